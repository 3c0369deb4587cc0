"""The batched kernel against the one-at-a-time kernel (the reference): bitwise equal on
every output, for a single car, a train, discrete track and observation points; grouping;
a failing case of a batch."""

from __future__ import annotations

import numpy as np
import pytest

from hsrdyna.errors import NonFiniteError
from hsrdyna.kernels import abi
from hsrdyna.kernels import batch as kernels_batch
from hsrdyna.kernels import loader as backend
from hsrdyna.model.build import build_model
from hsrdyna.solver.batch import batch_groups, integrate_batch, integrate_many
from hsrdyna.solver.equilibrium import static_equilibrium
from hsrdyna.solver.newmark import integrate
from hsrdyna.solver.packing import pack_case
from hsrdyna.solver.state import rest_state

FIELDS = (
    "contact_force",
    "wheel_displacement",
    "rail_displacement_at_wheel",
    "irregularity_at_wheel",
    "max_contact_force",
    "min_contact_force",
    "loss_fraction",
    "observation",
    "time",
)


def assert_bitwise(batch, one):
    for name in FIELDS:
        assert np.array_equal(getattr(batch, name), getattr(one, name)), name
    for name in ("u", "v", "a", "q", "qd", "qdd", "f", "origin"):
        assert np.array_equal(getattr(batch.final, name), getattr(one.final, name)), name
    assert batch.newton_iterations == one.newton_iterations
    assert batch.reinjections == one.reinjections
    assert batch.n_steps == one.n_steps
    assert len(batch.snapshots) == len(one.snapshots)
    for a, b in zip(batch.snapshots, one.snapshots, strict=True):
        assert a.time == b.time
        assert np.array_equal(a.nodes, b.nodes) and np.array_equal(a.rail, b.rail)


def short(cfg, **extra):
    over = {
        "irregularity.rough_start": 11.0,
        "irregularity.rough_length": 3.0,
        "output.snapshot_times": [0.1, 0.2],
    }
    over.update(extra)
    return cfg.replace(over)


def test_batch_equals_one_at_a_time_bitwise(cfg):
    # contact loss (2 mm at 1 m), window shifts, run lengths that differ by wavelength (the
    # sinusoid ends at a whole half wavelength), snapshots, and chunks shorter than the run
    c = short(cfg, **{"output.observation_points": [12.0, 13.3]})
    cases = [(1.0, 2.0), (0.7, 0.5), (1.3, 1.0), (0.5, 0.25), (2.0, 1.5)]
    models = [build_model(c, 250, wl, am) for wl, am in cases]
    assert len({m.n_steps for m in models}) > 1
    assert batch_groups(models) == [list(range(len(models)))]
    batch = integrate_batch(models, chunk_steps=3000)
    one = [integrate(m, chunk_steps=3000) for m in models]
    assert np.any(one[0].contact_force == 0.0) and one[0].reinjections > 5
    for b, o in zip(batch, one, strict=True):
        assert_bitwise(b, o)


def test_batch_of_a_train_equals_one_at_a_time_bitwise(cfg):
    c = short(cfg, **{"train.cars": 2, "irregularity.rough_start": 45.0})
    models = [build_model(c, 300, wl, 1.0) for wl in (0.8, 1.6)]
    batch = integrate_batch(models, chunk_steps=2500)
    for b, m in zip(batch, models, strict=True):
        assert_bitwise(b, integrate(m, chunk_steps=2500))


def test_batch_on_discrete_track_equals_one_at_a_time_bitwise(cfg):
    c = short(
        cfg,
        **{
            "track.support": "discrete",
            "track.mesh.fine_element_size": 0.3,
            "solver.reinjection_interval": 1.2,
            "output.observation_points": [12.5],
        },
    )
    models = [build_model(c, 200, wl, 0.5) for wl in (0.9, 1.8)]
    batch = integrate_batch(models)
    for b, m in zip(batch, models, strict=True):
        assert_bitwise(b, integrate(m))


def test_groups_split_what_cannot_share_a_kernel(cfg):
    c = short(cfg)
    fixed = short(cfg, **{"solver.mode": "fixed"})
    models = [
        build_model(c, 250, 1.0, 0.5),
        build_model(c, 300, 1.0, 0.5),
        build_model(c, 250, 2.0, 1.0),
        build_model(fixed, 250, 1.0, 0.5),
    ]
    assert batch_groups(models) == [[0, 2], [1], [3]]
    assert batch_groups(models, max_size=1) == [[0], [1], [2], [3]]
    with pytest.raises(ValueError, match="batch_groups"):
        integrate_batch(models[:2])


def test_a_failing_case_fails_alone(cfg):
    c = short(cfg)
    models = [
        build_model(c, 250, 1.0, 0.5),
        build_model(c, 250, 1.0, 1e250),
        build_model(c, 250, 2.0, 1.0),
    ]
    runs = integrate_many(models)
    assert isinstance(runs[1], NonFiniteError)
    assert_bitwise(runs[0], integrate(models[0]))
    assert_bitwise(runs[2], integrate(models[2]))


def test_jit_batch_kernel_equals_the_built_one(cfg, monkeypatch):
    if backend.load_batch_kernels().kind != "aot":
        pytest.skip("the ahead-of-time build is not available on this machine")
    c = short(cfg)
    models = [build_model(c, 300, wl, 1.0) for wl in (1.0, 1.5)]
    aot = integrate_batch(models)
    jit = backend.BatchKernels(kernels_batch.advance_batch, "jit")
    monkeypatch.setattr(backend, "load_batch_kernels", lambda: jit)
    for a, b in zip(aot, integrate_batch(models), strict=True):
        assert_bitwise(a, b)


def test_batch_across_track_sections_equals_one_at_a_time_bitwise(cfg):
    # the window's track changes under the train: the driver swaps the matrices for all cases
    sections = [
        {"start": 25.0, "end": 31.0, "sleepers": {"pad_stiffness": 1.3e8}},
        {"start": 31.0, "end": 60.0, "sleepers": {"pad_stiffness": 2.6e8}},
    ]
    c = short(
        cfg,
        **{
            "track.support": "discrete",
            "track.mesh.fine_element_size": 0.3,
            "solver.reinjection_interval": 1.2,
            "track.sections": sections,
            "irregularity.rough_length": 5.0,
        },
    )
    models = [build_model(c, 250, wl, 0.5) for wl in (1.0, 2.0)]
    batch = integrate_batch(models)
    for b, m in zip(batch, models, strict=True):
        assert_bitwise(b, integrate(m))


def test_batch_of_a_train_on_discrete_track_equals_one_at_a_time_bitwise(cfg):
    # the train's four-chain solve and column-support correction (docs/kernel.md) in both
    # kernels, across a track section whose matrices the driver swaps
    sections = [{"start": 40.0, "end": 200.0, "sleepers": {"pad_stiffness": 2.6e8}}]
    c = short(
        cfg,
        **{
            "train.cars": 2,
            "track.support": "discrete",
            "track.mesh.fine_element_size": 0.3,
            "solver.reinjection_interval": 1.2,
            "track.sections": sections,
            "irregularity.rough_start": 45.0,
        },
    )
    models = [build_model(c, 300, wl, 1.0) for wl in (0.9, 1.8)]
    pk = pack_case(models[0], rest_state(models[0], static_equilibrium(models[0])))
    assert pk.fac.shape[1] == abi.CHAIN_COLS and pk.repack  # the chain factor, a section swap
    batch = integrate_batch(models, chunk_steps=2500)
    for b, m in zip(batch, models, strict=True):
        assert_bitwise(b, integrate(m, chunk_steps=2500))
