"""The table's values kept by the solver jobs (hsrdyna.study.rows): the same table, from the
records while each file is still the one written, from the file otherwise (issue 24)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

import hsrdyna
from hsrdyna import study
from hsrdyna.study import rows
from hsrdyna.study import table as table_module

TINY = Path(__file__).parent / "data" / "tiny.yaml"


@pytest.fixture
def solved(tmp_path) -> tuple:
    """The tiny study's four cases solved as the workflow does (two jobs), with their rows."""
    root = tmp_path / "study"
    cfg = hsrdyna.load_config(TINY)
    paths = [c.path(root / "results") for c in study.study_grid(cfg)]
    study.solve_case_files(cfg, paths[:2])
    study.solve_case_files(cfg, paths[2:])
    return cfg, paths


def _table(cfg, paths, out: Path):
    out.mkdir(exist_ok=True)
    df = study.make_table(paths, out / "daf.parquet", out / "daf.csv", cfg)
    return df, out


def _no_rows(paths) -> None:
    for folder in {rows.cases_folder(Path(p)) for p in paths}:
        for f in (folder / rows.ROWS_FOLDER).glob("*.npz"):
            f.rename(f.with_suffix(".off"))


def _rows_back(paths) -> None:
    for folder in {rows.cases_folder(Path(p)) for p in paths}:
        for f in (folder / rows.ROWS_FOLDER).glob("*.off"):
            f.rename(f.with_suffix(".npz"))


def test_each_job_keeps_the_rows_of_its_files(solved):
    cfg, paths = solved
    kept = sorted((rows.cases_folder(paths[0]) / rows.ROWS_FOLDER).glob("*.npz"))
    assert len(kept) == 2  # one per job
    got = rows.read_rows(paths)
    assert sorted(got) == sorted(str(p) for p in paths)
    for path in paths:  # the values are the file's, bit for bit, and its config text
        values, attrs, text = got[str(path)]
        read, file_attrs, file_text = table_module._read_case(path, config=True)
        assert text == file_text
        assert {k: float(v) for k, v in attrs.items()} == {
            k: float(v) for k, v in file_attrs.items()
        }
        for name in rows.TABLE_VARIABLES:
            assert values[name].dtype == read[name].dtype
            assert values[name].tobytes() == read[name].tobytes(), name


def test_the_table_from_the_rows_is_the_table_from_the_files(solved, tmp_path, monkeypatch):
    cfg, paths = solved
    calls = []
    real = table_module._read_case
    monkeypatch.setattr(
        table_module, "_read_case", lambda *a, **k: calls.append(a[0]) or real(*a, **k)
    )
    fast, fast_dir = _table(cfg, paths, tmp_path / "fast")
    assert calls == []  # no case file opened
    _no_rows(paths)
    try:
        slow, slow_dir = _table(cfg, paths, tmp_path / "slow")
    finally:
        _rows_back(paths)
    assert len(calls) == len(paths)
    pd.testing.assert_frame_equal(fast, slow, check_exact=True)
    assert list(fast.dtypes) == list(slow.dtypes) and fast.attrs == slow.attrs
    assert (fast_dir / "daf.csv").read_bytes() == (slow_dir / "daf.csv").read_bytes()
    a, b = pq.read_table(fast_dir / "daf.parquet"), pq.read_table(slow_dir / "daf.parquet")
    assert a.schema.equals(b.schema, check_metadata=True) and a.equals(b)
    assert study.daf_table(paths).equals(slow)  # and without the study's config


def test_a_file_rewritten_since_is_read_from_the_file(solved, tmp_path, monkeypatch):
    cfg, paths = solved
    target = paths[1]
    data = target.read_bytes()
    target.unlink()
    target.write_bytes(data)  # the same bytes, another file: no longer the record's
    os.utime(paths[2])  # a file modified since its rows were kept neither
    calls = []
    real = table_module._read_case
    monkeypatch.setattr(
        table_module, "_read_case", lambda *a, **k: calls.append(a[0]) or real(*a, **k)
    )
    df, _ = _table(cfg, paths, tmp_path / "t")
    assert sorted(calls) == sorted([target, paths[2]])
    assert len(df) == 4 * len(paths)


def test_a_record_of_other_physics_is_refused_as_the_file_would_be(tmp_path):
    """A job of another study wrote the file (and its record): the check still refuses it."""
    cfg = hsrdyna.load_config(TINY)
    case = study.study_grid(cfg)[0]
    path = case.path(tmp_path / "results")
    other = cfg.replace({"track.foundation.stiffness": 7.0e7})
    study.solve_case_files(other, [path])
    assert str(path) in rows.read_rows([path])
    with pytest.raises(study.CaseFileError, match="track.foundation.stiffness: file 7"):
        study.make_table([path], tmp_path / "t.parquet", tmp_path / "t.csv", cfg)
    assert not (tmp_path / "t.parquet").exists()


def test_a_damaged_rows_file_costs_time_not_correctness(solved, tmp_path):
    cfg, paths = solved
    folder = rows.cases_folder(paths[0]) / rows.ROWS_FOLDER
    kept = sorted(folder.glob("*.npz"))
    saved = kept[0].read_bytes()
    try:
        kept[0].write_bytes(saved[:100])
        got = rows.read_rows(paths)
        assert 0 < len(got) < len(paths)  # the damaged file's cases are read from the files
        df, _ = _table(cfg, paths, tmp_path / "t")
        assert np.all(np.isfinite(df["daf"])) and len(df) == 4 * len(paths)
    finally:
        kept[0].write_bytes(saved)


def test_no_rows_for_a_moved_or_deleted_file(solved, tmp_path):
    _, paths = solved
    moved = tmp_path / "moved.nc"
    os.replace(paths[0], moved)
    assert str(paths[0]) not in rows.read_rows(paths)
    assert rows.read_rows([moved]) == {}  # another folder: no rows there
    os.replace(moved, paths[0])
    assert str(paths[0]) in rows.read_rows(paths)  # renamed back: the same file again
    other = tmp_path / "other.nc"
    other.write_bytes(paths[1].read_bytes())
    os.replace(other, paths[0])  # another case's file moved in: another inode
    assert str(paths[0]) not in rows.read_rows(paths)


def test_the_workflows_touch_keeps_the_rows(solved):
    """Snakemake touches every output of a finished job, in order: the case files, then the
    rows file (the last output). A case file touched after its rows file is read again."""
    _, paths = solved
    (rows_path,) = {rows.rows_file(paths[:2])}
    assert rows_path.exists()
    for p in paths[:2]:
        os.utime(p)
    assert sorted(rows.read_rows(paths)) == sorted(str(p) for p in paths[2:])
    os.utime(rows_path)
    assert sorted(rows.read_rows(paths)) == sorted(str(p) for p in paths)


def test_a_declared_rows_file_is_written_even_empty(tmp_path):
    path = tmp_path / "cases" / rows.ROWS_FOLDER / "job.npz"
    assert rows.write_rows([], path) == path
    assert rows.read_rows([tmp_path / "cases" / "x.nc"]) == {}
