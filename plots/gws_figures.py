#!/usr/bin/python3
"""Grasp wrench space figures from a kind-grasp run folder (`handsim run`).

  gws_figures.py GRASP_DIR [--out DIR]

gws_force.png   the final GWS sliced at zero torque: the force space (forces per unit
                total normal force), from gws_force.json.
gws_torque.png  the final GWS sliced at zero force: the torque space (torque / rho),
                from gws_torque.json.
gws_force_worst.png, gws_torque_worst.png  GraspIt!'s worst-case slices: the force space
                at the torque of the boundary wrench epsilon * w (w = worst_case_wrench) and the
                torque space at its force (gws_*_worst.json; drawn when present).
grasp_quality.png  number of contacts, force closure and epsilon vs time (grasp.csv).

Each polytope is drawn as its outward triangles (mpl_toolkits.mplot3d) with the origin
marked; an empty slice (not force closure) is drawn as a note naming the reason.
Deterministic output: Agg backend, fixed size and dpi, no dates in the metadata.
Exit code 2 with a message naming the file for missing or malformed input.
"""

import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

DPI = 150
META = {"Software": None}


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"gws_figures.py: {path}: {e}")


def polytope_figure(data, labels, title, path):
    fig = plt.figure(figsize=(6, 5.5))
    ax = fig.add_subplot(projection="3d")
    verts = data.get("vertices", [])
    tris = data.get("triangles", [])
    if verts and tris:
        faces = [[verts[i] for i in t] for t in tris]
        ax.add_collection3d(Poly3DCollection(faces, facecolor="tab:blue", edgecolor="k", linewidths=0.2, alpha=0.35))
        for k in range(3):
            lo = min(v[k] for v in verts)
            hi = max(v[k] for v in verts)
            pad = 0.05 * (hi - lo if hi > lo else 1.0)
            getattr(ax, "set_" + "xyz"[k] + "lim")(lo - pad, hi + pad)
    else:
        ax.text2D(0.05, 0.9, "empty slice: " + (data.get("empty_reason") or "no polytope"), transform=ax.transAxes)
    ax.scatter([0], [0], [0], color="tab:red", s=20, label="origin")
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.set_zlabel(labels[2])
    ax.set_title(title)
    ax.legend(loc="upper right")
    fig.savefig(path, dpi=DPI, metadata=META)
    plt.close(fig)


def quality_figure(grasp_csv, path):
    try:
        with open(grasp_csv) as f:
            rows = list(csv.DictReader(f))
        t = [float(r["time_s"]) for r in rows]
        n = [float(r["num_contacts"]) for r in rows]
        fc = [float(r["force_closure"]) for r in rows]
        eps = [float(r["epsilon"]) for r in rows]
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"gws_figures.py: {grasp_csv}: {e}")
    fig, axs = plt.subplots(3, 1, figsize=(6, 6), sharex=True)
    axs[0].plot(t, n)
    axs[0].set_ylabel("contacts")
    axs[1].step(t, fc, where="post")
    axs[1].set_ylabel("force closure")
    axs[2].plot(t, eps)
    axs[2].set_ylabel("epsilon")
    axs[2].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, metadata=META)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("grasp_dir")
    ap.add_argument("--out")
    a = ap.parse_args()
    out = a.out or a.grasp_dir
    os.makedirs(out, exist_ok=True)
    polytope_figure(load_json(os.path.join(a.grasp_dir, "gws_force.json")), ("fx", "fy", "fz"),
                    "GWS force space at zero torque", os.path.join(out, "gws_force.png"))
    polytope_figure(load_json(os.path.join(a.grasp_dir, "gws_torque.json")), ("tx / rho", "ty / rho", "tz / rho"),
                    "GWS torque space at zero force", os.path.join(out, "gws_torque.png"))
    # GraspIt!'s worst-case slices (older runs may not have them)
    for name, labels, title in (("gws_force_worst", ("fx", "fy", "fz"), "GWS force space at the worst-case torque"),
                                ("gws_torque_worst", ("tx / rho", "ty / rho", "tz / rho"),
                                 "GWS torque space at the worst-case force")):
        src = os.path.join(a.grasp_dir, name + ".json")
        if os.path.exists(src):
            polytope_figure(load_json(src), labels, title, os.path.join(out, name + ".png"))
    quality_figure(os.path.join(a.grasp_dir, "grasp.csv"), os.path.join(out, "grasp_quality.png"))


if __name__ == "__main__":
    main()
