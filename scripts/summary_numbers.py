#!/usr/bin/env python3
"""Writes the numbers of `cipg run` output folders as a generated numbers file (docs/generated/).

    summary_numbers.py OUT.md TITLE WRITTEN_BY NAME=FOLDER [NAME=FOLDER ...]

For every folder's summary.csv, every metric with a mean column and every iteration, two keys:
"NAME.METRIC.ITERATION" ("mean [lo, hi]", the 95% percentile bootstrap interval of summary.csv)
and "NAME.METRIC.ITERATION.mean", numbers to 4 significant digits as cipg prints them. The rows
have the form tests/test_quoted_numbers.cc reads; WRITTEN_BY names the commands and the commit.
"""
import csv
import os
import sys


def fmt(text):
    return f"{float(text):.4g}"


def main():
    if len(sys.argv) < 5:
        print(__doc__, file=sys.stderr)
        return 2
    out, title, written_by = sys.argv[1], sys.argv[2], sys.argv[3]
    rows = []
    for spec in sys.argv[4:]:
        name, _, folder = spec.partition("=")
        path = os.path.join(folder, "summary.csv")
        if not name or not os.path.exists(path):
            print(f"summary_numbers: no {path} for '{spec}'", file=sys.stderr)
            return 2
        with open(path, newline="") as f:
            table = list(csv.DictReader(f))
        metrics = [c[: -len("_mean")] for c in table[0] if c.endswith("_mean") and not c.startswith("p_left_")]
        for row in table:
            for m in metrics:
                if not row[m + "_mean"]:
                    continue
                key = f"{name}.{m}.{row['iteration']}"
                rows.append((key, f"{fmt(row[m + '_mean'])} [{fmt(row[m + '_lo'])}, {fmt(row[m + '_hi'])}]",
                             f"{name}: {m} after {row['iteration']}, mean [95% percentile bootstrap interval] over {row['runs_used']} runs"))
                rows.append((key + ".mean", fmt(row[m + "_mean"]), f"{name}: {m} after {row['iteration']}, mean"))
    with open(out, "w") as f:
        f.write(f"# {title} (generated)\n\nWritten by {written_by}. Regenerate with `scripts/generate_docs.sh`.\n\n")
        f.write("| key | value | what |\n|---|---|---|\n")
        for key, value, what in rows:
            f.write(f'| <a id="{key}"></a>`{key}` | {value} | {what} |\n')
    return 0


if __name__ == "__main__":
    sys.exit(main())
