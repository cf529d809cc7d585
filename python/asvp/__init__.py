"""asvp: highway trajectory planning with Adaptive Spatio-temporal Voxels.

Python bindings of the C++ library. The planner::

    import asvp
    planner = asvp.Planner(asvp.PlannerParams(v_max=25.0))
    inp = asvp.PlanningInput(road=asvp.Road.straight(3, 3.5))
    inp.ego.cartesian = asvp.CartesianState(x=0.0, y=3.5, speed=15.0)
    inp.agents = [asvp.Agent(id=1, x=30.0, y=3.5, speed=8.0)]
    result = planner.plan(inp)
    if result.has_trajectory():
        samples = result.trajectory.sample(dt=0.1)   # dict of numpy arrays

Submodules: ``asvp.data`` (JSON snapshots, result JSON, CommonRoad, built-in examples),
``asvp.sim`` (the highway simulator), ``asvp.eval`` (the closed-loop runner) and
``asvp.highway_env`` (driving highway-env's ego with the planner). See docs/python.md.
"""

import sys as _sys

from . import _asvp
from ._asvp import *  # noqa: F401,F403  (every public name of the compiled module)

__version__ = _asvp.__version__

# The compiled submodules, importable as `import asvp.data` too.
for _name in ("data", "sim", "eval"):
    if hasattr(_asvp, _name):
        _sys.modules[__name__ + "." + _name] = getattr(_asvp, _name)
        globals()[_name] = getattr(_asvp, _name)
del _name


def _make_int_like(enum_type):
    """pybind11 compares the members of an `enum class` only with members of the same enum; make
    them compare (==, !=, <, <=, >, >=) with ints as well, like IntEnum members do, keeping
    hash(member) == hash(int(member))."""
    def key(other):
        if isinstance(other, enum_type):
            return int(other)
        if isinstance(other, int):
            return other
        return None

    def comparison(op):
        def method(self, other):
            k = key(other)
            return NotImplemented if k is None else op(int(self), k)
        method.__name__ = op.__name__
        return method

    import operator
    for name in ("eq", "ne", "lt", "le", "gt", "ge"):
        setattr(enum_type, "__%s__" % name, comparison(getattr(operator, name)))
    enum_type.__hash__ = lambda self: hash(int(self))


def _enums(module):
    for value in vars(module).values():
        if isinstance(value, type) and hasattr(value, "__members__") and hasattr(value, "__int__"):
            yield value


for _module in [_asvp] + [getattr(_asvp, n) for n in ("data", "sim", "eval") if hasattr(_asvp, n)]:
    for _enum in _enums(_module):
        _make_int_like(_enum)
del _module, _enum


def to_dict(value):
    """A plain-Python copy of a bound struct (recursively, by its ``_fields``): dicts for
    structs, lists for tuples, enums and numbers as they are. Handy for printing or JSON."""
    fields = getattr(type(value), "_fields", None)
    if fields is not None:
        return {name: to_dict(getattr(value, name)) for name in fields}
    if isinstance(value, (list, tuple)):
        return [to_dict(v) for v in value]
    if isinstance(value, dict):
        return {k: to_dict(v) for k, v in value.items()}
    return value
