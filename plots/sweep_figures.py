#!/usr/bin/python3
"""Sweep figures from a `handsim sweep` output folder, for any experiment kind.

  sweep_figures.py SWEEP_DIR [--out DIR] [--pdf] [--x PATH] [--line PATH] [--metric NAME]

summary.csv has the columns run_index, run_id, one per swept parameter path, status,
t_end_s, the kind's metrics, reason. The metrics are the numeric columns between t_end_s
and reason (known names get a descriptive axis label, others keep the column name).
Figures, each made only when the summary supports it:

sweep_peak_force.png      peak contact force (peak_fn_N) vs the --x parameter, one line per
                          value of the --line parameter (log axes where all values are > 0).
                          Made when summary.csv has peak_fn_N (trajectory sweeps).
sweep_heatmap_<NAME>.png  the metric NAME over the --x and --line parameters (log axes where
                          the values span more than 2 decades; with more than two swept
                          parameters the maximum over the rest). Made for every sweep with
                          two or more parameters; NAME is --metric, by default peak_fn_N,
                          else epsilon, else the first metric column.
grasp_sweep_epsilon.png   grasp sweeps (summary.csv has epsilon and force_closure): the
                          GraspIt! epsilon (L1) quality over --x (x axis) and --line (y axis),
                          one equal-sized cell per parameter pair, coloured by epsilon with a
                          colour bar; cells that are not force closure are hatched and labelled
                          "no force closure"; every cell shows its epsilon (3 decimals) and
                          number of contacts. With one swept parameter: epsilon vs that
                          parameter as a line, non-closure points hollow. With more than two
                          parameters: the best run (largest epsilon) over the rest.

Defaults: --x is the swept path containing 'stiffness' (else the first), --line the first
other swept path. Failed runs (status != ok) are shown as missing: a gap in the lines with
a grey x at their abscissa, a grey hatched cell in the heat maps; they are listed under
the plots and on stdout. Parameter axes are labelled with the object name and unit when
the path says so (objects.0.position_mm.1 -> "mug position y (mm)", objects.0.mu -> "mug
friction coefficient μ"), followed by the path. --pdf also writes a .pdf of each figure.
--out defaults to SWEEP_DIR. Output is deterministic (fixed size and dpi, no dates or
versions in the metadata): the same input gives byte-identical files. Exit code 2 with a
message naming the path for missing or malformed input, or a --metric that is not a
metric column of summary.csv (the message lists them).
"""

import argparse
import csv
import math
import os
import re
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
    # trajectory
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
    # grasp (GraspIt!-style quality of the final grasp)
    "force_closure": "force closure (1 = yes, 0 = no)",
    "epsilon": "\u03b5 (GraspIt! L1 quality)",
    "volume": "GWS volume",
    "min_facet_margin": "min GWS facet margin (signed distance of the origin)",
    "num_contacts": "number of contacts",
    "links_in_contact": "links in contact",
    "breakaways": "breakaways (clutch slips)",
    "first_breakaway_s": "time of first breakaway (s)",
    # teleop
    "frames": "recording frames used",
    "flagged_frames": "flagged frames",
    "via_points": "via points",
    "max_tip_error_at_via_points_m": "max fingertip error at via points (m)",
    "rms_tip_error_at_via_points_m": "RMS fingertip error at via points (m)",
    "max_joint_error_rad": "max joint error (rad)",
    "max_feedback_force_N": "max feedback force (N)",
    # tendon
    "tension_N": "tendon tension (N)",
    "phalanges_in_contact": "phalanges in contact",
    "max_torque_residual_Nm": "max joint torque residual (N\u00b7m)",
    "max_joint_speed_rad_per_s": "max joint speed (rad/s)",
    "force_closure_frictionless": "frictionless force closure (1 = yes, 0 = no)",
}
FIXED = ["run_index", "run_id", "status", "t_end_s", "reason"]
PHALANX_FN = re.compile(r"^(\w+?)_phalanx(\d+)_fn_N$")
GRASP_REQUIRED = ("epsilon", "force_closure")
NO_CLOSURE_COLOR = "#f4f4f4"
NO_CLOSURE_HATCH = "///"


def metric_label(name):
    """Axis label of a metric column: the known description, else the column name."""
    if name in METRICS:
        return METRICS[name]
    m = PHALANX_FN.match(name)
    if m:
        return f"{m.group(1).upper()} phalanx {m.group(2)} normal force (N)"
    return name


# Unit suffixes of config keys (longest first) -> how the unit reads on an axis.
UNITS = [("_N_s_per_m", "N\u00b7s/m"), ("_Nms_per_rad", "N\u00b7m\u00b7s/rad"), ("_Nm_per_rad", "N\u00b7m/rad"),
         ("_deg_per_s", "deg/s"), ("_rad_per_s", "rad/s"), ("_m_per_s2", "m/s\u00b2"), ("_m_per_s", "m/s"),
         ("_N_per_m", "N/m"), ("_s_per_m", "s/m"), ("_Nm", "N\u00b7m"), ("_mm", "mm"), ("_deg", "deg"),
         ("_rad", "rad"), ("_kg", "kg"), ("_m", "m"), ("_s", "s"), ("_N", "N")]
WORDS = {"mu": "friction coefficient \u03bc", "kp": "Kp", "kd": "Kd", "ki": "Ki", "rpy": "rpy",
         "xyz": "xyz"}


def param_label(sweep, path):
    """'<object> <quantity> [x|y|z] (<unit>)  [path]' for a swept config path."""
    parts = path.split(".")
    idx = None
    if len(parts) > 1 and parts[-1].isdigit():
        idx = int(parts[-1])
        parts = parts[:-1]
    key = parts[-1]
    unit = ""
    for suffix, text in UNITS:
        if key.endswith(suffix) and len(key) > len(suffix):
            key, unit = key[: -len(suffix)], text
            break
    words = WORDS.get(key, key.replace("_", " "))
    if idx is not None:
        words += " " + ("xyz"[idx] if idx < 3 and key in ("position", "size", "base_xyz", "normal", "xyz")
                        else ("roll", "pitch", "yaw")[idx] if idx < 3 and key in ("rpy", "base_rpy")
                        else f"[{idx}]")
    owner = ""
    if len(parts) >= 3 and parts[0] == "objects" and parts[1].isdigit():
        owner = sweep.object_name(int(parts[1]))
    elif len(parts) >= 2:
        owner = parts[-2].replace("_", " ")
    text = f"{owner} {words}".strip()
    if unit:
        text += f" ({unit})"
    return f"{text}  [{path}]" if text != path else path


def short_param(path):
    return path.split(".")[-1] if not path.split(".")[-1].isdigit() else ".".join(path.split(".")[-2:])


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
        else:  # the columns between run_id and status
            lo = self.header.index("run_id") + 1
            params = [h for h in self.header[lo:self.header.index("status")] if h not in FIXED]
        if not params:
            raise hp.InputError(f"{self.path}: no parameter columns")
        self.params = params
        self.metrics = self._metric_columns()
        self.mode = spec.get("mode", "product")
        self.name = os.path.basename(os.path.normpath(sweep_dir))
        self._objects = None

    def _metric_columns(self):
        """Numeric columns between t_end_s (else status) and reason (else the end)."""
        start = self.header.index("t_end_s" if "t_end_s" in self.header else "status") + 1
        end = self.header.index("reason") if "reason" in self.header else len(self.header)
        out = []
        for h in self.header[start:end]:
            if h in self.params or h in FIXED:
                continue
            cells = [r.get(h, "") for r in self.rows]
            try:
                [float(c) for c in cells if c != ""]
            except ValueError:
                continue  # e.g. a vector-valued metric written as JSON text
            out.append(h)
        return out

    def object_name(self, k):
        """objects[k].name from the first run's meta.json config, else 'object k'."""
        if self._objects is None:
            self._objects = []
            for r in self.rows:
                meta = hp.read_json(os.path.join(self.dir, "runs", r["run_id"], "meta.json"), required=False)
                objs = ((meta or {}).get("config") or {}).get("objects")
                if isinstance(objs, list):
                    self._objects = objs
                    break
        if k < len(self._objects) and isinstance(self._objects[k], dict) and self._objects[k].get("name"):
            return str(self._objects[k]["name"])
        return f"object {k}"

    def is_grasp(self):
        return all(m in self.metrics for m in GRASP_REQUIRED)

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
        reason = meta.get("reason") or row.get("reason") or ""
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
        self.label = param_label(sweep, path)
        texts = [r[path] for r in sweep.rows]
        try:
            vals = [float(v) for v in texts]
            self.numeric = True
            self.levels = sorted(set(vals))
            self.pos = dict(zip(texts, vals))
            self.raw = {}
            for t, v in zip(texts, vals):
                self.raw.setdefault(v, t)
        except ValueError:
            self.numeric = False
            self.levels = sorted(set(texts))
            self.pos = {t: float(self.levels.index(t)) for t in texts}
        self.log = self.numeric and len(self.levels) > 1 and hp.all_positive(self.levels)

    def value(self, row):
        return self.pos[row[self.path]]

    def text(self, v):
        return self.levels[int(v)] if not self.numeric else f"{v:.4g}"

    def as_written(self, v):
        """The level as summary.csv writes it (1.0 stays 1.0); categories as they are."""
        return self.raw.get(v, self.text(v)) if self.numeric else v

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
        set_label(self.label)


def params_text(sweep, row):
    return ", ".join(f"{short_param(p)}={row[p]}" for p in sweep.params)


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
        label = ", ".join(f"{short_param(p)} = {v}" for p, v in zip(key_params, k)) or "all runs"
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
    ax.set_ylabel(metric_label(metric))
    ax.legend(loc="best")
    ax.set_title(f"{metric_label(metric)} vs {short_param(x_path)} \u2014 sweep {sweep.name}")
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
    cb.set_label(metric_label(metric))
    rest = [p for p in sweep.params if p not in (x_path, y_path)]
    title = f"{metric_label(metric)} \u2014 sweep {sweep.name}"
    if rest:
        title += f"\n(max over {', '.join(short_param(p) for p in rest)})"
    ax.set_title(title)
    if failed_cell.any():
        ax.legend(handles=[Patch(facecolor=hp.FAILED_COLOR, hatch=hp.FAILED_HATCH, edgecolor="dimgrey",
                                 label="failed run")], loc="upper left", bbox_to_anchor=(0.0, -0.12),
                  fontsize=7.5)
    safe = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in metric)
    return hp.save_figure(fig, out_dir, f"sweep_heatmap_{safe}", pdf)


def grasp_cells(sweep, xa, ya):
    """Per (y, x) cell: the best ok run (largest epsilon) and whether all its runs failed."""
    levels = lambda a: a.levels if a is not None else [0.0]  # noqa: E731
    nx, ny = len(levels(xa)), len(levels(ya))
    best = [[None] * nx for _ in range(ny)]
    failed = np.zeros((ny, nx), dtype=bool)
    count = np.zeros((ny, nx), dtype=int)

    def index(a, r):
        if a is None:
            return 0
        return a.levels.index(a.value(r)) if a.numeric else int(a.value(r))

    for r in sweep.rows:
        i, j = index(ya, r), index(xa, r)
        count[i, j] += 1
        if not sweep.ok(r):
            failed[i, j] = True
            continue
        eps = sweep.metric(r, "epsilon")
        cur = best[i][j]
        if cur is None or (np.isfinite(eps) and not eps <= sweep.metric(cur, "epsilon")):
            best[i][j] = r
    for i in range(ny):
        for j in range(nx):
            if best[i][j] is not None:
                failed[i, j] = False
    return best, failed, count


def grasp_cell_text(sweep, row):
    """(force closure?, epsilon, 'ε = 0.123\\n10 contacts')."""
    eps = sweep.metric(row, "epsilon")
    fc = sweep.metric(row, "force_closure") == 1.0
    lines = [f"\u03b5 = {eps:.3f}" if np.isfinite(eps) else "\u03b5 = n/a"]
    if "num_contacts" in sweep.metrics:
        n = sweep.metric(row, "num_contacts")
        lines.append(f"{int(n)} contact{'s' if n != 1 else ''}" if np.isfinite(n) else "contacts: n/a")
    return fc, eps, lines


def grasp_title(sweep, rest, n_fc):
    n_ok = len(sweep.rows) - len(sweep.failed())
    title = (f"grasp quality \u03b5 (GraspIt! L1) \u2014 sweep {sweep.name}\n"
             f"{n_fc} of {len(sweep.rows)} runs force closure")
    if n_ok < len(sweep.rows):
        title += f", {len(sweep.rows) - n_ok} failed"
    if rest:
        title += f"; best run over {', '.join(short_param(p) for p in rest)}"
    return title


def grasp_figure(sweep, x_path, y_path, out_dir, pdf):
    """grasp_sweep_epsilon.png: epsilon over the two parameters (a line with one)."""
    xa = Axis(sweep, x_path)
    ya = Axis(sweep, y_path) if y_path else None
    rest = [p for p in sweep.params if p not in (x_path, y_path)]
    best, failed, count = grasp_cells(sweep, xa, ya)
    n_fc = sum(1 for r in sweep.rows if sweep.ok(r) and sweep.metric(r, "force_closure") == 1.0)
    fig = hp.new_figure(hp.FIGSIZE_SINGLE)
    ax = layout(fig, sweep)
    if ya is None:
        _grasp_line(sweep, ax, xa, best[0], failed[0])
    else:
        _grasp_grid(sweep, fig, ax, xa, ya, best, failed, count)
    ax.set_title(grasp_title(sweep, rest, n_fc))
    return hp.save_figure(fig, out_dir, "grasp_sweep_epsilon", pdf)


def _grasp_grid(sweep, fig, ax, xa, ya, best, failed, count):
    ax.grid(False)
    ny, nx = len(best), len(best[0])
    eps = np.full((ny, nx), np.nan)
    closure = np.zeros((ny, nx), dtype=bool)
    for i in range(ny):
        for j in range(nx):
            if best[i][j] is not None:
                closure[i, j], eps[i, j], _ = grasp_cell_text(sweep, best[i][j])
    shown = np.where(closure, eps, np.nan)
    vals = hp.finite(shown)
    hi = float(vals.max()) if vals.size else 1.0
    norm = mcolors.Normalize(vmin=0.0, vmax=hi if hi > 0 else 1.0)
    mesh = ax.pcolormesh(np.arange(nx + 1) - 0.5, np.arange(ny + 1) - 0.5, np.ma.masked_invalid(shown),
                         norm=norm, cmap="viridis", shading="flat")
    cmap = mesh.get_cmap()
    fs = 8 if max(nx, ny) <= 6 else 6.5
    for i in range(ny):
        for j in range(nx):
            box = (j - 0.5, i - 0.5)
            if best[i][j] is None:
                if failed[i, j]:
                    ax.add_patch(Rectangle(box, 1, 1, facecolor=hp.FAILED_COLOR, hatch=hp.FAILED_HATCH,
                                           edgecolor="dimgrey", linewidth=0.5))
                    text, color = "failed", "k"
                else:
                    text, color = "not run" if count[i, j] == 0 else "n/a", "dimgrey"
                ax.text(j, i, text, ha="center", va="center", fontsize=fs, color=color,
                        bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="none", alpha=0.85)
                        if failed[i, j] else None)
                continue
            fc, e, lines = grasp_cell_text(sweep, best[i][j])
            if fc:
                lum = np.dot(cmap(norm(e))[:3], [0.299, 0.587, 0.114])
                ax.text(j, i, "\n".join(lines), ha="center", va="center", fontsize=fs, linespacing=1.3,
                        color="k" if lum > 0.5 else "w")
            else:
                ax.add_patch(Rectangle(box, 1, 1, facecolor=NO_CLOSURE_COLOR, hatch=NO_CLOSURE_HATCH,
                                       edgecolor="#9a9a9a", linewidth=0.5))
                ax.text(j, i, "\n".join(["no force closure"] + lines), ha="center", va="center", fontsize=fs,
                        linespacing=1.3, color="k",
                        bbox=dict(boxstyle="round,pad=0.25", facecolor="white", edgecolor="none", alpha=0.9))
    # thin white lines between the cells
    for j in range(nx + 1):
        ax.axvline(j - 0.5, color="white", linewidth=1.0)
    for i in range(ny + 1):
        ax.axhline(i - 0.5, color="white", linewidth=1.0)
    ax.set_xticks(range(nx), [xa.as_written(v) for v in xa.levels])
    ax.set_yticks(range(ny), [ya.as_written(v) for v in ya.levels])
    ax.xaxis.set_minor_locator(mticker.NullLocator())
    ax.yaxis.set_minor_locator(mticker.NullLocator())
    ax.tick_params(length=0)
    ax.set_xlim(-0.5, nx - 0.5)
    ax.set_ylim(-0.5, ny - 0.5)
    ax.set_xlabel(xa.label)
    ax.set_ylabel(ya.label)
    cb = fig.colorbar(mesh, ax=ax)
    cb.set_label(METRICS["epsilon"] + " of force-closure grasps")
    handles = []
    if (~closure & np.array([[b is not None for b in row] for row in best])).any():
        handles.append(Patch(facecolor=NO_CLOSURE_COLOR, hatch=NO_CLOSURE_HATCH, edgecolor="#9a9a9a",
                             label="no force closure (\u03b5 = 0 by definition)"))
    if failed.any():
        handles.append(Patch(facecolor=hp.FAILED_COLOR, hatch=hp.FAILED_HATCH, edgecolor="dimgrey",
                             label="failed run"))
    if handles:
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.0, -0.13), ncol=len(handles),
                  fontsize=7.5, frameon=False)


def _grasp_line(sweep, ax, xa, best, failed):
    xs, ys, fcs, texts = [], [], [], []
    for j, r in enumerate(best):
        if r is None:
            continue
        fc, e, lines = grasp_cell_text(sweep, r)
        xs.append(xa.levels[j] if xa.numeric else float(j))
        ys.append(e)
        fcs.append(fc)
        texts.append(("" if fc else "no force closure\n") + "\n".join(lines))
    xs, ys, fcs = np.array(xs), np.array(ys), np.array(fcs, dtype=bool)
    ax.plot(xs, ys, color=hp.finger_color(0), linewidth=1.0, zorder=1)
    ax.plot(xs[fcs], ys[fcs], "o", color=hp.finger_color(0), markersize=6, zorder=2, label="force closure")
    if (~fcs).any():
        ax.plot(xs[~fcs], ys[~fcs], "o", markerfacecolor="white", markeredgecolor=hp.finger_color(1),
                markeredgewidth=1.5, markersize=6, zorder=2, label="no force closure")
    for x, y, t in zip(xs, ys, texts):
        ax.annotate(t, (x, y), xytext=(0, 8), textcoords="offset points", ha="center", va="bottom",
                    fontsize=7.5, linespacing=1.2)
    fx = [xa.levels[j] if xa.numeric else float(j) for j in range(len(best)) if failed[j]]
    if fx:
        tr = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
        ax.plot(fx, [0.03] * len(fx), "x", color="dimgrey", markersize=8, markeredgewidth=2, transform=tr,
                clip_on=False, label=f"failed run ({len(fx)}): no value")
    top = float(np.nanmax(ys)) if ys.size and np.isfinite(ys).any() else 1.0
    ax.set_ylim(-0.05 * max(top, 1e-3), 1.35 * max(top, 1e-3))
    if xa.numeric:
        ax.set_xticks(xa.levels, [xa.as_written(v) for v in xa.levels])
        pad = 0.08 * (xa.levels[-1] - xa.levels[0] if len(xa.levels) > 1 else 1.0)
        ax.set_xlim(xa.levels[0] - pad, xa.levels[-1] + pad)
    xa.apply(ax, "x", False)
    ax.set_ylabel(METRICS["epsilon"])
    ax.legend(loc="upper left")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("sweep_dir", metavar="SWEEP_DIR")
    ap.add_argument("--out", metavar="DIR", help="output folder (default: SWEEP_DIR)")
    ap.add_argument("--pdf", action="store_true", help="also write PDFs")
    ap.add_argument("--x", metavar="PATH", help="parameter on the x axis (default: the 'stiffness' one, else the first)")
    ap.add_argument("--line", metavar="PATH", help="parameter giving one line per value (heat map y axis)")
    ap.add_argument("--metric", metavar="NAME",
                    help="heat map metric (default: peak_fn_N, else epsilon, else the first metric column)")
    a = ap.parse_args(argv)
    sweep = Sweep(a.sweep_dir)
    for flag, p in (("--x", a.x), ("--line", a.line)):
        if p is not None and p not in sweep.params:
            raise hp.InputError(f"{sweep.path}: {flag} {p}: not a swept parameter "
                                f"(swept: {', '.join(sweep.params)})")
    metric = a.metric or next((m for m in ("peak_fn_N", "epsilon") if m in sweep.metrics),
                              sweep.metrics[0] if sweep.metrics else None)
    if a.metric is not None and a.metric not in sweep.metrics and a.metric != "t_end_s":
        raise hp.InputError(f"{sweep.path}: no metric column '{a.metric}' "
                            f"(metric columns: {', '.join(sweep.metrics) or 'none'})")
    x = a.x or next((p for p in sweep.params if "stiffness" in p), sweep.params[0])
    line = a.line or next((p for p in sweep.params if p != x), None)
    if line == x:
        raise hp.InputError(f"{sweep.path}: --line must differ from --x ({x})")
    out = a.out or a.sweep_dir
    hp.apply_style()
    for text in failure_lines(sweep, limit=len(sweep.rows)):
        print(f"failed run: {text}")
    made = []
    if "peak_fn_N" in sweep.metrics:
        made += line_figure(sweep, x, line, out, a.pdf)
    if line is None:
        print(f"note: {sweep.path}: one swept parameter, heat map skipped")
    elif metric is None:
        print(f"note: {sweep.path}: no numeric metric columns, heat map skipped")
    else:
        made += heatmap_figure(sweep, x, line, metric, out, a.pdf)
    if sweep.is_grasp():
        made += grasp_figure(sweep, x, line, out, a.pdf)
    if not made:
        print(f"note: {sweep.path}: no figure for these columns "
              f"(metrics: {', '.join(sweep.metrics) or 'none'})")
    return 0


if __name__ == "__main__":
    hp.run_main(main)
