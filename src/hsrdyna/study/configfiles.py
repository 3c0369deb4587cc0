"""The workflow's config files, read as the command line reads them.

Snakemake reads ``configfile:`` and ``--configfile`` files with its own YAML 1.1 loader, where
``8e7`` is a string, ``010`` is 8 and a repeated key silently keeps the last value. The
Snakefile therefore reads the same files again with the package's reader
(:func:`hsrdyna.config.yamlio.read_yaml`, the one ``hsrdyna --config`` uses) and merges them as
Snakemake does (:func:`merge_config_data`): the Snakefile's ``configfile`` first, then each
``--configfile`` in order, then ``--config KEY=VALUE``; nested sections are merged key by key,
every other value (lists included) is replaced. A file then means the same in both.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from hsrdyna.config.yamlio import read_yaml
from hsrdyna.errors import ConfigError

__all__ = [
    "merge_config_data",
    "read_config_files",
    "workflow_config_data",
    "configfiles_in_argv",
]


def merge_config_data(base: Mapping[str, Any], update: Mapping[str, Any]) -> dict[str, Any]:
    """``update`` merged over ``base`` as Snakemake merges config files (a new dict).

    Nested mappings are merged key by key; any other value, lists included, replaces the
    value of ``base``.
    """
    out = copy.deepcopy(dict(base))
    for key, value in update.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = merge_config_data(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _read(path: Path) -> dict[str, Any]:
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ConfigError(f"config file {path}: cannot be read ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"config file {path} is not UTF-8 text (a binary file?)") from None
    try:
        data = read_yaml(text)
    except ConfigError as exc:
        raise ConfigError(f"config file {path}: {exc}") from None
    except Exception as exc:  # noqa: BLE001 - the YAML library's own error types
        raise ConfigError(f"config file {path} is not valid YAML: {exc}") from None
    if data is None:
        return {}
    if not isinstance(data, Mapping):
        raise ConfigError(f"config file {path}: expected a mapping at the top level")
    return dict(data)


def read_config_files(paths: Iterable[str | Path]) -> dict[str, Any]:
    """Read config files with the package's YAML reader and merge them in order.

    Raises
    ------
    hsrdyna.ConfigError
        Naming the file, for a file that cannot be read, is not UTF-8, is not valid YAML to
        the package's reader (e.g. a repeated key) or is not a mapping.
    """
    data: dict[str, Any] = {}
    for path in paths:
        data = merge_config_data(data, _read(Path(path)))
    return data


def workflow_config_data(
    configfiles: Iterable[str | Path],
    cli_configfiles: Iterable[str | Path],
    cli_config: Mapping[str, Any] | None = None,
    replace_workflow_config: bool = False,
    argv: Iterable[str] | None = None,
) -> dict[str, Any]:
    """The workflow's config as the package reads it.

    Parameters
    ----------
    configfiles : iterable of path
        Every config file Snakemake loaded (``workflow.configfiles``: the ``--configfile``
        files and the Snakefile's ``configfile``).
    cli_configfiles : iterable of path
        The ``--configfile`` files, in order (``workflow.config_settings.configfiles``).
    cli_config : mapping, optional
        The ``--config KEY=VALUE`` settings, applied last (Snakemake has parsed them).
    replace_workflow_config : bool
        Snakemake's ``--replace-workflow-config``: the Snakefile's configfile is dropped.
    argv : iterable of str, optional
        Snakemake's command line (``sys.argv``): a repeated ``--configfile`` option, of which
        Snakemake keeps only the last, then counts in full (:func:`all_cli_configfiles`).
    """
    cli = [Path(p) for p in cli_configfiles]
    if argv is not None:
        cli = all_cli_configfiles(cli, argv)
    cli_set = {p.resolve() for p in cli}
    own = [Path(p) for p in configfiles if Path(p).resolve() not in cli_set]
    files = cli if replace_workflow_config else [*own, *cli]
    data = read_config_files(files)
    if cli_config:
        data = merge_config_data(data, cli_config)
    if not replace_workflow_config:
        user = merge_config_data(read_config_files(cli), cli_config or {})
        _unset_shipped_defaults(data, user)
    return data


def _unset_shipped_defaults(data: dict[str, Any], user: Mapping[str, Any]) -> None:
    """Leave unset the keys whose default follows the support
    (:data:`hsrdyna.config.loader.SUPPORT_MESH_KEYS`) when only the Snakefile's own config
    file gives them, at their schema default: they then follow ``track.support`` as they do
    for ``hsrdyna run``, and a value the user's files or ``--config`` give is kept."""
    from hsrdyna.config.loader import SUPPORT_MESH_KEYS, default_config_dict

    defaults = default_config_dict()
    for dotted in SUPPORT_MESH_KEYS:
        *parents, last = dotted.split(".")
        node, mine, default = data, user, defaults
        for part in parents:
            node = node.get(part) if isinstance(node, dict) else None
            mine = mine.get(part) if isinstance(mine, Mapping) else None
            default = default[part]
        if not isinstance(node, dict) or last not in node:
            continue
        if (not isinstance(mine, Mapping) or last not in mine) and node[last] == default[last]:
            del node[last]


#: Snakemake's options that name config files (``nargs="+"``).
_CONFIGFILE_OPTIONS = ("--configfile", "--configfiles")


def configfiles_in_argv(argv: Iterable[str]) -> list[Path]:
    """Every config file named by ``--configfile`` on a Snakemake command line, in order.

    Snakemake's own parser keeps only the last ``--configfile`` option when it is repeated
    (``--configfile a.yaml --configfile b.yaml`` drops ``a.yaml``; ``--configfile a.yaml
    b.yaml`` keeps both); the Snakefile reads them all from the command line with this, so that
    repeated options combine in order, later keys winning, as ``hsrdyna --config`` does.
    """
    files: list[Path] = []
    taking = False
    for item in argv:
        name, eq, value = item.partition("=")
        if name in _CONFIGFILE_OPTIONS:
            taking = not eq
            if eq:
                files.append(Path(value))
            continue
        if taking and not item.startswith("-"):
            files.append(Path(item))
        else:
            taking = False
    return files


def all_cli_configfiles(kept: Iterable[str | Path], argv: Iterable[str]) -> list[Path]:
    """The ``--configfile`` files of the command line: ``argv``'s when Snakemake kept only the
    last of several options (``kept`` is then their tail), else ``kept`` itself."""
    kept = [Path(p) for p in kept]
    given = configfiles_in_argv(argv)
    if not kept or len(given) <= len(kept):
        return kept
    # Snakemake made its files absolute against the directory it was started in (before any
    # ``-d``): find that directory from the last file, and the others' paths with it
    last = given[-1]
    starts = [d for d in kept[-1].parents if not last.is_absolute() and d / last == kept[-1]]
    starts += [Path(os.environ["PWD"])] if os.environ.get("PWD") else []
    starts.append(Path.cwd())
    for start in starts:
        full = [p if p.is_absolute() else start / p for p in given]
        if full[len(full) - len(kept) :] == kept and all(p.is_file() for p in full):
            return full
    raise ConfigError(
        f"--configfile given {len(given)} times: Snakemake keeps only the last, and the "
        "earlier files could not be located from here; give them to one option, "
        "--configfile a.yaml b.yaml (they combine in order, later keys winning)"
    )
