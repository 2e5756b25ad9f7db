"""handsim from Python: runs, models and grasp measures, numbers in numpy (docs/python.md)."""
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_ArrayLike = npt.ArrayLike
_PathLike = Union[str, os.PathLike]

class ConfigError(ValueError):
    """Bad config input; the message names file:line: key (as `handsim run` prints it)."""

class ModelError(ValueError):
    """A URDF or model query refused (unknown link or joint, malformed URDF)."""

class OutputFolderError(OSError):
    """An output folder refused (`/`, $HOME, another config's run; force=True where it helps)."""

class OutputError(OSError):
    """A run's files could not be written (full disk, ...)."""

def read_csv(path: _PathLike) -> Tuple[List[str], List[Union[np.ndarray, List[str]]]]:
    """A CSV file as (header, columns): number columns as float64 arrays, others as lists of str."""

def read_table(path: _PathLike) -> Dict[str, np.ndarray]:
    """A run's CSV file as {column: numpy array} (text columns as arrays of str)."""

class Result:
    """One run's outcome and the files in its folder `out`."""
    out: str
    """The run folder."""
    ok: bool
    """True when the run reached duration_s."""
    status: str
    """'ok' or 'failed' (meta.json status)."""
    reason: str
    """Why it failed ('' when ok)."""
    t_end_s: float
    """Simulated time reached (s)."""
    wall_time_s: float
    """Wall-clock time of the run (s)."""
    verdict: str
    """The kind's one-line verdict ('' if none)."""
    warnings: List[str]
    """Run warnings (meta.json warnings)."""
    meta: Dict[str, Any]
    """meta.json as a dict."""
    metrics: Dict[str, Any]
    """The kind's metrics (meta.json metrics; None where a metric is undefined)."""
    files: Dict[str, str]
    """Every file of the run folder: name -> path."""
    @property
    def trajectory(self) -> Dict[str, np.ndarray]:
        """trajectory.csv (trajectory.partial.csv if failed) as {column (units in the name): float64 array}."""
    @property
    def tables(self) -> Dict[str, Dict[str, np.ndarray]]:
        """Every other CSV file of the run (contacts, grasp, ...) by stem, as {column: array}."""
    def table(self, name: str) -> Dict[str, np.ndarray]:
        """One CSV file of the run ('contacts' or 'contacts.csv') as {column: array}."""

def run(config: Union[_PathLike, str, Mapping[str, Any]], out: Optional[_PathLike] = None, *,
        overrides: Optional[Mapping[str, Any]] = None, force: bool = False, **kwargs: Any) -> Result:
    """Run a config (path, YAML string or dict) as `handsim run`; overrides by dotted path; GIL released."""

class Model:
    """A URDF hand with one scratch State: fk, Jacobians, mass matrix, gravity on numpy arrays (SI, rad)."""
    def __init__(self, urdf: _PathLike, coupled: bool = True, inertia: str = "repair",
                 gravity: _ArrayLike = (0.0, 0.0, -9.80665)) -> None:
        """Load a URDF (coupled: enforce <mimic>; inertia: repair | strict; gravity in World, m/s^2)."""
    nq: int
    """Number of independent coordinates (the length of q)."""
    actuated: List[str]
    """Names of the independent coordinates, in q's order."""
    joints: List[str]
    """Every joint's name (fixed and coupled ones too)."""
    links: List[str]
    """Every link's name."""
    joint_info: List[Dict[str, Any]]
    """Per joint: name, type, parent, child, actuated_index, coupled, leader, multiplier, offset, limits, effort, damping."""
    link_masses: Dict[str, float]
    """Mass of each link (kg)."""
    total_mass: float
    """Sum of the link masses (kg)."""
    warnings: List[str]
    """URDF loader warnings (e.g. repaired inertias)."""
    urdf: str
    """The URDF path."""
    coupled: bool
    """Whether <mimic> couplings are enforced."""
    coupling_matrix: np.ndarray
    """S (nu x nq): every mobility's velocity u = S qdot."""
    @property
    def limits(self) -> Dict[str, Tuple[float, float]]:
        """{joint: (lower, upper)} for the joints with limits (rad or m)."""
    @property
    def couplings(self) -> Dict[str, Tuple[str, float, float]]:
        """{follower: (leader, multiplier, offset)}: q_follower = multiplier q_leader + offset."""
    def q_from_dict(self, values: Mapping[str, float], default: float = 0.0) -> np.ndarray:
        """A q vector from {independent joint: value}."""
    def summary_json(self) -> str:
        """The model summary `handsim model` prints (JSON text)."""
    def fk(self, q: _ArrayLike) -> Dict[str, np.ndarray]:
        """Every link's pose in World as a 4x4 homogeneous transform at q."""
    def link_pose(self, link: str, q: _ArrayLike) -> np.ndarray:
        """One link's pose in World (4x4) at q."""
    def jacobian(self, link: str, point_L: _ArrayLike, q: _ArrayLike, angular: bool = False) -> np.ndarray:
        """d(velocity of point_L on link, World)/d(qdot): 3 x nq; angular=True: 6 x nq, rows [omega; v]."""
    def mass_matrix(self, q: _ArrayLike) -> np.ndarray:
        """Joint-space mass matrix S^T M S (nq x nq), symmetric positive definite."""
    def gravity(self, q: _ArrayLike) -> np.ndarray:
        """Generalized force holding the hand against gravity (tau = M qddot + c + g), N m or N."""
    def center_of_mass(self, q: _ArrayLike) -> np.ndarray:
        """The whole hand's mass center in World (m)."""
    def full_q(self, q: _ArrayLike) -> np.ndarray:
        """Every mobility's coordinate (followers on their couplings) in Simbody's order."""

def grasp_quality(points: _ArrayLike, normals: _ArrayLike, mu: Union[float, _ArrayLike],
                  cog: Optional[_ArrayLike] = None, rho: Optional[float] = None, cone_edges: int = 8,
                  volume: bool = True) -> Dict[str, Any]:
    """L1 grasp quality of k contacts (k x 3 points, inward unit normals): epsilon, volume, force_closure, worst_wrench."""
