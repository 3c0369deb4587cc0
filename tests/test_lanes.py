"""The lane kernel (hsrdyna.kernels.lanes): lane independence, bitwise equality with the
one-at-a-time kernel, and which batches it covers (the rest fall back to the case-by-case
batched kernel)."""

from __future__ import annotations

import numpy as np
import pytest

from hsrdyna.kernels import lanes
from hsrdyna.model.build import build_model
from hsrdyna.solver.batch import integrate_batch
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.packing import pack_case
from hsrdyna.solver.state import rest_state
from test_batch import assert_bitwise, short


def _grid_cases(cfg, speed):
    """The default grid's 16 cases of one speed, on a short rough zone (fast)."""
    st = cfg.study
    c = short(cfg, **{"output.snapshot_times": [0.1]})
    return [build_model(c, speed, wl, am) for wl in st.wavelengths_m for am in st.amplitudes_mm]


@pytest.mark.parametrize("speed", [250.0, 400.0])
def test_lane_independence_random_batches(cfg, speed):
    # every case alone (a batch of one), then the same cases shuffled into batches of random
    # sizes (1, part of a lane block, more than a block): bitwise the same results
    models = _grid_cases(cfg, speed)
    statics = [static_equilibrium(m) for m in models]
    alone = [integrate_batch([m], [s])[0] for m, s in zip(models, statics, strict=True)]
    rng = np.random.default_rng(24 + int(speed))
    order = rng.permutation(len(models))
    sizes = [1, 3, lanes.LANES + 1, len(models)]
    cut = 0
    seen = set()
    while cut < len(order):
        size = int(rng.choice(sizes))
        part = [int(i) for i in order[cut : cut + size]]
        cut += size
        runs = integrate_batch([models[i] for i in part], [statics[i] for i in part])
        for i, run in zip(part, runs, strict=True):
            assert_bitwise(run, alone[i])
            seen.add(i)
    assert seen == set(range(len(models)))
    # and the lanes are the one-at-a-time kernel's results, bitwise (some of these lose
    # contact: the test covers the Newton's zero forces)
    for i in (0, 15):
        assert_bitwise(alone[i], integrate(models[i], static=statics[i]))


def test_lanes_and_case_by_case_paths_agree(cfg):
    # the lane kernel against the batched kernel's own case-by-case path (lanes=False), with
    # contact loss, observation points, snapshots, window shifts and unequal run lengths
    c = short(cfg, **{"output.observation_points": [12.0, 13.3]})
    models = [build_model(c, 250, wl, am) for wl, am in [(1.0, 2.0), (0.7, 0.5), (1.3, 1.0)]]
    assert len({m.n_steps for m in models}) > 1
    fast = integrate_batch(models, chunk_steps=2000)
    slow = integrate_batch(models, chunk_steps=2000, lanes=False)
    assert np.any(fast[0].contact_force == 0.0) and fast[0].reinjections > 5
    for a, b in zip(fast, slow, strict=True):
        assert_bitwise(a, b)


def _applies(model) -> bool:
    pk = pack_case(model, rest_state(model, static_equilibrium(model)))
    return bool(lanes.lanes_apply.py_func(pk.par, pk.fac, pk.iwheel, pk.x0.size))


def test_which_batches_the_lane_kernel_covers(cfg):
    assert _applies(build_model(short(cfg), 250, 1.0, 0.5))  # the default study's cases
    fallback = {
        "train": {"train.cars": 2},
        "discrete track": {
            "track.support": "discrete",
            "track.mesh.fine_element_size": 0.3,
            "solver.reinjection_interval": 1.2,
        },
        "Timoshenko rail": {"track.rail.beam": "timoshenko", "track.mesh.fine_element_size": 0.1},
    }
    for name, over in fallback.items():
        assert not _applies(build_model(short(cfg, **over), 250, 1.0, 0.5)), name
