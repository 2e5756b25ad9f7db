#!/usr/bin/python3
"""Sweep figures from a `handsim sweep` output folder.

  sweep_figures.py SWEEP_DIR [--out DIR] [--pdf] [--x PATH] [--line PATH] [--metric NAME]

sweep_peak_force.png      peak contact force (peak_fn_N) vs the --x parameter, one line per
                          value of the --line parameter (log axes where all values are > 0).
sweep_heatmap_<NAME>.png  the metric NAME (default peak_fn_N) over the --x and --line
                          parameters (log axes where the values span more than 2 decades).

Defaults: --x is the swept path containing 'stiffness' (else the first), --line the first
other swept path. Failed runs (status != ok) are shown as missing: a gap in the lines with
a grey x at their abscissa, a grey hatched cell in the heat map; they are listed under
the plots and on stdout. --out defaults to SWEEP_DIR. Exit code 2 with a message naming
the path for missing or malformed input.
"""

import argparse
import csv
import math
import os
import sys

import numpy as np
from matplotlib import colors as mcolors
from matplotlib import ticker as mticker
from matplotlib import transforms as mtransforms
from matplotlib.patches import Patch, Rectangle

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import handsim_plots as hp  # noqa: E402

METRICS = {
    "t_end_s": "end time (s)",
    "peak_fn_N": "peak contact force (N)",
    "t_peak_s": "time of peak force (s)",
    "steady_fn_N": "steady-state contact force (N)",
    "rms_joint_error_rad": "RMS joint error (rad)",
    "final_joint_error_rad": "final joint error (rad)",
    "rms_tip_error_m": "RMS fingertip error (m)",
    "final_tip_error_m": "final fingertip error (m)",
    "overshoot_rad": "overshoot (rad)",
    "settling_time_s": "settling time (s)",
    "saturated_samples": "saturated samples",
}
FIXED = ["run_index", "run_id", "status"] + list(METRICS)


class Sweep:
    """summary.csv (+ sweep.json) of one sweep folder."""

    def __init__(self, sweep_dir):
        if not os.path.isdir(sweep_dir):
            raise hp.InputError(f"{sweep_dir}: sweep directory not found")
        self.dir = sweep_dir
        self.path = os.path.join(sweep_dir, "summary.csv")
        if not os.path.isfile(self.path):
            raise hp.InputError(f"{sweep_dir}: no summary.csv in this directory")
        with open(self.path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            self.header = [h.strip() for h in (reader.fieldnames or [])]
            self.rows = [{k.strip(): (v or "").strip() for k, v in r.items() if k is not None} for r in reader]
        for need in ("run_id", "status"):
            if need not in self.header:
                raise hp.InputError(f"{self.path}: no '{need}' column")
        spec = hp.read_json(os.path.join(sweep_dir, "sweep.json"), required=False) or {}
        params = spec.get("parameters")
        if params:
            params = [p if isinstance(p, str) else p.get("path") for p in params]
            missing = [p for p in params if p not in self.header]
            if missing:
                raise hp.InputError(f"{self.path}: parameter column(s) {', '.join(missing)} "
                                    f"listed in sweep.json are missing")
        else:
            params = [h for h in self.header if h not in FIXED]
        if not params:
            raise hp.InputError(f"{self.path}: no parameter columns")
        self.params = params
        self.mode = spec.get("mode", "product")
        self.name = os.path.basename(os.path.normpath(sweep_dir))

    def ok(self, row):
        return row["status"] == "ok"

    def failed(self):
        return [r for r in self.rows if not self.ok(r)]

    def metric(self, row, name):
        """Float value, nan for failed runs, empty or non-numeric cells."""
        if not self.ok(row):
            return math.nan
        try:
            return float(row.get(name, ""))
        except ValueError:
            return math.nan

    def failure_reason(self, row):
        meta = hp.read_json(os.path.join(self.dir, "runs", row["run_id"], "meta.json"), required=False) or {}
        reason = meta.get("reason") or ""
        t_end = row.get("t_end_s") or meta.get("t_end_s")
        text = row["status"]
        if t_end not in (None, "", "nan"):
            text += f" at t = {float(t_end):.4g} s"
        if reason:
            text += f": {hp.shorten(reason, 50)}"
        return text


class Axis:
    """A swept parameter's values along a plot axis: numeric, or categories by index."""

    def __init__(self, sweep, path):
        self.path = path
        texts = [r[path] for r in sweep.rows]
        try:
            vals = [float(v) for v in texts]
            self.numeric = True
            self.levels = sorted(set(vals))
            self.pos = dict(zip(texts, vals))
        except ValueError:
            self.numeric = False
            self.levels = sorted(set(texts))
            self.pos = {t: float(self.levels.index(t)) for t in texts}
        self.log = self.numeric and len(self.levels) > 1 and hp.all_positive(self.levels)

    def value(self, row):
        return self.pos[row[self.path]]

    def text(self, v):
        return self.levels[int(v)] if not self.numeric else f"{v:.4g}"

    def edges(self, log):
        """Cell edges around each level (geometric midpoints on a log axis)."""
        if not self.numeric:
            return np.arange(len(self.levels) + 1) - 0.5
        v = np.asarray(self.levels, dtype=float)
        if log:
            lv = np.log10(v)
            mid = (lv[1:] + lv[:-1]) / 2
            d0 = (lv[1] - lv[0]) / 2 if len(lv) > 1 else 0.5
            d1 = (lv[-1] - lv[-2]) / 2 if len(lv) > 1 else 0.5
            return 10.0 ** np.concatenate([[lv[0] - d0], mid, [lv[-1] + d1]])
        mid = (v[1:] + v[:-1]) / 2
        d0 = (v[1] - v[0]) / 2 if len(v) > 1 else max(abs(v[0]) * 0.5, 0.5)
        d1 = (v[-1] - v[-2]) / 2 if len(v) > 1 else d0
        return np.concatenate([[v[0] - d0], mid, [v[-1] + d1]])

    def apply(self, ax, which, log):
        set_scale = ax.set_xscale if which == "x" else ax.set_yscale
        set_label = ax.set_xlabel if which == "x" else ax.set_ylabel
        if log:
            set_scale("log")
        if not self.numeric:
            (ax.set_xticks if which == "x" else ax.set_yticks)(range(len(self.levels)), self.levels)
        set_label(self.path)


def params_text(sweep, row):
    return ", ".join(f"{p.split('.')[-1]}={row[p]}" for p in sweep.params)


def failure_lines(sweep, limit=8):
    failed = sweep.failed()
    lines = [f"{r['run_id']} ({params_text(sweep, r)}): {sweep.failure_reason(r)}" for r in failed[:limit]]
    if len(failed) > limit:
        lines.append(f"... and {len(failed) - limit} more (see summary.csv)")
    return lines


def add_failure_list(fig, gs_cell, sweep):
    ax = fig.add_subplot(gs_cell)
    ax.axis("off")
    lines = failure_lines(sweep)
    head = f"failed runs ({len(sweep.failed())} of {len(sweep.rows)}), shown as missing:"
    ax.text(0.0, 1.0, "\n".join([head] + lines), va="top", ha="left", fontsize=7.5,
            family="monospace", transform=ax.transAxes)


def layout(fig, sweep):
    """Main axes (+ a text row listing failed runs when there are any)."""
    if sweep.failed():
        n = min(len(sweep.failed()), 9)
        gs = fig.add_gridspec(2, 1, height_ratios=[6, 0.35 + 0.17 * n])
        add_failure_list(fig, gs[1, 0], sweep)
        return fig.add_subplot(gs[0, 0])
    return fig.add_subplot(1, 1, 1)


def line_figure(sweep, x_path, line_path, out_dir, pdf, metric="peak_fn_N"):
    xa = Axis(sweep, x_path)
    others = [p for p in sweep.params if p not in (x_path,)]
    key_params = [line_path] + [p for p in others if p != line_path] if line_path else others
    groups = {}
    for r in sweep.rows:
        groups.setdefault(tuple(r[p] for p in key_params), []).append(r)

    def sort_key(k):
        out = []
        for v in k:
            try:
                out.append((0, float(v), ""))
            except ValueError:
                out.append((1, 0.0, v))
        return out

    fig = hp.new_figure(hp.FIGSIZE_SINGLE)
    ax = layout(fig, sweep)
    all_y = [sweep.metric(r, metric) for r in sweep.rows]
    y_log = hp.all_positive(all_y)
    for n, k in enumerate(sorted(groups, key=sort_key)):
        rows = sorted(groups[k], key=xa.value)
        x = np.array([xa.value(r) for r in rows])
        y = np.array([sweep.metric(r, metric) for r in rows])
        label = ", ".join(f"{p.split('.')[-1]} = {v}" for p, v in zip(key_params, k)) or "all runs"
        ax.plot(x, y, marker="o", markersize=4, color=hp.finger_color(n), label=label)
    failed = sweep.failed()
    if failed:
        tr = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
        fx = [xa.value(r) for r in failed]
        ax.plot(fx, [0.03] * len(fx), "x", color="dimgrey", markersize=8, markeredgewidth=2,
                transform=tr, clip_on=False, label=f"failed run ({len(failed)}): no value")
    xa.apply(ax, "x", xa.log)
    if y_log:
        ax.set_yscale("log")
    ax.set_ylabel(METRICS.get(metric, metric))
    ax.legend(loc="best")
    ax.set_title(f"{METRICS.get(metric, metric)} vs {x_path.split('.')[-1]} \u2014 sweep {sweep.name}")
    return hp.save_figure(fig, out_dir, "sweep_peak_force", pdf)


def heatmap_figure(sweep, x_path, y_path, metric, out_dir, pdf):
    xa, ya = Axis(sweep, x_path), Axis(sweep, y_path)
    x_log = xa.numeric and hp.spans_decades(xa.levels, 2)
    y_log = ya.numeric and hp.spans_decades(ya.levels, 2)
    nx, ny = len(xa.levels), len(ya.levels)
    grid = np.full((ny, nx), np.nan)
    failed_cell = np.zeros((ny, nx), dtype=bool)
    count = np.zeros((ny, nx), dtype=int)
    xi = {v: i for i, v in enumerate(xa.levels)} if xa.numeric else None
    yi = {v: i for i, v in enumerate(ya.levels)} if ya.numeric else None
    for r in sweep.rows:
        i = yi[ya.value(r)] if yi else int(ya.value(r))
        j = xi[xa.value(r)] if xi else int(xa.value(r))
        count[i, j] += 1
        v = sweep.metric(r, metric)
        if not sweep.ok(r):
            failed_cell[i, j] = True
        elif np.isfinite(v):
            grid[i, j] = v if np.isnan(grid[i, j]) else max(grid[i, j], v)
    failed_cell &= np.isnan(grid)

    fig = hp.new_figure(hp.FIGSIZE_SINGLE)
    ax = layout(fig, sweep)
    ax.grid(False)
    xe, ye = xa.edges(x_log), ya.edges(y_log)
    vals = hp.finite(grid)
    if vals.size and hp.spans_decades(vals, 2):
        norm = mcolors.LogNorm(vmin=vals.min(), vmax=vals.max())
    elif vals.size:
        lo, hi = float(vals.min()), float(vals.max())
        norm = mcolors.Normalize(vmin=lo, vmax=hi if hi > lo else lo + 1.0)
    else:
        norm = mcolors.Normalize(0.0, 1.0)
    mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(grid), norm=norm, cmap="viridis", shading="flat")
    cmap = mesh.get_cmap()
    for i in range(ny):
        for j in range(nx):
            x0, x1, y0, y1 = xe[j], xe[j + 1], ye[i], ye[i + 1]
            cx = math.sqrt(x0 * x1) if x_log else (x0 + x1) / 2
            cy = math.sqrt(y0 * y1) if y_log else (y0 + y1) / 2
            if failed_cell[i, j]:
                ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor=hp.FAILED_COLOR,
                                       hatch=hp.FAILED_HATCH, edgecolor="dimgrey", linewidth=0.5))
                ax.text(cx, cy, "failed", ha="center", va="center", fontsize=8, color="k")
            elif np.isfinite(grid[i, j]):
                lum = np.dot(cmap(norm(grid[i, j]))[:3], [0.299, 0.587, 0.114])
                ax.text(cx, cy, f"{grid[i, j]:.3g}", ha="center", va="center", fontsize=8,
                        color="k" if lum > 0.5 else "w")
            elif count[i, j] == 0:
                ax.text(cx, cy, "not run", ha="center", va="center", fontsize=7, color="dimgrey")
            else:
                ax.text(cx, cy, "n/a", ha="center", va="center", fontsize=7, color="dimgrey")
    xa.apply(ax, "x", x_log)
    ya.apply(ax, "y", y_log)
    if xa.numeric:
        ax.set_xticks(xa.levels, [xa.text(v) for v in xa.levels])
        ax.xaxis.set_minor_locator(mticker.NullLocator())
    if ya.numeric:
        ax.set_yticks(ya.levels, [ya.text(v) for v in ya.levels])
        ax.yaxis.set_minor_locator(mticker.NullLocator())
    ax.set_xlim(xe[0], xe[-1])
    ax.set_ylim(ye[0], ye[-1])
    cb = fig.colorbar(mesh, ax=ax)
    cb.set_label(METRICS.get(metric, metric))
    rest = [p for p in sweep.params if p not in (x_path, y_path)]
    title = f"{METRICS.get(metric, metric)} \u2014 sweep {sweep.name}"
    if rest:
        title += f"\n(max over {', '.join(p.split('.')[-1] for p in rest)})"
    ax.set_title(title)
    if failed_cell.any():
        ax.legend(handles=[Patch(facecolor=hp.FAILED_COLOR, hatch=hp.FAILED_HATCH, edgecolor="dimgrey",
                                 label="failed run")], loc="upper left", bbox_to_anchor=(0.0, -0.12),
                  fontsize=7.5)
    safe = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in metric)
    return hp.save_figure(fig, out_dir, f"sweep_heatmap_{safe}", pdf)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("sweep_dir", metavar="SWEEP_DIR")
    ap.add_argument("--out", metavar="DIR", help="output folder (default: SWEEP_DIR)")
    ap.add_argument("--pdf", action="store_true", help="also write PDFs")
    ap.add_argument("--x", metavar="PATH", help="parameter on the x axis (default: the 'stiffness' one)")
    ap.add_argument("--line", metavar="PATH", help="parameter giving one line per value (heat map y axis)")
    ap.add_argument("--metric", metavar="NAME", default="peak_fn_N", help="heat map metric (default peak_fn_N)")
    a = ap.parse_args(argv)
    sweep = Sweep(a.sweep_dir)
    for flag, p in (("--x", a.x), ("--line", a.line)):
        if p is not None and p not in sweep.params:
            raise hp.InputError(f"{sweep.path}: {flag} {p}: not a swept parameter "
                                f"(swept: {', '.join(sweep.params)})")
    for m in (a.metric, "peak_fn_N"):
        if m not in sweep.header:
            avail = [h for h in sweep.header if h in METRICS or h not in sweep.params + FIXED]
            raise hp.InputError(f"{sweep.path}: no metric column '{m}' (columns: {', '.join(avail)})")
    x = a.x or next((p for p in sweep.params if "stiffness" in p), sweep.params[0])
    line = a.line or next((p for p in sweep.params if p != x), None)
    if line == x:
        raise hp.InputError(f"{sweep.path}: --line must differ from --x ({x})")
    out = a.out or a.sweep_dir
    hp.apply_style()
    for text in failure_lines(sweep, limit=len(sweep.rows)):
        print(f"failed run: {text}")
    line_figure(sweep, x, line, out, a.pdf)
    if line is None:
        print(f"note: {sweep.path}: one swept parameter, heat map skipped")
    else:
        heatmap_figure(sweep, x, line, a.metric, out, a.pdf)
    return 0


if __name__ == "__main__":
    hp.run_main(main)
