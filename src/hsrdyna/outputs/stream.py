"""Time histories streamed to a NetCDF file call by call (:func:`hsrdyna.solver.newmark.integrate`
with ``sink=``), so that a long run's memory does not grow with its length: the file grows,
the process does not.

The file holds the sampled histories of the run along an unlimited ``time`` dimension, with the
units and long names of :func:`hsrdyna.outputs.dataset.to_dataset`'s variables of the same
names; the extremes, the DAF and the snapshots stay in the returned
:class:`hsrdyna.solver.state.RunResult`.
"""

from __future__ import annotations

from pathlib import Path
from types import TracebackType

import numpy as np

from hsrdyna.kernels import abi

__all__ = ["CHUNK_CACHE_BYTES", "HISTORY_VARIABLES", "HistoryFile"]

#: HDF5's chunk cache per variable [bytes]: a few chunks of 1024 samples. netCDF's default
#: (tens of MB per variable) keeps the written chunks in memory until it is full, so that
#: the process would grow with the run up to that size
CHUNK_CACHE_BYTES = 1 << 20

#: the wheel histories: kernel output row, variable name, units, long name
HISTORY_VARIABLES = (
    (abi.O_FORCE, "contact_force", "N", "wheel-rail contact force"),
    (abi.O_WHEEL, "wheel_displacement", "m", "vertical wheel displacement"),
    (abi.O_RAIL, "rail_displacement_at_wheel", "m", "rail deflection at the contact point"),
    (abi.O_ETA, "irregularity_at_wheel", "m", "rail irregularity at the contact point"),
)


class HistoryFile:
    """A NetCDF-4 file the run's sampled histories are appended to, chunk by chunk.

    Parameters
    ----------
    path : str or Path
        The file (written anew).
    n_wheels : int
        Wheels of the train.
    n_observation : int
        Columns of the observation block (``RunResult.observation``: 3 per point, then 3 per
        car).
    sample_time : float
        Time between two samples [s] (``stride * time_step``).

    Use it as the ``sink`` of :func:`hsrdyna.solver.newmark.integrate`, inside a ``with``
    block (the file is closed at its end)::

        with HistoryFile(path, nw, nobs, stride * dt) as sink:
            run = integrate(model, sink=sink)
    """

    def __init__(
        self, path: str | Path, n_wheels: int, n_observation: int, sample_time: float
    ) -> None:
        import netCDF4

        self.path = Path(path)
        self.sample_time = float(sample_time)
        self.n = 0
        ds = netCDF4.Dataset(self.path, "w", format="NETCDF4")
        ds.createDimension("time", None)
        ds.createDimension("wheel", n_wheels)
        ds.createDimension("observation_column", n_observation)
        # chunks of 1024 samples: netCDF's default along an unlimited dimension is one sample
        # per chunk, whose index (held in memory by HDF5) would grow with the run
        t = ds.createVariable("time", "f8", ("time",), chunksizes=(1024,))
        t.set_var_chunk_cache(size=CHUNK_CACHE_BYTES)
        t.units = "s"
        t.long_name = "time since the start of the run"
        for _, name, units, long_name in HISTORY_VARIABLES:
            v = ds.createVariable(name, "f8", ("time", "wheel"), chunksizes=(1024, n_wheels))
            v.set_var_chunk_cache(size=CHUNK_CACHE_BYTES)
            v.units = units
            v.long_name = long_name
            if name != "contact_force":
                v.positive = "up"
        v = ds.createVariable(
            "observation",
            "f8",
            ("time", "observation_column"),
            chunksizes=(1024, max(n_observation, 1)),
        )
        v.set_var_chunk_cache(size=CHUNK_CACHE_BYTES)
        v.long_name = "observation histories (hsrdyna.kernels.abi OBS_* blocks)"
        self._ds = ds

    def __call__(self, first: int, out: np.ndarray, obs: np.ndarray) -> None:
        """Append samples ``first ..`` (``out``: (abi.N_OUT, k, wheels), ``obs``: (k, columns))."""
        if first != self.n:
            raise ValueError(f"samples from {first}: the file holds {self.n}, expected {self.n}")
        k = out.shape[1]
        sl = slice(first, first + k)
        self._ds["time"][sl] = np.arange(first, first + k) * self.sample_time
        for row, name, _, _ in HISTORY_VARIABLES:
            self._ds[name][sl, :] = out[row]
        if obs.shape[1]:
            self._ds["observation"][sl, :] = obs
        self.n += k

    def close(self) -> None:
        """Close the file."""
        if self._ds.isopen():
            self._ds.close()

    def __enter__(self) -> HistoryFile:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
