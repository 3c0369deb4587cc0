"""Moving window: re-injection exactness, compiled vs reference, window vs fixed mesh."""

from __future__ import annotations

import numpy as np
import pytest

import hsrdyna
from hsrdyna.kernels import abi as kernel_abi
from hsrdyna.kernels.step import reinject
from hsrdyna.model.build import build_model
from hsrdyna.physics.track import window_mesh
from hsrdyna.physics.vehicle import wheel_offsets
from hsrdyna.solver.progress import ProgressBar
from hsrdyna.solver.reference import reinject_reference


def _mesh(cfg):
    return window_mesh(cfg.track.mesh, wheel_offsets(cfg.vehicle), cfg.solver.reinjection_interval)


def _rail_only(mesh):
    """The kernel's DOF maps of a track that is the rail alone."""
    rail_dof = 2 * np.arange(mesh.n_nodes, dtype=np.int64)
    return rail_dof, np.full(mesh.n_dof, kernel_abi.CARRY_RAIL, dtype=np.int64)


def _nodal(poly, x):
    out = np.empty(2 * x.size)
    out[0::2], out[1::2] = poly(x), poly.deriv()(x)
    return out


def test_reinjection_reproduces_a_cubic_exactly(cfg):
    # Hermite interpolation is exact for cubics: the shifted window carries a cubic field
    # unchanged (inside the old window) and starts the entering front nodes at rest
    mesh = _mesh(cfg)
    old, new = 3.0, 4.0
    polys = [
        np.poly1d([1e-5, -2e-4, 3e-3, 0.1]),
        np.poly1d([2e-6, 1e-5, -1e-3, 0.0]),
        np.poly1d([-3e-6, 0.0, 2e-3, 1.0]),
    ]
    fields = np.array([_nodal(p, old + mesh.offsets) for p in polys])
    work = np.empty_like(fields)
    got = fields.copy()
    reinject(mesh.offsets, *_rail_only(mesh), old, new, got, work)
    x_new = new + mesh.offsets
    inside = x_new <= old + mesh.offsets[-1] + 1e-9
    for f, p in enumerate(polys):
        expect = _nodal(p, x_new)
        expect[0::2][~inside] = 0.0
        expect[1::2][~inside] = 0.0
        assert np.allclose(got[f], expect, rtol=1e-12, atol=1e-14)
    assert (~inside).sum() == round(1.0 / cfg.track.mesh.coarse_element_size)


def test_compiled_reinjection_equals_reference(cfg):
    mesh = _mesh(cfg)
    rng = np.random.default_rng(7)
    fields = rng.standard_normal((3, mesh.n_dof))
    for shift in (0.25, 1.0, 2.0, 0.3):
        got = fields.copy()
        reinject(mesh.offsets, *_rail_only(mesh), 10.0, 10.0 + shift, got, np.empty_like(got))
        ref = reinject_reference(mesh.offsets, 10.0, 10.0 + shift, fields)
        assert np.allclose(got, ref, rtol=1e-12, atol=1e-12)


def test_support_dofs_travel_with_their_support_and_enter_at_rest(cfg):
    # a track with one extra DOF per rail node, stored after the rail DOFs: the rail part is
    # re-injected exactly as on the rail alone, each extra DOF takes the old DOF its carry map
    # names, and those entering at the front start at rest
    mesh = _mesh(cfg)
    nn, nr = mesh.n_nodes, mesh.n_dof
    rail_dof = 2 * np.arange(nn, dtype=np.int64)
    shift_nodes = 4
    carry = np.full(nr + nn, kernel_abi.CARRY_RAIL, dtype=np.int64)
    carry[nr:] = kernel_abi.CARRY_REST
    carry[nr : nr + nn - shift_nodes] = nr + np.arange(shift_nodes, nn)
    rng = np.random.default_rng(3)
    fields = rng.standard_normal((3, nr + nn))
    got = fields.copy()
    reinject(mesh.offsets, rail_dof, carry, 10.0, 11.0, got, np.empty_like(got))
    alone = fields[:, :nr].copy()
    reinject(mesh.offsets, *_rail_only(mesh), 10.0, 11.0, alone, np.empty_like(alone))
    assert np.array_equal(got[:, :nr], alone)
    assert np.array_equal(got[:, nr : nr + nn - shift_nodes], fields[:, nr + shift_nodes :])
    assert np.all(got[:, nr + nn - shift_nodes :] == 0.0)


def test_reinjection_follows_the_rail_dof_map(cfg):
    # the rail's DOFs interleaved with one extra DOF per node give the same rail values
    mesh = _mesh(cfg)
    nn = mesh.n_nodes
    rail_dof = 3 * np.arange(nn, dtype=np.int64)
    carry = np.full(3 * nn, kernel_abi.CARRY_RAIL, dtype=np.int64)
    carry[2::3] = np.arange(2, 3 * nn, 3)  # the extra DOFs stay where they are
    rng = np.random.default_rng(4)
    rail = rng.standard_normal((3, mesh.n_dof))
    mixed = np.zeros((3, 3 * nn))
    mixed[:, 0::3], mixed[:, 1::3] = rail[:, 0::2], rail[:, 1::2]
    mixed[:, 2::3] = 7.0
    reinject(mesh.offsets, rail_dof, carry, 10.0, 10.5, mixed, np.empty_like(mixed))
    reinject(mesh.offsets, *_rail_only(mesh), 10.0, 10.5, rail, np.empty_like(rail))
    assert np.array_equal(mixed[:, 0::3], rail[:, 0::2])
    assert np.array_equal(mixed[:, 1::3], rail[:, 1::2])
    assert np.all(mixed[:, 2::3] == 7.0)


def test_window_matrices_do_not_depend_on_the_run_length(cfg):
    short = build_model(cfg, 200, 1.0, 0.5)
    long = build_model(cfg.replace({"irregularity.rough_length": 500.0}), 200, 1.0, 0.5)
    assert long.mesh.n_dof == short.mesh.n_dof
    assert np.array_equal(long.track.K, short.track.K)
    assert long.n_steps > 8 * short.n_steps


def test_window_equals_long_fixed_mesh_base_case(cfg, base_case):
    # issue acceptance: DAF of every wheel within 0.5 %, force history within 1 % RMS of P0
    # (measured: 0.02 % and 0.05 %; docs/verification.md lists the grid corners)
    win = hsrdyna.simulate(cfg, **base_case)
    fix = hsrdyna.simulate(cfg.replace({"solver.mode": "fixed"}), **base_case)
    assert win.attrs["reinjections"] > 50 and fix.attrs["reinjections"] == 0
    assert win.attrs["rail_dofs"] < 0.6 * fix.attrs["rail_dofs"]
    P0 = float(win.static_wheel_load[0])
    assert np.all(np.abs(win.daf / fix.daf - 1) < 0.005)
    rms = np.sqrt(((win.contact_force - fix.contact_force) ** 2).mean("time")) / P0
    assert np.all(rms < 0.01)
    # the snapshot at t = 0.55 s is the same rail in both modes
    ws, fs = win.rail_deflection_snapshot[0], fix.rail_deflection_snapshot[0]
    assert float(win.snapshot_time[0]) == pytest.approx(0.55)
    assert np.allclose(win.snapshot_x, fix.snapshot_x)
    assert float(np.abs(ws - fs).max()) < 0.01 * float(np.abs(fs).max())


class _Stream:
    def __init__(self, tty):
        self.tty, self.text = tty, ""

    def isatty(self):
        return self.tty

    def write(self, s):
        self.text += s

    def flush(self):
        pass


def test_progress_bar_only_on_a_terminal():
    quiet = _Stream(False)
    bar = ProgressBar(1e-4, 50.0, stream=quiet, delay=0.0)
    bar(500, 1000)
    bar(1000, 1000)
    assert quiet.text == ""
    tty = _Stream(True)
    bar = ProgressBar(1e-4, 50.0, stream=tty, delay=0.0)
    bar(500, 1000)
    bar(1000, 1000)
    assert "50.0%" in tty.text and "ETA" in tty.text and tty.text.endswith("\n")
