"""Type stub of the nsq module (app/python): null-space quality for reactive obstacle avoidance.

Every array returned is numpy.float64 and C-contiguous; n is Model.nq, k the rank of the
null-space quality (1 for the Panda under a 6-D task).
"""

from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]

class Model:
    """A robot model from a URDF: the chain from the base to `ee`, other joints locked."""

    def __init__(self, urdf: str, ee: Optional[str] = None,
                 locked: Mapping[str, float] = ...) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def urdf(self) -> str: ...
    @property
    def nq(self) -> int: ...
    @property
    def ee(self) -> str: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def link_names(self) -> List[str]: ...
    @property
    def lower_limits(self) -> Array:
        """shape (n,), rad or m"""
    @property
    def upper_limits(self) -> Array:
        """shape (n,), rad or m"""
    @property
    def velocity_limits(self) -> Array:
        """shape (n,), rad/s or m/s"""
    @property
    def effort_limits(self) -> Array:
        """shape (n,), N m or N"""
    @property
    def link_masses(self) -> Dict[str, float]: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def has_masses(self) -> bool: ...
    @property
    def locked(self) -> Dict[str, float]: ...
    def fk(self, q: ArrayLike, frame: Optional[str] = None) -> Array:
        """Pose of `frame` (default ee) in the base frame, shape (4, 4)."""
    def jacobian(self, q: ArrayLike, frame: Optional[str] = None) -> Array:
        """Geometric Jacobian [v; w] of `frame`, shape (6, n), base frame."""
    def point_jacobian(self, q: ArrayLike, link: str,
                       point: ArrayLike = (0.0, 0.0, 0.0)) -> Array:
        """Translational Jacobian of a point in `link`'s frame (m), shape (3, n)."""
    def mass_matrix(self, q: ArrayLike) -> Array:
        """A(q), shape (n, n), kg m^2."""
    def gravity(self, q: ArrayLike, gravity: ArrayLike = (0.0, 0.0, -9.81)) -> Array:
        """g(q), shape (n,), N m."""
    def coriolis(self, q: ArrayLike, v: ArrayLike) -> Array:
        """h(q, v) without gravity, shape (n,), N m."""

class Projector:
    """A null-space projector of the ee frame's 6-D pose task."""
    @property
    def kind(self) -> str: ...
    @property
    def matrix(self) -> Array:
        """N_P^T, shape (n, n)."""
    @property
    def joint_basis(self) -> Array:
        """Z, shape (n, n - r_P)."""
    @property
    def torque_basis(self) -> Array:
        """B, shape (n, n - r_P)."""
    @property
    def task_sigma(self) -> Array:
        """J_P's singular values, shape (min(6, n),)."""
    task_dimension: int
    task_rank: int
    @property
    def null_dimension(self) -> int: ...

class NullSpaceQuality:
    """Null-space quality of a point under a projector (eq. 7-13)."""
    @property
    def sigma(self) -> Array:
        """shape (k,), m/rad"""
    @property
    def axes(self) -> Array:
        """V_1..V_k, shape (k, 3)"""
    @property
    def directions(self) -> Array:
        """V_iX, unit, shape (k, 3)"""
    @property
    def null_jacobian_transpose(self) -> Array:
        """J_N^T, shape (n, 3)"""
    quality: float
    manipulability: float
    rank: int
    available_rank: int

class Singularity:
    @property
    def type(self) -> str:
        """'none', 'type1' or 'type2'"""
    null_sigma: float
    secondary_sigma: float
    @property
    def dot_products(self) -> Array:
        """shape (n - r_P, r_S)"""
    @property
    def principal_cosines(self) -> Array: ...

class ProjectedForce:
    @property
    def force(self) -> Array:
        """shape (3,), N"""
    directions_used: int
    alignment: float
    scale: float

def projector(model: Model, q: ArrayLike, kind: str = "kinematic",
              stiffness: Optional[ArrayLike] = None, ee: Optional[str] = None) -> Projector: ...
def null_space_quality(model: Model, q: ArrayLike, link: str,
                       point: ArrayLike = (0.0, 0.0, 0.0), kind: str = "kinematic",
                       stiffness: Optional[ArrayLike] = None,
                       ee: Optional[str] = None) -> NullSpaceQuality: ...
def singularity(model: Model, q: ArrayLike, link: str, point: ArrayLike = (0.0, 0.0, 0.0),
                kind: str = "kinematic", stiffness: Optional[ArrayLike] = None,
                ee: Optional[str] = None) -> Singularity: ...
def projected_force(quality: NullSpaceQuality, force: ArrayLike,
                    sign_band: float = 0.05) -> ProjectedForce: ...
def repulsive_force(rho: float, normal: ArrayLike, gain: float = 0.002, rho0: float = 0.15,
                    rho_min: float = 0.005) -> Array:
    """shape (3,), N"""
def repulsive_magnitude(rho: float, gain: float = 0.002, rho0: float = 0.15,
                        rho_min: float = 0.005) -> float: ...

class Scene:
    """Link geometry and obstacle meshes for distance queries."""
    def __init__(self, model: Model, meshes: Sequence[str],
                 scales: Optional[ArrayLike] = None) -> None: ...
    def distances(self, q: ArrayLike, poses: Sequence[ArrayLike]) -> List[Dict[str, Any]]:
        """One dict per link-obstacle pair: link, obstacle, distance, p_link, p_obstacle,
        normal (shape (3,) each), degenerate."""

class Scenario:
    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def content_hash(self) -> str: ...
    @property
    def modes(self) -> List[str]: ...
    @property
    def duration(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def log_rate(self) -> float: ...
    @property
    def q0(self) -> Array: ...
    @property
    def model(self) -> Model: ...

class RunResult:
    @property
    def mode(self) -> str: ...
    @property
    def summary(self) -> Dict[str, Any]:
        """summary.json's keys and values."""
    @property
    def timeseries(self) -> Optional[Dict[str, Array]]:
        """timeseries.csv's columns, each shape (samples,)."""

def load_scenario(path: str, overrides: Optional[Mapping[str, Any]] = None) -> Scenario: ...
def run(scenario: Scenario, mode: str = "projected", out: Optional[str] = None,
        timeseries: bool = True) -> RunResult: ...
def compare(scenario: Scenario, modes: Optional[Sequence[str]] = None, out: Optional[str] = None,
            timeseries: bool = True) -> Dict[str, RunResult]: ...
def sweep(path: str, jobs: int = 1, out: Optional[str] = None,
          overrides: Optional[Mapping[str, Any]] = None) -> List[Dict[str, Any]]: ...
