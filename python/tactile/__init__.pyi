from typing import Dict, Tuple

import numpy as np
import numpy.typing as npt

from . import eval as eval
from . import geom as geom
from . import sense as sense

class Error(RuntimeError): ...
class InputError(ValueError): ...

def read_cloud(
    path: str, scale: float = ..., drop_non_finite: bool = ...
) -> Tuple[npt.NDArray[np.float64], Dict[str, npt.NDArray[np.float64]]]: ...
