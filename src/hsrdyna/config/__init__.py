"""The configuration: parameter dataclasses (:mod:`~hsrdyna.config.params`), YAML in and out
(:mod:`~hsrdyna.config.yamlio`), the schema's defaults, overrides, validation and the build of
a :class:`Config` (:mod:`~hsrdyna.config.loader`, schema file ``schema.yaml`` beside it), the
cross-key checks (:mod:`~hsrdyna.config.consistency`) and the page of every key
(:mod:`~hsrdyna.config.reference`).

:func:`load_config` is the entry point (also ``hsrdyna.load_config``); the names below are
re-exported from the submodules so that ``hsrdyna.config.X`` keeps working.
"""

from __future__ import annotations

from hsrdyna.config.loader import (
    PHYSICS_SECTIONS,
    SCHEMA_PATH,
    Config,
    apply_overrides,
    config_from_dict,
    default_config_dict,
    load_config,
    plain_value,
    schema,
)
from hsrdyna.config.params import *  # noqa: F403
from hsrdyna.config.params import __all__ as _params_all
from hsrdyna.config.yamlio import dump_yaml, read_yaml
from hsrdyna.errors import ConfigError, ConfigTypeError

__all__ = [
    "Config",
    "ConfigError",
    "ConfigTypeError",
    "PHYSICS_SECTIONS",
    "SCHEMA_PATH",
    "apply_overrides",
    "config_from_dict",
    "default_config_dict",
    "dump_yaml",
    "load_config",
    "plain_value",
    "read_yaml",
    "schema",
    *_params_all,
]
