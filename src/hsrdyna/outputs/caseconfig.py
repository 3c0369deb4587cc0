"""The ``config`` attribute of a case file: what the case depends on, as YAML text.

Its own module, light to import: the study's table and membership checks need the text
(:func:`case_config_yaml`) without the model and the solver that
:mod:`hsrdyna.outputs.dataset` imports (about 0.3 s of a table job).
"""

from __future__ import annotations

from functools import lru_cache

from hsrdyna.config.loader import physics_dict
from hsrdyna.config.yamlio import dump_yaml

__all__ = ["case_config_yaml"]


def case_config_yaml(cfg) -> str:
    """The resolved configuration of one case as YAML: what it depends on,
    :func:`~hsrdyna.config.loader.physics_dict` (every section but ``study``; the soil and
    ground only with receivers). Remembered per configuration (a frozen, hashable
    :class:`~hsrdyna.config.loader.Config`): the cases of a study batch share it, and the
    YAML dump is most of the cost of a case's contents (about 5 ms)."""
    try:
        return _case_config_yaml(cfg)
    except TypeError:  # not hashable
        return dump_yaml(physics_dict(cfg.to_dict()))


@lru_cache(maxsize=256)
def _case_config_yaml(cfg) -> str:
    return dump_yaml(physics_dict(cfg.to_dict()))
