"""The model of one case: the configuration turned into a mesh, matrices, a train and an
excitation (:mod:`~hsrdyna.model.build`), with the physical limits it checks
(:mod:`~hsrdyna.model.limits`) and the excitation's length (:mod:`~hsrdyna.model.excitation`).
``hsrdyna.model.build_model`` and the other names of the former ``hsrdyna.model`` module are
re-exported here."""

from __future__ import annotations

from hsrdyna.model.build import *  # noqa: F403
from hsrdyna.model.build import __all__ as _build_all

__all__ = list(_build_all)
