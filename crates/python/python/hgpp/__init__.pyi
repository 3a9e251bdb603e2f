"""Type stubs of hgpp (the extension module hgpp._hgpp)."""

import os
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

_Point = Union[Tuple[float, float], Sequence[float], npt.ArrayLike]
_Path = Union[str, "os.PathLike[str]"]
_Problem = Tuple[Optional[int], Optional[int], str]

class HgppError(Exception):
    """The base class of every error hgpp raises."""

class SceneError(HgppError):
    """An invalid scene: every problem, with file, line and column."""

    file: Optional[str]
    line: Optional[int]
    column: Optional[int]
    problems: List[_Problem]

class InputError(HgppError):
    """An invalid task or catalogue file, with file, line and column."""

    file: Optional[str]
    line: Optional[int]
    column: Optional[int]
    problems: List[_Problem]

class QueryError(HgppError):
    """A query the planner refuses."""

class PlannerError(HgppError):
    """An unknown planner, or a global planner that cannot be built."""

class ConfigurationError(HgppError):
    """Configurations of the wrong shape for the arm."""

class AssemblyError(HgppError):
    """An assembly search that cannot run."""

class Certificate:
    """The certificate of one straight joint-space motion."""

    @property
    def certified(self) -> bool: ...
    @property
    def min_clearance(self) -> float: ...
    @property
    def steps(self) -> int: ...

class Plan:
    """A planner's answer; configurations unwrapped (linear interpolation is the certified motion)."""

    @property
    def configurations(self) -> npt.NDArray[np.float64]: ...
    @property
    def solved(self) -> bool: ...
    @property
    def certified(self) -> bool: ...
    @property
    def stage(self) -> Optional[str]: ...
    @property
    def failure(self) -> Optional[str]: ...
    @property
    def failure_kind(self) -> Optional[str]: ...
    @property
    def certificates(self) -> List[Certificate]: ...
    @property
    def motion_stages(self) -> List[str]: ...
    @property
    def end_effector(self) -> npt.NDArray[np.float64]: ...
    @property
    def path(self) -> npt.NDArray[np.float64]: ...
    @property
    def time(self) -> float: ...
    @property
    def planner(self) -> str: ...
    @property
    def seed(self) -> int: ...
    def to_json(self) -> str: ...
    def trajectory(self, dt: float) -> Dict[str, npt.NDArray[Any]]: ...
    def __len__(self) -> int: ...

class Scene:
    """A validated scene: workspace, obstacles, the arm, an optional query."""

    def __init__(
        self,
        workspace: _Point,
        obstacles: Sequence[npt.ArrayLike],
        base: _Point,
        links: npt.ArrayLike,
        *,
        thickness: Optional[npt.ArrayLike] = None,
        joint_limits: Optional[npt.ArrayLike] = None,
        self_collision: bool = False,
        start: Optional[_Point] = None,
        goal: Optional[_Point] = None,
        start_config: Optional[npt.ArrayLike] = None,
        name: str = "python",
    ) -> None: ...
    @staticmethod
    def load(path: _Path) -> "Scene": ...
    @staticmethod
    def from_ron(text: str, file: str = "<string>") -> "Scene": ...
    @staticmethod
    def from_json(text: str, file: str = "<string>") -> "Scene": ...
    @property
    def name(self) -> str: ...
    @property
    def workspace(self) -> Tuple[float, float]: ...
    @property
    def obstacles(self) -> List[npt.NDArray[np.float64]]: ...
    @property
    def base(self) -> Tuple[float, float]: ...
    @property
    def links(self) -> npt.NDArray[np.float64]: ...
    @property
    def dof(self) -> int: ...
    @property
    def reach(self) -> float: ...
    @property
    def thickness(self) -> npt.NDArray[np.float64]: ...
    @property
    def joint_limits(self) -> npt.NDArray[np.float64]: ...
    @property
    def self_collision(self) -> bool: ...
    @property
    def start(self) -> Optional[Tuple[float, float]]: ...
    @property
    def goal(self) -> Optional[Tuple[float, float]]: ...
    @property
    def start_config(self) -> Optional[npt.NDArray[np.float64]]: ...
    def joint_points(self, config: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    @overload
    def is_free(self, configs: Sequence[float]) -> bool: ...
    @overload
    def is_free(self, configs: npt.ArrayLike) -> Union[bool, npt.NDArray[np.bool_]]: ...
    def certify_motion(self, a: npt.ArrayLike, b: npt.ArrayLike) -> Certificate: ...
    def plan(
        self,
        *,
        start: Optional[_Point] = None,
        start_config: Optional[npt.ArrayLike] = None,
        goal: Optional[_Point] = None,
        goal_config: Optional[npt.ArrayLike] = None,
        planner: str = "hgpp",
        time_limit: Optional[float] = 10.0,
        seed: int = 1,
    ) -> Plan: ...

class Ranking:
    """The ranking of an assembly search (records as dicts)."""

    @property
    def front(self) -> List[Dict[str, Any]]: ...
    @property
    def ranking(self) -> List[Dict[str, Any]]: ...
    @property
    def records(self) -> List[Dict[str, Any]]: ...
    @property
    def queries(self) -> List[Dict[str, List[float]]]: ...
    @property
    def required_success(self) -> float: ...
    @property
    def seed(self) -> int: ...

def planners() -> Dict[str, str]:
    """The planners by name (the default first): name -> what it is."""

def assemble(
    task: _Path,
    catalogue: _Path,
    seed: int = 1,
    threads: Optional[int] = None,
) -> Ranking: ...

__all__: List[str]
