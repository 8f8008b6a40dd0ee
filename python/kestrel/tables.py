"""Tables as lists of records (dicts), and as pandas DataFrames when pandas is there."""

import csv
import io


_TEXT_COLUMNS = {"variant", "baseline", "status"}


def _value(column, text):
    """A CSV field: None when empty, int or float when it is a number (nan
    included), else the text; names (variant, baseline, status) stay text."""
    if column in _TEXT_COLUMNS:
        return text
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def require_pandas(what):
    """pandas, or an ImportError saying what needs it and what to use instead."""
    try:
        import pandas
    except ImportError as e:
        raise ImportError(
            f"{what} needs pandas, which is not installed (apt-get install python3-pandas, "
            f"or pip install pandas); without it use .records (a list of dicts)") from e
    return pandas


class Table:
    """One CSV table an experiment wrote: ``columns`` in file order,
    ``records`` one dict per row (numbers as int or float, empty fields as
    None, names as text)."""

    def __init__(self, name, csv_text, path=None):
        self.name = name
        self.path = path  #: the CSV file it was written to, when there is one
        self.csv = csv_text
        rows = list(csv.reader(io.StringIO(csv_text)))
        self.columns = rows[0] if rows else []
        self.records = [{c: _value(c, v) for c, v in zip(self.columns, r)} for r in rows[1:] if r]

    def __len__(self):
        return len(self.records)

    def __iter__(self):
        return iter(self.records)

    def __getitem__(self, i):
        return self.records[i]

    def to_pandas(self):
        """The table as a pandas.DataFrame (ImportError when pandas is not installed)."""
        pandas = require_pandas(f"Table.to_pandas ({self.name})")
        return pandas.DataFrame.from_records(self.records, columns=self.columns)

    def __repr__(self):
        return f"<kestrel.Table {self.name}: {len(self.records)} rows, columns {self.columns}>"
