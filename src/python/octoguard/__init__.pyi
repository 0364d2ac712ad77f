from typing import Any, Optional, TypedDict

import numpy as np
import numpy.typing as npt

class Error(ValueError): ...

class Scene:
    @property
    def source(self) -> str: ...
    @property
    def robots(self) -> list[str]: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def cycle_s(self) -> float: ...
    @property
    def buffer_m(self) -> float: ...

def load_scene(path: str) -> Scene: ...

class StepReport(TypedDict):
    cycle: int
    pairs: list[tuple[str, str, float, float]]
    events: list[dict[str, Any]]

class RunResult(TypedDict):
    pair_count: npt.NDArray[np.int64]
    event_count: npt.NDArray[np.int64]
    min_gap_m: npt.NDArray[np.float64]
    pair_cycle: npt.NDArray[np.int64]
    pairs: npt.NDArray[np.int64]
    pair_gap_m: npt.NDArray[np.float64]
    pair_required_m: npt.NDArray[np.float64]
    primitive_names: list[str]

class Monitor:
    def __init__(self, scene: Scene, index: str = "octree") -> None: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def primitive_names(self) -> list[str]: ...
    @property
    def buffer_m(self) -> float: ...
    def step(self, q: npt.ArrayLike, t: Optional[float] = None) -> StepReport: ...
    def run(self, Q: npt.ArrayLike, times: Optional[npt.ArrayLike] = None) -> RunResult: ...
