"""handsim from Python: runs, models and grasp measures, numbers in numpy (docs/python.md).

    import handsim
    r = handsim.run("experiments/configs/barrett_paper_joint.yaml", duration_s=0.1)
    r.trajectory["time_s"], r.metrics, r.files
    m = handsim.Model("model/hands/barrett_bh8.urdf")
    m.fk(q)["f1_link3"], m.jacobian("f1_link3", [0, 0, 0], q), m.mass_matrix(q)
    handsim.grasp_quality(points, normals, mu=0.5)
"""
import json
import os
import tempfile
import warnings

import numpy as np

from . import _paths

if _paths.DATA_DIR and os.path.isdir(_paths.DATA_DIR):
    # an installed package: the shipped data files in PREFIX/share/handsim (model/data_files.h)
    os.environ.setdefault("HANDSIM_DATA_DIR", _paths.DATA_DIR)

from . import _core
from ._core import ConfigError, ModelError, OutputError, OutputFolderError, read_csv

__version__ = _core.__version__
__all__ = ["run", "Result", "Model", "grasp_quality", "read_table", "ConfigError", "ModelError",
           "OutputError", "OutputFolderError", "__version__"]


def read_table(path):
    """A CSV file of a run as {column: numpy array} (text columns as arrays of str)."""
    header, cols = read_csv(os.fspath(path))
    return {name: (c if isinstance(c, np.ndarray) else np.array(c, dtype=str)) for name, c in zip(header, cols)}


class Result:
    """One run's outcome and files (the folder `out`, as `handsim run --out` writes it)."""

    def __init__(self, out, outcome):
        self.out = out
        self.ok = bool(outcome["ok"])
        self.status = outcome["status"]
        self.reason = outcome["reason"]
        self.t_end_s = outcome["t_end_s"]
        self.wall_time_s = outcome["wall_time_s"]
        self.verdict = outcome["verdict"]
        self.warnings = list(outcome["warnings"])
        with open(os.path.join(out, "meta.json"), encoding="utf-8") as f:
            self.meta = json.load(f)
        self.metrics = self.meta.get("metrics", {})
        self.files = {name: os.path.join(out, name) for name in sorted(os.listdir(out))
                      if os.path.isfile(os.path.join(out, name))}
        self._trajectory = None
        self._tables = {}

    @property
    def trajectory(self):
        """trajectory.csv (trajectory.partial.csv if the run failed) as {column: numpy array}."""
        if self._trajectory is None:
            self._trajectory = read_table(os.path.join(self.out, self.meta.get("trajectory", "trajectory.csv")))
        return self._trajectory

    @property
    def tables(self):
        """Every other CSV file the run wrote (contacts, grasp, ...), by file stem: {column: array}."""
        for name, path in self.files.items():
            stem = name[:-4] if name.endswith(".csv") else None
            if stem and not stem.startswith("trajectory") and stem not in self._tables:
                self._tables[stem] = read_table(path)
        return self._tables

    def table(self, name):
        """One CSV file of the run ('contacts' or 'contacts.csv') as {column: numpy array}."""
        stem = name[:-4] if name.endswith(".csv") else name
        if stem not in self._tables:
            path = self.files.get(stem + ".csv") or self.files.get(stem + ".partial.csv")
            if path is None:
                raise KeyError(f"{name}: the run wrote no such table (files: {', '.join(self.files)})")
            self._tables[stem] = read_table(path)
        return self._tables[stem]

    def __repr__(self):
        return f"<handsim.Result {self.status} t_end={self.t_end_s:g} s out={self.out!r}>"


def _source_kind(config):
    if isinstance(config, dict):
        return "tree", config
    if isinstance(config, os.PathLike):
        return "path", os.fspath(config)
    if isinstance(config, str):
        if "\n" not in config and (config.endswith((".yaml", ".yml", ".json")) or os.path.isfile(config)):
            return "path", config
        return "yaml", config
    raise TypeError(f"config: expected a path, a YAML string or a dict, got {type(config).__name__}")


def run(config, out=None, *, overrides=None, force=False, **kwargs):
    """Run one experiment config as `handsim run CONFIG --out OUT` does; return a Result.

    config: a file path (or a run's meta.json), a YAML string or a dict. overrides: dotted
    paths as in sweeps, {"objects.0.stiffness_N_per_m": 1e5}; keyword arguments add
    top-level ones (duration_s=0.1), and `a__b__0__c=v` stands for "a.b.0.c". out: the run
    folder (None: a new temporary folder, kept). force: write into a folder holding another
    config's run. Raises ConfigError (a ValueError) naming file:line:key on bad input.
    """
    kind, value = _source_kind(config)
    ov = [(k.replace("__", "."), v) for k, v in kwargs.items()]
    ov += list((overrides or {}).items())
    out = tempfile.mkdtemp(prefix="handsim-run-") if out is None else os.fspath(out)
    outcome = _core._run(kind, value, out, ov, bool(force))
    if outcome["sweep_ignored"]:
        warnings.warn("the sweep: section is ignored by run()", stacklevel=2)
    for w in outcome["warnings"]:
        warnings.warn(w, stacklevel=2)
    return Result(out, outcome)


class Model(_core.Model):
    """A hand model (URDF) and one scratch State: kinematics and dynamics on numpy arrays, SI.

    q is the vector of independent coordinates, in the order of `actuated` (coupled=True:
    followers of <mimic> couplings are set from their leaders). One Model is not for use
    from two threads at once (its State is shared); make one Model per thread.
    """

    def __repr__(self):
        return f"<handsim.Model {os.path.basename(self.urdf)} nq={self.nq} links={len(self.links)}>"

    @property
    def limits(self):
        """{joint: (lower, upper)} of the joints with limits (rad or m)."""
        return {j["name"]: (j["lower"], j["upper"]) for j in self.joint_info if j["has_limits"]}

    @property
    def couplings(self):
        """{follower: (leader, multiplier, offset)}: q_follower = multiplier q_leader + offset."""
        return {j["name"]: (j["leader"], j["multiplier"], j["offset"]) for j in self.joint_info if j["coupled"]}

    def q_from_dict(self, values, default=0.0):
        """A q vector from {actuated joint: value} (others `default`)."""
        unknown = set(values) - set(self.actuated)
        if unknown:
            raise KeyError(f"not independent coordinates of this model: {', '.join(sorted(unknown))}")
        return np.array([values.get(n, default) for n in self.actuated], dtype=float)


def grasp_quality(points, normals, mu, cog=None, rho=None, cone_edges=8, volume=True):
    """GraspIt!'s L1 grasp quality of point contacts with friction (contact/grasp_wrench_space.h).

    points, normals: k x 3 (m; inward unit normals, pushing into the object), in the object
    frame; mu: one coefficient or one per contact; cog: the object's mass center (default:
    the contacts' mean); rho: the torque scale, the object's largest COG-to-surface distance
    (default: the largest COG-to-contact distance). Returns a dict: epsilon, volume,
    force_closure, worst_wrench (unit outward normal of the nearest facet), and the details.
    """
    p = np.atleast_2d(np.asarray(points, dtype=float))
    n = np.atleast_2d(np.asarray(normals, dtype=float))
    mu = np.broadcast_to(np.asarray(mu, dtype=float), (p.shape[0],)).copy()
    c = p.mean(axis=0) if cog is None else np.asarray(cog, dtype=float)
    if rho is None:
        rho = float(np.max(np.linalg.norm(p - c, axis=1))) if len(p) else 1.0
    if not rho > 0:
        raise ValueError(f"rho must be > 0 (got {rho})")
    return _core._grasp_quality(p, n, mu, c, float(rho), int(cone_edges), bool(volume))
