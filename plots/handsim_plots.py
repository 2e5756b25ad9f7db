"""Shared helpers for the handsim plot scripts.

Reads only the files `handsim run` / `handsim sweep` write (trajectory.csv,
meta.json, summary.csv, sweep.json); never imports the C++ build. SI units in the
files; degrees and millimetres only on the plots (deg(), mm()).

Output is deterministic: fixed figure sizes and dpi, the Agg backend, and no dates
or software versions embedded in PNG/PDF/SVG metadata (save_figure()).
"""

import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

DPI = 150
FIGSIZE_SINGLE = (8.0, 6.0)   # inches
FIGSIZE_WIDE = (11.0, 6.5)

# One colour per finger, the same in every figure (F1, F2, F3, then others).
FINGER_COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
FAILED_COLOR = "#b0b0b0"
FAILED_HATCH = "xx"

TRAJECTORY = "trajectory.csv"
TRAJECTORY_PARTIAL = "trajectory.partial.csv"


class InputError(Exception):
    """A missing or malformed input file; the message names the path."""


def apply_style():
    """Fixed rcParams so every figure looks alike and output bytes are reproducible."""
    matplotlib.rcdefaults()
    matplotlib.rcParams.update({
        "figure.dpi": DPI,
        "savefig.dpi": DPI,
        "font.size": 9,
        "axes.titlesize": 10,
        "axes.labelsize": 9,
        "legend.fontsize": 8,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "lines.linewidth": 1.4,
        "svg.hashsalt": "handsim",
        "pdf.compression": 6,
        "path.simplify": False,
    })


def deg(x_rad):
    """rad -> deg (arrays or scalars)."""
    return np.degrees(x_rad)


def mm(x_m):
    """m -> mm (arrays or scalars)."""
    return np.asarray(x_m, dtype=float) * 1e3


def _to_float(text):
    text = text.strip()
    if text == "":
        return math.nan
    return float(text)  # accepts nan, -nan, inf, -inf and full-precision decimals


def read_csv_columns(path):
    """Reads a numeric CSV with a header row into (header, {name: float array}).

    Empty fields become nan. A last line cut short (a run killed mid-write) is dropped.
    Raises InputError naming the path for a missing file, no header, or a bad value.
    """
    if not os.path.isfile(path):
        raise InputError(f"{path}: file not found")
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows or not rows[0]:
        raise InputError(f"{path}: empty file (expected a header row)")
    header = [h.strip() for h in rows[0]]
    body = rows[1:]
    if body and len(body[-1]) != len(header):
        body = body[:-1]  # truncated last line of a partial file
    values = np.full((len(body), len(header)), math.nan)
    for i, row in enumerate(body):
        if len(row) != len(header):
            raise InputError(f"{path}:{i + 2}: {len(row)} fields, header has {len(header)}")
        for j, cell in enumerate(row):
            try:
                values[i, j] = _to_float(cell)
            except ValueError:
                raise InputError(f"{path}:{i + 2}: column '{header[j]}': not a number: {cell!r}") from None
    return header, {name: values[:, j] for j, name in enumerate(header)}


def read_json(path, required=True, keys=()):
    """Parsed JSON, or None when absent and not required. Raises InputError naming the
    path for invalid JSON or a missing one of `keys` (top-level)."""
    if not os.path.isfile(path):
        if required:
            raise InputError(f"{path}: file not found")
        return None
    try:
        with open(path, encoding="utf-8") as f:
            j = json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: invalid JSON: {e}") from None
    missing = [k for k in keys if k not in j]
    if missing:
        raise InputError(f"{path}: missing key(s) {', '.join(missing)}")
    return j


def read_csv_rows(path, needed=(), allow_empty=True):
    """A CSV's rows as dicts of strings (mixed text and number columns, e.g. grasps.csv).
    Raises InputError naming the path for a missing file, no rows (unless allow_empty)
    or a missing one of the `needed` columns."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: file not found")
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        header = reader.fieldnames or []
    if not rows and not allow_empty:
        raise InputError(f"{path}: no rows")
    missing = [c for c in needed if c not in header]
    if missing and header:  # an empty file is "no rows", not missing columns
        raise InputError(f"{path}: missing column(s) {', '.join(missing)}")
    return rows


def cell(row, key, path):
    """row[key] of read_csv_rows as a float; InputError naming the path and column otherwise."""
    try:
        return float(row[key])
    except (TypeError, ValueError):
        raise InputError(f"{path}: column {key}: not a number: {row[key]!r}") from None


class Run:
    """One `handsim run` output folder: trajectory columns + meta.json.

    header: column names in file order; cols: name -> array; meta: dict (may be {});
    partial: True when only trajectory.partial.csv exists (a failed run).
    """

    def __init__(self, run_dir):
        if not os.path.isdir(run_dir):
            raise InputError(f"{run_dir}: run directory not found")
        full = os.path.join(run_dir, TRAJECTORY)
        part = os.path.join(run_dir, TRAJECTORY_PARTIAL)
        if os.path.isfile(full):
            self.csv_path, self.partial = full, False
        elif os.path.isfile(part):
            self.csv_path, self.partial = part, True
        else:
            raise InputError(f"{run_dir}: no {TRAJECTORY} or {TRAJECTORY_PARTIAL} in this directory")
        self.dir = run_dir
        self.header, self.cols = read_csv_columns(self.csv_path)
        if "time_s" not in self.cols:
            raise InputError(f"{self.csv_path}: no 'time_s' column")
        self.meta = read_json(os.path.join(run_dir, "meta.json"), required=False) or {}
        if self.meta.get("status") == "failed":
            self.partial = True
        self.t = self.cols["time_s"]

    @property
    def name(self):
        return os.path.basename(os.path.normpath(self.dir))

    def has(self, column):
        return column in self.cols

    def columns_ending(self, suffix):
        """Names (file order) of columns ending in suffix, with the suffix stripped."""
        return [h[: -len(suffix)] for h in self.header if h.endswith(suffix)]

    def joints(self):
        """Moving joints (those with a `_q_rad` column), file order."""
        return self.columns_ending("_q_rad")

    def actuated_joints(self):
        """Joints with a reference (`_qdes_rad`), file order."""
        return self.columns_ending("_qdes_rad")

    def fingertips(self):
        """Fingers with a tracked tip (`<f>_tip_x_m`), file order."""
        return self.columns_ending("_tip_x_m")

    def contacts(self):
        """Contacts with a normal-force column (`<c>_fn_N`), file order."""
        return self.columns_ending("_fn_N")

    def status_note(self):
        """'' for a complete run; else a short note for titles."""
        if not self.partial:
            return ""
        t_end = self.meta.get("t_end_s")
        reason = self.meta.get("reason") or ""
        note = "partial run"
        if t_end is not None:
            note += f": failed at t = {float(t_end):.4g} s"
        if reason:
            note += f" ({shorten(reason, 60)})"
        return note


def shorten(text, n):
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[: n - 1] + "\u2026"


def title_with_status(title, run):
    note = run.status_note()
    return f"{title}\n[{note}]" if note else title


def finger_color(i):
    return FINGER_COLORS[i % len(FINGER_COLORS)]


def new_figure(size=FIGSIZE_SINGLE):
    return plt.figure(figsize=size, dpi=DPI, layout="constrained")


def save_figure(fig, out_dir, stem, pdf=False):
    """Writes out_dir/stem.png (and .pdf) without dates or version metadata; returns paths."""
    os.makedirs(out_dir, exist_ok=True)
    paths = [os.path.join(out_dir, stem + ".png")]
    fig.savefig(paths[0], format="png", dpi=DPI, metadata={"Software": None})
    if pdf:
        paths.append(os.path.join(out_dir, stem + ".pdf"))
        fig.savefig(paths[1], format="pdf", dpi=DPI,
                    metadata={"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None})
    plt.close(fig)
    for p in paths:
        print(f"wrote {p}")
    return paths


def finite(a):
    a = np.asarray(a, dtype=float)
    return a[np.isfinite(a)]


def spans_decades(values, decades):
    """True when all values are > 0 and max/min exceeds 10**decades."""
    v = finite(values)
    if v.size == 0 or np.any(v <= 0):
        return False
    return v.max() / v.min() > 10.0 ** decades


def all_positive(values):
    v = finite(values)
    return v.size > 0 and bool(np.all(v > 0))


def run_main(main):
    """Runs main(argv) and turns InputError into 'error: ...' on stderr with exit code 2."""
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
