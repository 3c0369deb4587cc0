"""YAML in and out: every config, in the package, the command line and the workflow, is read
as YAML 1.2 (ruamel.yaml) with duplicate keys refused; plain data is written with PyYAML's
safe dumper (its text is what every case file stores, so it stays bitwise the same).
"""

from __future__ import annotations

import copy
import os
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml
from ruamel.yaml import YAML
from ruamel.yaml.constructor import DuplicateKeyError
from ruamel.yaml.error import YAMLError

from hsrdyna.errors import ConfigError, ConfigTypeError

__all__ = ["read_yaml", "read_yaml_file_cached", "dump_yaml"]


# --------------------------------------------------------------------------------------------
# YAML: every config, in the package, the command line and the workflow, is read as YAML 1.2
# (ruamel.yaml) with duplicate keys refused. YAML 1.1 (PyYAML, Snakemake's --configfile) reads
# ``010`` as 8, ``1:30`` as 90 and ``1.34e6`` as a string; YAML 1.2 reads 10, the string
# "1:30" (which validation then refuses) and a float.
def _yaml12() -> YAML:
    reader = YAML(typ="safe", pure=True)
    reader.version = (1, 2)
    reader.allow_duplicate_keys = False
    return reader


def _dotted_key_at(text: str, line: int, key: str) -> str:
    """The dotted path of block-style ``key`` on 0-based ``line`` (``key`` if not found)."""
    lines = text.splitlines()
    if not 0 <= line < len(lines):
        return key
    indent = len(lines[line]) - len(lines[line].lstrip())
    path = [key]
    for above in reversed(lines[:line]):
        stripped = above.lstrip()
        depth = len(above) - len(stripped)
        if stripped and not stripped.startswith("#") and depth < indent and ":" in stripped:
            path.insert(0, stripped.split(":", 1)[0].strip().strip("'\""))
            indent = depth
            if depth == 0:
                break
    return ".".join(path)


def _yaml_message(exc: YAMLError, text: str = "") -> str:
    problem = getattr(exc, "problem", None)
    mark = getattr(exc, "problem_mark", None)
    if isinstance(exc, DuplicateKeyError) and problem:
        key = problem.split('"')[1] if problem.count('"') >= 2 else problem
        if mark is not None:
            key = _dotted_key_at(text, mark.line, key)
        first = getattr(exc, "context_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        start = f" (in the mapping that starts at line {first.line + 1})" if first else ""
        return f"duplicate key '{key}'{where}{start}: each key may appear only once"
    if problem and mark is not None:
        return f"{problem} at line {mark.line + 1}, column {mark.column + 1}"
    return str(exc).split("\n\nTo suppress")[0]


def _decode(raw: bytes, name: str) -> str:
    if b"\x00" in raw:
        raise ConfigError(f"{name} is a binary file, not YAML text (it contains NUL bytes)")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"{name} is not UTF-8 text: byte 0x{raw[exc.start]:02x} at offset {exc.start} "
            "cannot be decoded; save the file as UTF-8"
        ) from None


def read_yaml(source: str | bytes | os.PathLike[str], *, name: str | None = None) -> Any:
    """Parse YAML 1.2, refusing duplicate keys: the one reader of every hsrdyna config.

    Parameters
    ----------
    source : str, bytes or path-like
        A ``str`` is YAML *text*; ``bytes`` are UTF-8 YAML text; a path-like (``pathlib.Path``)
        names a file to read.
    name : str, optional
        How to name the source in messages (default: the file's path, or ``"YAML text"``).

    Returns
    -------
    Any
        Plain data: dict, list, str, int, float, bool or None. Under YAML 1.2, ``010`` is 10,
        ``1.34e6`` is a float, ``1:30`` and ``yes`` are strings.

    Raises
    ------
    ConfigError
        For a missing or unreadable file, a binary or non-UTF-8 file, invalid YAML or a
        duplicated key (the message gives the key and the line).
    """
    if isinstance(source, os.PathLike):
        path = Path(source)
        name = name or f"config file {path}"
        if not path.is_file():
            raise ConfigError(f"{name}: not found (or not a regular file)")
        try:
            raw = path.read_bytes()
        except OSError as exc:
            raise ConfigError(f"{name}: cannot be read ({exc.strerror})") from None
        text = _decode(raw, name)
    elif isinstance(source, bytes | bytearray):
        name = name or "YAML text"
        text = _decode(bytes(source), name)
    elif isinstance(source, str):
        name = name or "YAML text"
        text = source
        if "\x00" in text:
            raise ConfigError(f"{name} is binary, not YAML text (it contains NUL characters)")
    else:
        raise ConfigTypeError(
            f"read_yaml expects YAML text (str), bytes or a path (pathlib.Path), "
            f"got {type(source).__name__}"
        )
    try:
        # a copy: the parse is cached (every case file of a study stores the same config text,
        # and the pure-Python YAML 1.2 parser takes ~10 ms a config)
        return copy.deepcopy(_parse_yaml12(text))
    except YAMLError as exc:
        raise ConfigError(f"{name} is not valid YAML: {_yaml_message(exc, text)}") from None
    except (ValueError, TypeError) as exc:  # e.g. an unhashable mapping key
        raise ConfigError(f"{name} is not valid YAML: {exc}") from None


@lru_cache(maxsize=64)
def _parse_yaml12(text: str) -> Any:
    return _yaml12().load(text)


def read_yaml_file_cached(path: str | os.PathLike[str]) -> Any:
    """:func:`read_yaml` of a file that rarely changes (the package's config schema), the
    parse kept on disk between processes.

    The pure-Python YAML 1.2 parser takes about 0.3 s for the schema, and every process that
    loads a config needs it: the Snakemake start and each job of a study. The parsed data are
    kept as a pickle in the user's cache folder (:func:`hsrdyna.fileio.cache_root`, folder
    ``yaml``), named by the SHA-256 of the file's bytes, the ruamel.yaml version and the
    Python version: a changed file, parser or Python is parsed again. A cache that cannot be
    read or written is ignored (the file is parsed as by :func:`read_yaml`, with its errors).

    Returns
    -------
    Any
        A fresh copy of the file's data (the caller may change it).
    """
    import hashlib
    import pickle
    import sys

    import ruamel.yaml

    from hsrdyna.fileio import atomic_write, cache_root

    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError:
        return read_yaml(path)  # its error names the file
    h = hashlib.sha256(raw)
    h.update(f"|ruamel.yaml {ruamel.yaml.__version__}|{sys.version}".encode())
    cached = cache_root() / "yaml" / f"{path.stem}-{h.hexdigest()[:32]}.pickle"
    try:
        return pickle.loads(cached.read_bytes())
    except Exception:  # noqa: BLE001 - no cache yet, or a damaged one: parse the file
        pass
    data = read_yaml(path)
    try:
        atomic_write(cached, lambda tmp: tmp.write_bytes(pickle.dumps(data, protocol=4)))
    except Exception:  # noqa: BLE001 - a read-only cache costs time, not correctness
        pass
    return data


def dump_yaml(data: Any) -> str:
    """YAML text of plain data, in file order (the C dumper when PyYAML has it)."""
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    return yaml.dump(data, Dumper=dumper, sort_keys=False, default_flow_style=None, width=100)


def _plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    return obj
