#!/usr/bin/env python3
"""Reads reports/metrics.parquet with pyarrow (an independent Parquet reader)
and checks it holds exactly the rows of the run folders' metrics.csv files
that `o2a report` covered, value for value.

    python3 scripts/check_metrics_parquet.py [results] [reports/metrics.parquet]

Needs pyarrow (pip install pyarrow). Exits 1 on a difference."""
import csv
import json
import math
import pathlib
import sys

import pyarrow.parquet as pq


def rows_of(results):
    rows = []
    for run in sorted(p for p in pathlib.Path(results).glob("*/*") if p.is_dir()):
        exp = run.parent.name
        if exp == "baselines" or exp.startswith("nightly"):
            continue
        meta = run / "run.json"
        if not meta.is_file() or not (run / "metrics.csv").is_file():
            continue
        if json.loads(meta.read_text()).get("status") != "complete":
            continue
        with open(run / "metrics.csv") as f:
            for r in csv.DictReader(f):
                rows.append((r["experiment"], r["variant"], int(r["seed"]), int(r["step"]),
                             r["metric"], float(r["value"])))
    return rows


def main():
    results = sys.argv[1] if len(sys.argv) > 1 else "results"
    path = sys.argv[2] if len(sys.argv) > 2 else "reports/metrics.parquet"
    t = pq.read_table(path).to_pydict()
    got = list(zip(t["experiment"], t["variant"], t["seed"], t["step"], t["metric"], t["value"]))
    want = rows_of(results)
    same = len(got) == len(want) and all(
        a[:5] == b[:5] and (a[5] == b[5] or (math.isnan(a[5]) and math.isnan(b[5])))
        for a, b in zip(got, want))
    print(f"{path}: {len(got)} rows, metrics.csv files: {len(want)} rows; "
          f"columns {list(t)}; {'identical' if same else 'DIFFERENT'}")
    sys.exit(0 if same else 1)


if __name__ == "__main__":
    main()
