"""Shared helpers for the sigmaplan plot scripts: strict CSV loading and figure setup."""

import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend must be chosen first)
import numpy as np  # noqa: E402


def die(message):
    """Prints an error naming the script and exits with status 1."""
    print(f"{os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    sys.exit(1)


def read_csv(path, header, text_columns=(), allow_empty=False):
    """Reads a CSV file whose first line must be exactly `header`.

    Returns a dict column -> numpy array: float64 for numeric columns (empty cells
    and 'nan' become NaN), str for the columns named in `text_columns`.
    Exits with a clear message when the file is missing, the header differs,
    a row has the wrong width, a number does not parse, or (unless allow_empty)
    there are no data rows.
    """
    if not os.path.isfile(path):
        die(f"{path}: file not found")
    with open(path, newline="") as f:
        reader = csv.reader(f)
        found = next(reader, None)
        found = [c.strip() for c in found] if found else []
        if found != list(header):
            die(f"{path}: bad header\n  expected: {','.join(header)}\n"
                f"  found:    {','.join(found)}")
        rows, line_nos = [], []
        for line_no, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                die(f"{path}:{line_no}: expected {len(header)} fields, got {len(row)}")
            rows.append(row)
            line_nos.append(line_no)
    if not rows and not allow_empty:
        die(f"{path}: no data rows")

    data = {}
    for i, name in enumerate(header):
        cells = [row[i].strip() for row in rows]
        if name in text_columns:
            data[name] = np.array(cells, dtype=str)
            continue
        values = np.empty(len(cells), dtype=float)
        for j, cell in enumerate(cells):
            try:
                values[j] = float(cell) if cell else np.nan
            except ValueError:
                die(f"{path}:{line_nos[j]}: column '{name}': not a number: {cell!r}")
        data[name] = values
    return data


def zero_line(ax):
    """Dashed y = 0 reference line (contact / constraint boundary)."""
    ax.axhline(0.0, color="black", linestyle="--", linewidth=1.0)


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"wrote {path}")
