"""Kestrel's exceptions: the engine's error family (engine/include/kestrel/error.hpp).

The messages are the ones the ``kestrel`` command prints: a configuration
error names ``file:line:column: key.path: message`` (every problem at once,
one per line), a data error names the file (and line or message index), a
plugin error names the library file.
"""

from typing import NamedTuple


class Diagnostic(NamedTuple):
    """One configuration problem (kestrel::Diagnostic)."""

    file: str        #: the file ("<command line>" for an override)
    line: int        #: 1-based; 0 when unknown
    column: int      #: 1-based; 0 when unknown
    key_path: str    #: e.g. "factors.position.sigma"
    message: str     #: what was expected, what was found

    def __str__(self):
        where = self.file or "<unknown>"
        if self.line > 0:
            where += f":{self.line}"
            if self.column > 0:
                where += f":{self.column}"
        return f"{where}: {self.key_path + ': ' if self.key_path else ''}{self.message}"


class Error(Exception):
    """Base of every error Kestrel reports (kestrel::Error)."""


class ConfigError(Error):
    """Configuration problems, all of them: ``diagnostics`` is a list of Diagnostic."""

    def __init__(self, message, diagnostics=()):
        super().__init__(message)
        self.diagnostics = list(diagnostics)


class DataError(Error):
    """Bad input data: the message names the file (and line or message index)."""


class PluginError(Error):
    """A plugin that cannot be found, loaded or used."""


class HealthError(Error):
    """The run ended, its outputs are written, and its health check failed:
    the estimate diverged (always an error, as ``kestrel run`` exits 3), or it
    has warnings under ``strict=True`` (``kestrel run --strict`` exits 5).
    ``result`` is the run's Result."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


class ExperimentError(Error):
    """Some simulations or runs of an experiment failed (``kestrel experiment``
    exits 3), raised with ``check=True``; ``result`` is the ExperimentResult."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result
