#!/usr/bin/python3
"""Generate a convex decomposition of a coffee mug, as a dataset ships one.

One Wavefront OBJ file, experiments/data/mug_decomposed.obj, with one `o part_NN`
group per convex part; each group lists its own vertices and its triangles (`f`
lines, counter-clockwise seen from outside), and every part is a closed convex
polyhedron. This is the form of V-HACD / CoACD output that grasping datasets
ship; handsim reads it as a union of one convex hull per group
(contact/convex_mesh.h readObjGroups; a config sets `shape: mesh`,
`mesh_scale_to_m: 1`, the file being in metres).

The mug (object frame: axis z, bottom face at z = 0, handle on +x):
  wall    N_WALL annular sectors of the ring R_IN..R_OUT, z = 0..H. A sector of a
          ring is not convex (its inner arc is concave), so each part is the
          convex sector between the outer arc (subdivided into N_ARC points) and
          the inner chord: a prism over that convex polygon. The inner surface is
          a regular N_WALL-gon inscribed in the circle of radius R_IN.
  bottom  N_BOTTOM fan sectors of that inner N_WALL-gon, z = 0..T_BOTTOM (prisms).
  handle  N_HANDLE segments of a C-shaped handle in the x-z plane: a semicircular
          centreline of radius RHO about (X_HANDLE, 0, Z_HANDLE), elliptical
          cross-section HW (radial) x HH (along y) with N_SECTION points; each
          segment is the convex hull of two neighbouring cross-sections (its side
          faces are isosceles trapezoids, planar by the mirror symmetry of the two
          sections). Its ends sit 0.5 mm inside the wall's outer surface.
Dimensions: a 330 ml mug, 120 mm tall, 80 mm outer diameter, 5 mm wall.

Deterministic (no randomness): same file byte for byte on every run. Each part is
checked before writing: closed (every edge in two triangles, opposite senses),
outward (positive volume), convex (every vertex behind every face plane within
10 nm, the file rounds to 1 nm) and every vertex a corner of the hull (none inside a
face or edge).

Run: /usr/bin/python3 scripts/make_decomposed_mug.py   (python3 with numpy)
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "experiments", "data", "mug_decomposed.obj")

H = 0.120          # height (m)
R_OUT = 0.040      # outer radius
WALL = 0.005       # wall thickness
R_IN = R_OUT - WALL
N_WALL = 20        # wall segments around the ring
N_ARC = 33         # points on each segment's outer arc (both ends included)
N_BOTTOM = 4       # bottom parts (fan sectors of 5 wall segments each)
T_BOTTOM = 0.005   # bottom thickness
N_HANDLE = 6       # handle segments
RHO = 0.032        # handle centreline radius
X_HANDLE = R_OUT - 0.0005   # handle centre x: its end sections 0.5 mm inside the wall
Z_HANDLE = 0.060   # handle centre height
HW, HH = 0.008, 0.012       # handle cross-section: radial width, height along y
N_SECTION = 12     # points per handle cross-section
DIGITS = 9         # decimals in the file (1 nm)


def prism(polygon_xy, z0, z1):
    """Vertices and triangles of the prism over a convex polygon (CCW seen from +z)."""
    n = len(polygon_xy)
    v = [(x, y, z0) for (x, y) in polygon_xy] + [(x, y, z1) for (x, y) in polygon_xy]
    tris = []
    for k in range(1, n - 1):
        tris.append((0, k + 1, k))              # bottom cap, facing -z
        tris.append((n, n + k, n + k + 1))      # top cap, facing +z
    for k in range(n):
        k1 = (k + 1) % n
        tris.append((k, k1, n + k1))            # side quad, outward
        tris.append((k, n + k1, n + k))
    return np.array(v), tris


def wall_segment(i):
    a0, a1 = 2 * math.pi * i / N_WALL, 2 * math.pi * (i + 1) / N_WALL
    # CCW seen from +z: the outer arc from a0 to a1, then the inner chord back
    poly = [(R_OUT * math.cos(a), R_OUT * math.sin(a)) for a in np.linspace(a0, a1, N_ARC)]
    poly += [(R_IN * math.cos(a1), R_IN * math.sin(a1)), (R_IN * math.cos(a0), R_IN * math.sin(a0))]
    return prism(poly, 0.0, H)


def bottom_part(j):
    per = N_WALL // N_BOTTOM
    # the centre, then the inner polygon's corners of wall segments j*per .. (j+1)*per
    poly = [(0.0, 0.0)]
    poly += [(R_IN * math.cos(2 * math.pi * k / N_WALL), R_IN * math.sin(2 * math.pi * k / N_WALL))
             for k in range(j * per, (j + 1) * per + 1)]
    return prism(poly, 0.0, T_BOTTOM)


def handle_section(phi):
    """N_SECTION points of the handle's cross-section at centreline angle phi (0: +x, pi/2: +z)."""
    e = np.array([math.cos(phi), 0.0, math.sin(phi)])           # radial direction in the x-z plane
    c = np.array([X_HANDLE, 0.0, Z_HANDLE]) + RHO * e
    pts = []
    for k in range(N_SECTION):
        t = 2 * math.pi * k / N_SECTION
        pts.append(c + 0.5 * HW * math.cos(t) * e + 0.5 * HH * math.sin(t) * np.array([0.0, 1.0, 0.0]))
    return pts


def handle_segment(j):
    p0 = -math.pi / 2 + math.pi * j / N_HANDLE
    p1 = -math.pi / 2 + math.pi * (j + 1) / N_HANDLE
    n = N_SECTION
    v = np.array(handle_section(p0) + handle_section(p1))
    tris = []
    for k in range(n):
        k1 = (k + 1) % n
        tris.append((k, k1, n + k1))
        tris.append((k, n + k1, n + k))
    for k in range(1, n - 1):
        tris.append((0, k, k + 1))
        tris.append((n, n + k + 1, n + k))
    return orient_outward(v, tris)


def orient_outward(v, tris):
    """Flip every triangle whose normal points toward the part's centroid."""
    c = v.mean(axis=0)
    out = []
    for (a, b, d) in tris:
        nrm = np.cross(v[b] - v[a], v[d] - v[a])
        out.append((a, b, d) if np.dot(nrm, v[a] - c) > 0 else (a, d, b))
    return v, out


def check_part(name, v, tris, tol=1e-8):
    """Closed, outward, convex, every vertex a strict corner. Raises on failure."""
    edges = {}
    for t in tris:
        for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            edges[e] = edges.get(e, 0) + 1
    for (a, b), cnt in edges.items():
        if cnt != 1 or edges.get((b, a), 0) != 1:
            raise SystemExit(f"{name}: edge {a}-{b} is not shared by exactly two opposite triangles")
    used = {i for t in tris for i in t}
    if used != set(range(len(v))):
        raise SystemExit(f"{name}: unused vertices")
    # Euler: V - E + F = 2 for a closed genus-0 triangulated surface
    if len(v) - len(edges) // 2 + len(tris) != 2:
        raise SystemExit(f"{name}: not a sphere-like surface")
    vol = sum(np.dot(v[a], np.cross(v[b], v[d])) for (a, b, d) in tris) / 6
    if not vol > 0:
        raise SystemExit(f"{name}: volume {vol} <= 0 (inward faces)")
    for (a, b, d) in tris:
        nrm = np.cross(v[b] - v[a], v[d] - v[a])
        ln = np.linalg.norm(nrm)
        if ln < 1e-14:
            raise SystemExit(f"{name}: degenerate triangle {a} {b} {d}")
        s = (v - v[a]) @ (nrm / ln)
        if s.max() > tol:
            raise SystemExit(f"{name}: not convex (a vertex {s.max():.3g} m outside a face plane)")
    # every vertex a corner: not a convex combination of the others (its own
    # tangent cone is pointed). Test: some direction has it strictly farthest.
    c = v.mean(axis=0)
    for i in range(len(v)):
        incident = [t for t in tris if i in t]
        nsum = sum(np.cross(v[b] - v[a], v[d] - v[a]) / np.linalg.norm(np.cross(v[b] - v[a], v[d] - v[a]))
                   for (a, b, d) in incident)
        s = (v - v[i]) @ nsum
        s[i] = -1.0
        if s.max() > -1e-12:
            raise SystemExit(f"{name}: vertex {i} is not a corner of the hull")
    return vol


def main():
    parts = []
    for i in range(N_WALL):
        parts.append(("wall", *wall_segment(i)))
    for j in range(N_BOTTOM):
        parts.append(("bottom", *bottom_part(j)))
    for j in range(N_HANDLE):
        parts.append(("handle", *handle_segment(j)))

    lines = [
        "# Mug, convex decomposition (scripts/make_decomposed_mug.py): metres, object frame z = axis,",
        f"# bottom at z = 0, handle on +x. {N_WALL} wall segments, {N_BOTTOM} bottom parts, {N_HANDLE} handle segments;",
        "# one `o part_NN` group per convex part, triangles counter-clockwise seen from outside.",
    ]
    first = 1
    total_v = 0
    total_f = 0
    volume = 0.0
    fmt = f"{{:.{DIGITS}f}}"
    for n, (kind, v, tris) in enumerate(parts):
        name = f"part_{n:02d}"
        # the file's rounded coordinates are what is checked
        v = np.round(np.asarray(v, dtype=float), DIGITS) + 0.0
        volume += check_part(f"{name} ({kind})", v, tris)
        lines.append(f"o {name}")
        lines.append(f"# {kind}")
        lines += ["v " + " ".join(fmt.format(c) for c in p) for p in v]
        lines += [f"f {first + a} {first + b} {first + d}" for (a, b, d) in tris]
        first += len(v)
        total_v += len(v)
        total_f += len(tris)
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        f.write("\n".join(lines) + "\n")
    counts = {k: sum(1 for p in parts if p[0] == k) for k in ("wall", "bottom", "handle")}
    print(f"{os.path.relpath(OUT)}: {len(parts)} convex parts ({counts['wall']} wall, {counts['bottom']} bottom, "
          f"{counts['handle']} handle), {total_v} vertices, {total_f} triangles, "
          f"volume {volume * 1e6:.2f} cm^3")


if __name__ == "__main__":
    # --wall N (a multiple of N_BOTTOM) and --out PATH: other part counts for the scaling benchmark
    args = sys.argv[1:]
    if "--wall" in args:
        N_WALL = int(args[args.index("--wall") + 1])
        if N_WALL % N_BOTTOM or N_WALL < N_BOTTOM:
            raise SystemExit(f"--wall {N_WALL}: a positive multiple of {N_BOTTOM}")
    if "--out" in args:
        OUT = args[args.index("--out") + 1]
    main()
