from typing import Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from .geom import Mesh

ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]

class Alignment:
    @property
    def matrix(self) -> F64: ...
    rms: float
    scale: float
    iterations: int
    converged: bool
    overlap: float
    method: str

class Stats:
    count: int
    invalid: int
    mean: float
    std: float
    rms: float
    min: float
    max: float
    p50: float
    p95: float
    p99: float
    def as_dict(self) -> Dict[str, float]: ...

class Evaluation:
    @property
    def matrix(self) -> F64: ...
    @property
    def alignment(self) -> Alignment: ...
    @property
    def stats(self) -> Dict[str, Stats]: ...
    @property
    def field(self) -> Dict[str, np.ndarray]: ...
    @property
    def points(self) -> F64: ...
    @property
    def hausdorff(self) -> Optional[Dict[str, float]]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def timings(self) -> Dict[str, float]: ...

def c2m(points: ArrayLike, mesh: Mesh, sign: str = ..., threads: int = ...) -> F64: ...
def c2c(
    points: ArrayLike, reference_points: ArrayLike, threads: int = ...
) -> Tuple[F64, F64]: ...
def hausdorff(
    a: Union[ArrayLike, Mesh],
    b: Union[ArrayLike, Mesh],
    samples: int = ...,
    seed: int = ...,
    threads: int = ...,
) -> Dict[str, float]: ...
def icp(
    source: ArrayLike,
    target: Union[ArrayLike, Mesh],
    kind: str = ...,
    max_iterations: int = ...,
    overlap: float = ...,
    init: Optional[ArrayLike] = ...,
    rms_decrease: float = ...,
    max_correspondence: float = ...,
    sampling_limit: int = ...,
    threads: int = ...,
    seed: int = ...,
) -> Alignment: ...
def evaluate(
    reference: Union[Mesh, ArrayLike],
    compared: Union[Mesh, ArrayLike],
    align: str = ...,
    metrics: Sequence[str] = ...,
    sign: str = ...,
    samples: int = ...,
    reference_samples: int = ...,
    seed: int = ...,
    max_distance: float = ...,
    icp_kind: str = ...,
    icp_iterations: int = ...,
    icp_overlap: float = ...,
    threads: int = ...,
) -> Evaluation: ...
