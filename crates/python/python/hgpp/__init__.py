"""hgpp: certified collision-free motion planning for planar manipulators.

A :class:`Scene` (loaded from a RON scene file or built from lists and
numpy arrays) plans with any of hgpp's planners (:func:`planners`) and
checks configurations and motions in batches; :func:`assemble` ranks the
module assemblies of a catalogue for a task. Every error is a subclass of
:class:`HgppError`.
"""

from ._hgpp import (
    AssemblyError,
    Certificate,
    ConfigurationError,
    HgppError,
    InputError,
    Plan,
    PlannerError,
    QueryError,
    Ranking,
    Scene,
    SceneError,
    assemble,
    planners,
)

__all__ = [
    "AssemblyError",
    "Certificate",
    "ConfigurationError",
    "HgppError",
    "InputError",
    "Plan",
    "PlannerError",
    "QueryError",
    "Ranking",
    "Scene",
    "SceneError",
    "assemble",
    "planners",
]
