#!/usr/bin/env python3
"""Writes the sample log: the first N seconds of the figure-of-eight example data
(kestrel-figure8-sim output) as one JSON object per line, in time order."""
import csv, heapq, json, sys

src, dst, seconds = sys.argv[1], sys.argv[2], float(sys.argv[3]) if len(sys.argv) > 3 else 10.0
streams = [("/uav/imu", "imu", "imu.csv"), ("/uav/position", "position", "position.csv"),
           ("/uav/truth", "pose", "truth.csv")]
rows = []
for topic, typ, name in streams:
    with open(f"{src}/{name}") as f:
        r = csv.reader(f)
        next(r)
        t0 = None
        for row in r:
            t = float(row[0])
            t0 = t if t0 is None else t0
            if t - t0 > seconds:
                break
            rows.append((t, row[0], topic, typ, [float(v) for v in row[1:]]))
rows.sort(key=lambda x: x[0])
with open(dst, "w") as out:
    out.write("# figure-of-eight sample: t (s, exact text), topic, type, values\n")
    for _, t, topic, typ, values in rows:
        out.write(json.dumps({"t": t, "topic": topic, "type": typ, "values": values}) + "\n")
