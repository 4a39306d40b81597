from typing import Optional

import numpy as np
import numpy.typing as npt

def madgwick(
    gyr: npt.ArrayLike,
    acc: npt.ArrayLike,
    mag: Optional[npt.ArrayLike] = ...,
    rate_hz: float = ...,
    gain: float = ...,
    variant: str = ...,
    q0: Optional[npt.ArrayLike] = ...,
) -> npt.NDArray[np.float64]: ...
