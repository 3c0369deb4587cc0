"""Large work: an 8-car ICE3 over 1 km of German-low random track at 300 km/h, continuous and
discrete track, on one core; against the single-car base case and this core's measured peak,
and side by side with another checkout (``--base``, e.g. main) in the same run.

    OPENBLAS_NUM_THREADS=1 taskset -c 1 python benchmarks/bench_large.py
    git worktree add /tmp/base f42ba21   # the code to compare with
    OPENBLAS_NUM_THREADS=1 taskset -c 1 python benchmarks/bench_large.py --base /tmp/base/src \
        --base-cache /tmp/cache-base --rounds 3 --lengths 500,1000,2000 --kernel-rounds 20

With ``--base`` every case runs in both checkouts, the two interleaved round by round (each
run a fresh subprocess, ``PYTHONPATH`` set to the checkout's ``src``; ``--base-cache``: the
base's own kernel cache folder), and the medians and their ratios are printed, of the wall
time and of the process's CPU time (on a shared machine the CPU time is the steadier one).
``--lengths`` measures the peak memory of the discrete ICE3 case over those track lengths [m]:
in both checkouts with the histories held, and in this one with them streamed to a NetCDF
file (``integrate(sink=...)``, :class:`hsrdyna.outputs.stream.HistoryFile`).
``--kernel-rounds`` times the kernel alone against the base's build, in one process, and
checks that both give bitwise the same state (:func:`kernel_side_by_side`).

``--cli-lengths`` (with or without ``--base``) measures what a user runs, ``hsrdyna run`` in a
fresh process per run, over those track lengths [m] (:func:`cli_memory`): this checkout with
``--output`` (the histories streamed into the file: ``simulate(..., output=path)``) and without
(held, no file), and the base with ``--output`` (held, then written); the peak resident memory
of each process (``os.wait4``'s ``ru_maxrss``), its wall and CPU time, and whether this
checkout's file is the base's bit for bit. numpy asks the kernel for transparent huge pages for
its large arrays (``madvise``), and the kernel's ``khugepaged`` collapses such regions into
2 MB pages in the background, the more the longer a process runs: the peak of the same run
then varies by tens of MB with the machine's load; ``--no-hugepages`` sets
``NUMPY_MADVISE_HUGEPAGE=0`` in those processes, for a steady figure. ``--single-rounds``
times the default single car (V = 200 km/h, lambda = 1 m, a = 0.5 mm) with a file, held
against streamed, in one process and in fresh ``hsrdyna run --output`` processes
(:func:`single_car`)::

    OPENBLAS_NUM_THREADS=1 taskset -c 1 python benchmarks/bench_large.py --base /tmp/base/src \
        --base-cache /tmp/cache-base --rounds 0 --cli-lengths 300,600,1200 --cli-rounds 3 \
        --single-rounds 10

Each run is a fresh subprocess (its peak resident memory is its own); the integration alone is
timed after a short warm-up run. The floating-point operations and the bytes moved per step are
counted from the kernel's loops (this machine has no hardware performance counters: it is a
virtual machine), as a lower bound: every array pass counted once, the contact Newton with the
iterations the run took, the inverse-column solves left out. The core's peak is measured here:
``numpy.dot`` of 2000 x 2000 matrices (one BLAS thread) for the floating-point rate, a triad
``a = b + s c`` on arrays that fit in the L2 cache and on arrays that do not for the memory
bandwidth.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from _common import ROOT, machine

ICE3 = ROOT / "config" / "examples" / "ice3_pass.yaml"


def flops_and_bytes(
    n: int, bw: int, nw: int, ncar: int, newton_per_step: float, discrete: bool
) -> tuple[float, float]:
    """Floating-point operations and bytes moved per step, counted from the kernel's loops."""
    nd = 2 * bw + 1
    solve = 2 * nd * n  # forward + backward: one multiply and bw multiply-subtracts per row
    if discrete:  # C not proportional to M: two predictors, two products
        predictor = 10 * n + 4 * nd * n
        bytes_pred = (6 + 2 * nd + 3) * n
    else:
        predictor = 5 * n + 2 * nd * n
        bytes_pred = (4 + nd + 2) * n
    corrector = solve + 12 * n if nw > 4 else 32 * n + 12 * n
    vehicle = ncar * (14 * 100 + 300)
    pairs = nw * (nw + 1) // 2 if nw > 4 else nw * nw
    contact = pairs * 48 + newton_per_step * (2 * nw * nw + nw**3 / 3 + 4 * nw * nw)
    flops = predictor + solve + corrector + vehicle + contact
    bytes_solve = (nd + 4) * n
    bytes_corr = (bytes_solve + 9 * n) if nw > 4 else (16 + 8) * n
    return float(flops), float(8 * (bytes_pred + bytes_solve + bytes_corr))


def one(kind: str, length: float = 1000.0, stream: bool = False) -> dict:
    """Run one case in this process and report its cost (``stream``: the histories to a
    temporary NetCDF file instead of memory)."""
    import resource
    import tempfile

    import hsrdyna
    from hsrdyna.model.build import build_model
    from hsrdyna.solver.newmark import integrate

    if kind == "base":
        cfg = hsrdyna.load_config()
        args = (200.0, 1.0, 0.5)
    else:
        over = {
            "irregularity.random.length": length,
            "output.observation_points": [length / 2],
        }
        if kind == "continuous":
            over.update(
                {
                    "track.support": "continuous",
                    "track.mesh.fine_element_size": 0.25,
                    "solver.reinjection_interval": 1.0,
                }
            )
        cfg = hsrdyna.load_config(ICE3, overrides=over)
        args = (300.0,)
    model = build_model(cfg, *args)
    if stream:
        from hsrdyna.kernels import abi
        from hsrdyna.outputs.stream import HistoryFile
        from hsrdyna.solver.packing import sample_stride

        nw = model.train.n_wheels
        nobs = abi.N_OBS_POINT * len(cfg.output.observation_points) + 3 * model.train.n_cars
        dt_s = sample_stride(model) * model.time_step
        with tempfile.TemporaryDirectory() as tmp:
            with HistoryFile(f"{tmp}/h.nc", nw, nobs, dt_s) as sink:
                t0, c0 = time.perf_counter(), time.process_time()
                run = integrate(model, sink=sink)
                seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    else:
        t0, c0 = time.perf_counter(), time.process_time()
        run = integrate(model)
        seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    n = model.track_layout.n_dof
    bw = 5 if cfg.track.support == "discrete" else 3
    nw = run.max_contact_force.shape[0]
    ncar = 1 if model.train is None else len(model.train.cars)
    fl, by = flops_and_bytes(
        n, bw, nw, ncar, run.newton_iterations / run.n_steps, cfg.track.support == "discrete"
    )
    return {
        "kind": kind,
        "length": length,
        "stream": stream,
        "seconds": seconds,
        "cpu_seconds": cpu,
        "steps": run.n_steps,
        "dofs": n,
        "wheels": nw,
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "us_per_step": seconds / run.n_steps * 1e6,
        "ns_per_step_dof": seconds / run.n_steps / n * 1e9,
        "flops_per_step": fl,
        "bytes_per_step": by,
        "gflops": fl * run.n_steps / seconds / 1e9,
        "gbytes": by * run.n_steps / seconds / 1e9,
    }


def peaks() -> dict:
    """This core's measured floating-point rate and memory bandwidths."""
    a = np.random.default_rng(0).random((2000, 2000))
    a @ a
    t0 = time.perf_counter()
    for _ in range(3):
        a @ a
    gflops = 3 * 2 * 2000**3 / (time.perf_counter() - t0) / 1e9
    out = {"dgemm_gflops": gflops}
    for label, size, reps in (("l2", 20_000, 4000), ("dram", 20_000_000, 5)):
        b = np.random.default_rng(1).random(size)
        c = np.random.default_rng(2).random(size)
        x = np.empty(size)
        np.multiply(c, 3.0, out=x)
        t0 = time.perf_counter()
        for _ in range(reps):
            np.multiply(c, 3.0, out=x)
            np.add(x, b, out=x)
        dt = time.perf_counter() - t0
        out[f"triad_{label}_gbytes"] = reps * 5 * 8 * size / dt / 1e9  # 2 passes, 5 streams
    return out


def _run(kind: str, src: str | None, cache: str | None, length: float, stream: bool) -> dict:
    """One case in a fresh subprocess, with the hsrdyna at ``src`` (None: this checkout)."""
    import os

    env = dict(os.environ)
    env["PYTHONPATH"] = src if src is not None else str(ROOT / "src")
    if cache is not None:
        env["HSRDYNA_CACHE_DIR"] = cache
    cmd = [sys.executable, __file__, "--one", kind, str(length), "1" if stream else "0"]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _child(cmd: list[str], env: dict) -> dict:
    """Run ``cmd`` in a fresh process; its own peak resident memory [MB] (``os.wait4``: the
    child's rusage, not the maximum over every child so far), wall and CPU time [s]."""
    import os
    import tempfile

    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, env=env, stdout=out, stderr=err)
        _, status, usage = os.wait4(proc.pid, 0)  # reaps it: Popen.wait would lose the rusage
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        stdout, stderr = out.read().decode(), err.read().decode()
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {stderr[-2000:]}")
    return {
        "peak_mb": usage.ru_maxrss / 1024,
        "seconds": wall,
        "cpu_seconds": usage.ru_utime + usage.ru_stime,
        "stdout": stdout,
    }


#: ``--no-hugepages``: the children's numpy does not ask for transparent huge pages
NO_HUGEPAGES: dict[str, str] = {}


def _env(src: str | None, cache: str | None) -> dict:
    import os

    env = dict(os.environ) | NO_HUGEPAGES
    env["PYTHONPATH"] = src if src is not None else str(ROOT / "src")
    if cache is not None:
        env["HSRDYNA_CACHE_DIR"] = cache
    return env


def describe_file(path) -> dict:
    """Everything of a NetCDF case file but its byte offsets: dimensions, global attributes
    (in order, with their on-disk types) and per variable its dimensions, dtype, storage,
    filters, attributes and the bytes of its values."""
    import netCDF4

    def attrs(obj) -> list:
        return [
            (k, type(v).__name__, np.asarray(v).dtype.str, np.asarray(v).tobytes())
            for k, v in ((k, obj.getncattr(k)) for k in obj.ncattrs())
        ]

    with netCDF4.Dataset(path) as nc:
        nc.set_auto_maskandscale(False)
        return {
            "dims": [(d, len(v), v.isunlimited()) for d, v in nc.dimensions.items()],
            "global": attrs(nc),
            "variables": [
                (n, v.dimensions, v.dtype.str, v.chunking(), v.filters(), attrs(v))
                + (np.asarray(v[...]).tobytes(),)
                for n, v in nc.variables.items()
            ],
        }


def _ice3_args(length: float) -> list[str]:
    """``hsrdyna run`` of the discrete ICE3 case of :func:`one` over ``length`` m."""
    return [
        "run",
        "--config",
        str(ICE3),
        "--set",
        f"irregularity.random.length={length:g}",
        "--set",
        f"output.observation_points=[{length / 2:g}]",
        "--speed-kmh",
        "300",
    ]


def cli_memory(
    lengths: list[float], base: str | None, base_cache: str | None, rounds: int = 1
) -> None:
    """``hsrdyna run`` of the discrete ICE3 over each track length, each run a fresh process:
    this checkout with ``--output`` (streamed) and without (held, no file), the base (if
    given) with ``--output`` (held), ``rounds`` times each, the order of the three alternating
    round by round; the printed tables must agree, and the files too. Prints per length and
    kind the median peak (min-max over the rounds) and the median wall and CPU times."""
    import tempfile

    hs = [sys.executable, "-m", "hsrdyna.cli"]
    print(
        f"hsrdyna run, discrete ICE3 at 300 km/h, by track length (fresh process each, "
        f"{rounds} round(s)): peak resident memory median (min-max), wall, CPU"
    )
    kinds = ("streamed", "held", "base") if base else ("streamed", "held")
    rows = []
    with tempfile.TemporaryDirectory(dir=ROOT) as tmp:
        for length in lengths:
            args = _ice3_args(length)
            cmds = {
                "streamed": ([*hs, *args, "--output", f"{tmp}/this.nc"], _env(None, None)),
                "held": ([*hs, *args], _env(None, None)),
                "base": ([*hs, *args, "--output", f"{tmp}/base.nc"], _env(base, base_cache)),
            }
            got: dict[str, list[dict]] = {k: [] for k in kinds}
            tables = set()
            for r in range(rounds):
                for k in kinds if r % 2 == 0 else kinds[::-1]:
                    got[k].append(_child(*cmds[k]))
                    tables.add(got[k][-1].pop("stdout"))
            row = {"length": length, "runs": got, "same_table": len(tables) == 1}
            if base:
                row["same_file"] = describe_file(f"{tmp}/this.nc") == describe_file(
                    f"{tmp}/base.nc"
                )
            row["file_mb"] = Path(f"{tmp}/this.nc").stat().st_size / 2**20
            rows.append(row)
            parts = []
            for k in kinds:
                peak = [x["peak_mb"] for x in got[k]]
                wall = np.median([x["seconds"] for x in got[k]])
                cpu = np.median([x["cpu_seconds"] for x in got[k]])
                parts.append(
                    f"{k} {np.median(peak):.1f} MB ({min(peak):.1f}-{max(peak):.1f}), "
                    f"{wall:.1f} s, {cpu:.1f} s CPU"
                )
            text = f"{length:6.0f} m: " + "; ".join(parts)
            if base:
                text += f"; file bitwise the base's: {row['same_file']}"
            text += f"; tables equal: {row['same_table']}; file {row['file_mb']:.1f} MB"
            print(text, flush=True)
    print(json.dumps({"cli_memory": rows}))


def single_car(rounds: int, base: str | None, base_cache: str | None) -> None:
    """The default single car with a file, held against streamed: in this process
    (``simulate`` + ``write_netcdf`` + the table, against ``simulate(output=...)`` + the
    table), and in fresh ``hsrdyna run --output`` processes (this checkout against the base,
    when given), interleaved, medians."""
    import tempfile

    import hsrdyna
    from hsrdyna.cli.run import format_table
    from hsrdyna.outputs.dataset import write_netcdf

    cfg = hsrdyna.load_config()
    case = {"speed_kmh": 200.0, "wavelength_m": 1.0, "amplitude_mm": 0.5, "progress": False}

    def held(path: str) -> str:
        ds = hsrdyna.simulate(cfg, **case)
        write_netcdf(ds, path)
        return format_table(ds)

    def streamed(path: str) -> str:
        with hsrdyna.simulate(cfg, **case, output=path) as ds:
            return format_table(ds)

    with tempfile.TemporaryDirectory(dir=ROOT) as tmp:
        runs = {"held": held, "streamed": streamed}
        assert held(f"{tmp}/a.nc") == streamed(f"{tmp}/b.nc")  # warm, and the same table
        assert describe_file(f"{tmp}/a.nc") == describe_file(f"{tmp}/b.nc")
        times: dict[str, list[float]] = {k: [] for k in runs}
        for r in range(rounds):
            for k in runs if r % 2 == 0 else list(runs)[::-1]:
                t0 = time.perf_counter()
                runs[k](f"{tmp}/{k}.nc")
                times[k].append(time.perf_counter() - t0)
        th, ts = np.array(times["held"]), np.array(times["streamed"])
        print(
            f"single car, in one process ({rounds} interleaved rounds): held + write "
            f"{np.median(th) * 1e3:.1f} ms, streamed {np.median(ts) * 1e3:.1f} ms: "
            f"{np.median(ts / th):.3f}x (median of the per-round ratios)"
        )
        if base is None:
            return
        argv = [sys.executable, "-m", "hsrdyna.cli", "run", "--speed-kmh", "200"]
        argv += ["--wavelength-m", "1", "--amplitude-mm", "0.5", "--output"]
        who = {"base": _env(base, base_cache), "this": _env(None, None)}
        procs: dict[str, list[dict]] = {k: [] for k in who}
        for r in range(rounds):
            for k in who if r % 2 == 0 else list(who)[::-1]:
                procs[k].append(_child([*argv, f"{tmp}/{k}.nc"], who[k]))
        same = describe_file(f"{tmp}/base.nc") == describe_file(f"{tmp}/this.nc")
        w = {k: np.array([x["seconds"] for x in v]) for k, v in procs.items()}
        c = {k: np.array([x["cpu_seconds"] for x in v]) for k, v in procs.items()}
        m = {k: max(x["peak_mb"] for x in v) for k, v in procs.items()}
        print(
            f"single car, hsrdyna run --output, fresh processes ({rounds} interleaved rounds):"
            f" base {np.median(w['base']):.3f} s ({np.median(c['base']):.3f} s CPU, "
            f"{m['base']:.0f} MB), this {np.median(w['this']):.3f} s "
            f"({np.median(c['this']):.3f} s CPU, {m['this']:.0f} MB): wall "
            f"{np.median(w['this'] / w['base']):.3f}x, CPU {np.median(c['this'] / c['base']):.3f}x"
            f" (medians of the per-round ratios); files bitwise equal: {same}"
        )


def kernel_side_by_side(base_cache: str, steps: int, rounds: int) -> None:
    """The one-at-a-time kernel alone, this checkout's against the base's ahead-of-time build
    (the ``_hsrdyna_kernels-*.so`` in ``base_cache``), in this process on the same packed
    discrete ICE3 case: ``rounds`` calls of ``steps`` steps each, alternating, after a warm-up
    of 3000 steps; the CPU time per step, the median of the per-round ratios, and whether the
    two states and output blocks are bitwise equal at the end."""
    import glob
    import importlib.machinery
    import importlib.util

    import numpy as np

    import hsrdyna
    from hsrdyna.kernels import abi
    from hsrdyna.kernels import loader as backend
    from hsrdyna.model.build import build_model
    from hsrdyna.solver.chunks import irregularity_chunk
    from hsrdyna.solver.equilibrium import static_equilibrium
    from hsrdyna.solver.packing import pack_case, pack_track
    from hsrdyna.solver.state import rest_state

    (path,) = glob.glob(f"{base_cache}/_hsrdyna_kernels-*.so")
    ld = importlib.machinery.ExtensionFileLoader("_hsrdyna_kernels", path)
    mod = importlib.util.module_from_spec(
        importlib.util.spec_from_file_location("_hsrdyna_kernels", path, loader=ld)
    )
    ld.exec_module(mod)
    kernels = {"base": mod.advance, "this": backend.load_kernels().advance}
    over = {"irregularity.random.length": 1000.0, "output.observation_points": [500.0]}
    model = build_model(hsrdyna.load_config(ICE3, overrides=over), 300.0)
    static = static_equilibrium(model)
    packs = {k: pack_case(model, rest_state(model, static)) for k in kernels}
    # the base packs the one-sided factor (it has no four-chain solve): the same matrix
    packs["base"].fac = pack_track(model.track, packs["base"].a, chains=False)[1]
    fields = ("rail", "veh", "wheel", "iwheel", "out", "obs", "par", "ictl")

    def call(who: str, step: int, m: int, eta: np.ndarray) -> float:
        pk = packs[who]
        pk.ictl[abi.I_N_STEPS] = m
        pk.ictl[abi.I_STEP0] = step
        args = (pk.ictl, pk.par, pk.offsets, pk.rail_dof, pk.carry, pk.bands, pk.fac, pk.vmat)
        rest = (pk.vload, eta, pk.rail, pk.veh, pk.wheel, pk.iwheel, pk.cols, pk.out)
        t = time.process_time()
        assert kernels[who](*args, *rest, pk.points, pk.obs) == abi.OK
        return time.process_time() - t

    eta = irregularity_chunk(model, 0, 3000, packs["base"].x0)
    for who in kernels:
        call(who, 0, 3000, eta)
    times: dict[str, list[float]] = {k: [] for k in kernels}
    step = 3000
    for r in range(rounds):
        eta = irregularity_chunk(model, step, steps, packs["base"].x0)
        for who in ("base", "this") if r % 2 == 0 else ("this", "base"):
            times[who].append(call(who, step, steps, eta) / steps * 1e6)
        step += steps
    tb, tt = np.array(times["base"]), np.array(times["this"])
    same = all(np.array_equal(getattr(packs["base"], f), getattr(packs["this"], f)) for f in fields)
    P0 = model.vehicle.static_wheel_load
    k = int(packs["this"].ictl[abi.I_OUT_N])
    dforce = np.max(np.abs(packs["base"].out[abi.O_FORCE, :k] - packs["this"].out[abi.O_FORCE, :k]))
    print(
        f"kernel alone (discrete ICE3, {rounds} x {steps} steps from step 3000): base "
        f"{np.median(tb):.1f} us/step, this {np.median(tt):.1f} us/step (CPU): "
        f"{np.median(tt / tb):.3f}x (median of the per-round ratios); bitwise equal: {same}; "
        f"largest contact-force difference {dforce / P0:.2e} P0"
    )


def side_by_side(args: argparse.Namespace) -> None:
    """This checkout against ``--base``, interleaved round by round: medians and ratios."""
    import numpy as np

    print(f"side by side with {args.base} ({args.rounds} rounds, interleaved)")
    if args.kernel_rounds:
        kernel_side_by_side(args.base_cache, 2000, args.kernel_rounds)
    runs: dict[tuple[str, str], list[dict]] = {}
    for r in range(args.rounds):
        for kind in ("continuous", "discrete"):
            order = (("base", args.base), ("this", None))
            for who, src in order if r % 2 == 0 else order[::-1]:
                row = _run(kind, src, args.base_cache if src else None, 1000.0, False)
                runs.setdefault((kind, who), []).append(row)
    for kind in ("continuous", "discrete") if args.rounds > 0 else ():
        tb = np.median([x["seconds"] for x in runs[(kind, "base")]])
        tt = np.median([x["seconds"] for x in runs[(kind, "this")]])
        cb = np.median([x["cpu_seconds"] for x in runs[(kind, "base")]])
        ct = np.median([x["cpu_seconds"] for x in runs[(kind, "this")]])
        mb = max(x["peak_mb"] for x in runs[(kind, "base")])
        mt = max(x["peak_mb"] for x in runs[(kind, "this")])
        print(
            f"{kind:10s}: base {tb:6.2f} s ({cb:6.2f} s CPU), this {tt:6.2f} s ({ct:6.2f} s CPU):"
            f" {tt / tb:.3f}x the wall time, {ct / cb:.3f}x the CPU time (the medians); "
            f"peak {mb:.0f} MB -> {mt:.0f} MB"
        )
    if args.lengths:
        print("peak memory of the discrete case by track length (held; this checkout streamed):")
        for length in (float(x) for x in args.lengths.split(",")):
            b = _run("discrete", args.base, args.base_cache, length, False)
            t = _run("discrete", None, None, length, False)
            s = _run("discrete", None, None, length, True)
            print(
                f"{length:6.0f} m, {t['steps']} steps: base {b['peak_mb']:.0f} MB "
                f"({b['seconds']:.1f} s), this {t['peak_mb']:.0f} MB ({t['seconds']:.1f} s), "
                f"this streamed {s['peak_mb']:.0f} MB ({s['seconds']:.1f} s)"
            )
    print(json.dumps({f"{k}:{w}": v for (k, w), v in runs.items()}))


def main() -> None:
    if len(sys.argv) > 2 and sys.argv[1] == "--one":
        length = float(sys.argv[3]) if len(sys.argv) > 3 else 1000.0
        stream = len(sys.argv) > 4 and sys.argv[4] == "1"
        print(json.dumps(one(sys.argv[2], length, stream)))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", help="src folder of the checkout to compare with")
    ap.add_argument("--base-cache", help="HSRDYNA_CACHE_DIR for the base's kernel")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument(
        "--kernel-rounds", type=int, default=0, help="rounds of the kernel-alone comparison"
    )
    ap.add_argument("--lengths", default="", help="track lengths [m] for the memory check")
    ap.add_argument("--cli-lengths", default="", help="track lengths [m] for hsrdyna run's memory")
    ap.add_argument("--cli-rounds", type=int, default=1, help="rounds of --cli-lengths")
    ap.add_argument(
        "--no-hugepages",
        action="store_true",
        help="NUMPY_MADVISE_HUGEPAGE=0 in the hsrdyna run processes (a steadier peak)",
    )
    ap.add_argument(
        "--single-rounds", type=int, default=0, help="rounds of the single car, held/streamed"
    )
    args = ap.parse_args()
    print(machine())
    if args.no_hugepages:
        NO_HUGEPAGES["NUMPY_MADVISE_HUGEPAGE"] = "0"
    if args.single_rounds:
        single_car(args.single_rounds, args.base, args.base_cache)
    if args.cli_lengths:
        lengths = [float(x) for x in args.cli_lengths.split(",")]
        cli_memory(lengths, args.base, args.base_cache, args.cli_rounds)
    if args.single_rounds or args.cli_lengths:
        if args.base and (args.rounds or args.lengths or args.kernel_rounds):
            side_by_side(args)
        return
    if args.base:
        side_by_side(args)
        return
    rows = {}
    for kind in ("base", "continuous", "discrete"):
        rows[kind] = _run(kind, None, None, 1000.0, False)
    pk = peaks()
    print(
        f"core peak: dgemm {pk['dgemm_gflops']:.1f} GFLOP/s; triad {pk['triad_l2_gbytes']:.1f}"
        f" GB/s in L2, {pk['triad_dram_gbytes']:.1f} GB/s from memory"
    )
    base = rows["base"]["ns_per_step_dof"]
    for kind, r in rows.items():
        print(
            f"{kind:10s}: {r['seconds']:7.2f} s, peak {r['peak_mb']:5.0f} MB, {r['steps']} steps"
            f" x {r['dofs']} DOFs, {r['wheels']} wheels: {r['us_per_step']:.1f} us/step, "
            f"{r['ns_per_step_dof']:.2f} ns/step/DOF ({r['ns_per_step_dof'] / base:.2f}x base);"
            f" {r['gflops']:.2f} GFLOP/s ({r['gflops'] / pk['dgemm_gflops']:.1%} of dgemm), "
            f"{r['gbytes']:.1f} GB/s ({r['gbytes'] / pk['triad_l2_gbytes']:.1%} of L2 triad)"
        )
    print(json.dumps({"rows": rows, "peaks": pk}))


if __name__ == "__main__":
    main()
