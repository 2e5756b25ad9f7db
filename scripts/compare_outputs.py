#!/usr/bin/python3
"""Runs every shipped config at two revisions and compares all output files byte for byte.

Usage: /usr/bin/python3 scripts/compare_outputs.py BASE [HEAD] [--only REGEX] [--skip REGEX]
                                                  [--work DIR] [--jobs N]

Each revision is checked out in its own git worktree under --work (default
/work/handsim-compare: under ccache's base_dir, so the worktrees share its cache), built
(Release, target handsim_cli; ccache if installed), and each experiments/configs/*.yaml
of that revision is run (`handsim sweep` for a config with
a top-level `sweep:`, else `handsim run`). Then every output file of every config is
compared after removing what legitimately differs between two runs: the revision and the
wall time in meta.json files (keys git_revision, wall_time_s; and a sweep run's config_hash,
a hash of its resolved config, which holds the worktree's paths), a wall_time_s column in CSV
files, and the worktree's absolute path (configs record their resolved file paths).
Figures are not drawn (no --plot): the comparison is of the numbers.

Exit status 0 when every config's files are identical, 1 otherwise; the report lists each
config: identical, or the files that differ or exist on one side only.
"""
import argparse
import csv
import io
import json
import os
import re
import shutil
import subprocess
import sys

# what differs between two revisions' runs of the same config without a change of result:
# the revision, the wall time, and a sweep run's config_hash (the resolved config it
# hashes holds the worktree's absolute paths)
TIMING_KEYS = {"git_revision", "wall_time_s", "config_hash"}


def run(argv, **kw):
    return subprocess.run(argv, check=True, **kw)


def quiet(argv):
    # the build's compiler warnings are noise here; its output is shown if it fails
    r = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode:
        sys.stderr.write(r.stdout)
        raise SystemExit(f"failed: {' '.join(argv)}")


def worktree(repo, rev, work):
    sha = subprocess.check_output(["git", "-C", repo, "rev-parse", rev], text=True).strip()
    path = os.path.join(work, "src-" + sha[:12])
    if not os.path.isdir(path):
        run(["git", "-C", repo, "worktree", "add", "--detach", path, sha], stdout=subprocess.DEVNULL)
    return sha, path


def build(src):
    bdir = os.path.join(src, "build")
    args = ["cmake", "-S", src, "-B", bdir, "-DCMAKE_BUILD_TYPE=Release"]
    if shutil.which("ccache"):
        args.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    quiet(args)
    quiet(["cmake", "--build", bdir, "-j", str(os.cpu_count() or 2), "--target", "handsim_cli"])
    return os.path.join(bdir, "handsim")


def configs(src, only, skip):
    cdir = os.path.join(src, "experiments", "configs")
    out = []
    for name in sorted(os.listdir(cdir)):
        if not name.endswith(".yaml"):
            continue
        if only and not re.search(only, name):
            continue
        if skip and re.search(skip, name):
            continue
        out.append(name)
    return out


def run_config(binary, src, name, out_dir, jobs):
    path = os.path.join(src, "experiments", "configs", name)
    with open(path, encoding="utf-8") as f:
        is_sweep = any(line.startswith("sweep:") for line in f)
    # a fresh folder each time (`handsim sweep` has no --force; a stale folder would resume)
    shutil.rmtree(out_dir, ignore_errors=True)
    argv = [binary, "sweep" if is_sweep else "run", path, "--out", out_dir]
    if is_sweep:
        argv += ["--jobs", str(jobs)]
    r = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    return r.returncode, r.stderr.strip().splitlines()[-1:] if r.returncode else []


def normalise(path, data, root):
    text = None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        return data
    text = text.replace(root, "<ROOT>")
    if path.endswith(".json"):
        try:
            obj = json.loads(text)
        except ValueError:
            return text.encode()

        def strip(o):
            if isinstance(o, dict):
                return {k: strip(v) for k, v in o.items() if k not in TIMING_KEYS}
            if isinstance(o, list):
                return [strip(v) for v in o]
            return o

        return json.dumps(strip(obj), indent=1).encode()
    if path.endswith(".csv"):
        rows = list(csv.reader(io.StringIO(text)))
        if rows and "wall_time_s" in rows[0]:
            k = rows[0].index("wall_time_s")
            rows = [r[:k] + r[k + 1:] for r in rows]
            buf = io.StringIO()
            csv.writer(buf, lineterminator="\n").writerows(rows)
            return buf.getvalue().encode()
    return text.encode()


def files_under(d):
    out = set()
    for dirpath, _, names in os.walk(d):
        for n in names:
            out.add(os.path.relpath(os.path.join(dirpath, n), d))
    return out


def compare(a_dir, a_root, b_dir, b_root):
    fa, fb = files_under(a_dir), files_under(b_dir)
    diffs = [f"only in base: {f}" for f in sorted(fa - fb)] + [f"only in head: {f}" for f in sorted(fb - fa)]
    for f in sorted(fa & fb):
        with open(os.path.join(a_dir, f), "rb") as x, open(os.path.join(b_dir, f), "rb") as y:
            if normalise(f, x.read(), a_root) != normalise(f, y.read(), b_root):
                diffs.append(f"differs: {f}")
    return diffs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("base")
    ap.add_argument("head", nargs="?", default="HEAD")
    ap.add_argument("--only", help="run only configs whose file name matches this regex")
    ap.add_argument("--skip", help="skip configs whose file name matches this regex")
    ap.add_argument("--work", default="/work/handsim-compare")
    ap.add_argument("--jobs", type=int, default=2, help="--jobs of the sweeps (outputs do not depend on it)")
    a = ap.parse_args()
    repo = subprocess.check_output(["git", "rev-parse", "--show-toplevel"], text=True).strip()
    os.makedirs(a.work, exist_ok=True)
    sides = []
    for rev in (a.base, a.head):
        sha, src = worktree(repo, rev, a.work)
        print(f"{rev} = {sha[:12]}: building in {src}", file=sys.stderr, flush=True)
        sides.append((sha, src, build(src)))
    names = sorted(set(configs(sides[0][1], a.only, a.skip)) | set(configs(sides[1][1], a.only, a.skip)))
    same = True
    for name in names:
        dirs = []
        for sha, src, binary in sides:
            out = os.path.join(a.work, "out-" + sha[:12], name[:-5])
            if not os.path.exists(os.path.join(src, "experiments", "configs", name)):
                dirs.append((None, src, None))
                continue
            print(f"  {sha[:12]} {name} ...", file=sys.stderr, flush=True)
            dirs.append((out, src, run_config(binary, src, name, out, a.jobs)))
        if dirs[0][0] is None or dirs[1][0] is None:
            print(f"{name}: only at {'head' if dirs[0][0] is None else 'base'}")
            same = False
            continue
        codes = (dirs[0][2][0], dirs[1][2][0])
        diffs = compare(dirs[0][0], dirs[0][1], dirs[1][0], dirs[1][1])
        if codes[0] != codes[1]:
            diffs.insert(0, f"exit status {codes[0]} (base) vs {codes[1]} (head) {dirs[1][2][1]}")
        print(f"{name}: " + ("identical" + (f" (both exit {codes[0]})" if codes[0] else "") if not diffs else "DIFFERENT"))
        for d in diffs:
            print("    " + d)
        same = same and not diffs
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
