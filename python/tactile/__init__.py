"""tactile: surface reconstruction from tactile contacts, and its metrology, in Python.

Submodules: tactile.geom (meshes, reconstruction), tactile.eval (C2M, C2C, Hausdorff,
ICP, evaluate), tactile.sense (Madgwick). Units: mm, s, rad. Point arrays are float64
(N, 3); any array-like is accepted (copied only when not C-contiguous float64). Bad
input raises tactile.InputError, a ValueError carrying the C++ library's message.
See doc/python.md.
"""
import sys as _sys

from . import _tactile
from ._tactile import Error, InputError, eval, geom, read_cloud, sense

# `import tactile.geom` and `from tactile.eval import c2m` find the compiled submodules.
for _name in ("geom", "eval", "sense"):
    _sys.modules[__name__ + "." + _name] = getattr(_tactile, _name)
del _name

__all__ = ["Error", "InputError", "eval", "geom", "read_cloud", "sense"]
