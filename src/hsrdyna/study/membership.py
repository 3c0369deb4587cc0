"""Whether a case file belongs to a study: readable, complete, and computed with its physics.

Every case file records what it depends on: attribute ``config``, the YAML text of
:func:`~hsrdyna.study.cases.case_physics` (the study config with the case's axis values
applied, every physics section). A file belongs to the study when it can be read and that
record equals the case's physics under the study's config. Three uses, one definition:

- the workflow checks every existing case file when it plans the jobs: a file of another
  study (other physics) or a damaged file stops it before any job runs, so a finished study
  is never overwritten by a different one;
- the table step refuses a file that does not belong, naming it (no mixed table);
- ``hsrdyna study-solve --missing`` skips only the files that belong.

Each refusal is a :class:`CaseFileError` naming the file and saying how to recover.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.config.yamlio import read_yaml
from hsrdyna.errors import ConfigError
from hsrdyna.study.cases import Case, case_physics, parse_case_path

__all__ = [
    "CaseFileError",
    "ForeignCaseFileError",
    "StaleCaseFileError",
    "read_case_config",
    "expected_config_text",
    "check_case_file",
    "existing_case_files",
]


class CaseFileError(ConfigError):
    """A case file is damaged or belongs to another study (names the file and the recovery)."""


class ForeignCaseFileError(CaseFileError):
    """A complete case file computed with other physics than the study's (another study's)."""


def read_case_config(path: str | Path) -> str:
    """The ``config`` attribute of a case file (about 1 ms with h5py).

    Raises
    ------
    CaseFileError
        If the file cannot be read as a complete case file (truncated, not NetCDF-4, no
        ``config`` attribute), saying to delete it and rerun.
    """
    try:
        value = _config_attribute(path)
    except (OSError, KeyError, ValueError, TypeError) as exc:
        raise CaseFileError(
            f"case file {path} is damaged or not a case file ({type(exc).__name__}: "
            f"{str(exc)[:120]}); delete it and run again to recompute it"
        ) from None
    if isinstance(value, bytes):
        value = value.decode()
    return str(np.asarray(value).reshape(-1)[0]) if not isinstance(value, str) else value


def _config_attribute(path: str | Path) -> Any:
    """The raw ``config`` attribute: h5py for NetCDF-4 (fast), xarray for other formats."""
    import h5py

    if h5py.is_hdf5(path):
        with h5py.File(path, "r") as f:
            if "config" not in f.attrs or "daf" not in f:
                raise KeyError("no config attribute or no daf variable")
            return f.attrs["config"]
    import xarray as xr

    with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as ds:
        if "daf" not in ds:
            raise KeyError("no daf variable")
        return ds.attrs["config"]


def expected_config_text(cfg: Config, case: Case) -> str:
    """The ``config`` attribute a case file of ``case`` computed with ``cfg`` carries."""
    from hsrdyna.outputs.caseconfig import case_config_yaml

    return case_config_yaml(case.config(cfg))


def _first_difference(a: Any, b: Any, prefix: str = "") -> str | None:
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b), key=str):
            where = f"{prefix}{key}"
            if key not in a or key not in b:
                return f"{where}: {'missing in the file' if key not in a else 'not in the study'}"
            diff = _first_difference(a[key], b[key], where + ".")
            if diff:
                return diff
        return None
    if a != b:
        return f"{prefix.rstrip('.')}: file {a!r}, study {b!r}"
    return None


def check_case_file(
    path: str | Path,
    cfg: Config,
    case: Case | None = None,
    expected: str | None = None,
    text: str | None = None,
) -> None:
    """Refuse a case file that is damaged or was computed with other physics than ``cfg``.

    Parameters
    ----------
    path : path
        The case file.
    cfg : Config
        The study configuration.
    case : Case, optional
        The case the file stands for; default: read from the path.
    expected : str, optional
        :func:`expected_config_text` of the case, if already known (saves the YAML dump).
    text : str, optional
        The file's ``config`` attribute, if already read (saves opening the file again).

    Raises
    ------
    CaseFileError
        Naming the file, the first config key that differs, and what to do.
    """
    case = parse_case_path(path) if case is None else case
    text = read_case_config(path) if text is None else text
    if expected is None:
        expected = expected_config_text(cfg, case)
    if text == expected:
        _check_input_files(path, text)
        return
    try:
        diff = _first_difference(read_yaml(text), case_physics(cfg, case))
    except Exception:  # noqa: BLE001 - any unreadable record is a difference
        diff = "its config attribute cannot be read"
    if diff is None:
        return  # the same values written differently
    folder = Path(path)
    while folder.name != "cases" and folder.parent != folder:
        folder = folder.parent
    raise ForeignCaseFileError(
        f"case file {path} was computed with other physics than this study ({diff}): "
        f"{folder.parent}/ holds another study. Give this study its own study.name (its "
        f"files then go to results/NAME/), or delete {folder}/ to recompute it with this "
        "config"
    )


class StaleCaseFileError(CaseFileError):
    """A case file solved with an input file (a measured profile) that has changed since."""


def _check_input_files(path: str | Path, text: str) -> None:
    """Refuse a case file whose measured profile file changed since it was solved: the file
    records the profile's SHA-256 (attribute ``irregularity_file_sha256``)."""
    if "kind: profile" not in text:
        return
    physics = read_yaml(text)
    profile_file = physics.get("irregularity", {}).get("profile", {}).get("file")
    if physics.get("irregularity", {}).get("kind") != "profile" or not profile_file:
        return
    recorded = _case_attribute(path, "irregularity_file_sha256")
    if not recorded:
        return  # a case file of a version that did not record it
    now = _sha256(str(profile_file))
    if now != recorded:
        state = "is gone" if now is None else f"has changed (SHA-256 now {now[:12]}...)"
        raise StaleCaseFileError(
            f"case file {path} was solved with the profile file {profile_file} of SHA-256 "
            f"{recorded[:12]}..., which {state} since; delete the case file (or the study's "
            "cases/ folder) to solve it again with the file as it is now, or restore the file"
        )


def _case_attribute(path: str | Path, name: str) -> str:
    """A string attribute of a case file ('' when it has none)."""
    import h5py

    try:
        if h5py.is_hdf5(path):
            with h5py.File(path, "r") as f:
                value = f.attrs.get(name, "")
        else:
            import xarray as xr

            with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as ds:
                value = ds.attrs.get(name, "")
    except OSError:
        return ""
    if isinstance(value, bytes):
        value = value.decode()
    return value if isinstance(value, str) else str(np.asarray(value).reshape(-1)[0])


def _sha256(file: str) -> str | None:
    """SHA-256 of a file's bytes (None when it cannot be read), cached by size and time."""
    try:
        st = os.stat(file)
    except OSError:
        return None
    return _sha256_cached(os.path.abspath(file), st.st_size, st.st_mtime_ns)


@lru_cache(maxsize=64)
def _sha256_cached(file: str, size: int, mtime_ns: int) -> str | None:
    import hashlib

    try:
        with open(file, "rb") as fh:
            return hashlib.file_digest(fh, "sha256").hexdigest()
    except OSError:
        return None


def existing_case_files(
    cfg: Config, cases: Iterable[Case], paths: Iterable[str | Path]
) -> tuple[list[Case], list[Case]]:
    """Split cases into done (a file that belongs exists) and missing; refuse a bad file.

    Raises
    ------
    CaseFileError
        For the first existing file that is damaged or belongs to another study.
    """
    done, missing = [], []
    expected: dict[tuple, str] = {}
    for case, path in zip(cases, paths, strict=True):
        if not Path(path).exists():
            missing.append(case)
            continue
        text = expected.get(case.settings)
        if text is None:
            text = expected[case.settings] = expected_config_text(cfg, case)
        check_case_file(path, cfg, case, text)
        done.append(case)
    return done, missing
