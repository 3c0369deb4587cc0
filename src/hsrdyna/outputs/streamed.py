"""A case file written while the run goes: the time histories leave the process call by call,
so that its memory does not grow with the run's length (``hsrdyna run --output``,
``hsrdyna.simulate(..., output=path)``).

The file is the one the held path writes (``write_netcdf(to_dataset(model, run), path)``):
the same variables in the same order, dimensions, dtypes, values bit for bit, variable and
global attributes, NetCDF-4/HDF5, contiguous and uncompressed. How:

1. During the run, :class:`ScratchHistories` is the ``sink`` of
   :func:`hsrdyna.solver.newmark.integrate`: after each call of the kernel it writes the
   call's samples (the four wheel histories and the observation block) at their place in an
   anonymous temporary file in the destination's folder (no name on disk: it vanishes when
   closed, also when the process is killed). One call's samples are in memory at a time.
2. After the run, the case's contents are built by the held path's own code
   (:func:`hsrdyna.outputs.dataset.case_contents`, then ``output.variables``) from the run's
   extremes, counters and snapshots and from *placeholders* of the histories: arrays of the
   histories' shapes that take no memory (stride 0 along ``time``), whose one stored row tags
   each column with its place in the temporary file. Whatever the contents' code slices out
   of them (the observation block's points, cars and bogies) keeps its tags.
3. The file is written as :func:`hsrdyna.outputs.ncfile.write_contents` writes it (every
   dimension, variable and attribute defined first, in the held order, then the values); a
   variable whose data are a placeholder is copied from the temporary file in blocks of a few
   MB, ``time`` is computed block by block as ``integrate`` computes it
   (``arange(n) * stride * dt``). The whole file goes through
   :func:`hsrdyna.fileio.atomic_write` (``.NAME.XXXX.tmp``, then a rename): an error or an
   interrupt leaves no file, or the old one, at the destination.

Why not write the histories straight into the final file: its variables must be defined in
the held file's order, and that order puts the histories among variables whose sizes are known
only at the end (the snapshots); writing the histories a second time costs a sequential copy
(about 56 MB per km for the 8-car ICE3, 0.1-0.3 s) against a run of tens of seconds.

A case with receivers (``ground.receivers``) keeps the held path: the receivers' superposition
needs every source's whole force history in memory, so that run is not flat in length anyway.
Contents the direct writer does not cover (:func:`hsrdyna.outputs.ncfile.contents_reason`)
are read back into memory and written by :func:`hsrdyna.outputs.dataset.write_netcdf`.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING

import numpy as np

from hsrdyna.fileio import OutputWriteError, atomic_write
from hsrdyna.kernels import abi
from hsrdyna.model.build import Model
from hsrdyna.outputs.ncfile import NcContents, NcVar, contents_reason
from hsrdyna.solver.state import RunResult

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "BLOCK_BYTES",
    "ScratchHistories",
    "open_case_lazily",
    "run_to_file",
    "write_streamed",
]

#: Bytes of one block of the copy from the temporary file into the case file [B]
BLOCK_BYTES = 4 << 20

#: The kernel's output rows a case file holds, in the order of their sources in the
#: temporary file; the observation block is the last source
_OUT_ROWS = (abi.O_FORCE, abi.O_WHEEL, abi.O_RAIL, abi.O_ETA)
#: A placeholder column's tag: ``source * _TAG_SOURCE + column`` (exact in float64)
_TAG_SOURCE = float(1 << 32)
#: The source number of ``time`` (computed, not stored)
_TIME = len(_OUT_ROWS) + 1


class ScratchHistories:
    """The sink of a streamed run: its samples written into an anonymous temporary file.

    Parameters
    ----------
    folder : str or Path
        Where the temporary file goes (the destination's folder: the same file system, and
        space for the file is needed there anyway).
    n_samples : int
        Samples of the run (``n_steps // stride + 1``).
    destination : str or Path, optional
        The case file the samples are for, named when the temporary file cannot be made or
        written (a full disk): :class:`hsrdyna.fileio.OutputWriteError`.

    The file holds one region per source, each ``n_samples`` rows of the source's columns
    (float64, C order): the four wheel histories (``abi.O_FORCE`` .. ``abi.O_ETA``), then the
    observation block. Samples are written with ``os.pwrite`` and read with ``os.pread``
    (no memory map: mapped pages would count in the process's resident memory).
    """

    def __init__(
        self, folder: str | Path, n_samples: int, destination: str | Path | None = None
    ) -> None:
        self.n_samples = int(n_samples)
        self.n = 0
        self.destination = Path(folder if destination is None else destination)
        self._cols: list[int] = []
        self._offsets: list[int] = []
        try:
            self._file = tempfile.TemporaryFile(dir=folder, prefix=".hsrdyna-histories.")
        except OSError as exc:
            raise self._error(exc) from exc
        self._fd = self._file.fileno()

    def _error(self, exc: OSError) -> OutputWriteError:
        reason = exc.strerror or str(exc) or type(exc).__name__
        return OutputWriteError(
            f"could not write {self.destination}: {reason} (writing the time histories during "
            "the run); no file was left there"
        )

    def _layout(self, n_wheels: int, n_obs: int) -> None:
        self._cols = [n_wheels] * len(_OUT_ROWS) + [n_obs]
        sizes = [8 * self.n_samples * c for c in self._cols]
        self._offsets = [int(x) for x in np.cumsum([0, *sizes[:-1]])]

    def __call__(self, first: int, out: np.ndarray, obs: np.ndarray) -> None:
        """Write samples ``first ..`` (``out``: (abi.N_OUT, k, wheels), ``obs``: (k, columns))."""
        if not self._cols:
            self._layout(out.shape[2], obs.shape[1])
        k = out.shape[1]
        if first != self.n or first + k > self.n_samples:
            raise ValueError(
                f"samples {first} .. {first + k - 1}: the file holds {self.n} of "
                f"{self.n_samples}, expected samples from {self.n}"
            )
        blocks = [out[row, :k] for row in _OUT_ROWS] + [obs[:k]]
        try:
            for src, block in enumerate(blocks):
                self._write(self._offsets[src] + 8 * first * self._cols[src], block)
        except OSError as exc:  # a full disk: the run stops, naming the case file
            raise self._error(exc) from exc
        self.n += k

    def _write(self, offset: int, block: np.ndarray) -> None:
        view = memoryview(np.ascontiguousarray(block, dtype=np.float64)).cast("B")
        while view.nbytes:
            done = os.pwrite(self._fd, view, offset)
            view, offset = view[done:], offset + done

    def columns(self, source: int) -> int:
        """Columns of source ``source`` (:meth:`read`)."""
        return self._cols[source]

    def read(self, source: int, start: int, stop: int) -> np.ndarray:
        """Samples ``start .. stop - 1`` of source ``source`` (0-3 the wheel histories in the
        order of ``abi.O_FORCE`` .. ``O_ETA``, 4 the observation block): (rows, columns)."""
        cols = self._cols[source]
        n = 8 * (stop - start) * cols
        offset = self._offsets[source] + 8 * start * cols
        buf = bytearray(n)
        view = memoryview(buf)
        while view.nbytes:
            got = os.preadv(self._fd, [view], offset)
            if got == 0:
                raise OSError(f"the temporary histories end before byte {offset}")
            view, offset = view[got:], offset + got
        return np.frombuffer(buf, dtype=np.float64).reshape(stop - start, cols)

    def close(self) -> None:
        """Close (and so remove) the temporary file."""
        self._file.close()

    def __enter__(self) -> ScratchHistories:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


class _Placeholders:
    """The histories of a streamed run as tagged arrays that take no memory (module doc)."""

    def __init__(self, n_samples: int, n_wheels: int, n_obs: int) -> None:
        cols = [n_wheels] * len(_OUT_ROWS) + [n_obs]
        tags = [s * _TAG_SOURCE + np.arange(c) for s, c in enumerate(cols)]
        # one base array, so that a placeholder is known by sharing its memory
        self.base = np.concatenate([*tags, [_TIME * _TAG_SOURCE]])
        self.base.flags.writeable = False
        self.n = n_samples
        starts = np.cumsum([0, *cols])
        self.arrays = [self._rows(self.base[a : a + c]) for a, c in zip(starts, cols, strict=False)]
        self.time = np.lib.stride_tricks.as_strided(self.base[-1:], (n_samples,), (0,))

    def _rows(self, tags: np.ndarray) -> np.ndarray:
        out = np.lib.stride_tricks.as_strided(tags, (self.n, tags.size), (0, tags.strides[0]))
        out.flags.writeable = False
        return out

    def run(self, run: RunResult) -> RunResult:
        """``run`` (streamed: no histories) with the placeholders for its histories."""
        force, wheel, rail, eta, obs = self.arrays
        return replace(
            run,
            time=self.time,
            contact_force=force,
            wheel_displacement=wheel,
            rail_displacement_at_wheel=rail,
            irregularity_at_wheel=eta,
            observation=obs,
        )

    def source_of(self, data: np.ndarray) -> tuple[int, np.ndarray] | None:
        """(source, columns) of a placeholder (None: real data)."""
        if data.size == 0 or not np.may_share_memory(data, self.base):
            return None
        if data.strides[0] != 0 or data.shape[0] != self.n:
            raise ValueError("a streamed history was sliced along time")
        first = data[0].reshape(-1) if data.ndim > 1 else data[:1]
        source = np.floor(first / _TAG_SOURCE).astype(int)
        if not (source == source[0]).all():
            raise ValueError("a variable mixes columns of several streamed histories")
        return int(source[0]), (first - source[0] * _TAG_SOURCE).astype(np.intp)


def write_streamed(
    contents: NcContents,
    placeholders: _Placeholders,
    scratch: ScratchHistories,
    time: Callable[[int, int], np.ndarray],
    path: str | Path,
) -> None:
    """Write a case's contents to a new NetCDF-4 file ``path`` as
    :func:`hsrdyna.outputs.ncfile.write_contents` does, the placeholders' values copied from
    ``scratch`` and ``time`` (``time(start, stop)``: those samples' times) computed, in blocks
    of :data:`BLOCK_BYTES` (not atomic: see :func:`run_to_file`)."""
    import netCDF4

    from hsrdyna.outputs.ncfile import _coordinates, _put, _set_attribute

    # as write_contents: no _FillValue on any coordinate
    coords = [(k, NcVar(v.dims, v.data, v.attrs, no_fill=True)) for k, v in contents.coords.items()]
    variables = [*contents.data_vars.items(), *coords]
    sizes: dict[str, int] = {}
    for _, var in variables:
        for dim, n in zip(var.dims, var.data.shape, strict=True):
            sizes.setdefault(dim, n)
    coordinates = _coordinates({name: var.dims for name, var in variables}, contents.coords)
    nc = netCDF4.Dataset(str(path), "w", format="NETCDF4")
    try:
        nc.set_fill_off()  # every value is written below
        for dim, size in sizes.items():
            nc.createDimension(dim, size)
        targets = []
        for name, var in variables:
            fill = None
            if var.data.dtype.kind == "f" and not var.no_fill:
                fill = var.data.dtype.type(np.nan)  # xarray's default for a float variable
            nc_var = nc.createVariable(name, var.data.dtype, var.dims, fill_value=fill)
            var_attrs = dict(var.attrs)
            if name in coordinates:
                var_attrs["coordinates"] = coordinates[name]
            nc_var.setncatts(var_attrs)
            nc_var.set_auto_maskandscale(False)
            targets.append((nc_var, var.data))
        for key, value in contents.attrs.items():
            _set_attribute(nc, key, value)
        for nc_var, values in targets:
            where = placeholders.source_of(values)
            if where is None:
                _put(nc_var, values)
                continue
            source, cols = where
            n = values.shape[0]
            width = 1 if source == _TIME else scratch.columns(source)
            whole = np.array_equal(cols, np.arange(width))
            rows = max(1, BLOCK_BYTES // (8 * width))
            for a in range(0, n, rows):
                b = min(n, a + rows)
                if source == _TIME:
                    block = time(a, b)
                else:
                    block = scratch.read(source, a, b)
                    block = block if whole else np.ascontiguousarray(block[:, cols])
                nc_var[a:b] = block
    finally:
        nc.close()


def run_to_file(
    model: Model,
    path: str | Path,
    progress: Callable[[int, int], None] | None = None,
    chunk_steps: int = 20000,
) -> RunResult:
    """Run the case and write its case file to ``path``, the histories streamed (module doc).

    The file is ``write_netcdf(to_dataset(model, integrate(model)), path)``'s, bit for bit,
    written atomically (:func:`hsrdyna.fileio.atomic_write`): an error or an interrupt during
    the run or the write leaves no file at ``path`` (an existing one as it was).

    Parameters
    ----------
    model : Model
    path : str or Path
        The case file (replaced if it exists; check it first with
        :func:`hsrdyna.fileio.check_output_path`).
    progress : callable(step, n_steps), optional
        As :func:`hsrdyna.solver.newmark.integrate`'s.
    chunk_steps : int
        Steps per call of the kernel: one call's samples are what the process holds.

    Returns
    -------
    RunResult
        The run's extremes, counters, snapshots and final state; its histories are empty
        (0 samples: they are in the file) — held in full only for a case with receivers.
    """
    from hsrdyna.outputs.dataset import ALWAYS_STORED, case_contents, to_dataset, write_netcdf
    from hsrdyna.solver.newmark import integrate
    from hsrdyna.solver.packing import sample_stride

    path = Path(path)
    if model.source_x:  # receivers: the held path (module docstring)
        run = integrate(model, progress=progress, chunk_steps=chunk_steps)
        write_netcdf(to_dataset(model, run), path)
        return run
    stride = sample_stride(model)
    n_samples = model.n_steps // stride + 1
    folder = path.parent if str(path.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputWriteError(
            f"could not write {path}: {exc.strerror or exc}; no file was left there"
        ) from exc
    with ScratchHistories(folder, n_samples, path) as scratch:
        run = integrate(model, progress=progress, chunk_steps=chunk_steps, sink=scratch)
        if scratch.n != n_samples:
            raise RuntimeError(f"the run handed on {scratch.n} samples of {n_samples}")
        nw, n_obs = run.max_contact_force.shape[0], run.observation.shape[1]
        ph = _Placeholders(n_samples, nw, n_obs)
        cfg = model.config
        contents = case_contents(model, ph.run(run)).select(cfg.output.variables, ALWAYS_STORED)

        def time(start: int, stop: int) -> np.ndarray:
            # as integrate: np.arange(n_out) * stride * model.time_step, element by element
            return np.arange(start, stop) * run.stride * model.time_step

        if contents_reason(contents) is None:
            atomic_write(path, lambda tmp: write_streamed(contents, ph, scratch, time, tmp))
            return run
        held = _read_back(run, scratch, time(0, n_samples))  # what only xarray writes
    write_netcdf(to_dataset(model, held), path)
    return run


def _read_back(run: RunResult, scratch: ScratchHistories, time: np.ndarray) -> RunResult:
    """``run`` with its histories read back from ``scratch`` into memory."""
    n = scratch.n_samples
    force, wheel, rail, eta, obs = (scratch.read(s, 0, n) for s in range(len(_OUT_ROWS) + 1))
    return replace(
        run,
        time=time,
        contact_force=force,
        wheel_displacement=wheel,
        rail_displacement_at_wheel=rail,
        irregularity_at_wheel=eta,
        observation=obs,
    )


def open_case_lazily(path: str | Path) -> xr.Dataset:
    """The case file ``path`` as an ``xarray.Dataset`` whose variables are read from the file
    when used (close it, or use it in a ``with`` block); model time stays in seconds
    (``decode_times=False``, ``decode_timedelta=False``), so that the Dataset equals the one
    :func:`hsrdyna.outputs.dataset.to_dataset` builds in memory."""
    import xarray as xr

    return xr.open_dataset(
        path, engine="netcdf4", decode_times=False, decode_timedelta=False, cache=False
    )
