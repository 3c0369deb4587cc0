"""The default study, a fresh copy of a baseline revision beside a fresh copy of this code.

    python3 benchmarks/bench_study.py [--base f42ba21] [--new HEAD] [--rounds 1]
        [--skip-study | --built-only] [--skip-write] [--skip-others] [--keep DIR]

Study (``snakemake --cores 2`` with the shipped config/config.yaml, 496 cases): each revision is
exported with ``git archive`` into a folder of its own (a clean clone without ``.git``), run
with ``PYTHONPATH=<copy>/src`` and a kernel cache of its own (``HSRDYNA_CACHE_DIR``), and
timed, interleaved round by round (base, new, base, new ...):

* ``cold``: an empty kernel cache, no results. The baseline builds its kernels in the
  Snakefile's ``onstart``. The new code is installed as the README says, with the install
  step ``hsrdyna build-kernels`` (timed and printed on its own), then the study runs; and it is
  also run cold *without* that step (``cold_no_install``: the build in ``onstart``, as before);
* ``built``: the kernels built, no results (``results/`` and ``.snakemake/`` removed).

Each run's case files are compared bitwise with the baseline's (``scripts/compare_results.py``).

Write (one process, interleaved, medians of wall and CPU time): the study's per-case write
(the bar of issue 24: f42ba21's ``to_dataset`` + ``write_netcdf`` against this code's
``write_case``, which builds the contents and writes the file atomically, as a solver job
does), and the write of a given Dataset (``xarray.Dataset.to_netcdf``, f42ba21's
``write_netcdf``, against this code's ``write_netcdf``), on the case V = 300 km/h, λ = 1 m,
a = 0.5 mm of the default grid.

Others (this code only, issue 24): the receivers' superposition
(``benchmarks/bench_receivers.py``) and the soil table and critical speed
(``benchmarks/bench_soil.py``), imported and called.

Ratios are new / base (below 1: faster). The machine may be shared: the 1-minute load is
printed with every figure.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BENCH = Path(__file__).resolve().parent


def _export(rev: str, dest: Path) -> Path:
    """``git archive REV`` unpacked into ``dest`` (a clean copy of the revision)."""
    dest.mkdir(parents=True)
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", rev], check=True, capture_output=True
    ).stdout
    subprocess.run(["tar", "x", "-C", str(dest)], input=archive, check=True)
    return dest


def _env(copy: Path, cache: Path) -> dict[str, str]:
    env = dict(os.environ)
    env.update(PYTHONPATH=str(copy / "src"), HSRDYNA_CACHE_DIR=str(cache))
    env.pop("HSRDYNA_KERNEL", None)
    return env


def _clean(copy: Path) -> None:
    for name in ("results", ".snakemake", "logs"):
        shutil.rmtree(copy / name, ignore_errors=True)


#: CPU time [s] (user + system, every process of the run) of each run, by its log's name:
#: less affected by other work on a shared machine than the wall time
CPU: dict[str, float] = {}


def _timed(args: list[str], copy: Path, cache: Path, log: Path) -> float:
    """Wall time [s] of ``args`` run in ``copy``; its output goes to ``log``, its CPU time to
    :data:`CPU`."""
    import resource

    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    with open(log, "w") as fh:
        subprocess.run(args, cwd=copy, env=_env(copy, cache), stdout=fh, stderr=fh, check=True)
    wall = time.perf_counter() - t
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    CPU[log.stem] = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return wall


def _study(copy: Path, cache: Path, log: Path) -> float:
    _clean(copy)
    return _timed(["snakemake", "--cores", "2"], copy, cache, log)


def _install(copy: Path, cache: Path, log: Path) -> float:
    return _timed([sys.executable, "-m", "hsrdyna.cli", "build-kernels"], copy, cache, log)


def _same(base: Path, new: Path) -> str:
    out = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "compare_results.py"),
            str(base / "results"),
            str(new / "results"),
        ],
        capture_output=True,
        text=True,
    )
    return out.stdout.strip().splitlines()[-1] if out.stdout.strip() else out.stderr.strip()


def _load() -> str:
    return f"load {os.getloadavg()[0]:.1f}"


def built_only(
    base_rev: str, new_rev: str, rounds: int, keep: Path | None, cache_dir: Path | None
) -> None:
    """Only the built runs (each copy's kernels built first, untimed, unless ``cache_dir``
    holds them already), interleaved, with their CPU time."""
    work = Path(tempfile.mkdtemp(prefix="bench_study_", dir=keep))
    copies = {"base": _export(base_rev, work / "base"), "new": _export(new_rev, work / "new")}
    logs = work / "logs"
    logs.mkdir()
    cache = {k: cache_dir or work / f"cache-{k}" for k in copies}
    for k, copy in copies.items():  # the build (the kernel sources may differ)
        build = "from hsrdyna.kernels.loader import prepare_kernels; prepare_kernels()"
        _timed([sys.executable, "-c", build], copy, cache[k], logs / f"{k}_build.log")
    wall: dict[str, list[float]] = {"base": [], "new": []}
    cpu: dict[str, list[float]] = {"base": [], "new": []}
    for r in range(rounds):
        for k, copy in copies.items():
            wall[k].append(_study(copy, cache[k], logs / f"{k}_built_{r}.log"))
            cpu[k].append(CPU[f"{k}_built_{r}"])
            print(
                f"round {r}: {k} built {wall[k][-1]:.1f} s wall, {cpu[k][-1]:.1f} s CPU "
                f"({_load()})",
                flush=True,
            )
    print(f"cases: {_same(copies['base'], copies['new'])}")
    w = {k: statistics.median(v) for k, v in wall.items()}
    c = {k: statistics.median(v) for k, v in cpu.items()}
    print(f"ratio built, wall: {w['new'] / w['base']:.3f}; CPU: {c['new'] / c['base']:.3f}")
    if keep is None:
        shutil.rmtree(work, ignore_errors=True)


def study(base_rev: str, new_rev: str, rounds: int, keep: Path | None) -> None:
    work = Path(tempfile.mkdtemp(prefix="bench_study_", dir=keep))
    base = _export(base_rev, work / "base")
    new = _export(new_rev, work / "new")
    logs = work / "logs"
    logs.mkdir()
    print(f"copies: {base} ({base_rev}), {new} ({new_rev}); logs in {logs}", flush=True)
    times: dict[str, list[float]] = {
        k: []
        for k in (
            "base_cold",
            "new_install",
            "new_cold",
            "new_cold_no_install",
            "base_built",
            "new_built",
        )
    }
    for r in range(rounds):
        caches = {k: work / f"cache-{k}-{r}" for k in ("base", "new", "new_no_install")}
        # cold: empty kernel caches
        times["base_cold"].append(_study(base, caches["base"], logs / f"base_cold_{r}.log"))
        print(f"round {r}: base cold {times['base_cold'][-1]:.1f} s ({_load()})", flush=True)
        times["new_install"].append(_install(new, caches["new"], logs / f"new_install_{r}.log"))
        times["new_cold"].append(_study(new, caches["new"], logs / f"new_cold_{r}.log"))
        print(
            f"round {r}: new cold {times['new_cold'][-1]:.1f} s after the install step "
            f"(hsrdyna build-kernels {times['new_install'][-1]:.1f} s) ({_load()}); "
            f"cases: {_same(base, new)}",
            flush=True,
        )
        times["new_cold_no_install"].append(
            _study(new, caches["new_no_install"], logs / f"new_cold_no_install_{r}.log")
        )
        print(
            f"round {r}: new cold without the install step "
            f"{times['new_cold_no_install'][-1]:.1f} s ({_load()})",
            flush=True,
        )
        # built: the caches of the cold runs
        times["base_built"].append(_study(base, caches["base"], logs / f"base_built_{r}.log"))
        print(f"round {r}: base built {times['base_built'][-1]:.1f} s ({_load()})", flush=True)
        times["new_built"].append(_study(new, caches["new"], logs / f"new_built_{r}.log"))
        print(
            f"round {r}: new built {times['new_built'][-1]:.1f} s ({_load()}); "
            f"cases: {_same(base, new)}",
            flush=True,
        )
    print("CPU time of each run [s]: " + ", ".join(f"{k} {v:.1f}" for k, v in CPU.items()))
    med = {k: statistics.median(v) for k, v in times.items()}
    print("study medians [s]: " + ", ".join(f"{k} {v:.1f}" for k, v in med.items()))
    print(
        f"ratio cold (new after the install step / base cold): "
        f"{med['new_cold'] / med['base_cold']:.3f} (bar 0.5)"
    )
    print(
        f"ratio cold incl. the install step's build: "
        f"{(med['new_cold'] + med['new_install']) / med['base_cold']:.3f}"
    )
    print(
        f"ratio cold without the install step: {med['new_cold_no_install'] / med['base_cold']:.3f}"
    )
    print(f"ratio built (new / base): {med['new_built'] / med['base_built']:.3f} (bar 0.5)")
    if keep is None:
        shutil.rmtree(work, ignore_errors=True)


def _xarray_write(ds, path) -> None:
    """f42ba21's ``hsrdyna.outputs.dataset.write_netcdf`` (xarray's writer), verbatim."""
    from hsrdyna.fileio import atomic_write

    encoding = {name: {"_FillValue": None} for name in ds.coords if ds[name].dtype.kind == "f"}
    atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding))


def write(rounds: int, block: int = 5) -> None:
    """The per-case write, baseline against this code, one process, interleaved: ``rounds``
    rounds of ``block`` consecutive writes of each step."""
    from hsrdyna.config.loader import load_config
    from hsrdyna.model.build import build_model
    from hsrdyna.outputs.dataset import to_dataset, write_case, write_netcdf
    from hsrdyna.solver.batch import integrate_batch

    cfg = load_config(ROOT / "config" / "config.yaml")
    model = build_model(cfg, speed_kmh=300.0, wavelength_m=1.0, amplitude_mm=0.5)
    (run,) = integrate_batch([model])
    ds = to_dataset(model, run)
    steps = {
        "base_write": lambda p: _xarray_write(ds, p),
        "new_write": lambda p: write_netcdf(ds, p),
        "base_dataset_and_write": lambda p: _xarray_write(to_dataset(model, run), p),
        "new_write_case": lambda p: write_case(model, run, p),
    }
    times: dict[str, list[float]] = {k: [] for k in steps}
    cpu: dict[str, list[float]] = {k: [] for k in steps}
    with tempfile.TemporaryDirectory() as tmp:
        for k, step in steps.items():  # warm: imports, first file
            step(Path(tmp) / f"warm_{k}.nc")
        for r in range(rounds):
            for k, step in steps.items():
                # a block of writes of one step, then the next step's: interleaved against
                # the load's drift, without each write paying for the caches the previous
                # step's (xarray's) evicted
                paths = [Path(tmp) / f"{k}_{r}_{b}.nc" for b in range(block)]
                for path in paths:
                    t, c = time.perf_counter(), time.process_time()
                    step(path)
                    cpu[k].append(time.process_time() - c)
                    times[k].append(time.perf_counter() - t)
                for path in paths:
                    path.unlink()
    med = {k: 1e3 * statistics.median(v) for k, v in times.items()}
    med_cpu = {k: 1e3 * statistics.median(v) for k, v in cpu.items()}
    print(
        f"per-case write, {rounds} interleaved rounds of {block} writes each, medians [ms] "
        f"({_load()}): " + ", ".join(f"{k} {v:.2f}" for k, v in med.items())
    )
    print("  the same, CPU time [ms]: " + ", ".join(f"{k} {v:.2f}" for k, v in med_cpu.items()))
    study_path = med["new_write_case"]
    print(
        f"the study's per-case write (write_case: contents, file, atomic rename): "
        f"{study_path:.2f} ms wall, {med_cpu['new_write_case']:.2f} ms CPU; bar <= 5 ms: "
        + ("met" if study_path <= 5.0 else "NOT met")
        + f"; f42ba21's (to_dataset + xarray's write) {med['base_dataset_and_write']:.2f} ms"
    )
    print(
        "ratio of the study's write (new write_case / f42ba21's to_dataset + xarray's write): "
        f"{study_path / med['base_dataset_and_write']:.3f} (the bar, 5 ms of 30 ms: 0.167)"
    )
    print(
        f"ratio of the Dataset's write (new write_netcdf / xarray's): "
        f"{med['new_write'] / med['base_write']:.3f}"
    )


def others() -> None:
    """bench_receivers and bench_soil (this code), imported and called."""
    sys.path.insert(0, str(BENCH))
    import bench_receivers
    import bench_soil

    print("--- receivers' superposition (benchmarks/bench_receivers.py)", flush=True)
    argv, sys.argv = sys.argv, [str(BENCH / "bench_receivers.py")]
    try:
        bench_receivers.main()
    finally:
        sys.argv = argv
    print("--- soil table and critical speed (benchmarks/bench_soil.py)", flush=True)
    bench_soil.main(["--repeat", "3"])


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--base", default="f42ba21", help="baseline revision (default: f42ba21)")
    p.add_argument("--new", default="HEAD", help="revision of the new code (default: HEAD)")
    p.add_argument("--rounds", type=int, default=1, help="study rounds (default 1)")
    p.add_argument("--write-rounds", type=int, default=40)
    p.add_argument(
        "--write-block", type=int, default=5, help="consecutive writes of a step per round"
    )
    p.add_argument("--skip-study", action="store_true")
    p.add_argument(
        "--built-only", action="store_true", help="the study's built runs only, with CPU times"
    )
    p.add_argument("--skip-write", action="store_true")
    p.add_argument("--skip-others", action="store_true")
    p.add_argument("--keep", type=Path, help="keep the copies and logs under this folder")
    p.add_argument("--cache", type=Path, help="--built-only: a kernel cache to use for both")
    a = p.parse_args(argv)
    print(
        f"bench_study {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}, "
        f"{os.cpu_count()} cores, {_load()}",
        flush=True,
    )
    if not a.skip_write:
        write(a.write_rounds, a.write_block)
    if a.built_only:
        built_only(a.base, a.new, a.rounds, a.keep, a.cache)
    elif not a.skip_study:
        study(a.base, a.new, a.rounds, a.keep)
    if not a.skip_others:
        others()


if __name__ == "__main__":
    main()
