"""Writing a case ``xarray.Dataset`` to NetCDF-4 with the netCDF4 library directly.

``xarray.Dataset.to_netcdf`` costs about 30 ms for a study case (about 20 variables, 500 kB),
most of it xarray's encoding machinery and a file-manager lock around every call into the
library, interleaved with one data write per variable. :func:`write_dataset` writes the same
file in about a fifth of that: every dimension, variable and attribute is defined first, then
the data are written, in one pass, with no fill values written before the data
(``set_fill_off``: every value is written anyway). The file holds what xarray would have
written — the same variables in the same order, dimensions, dtypes, values, attributes
(including the ``coordinates`` attribute xarray derives from the non-dimension coordinates
and the default ``_FillValue`` NaN of a floating-point data variable), NetCDF-4/HDF5,
contiguous and uncompressed — which ``tests/test_ncfile.py`` checks against xarray's own
writer, attribute by attribute and bit by bit.

A study job need not build the ``xarray.Dataset`` at all: :class:`NcContents` holds a case's
variables and attributes as numpy arrays and dicts (:func:`hsrdyna.outputs.dataset.
case_contents`), :meth:`NcContents.to_dataset` makes the Dataset of them, and
:func:`write_contents` writes the same file from them directly, so that a solver job imports
neither xarray nor pandas nor dask (about 1 s a job).

The calls into netCDF-C are made directly through ctypes (:mod:`hsrdyna.outputs.nclib`: the
calls netCDF4-python makes, in the same order, so the same file byte for byte, without its
Python around each call); netCDF4-python writes what that module does not encode, and
everything where its library cannot be reached.

A Dataset this writer does not cover (an encoding other than ``_FillValue``, compression,
strings, dates, booleans, a coordinate no variable names) is written by xarray, as before:
:func:`fast_path_reason` says why.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "NcContents",
    "NcVar",
    "contents_reason",
    "fast_path_reason",
    "write_contents",
    "write_dataset",
]


@dataclass
class NcVar:
    """One variable: its dimensions, values and attributes; ``no_fill``: written without a
    ``_FillValue`` (a coordinate: CF forbids one there; xarray's encoding ``_FillValue: None``).
    """

    dims: tuple[str, ...]
    data: np.ndarray
    attrs: dict = field(default_factory=dict)
    no_fill: bool = False

    def __post_init__(self) -> None:
        self.dims = (self.dims,) if isinstance(self.dims, str) else tuple(self.dims)
        self.data = np.asarray(self.data)

    def to_variable(self) -> xr.Variable:
        import xarray as xr

        var = xr.Variable(self.dims, self.data, attrs=self.attrs)
        if self.no_fill:
            var.encoding["_FillValue"] = None
        return var


@dataclass
class NcContents:
    """A case file's contents without xarray: data variables, coordinates (each in the order
    ``xarray.Dataset(data_vars, coords=coords, attrs=attrs)`` keeps) and global attributes."""

    data_vars: dict[str, NcVar]
    coords: dict[str, NcVar]
    attrs: dict

    def to_dataset(self) -> xr.Dataset:
        """The ``xarray.Dataset`` of these contents."""
        import xarray as xr

        return xr.Dataset(
            {k: v.to_variable() for k, v in self.data_vars.items()},
            coords={k: v.to_variable() for k, v in self.coords.items()},
            attrs=self.attrs,
        )

    def select(self, keep: Iterable[str] | None, always: Iterable[str]) -> NcContents:
        """Only the data variables ``keep`` names (None: all) and ``always``; coordinates no
        kept variable uses are dropped (:func:`hsrdyna.outputs.dataset.select_variables`)."""
        if keep is None:
            return self
        wanted = set(keep) | set(always)
        data_vars = {k: v for k, v in self.data_vars.items() if k in wanted}
        used = {d for v in data_vars.values() for d in v.dims}
        coords = {k: v for k, v in self.coords.items() if set(v.dims) <= used}
        return NcContents(data_vars, coords, self.attrs)


#: dtypes the direct writer handles (numbers only; xarray encodes the others)
_KINDS = frozenset("fiu")
#: attribute types written as they are (exactly these types, not subclasses such as bool)
_PLAIN = frozenset({str, int, float, np.float64, np.int64})
#: encoding keys the direct writer honours (``_FillValue`` only; anything else: xarray)
_ENCODING_KEYS = frozenset({"_FillValue"})


def _attr_ok(value) -> bool:
    if type(value) in _PLAIN:  # the common case, first (a bool is not an int here)
        return True
    if isinstance(value, str | int | float | np.integer | np.floating):
        return not isinstance(value, bool)
    if isinstance(value, np.ndarray):
        return value.dtype.kind in _KINDS and value.ndim == 1
    return False


def fast_path_reason(ds) -> str | None:
    """Why :func:`write_dataset` would hand ``ds`` to xarray (None: it writes it itself)."""
    coords = set(ds.coords)
    for name, var in ds.variables.items():
        if not isinstance(name, str) or " " in name or "/" in name:
            return f"variable name {name!r}"
        if var.dtype.kind not in _KINDS or var.dtype.byteorder not in "=|<":
            return f"variable {name}: dtype {var.dtype}"
        if set(var.encoding) - _ENCODING_KEYS:
            return f"variable {name}: encoding {sorted(var.encoding)}"
        if "_FillValue" in var.encoding and var.encoding["_FillValue"] is not None:
            return f"variable {name}: an explicit _FillValue"
        if {"_FillValue", "coordinates", "missing_value"} & set(var.attrs):
            return f"variable {name}: an encoding attribute"
        if not all(isinstance(k, str) and _attr_ok(v) for k, v in var.attrs.items()):
            return f"variable {name}: an attribute of a type xarray encodes"
    if not all(isinstance(k, str) and _attr_ok(v) for k, v in ds.attrs.items()):
        return "a global attribute of a type xarray encodes"
    if "coordinates" in ds.attrs:
        return "a global coordinates attribute"
    dims_of = {name: var.dims for name, var in ds.variables.items()}
    named = {c for v in _coordinates(dims_of, coords).values() for c in v.split()}
    if (coords - set(ds.dims)) - named:
        return "a coordinate no variable names (xarray writes a global attribute)"
    return None


def _coordinates(dims_of: dict[str, tuple[str, ...]], coords: Iterable[str]) -> dict[str, str]:
    """The ``coordinates`` attribute of each variable (``dims_of``: the dimensions of every
    variable by name), as xarray derives it (``xarray.conventions._encode_coordinates``): for
    every variable that is not a coordinate itself, the non-dimension coordinates whose
    dimensions are among the variable's, sorted."""
    dims = {d for v in dims_of.values() for d in v}
    non_dim = sorted(c for c in coords if c not in dims)
    out = {}
    for name, var_dims in dims_of.items():
        if name in non_dim or name in var_dims:
            continue
        own = [c for c in non_dim if set(dims_of[c]) <= set(var_dims)]
        if own:
            out[name] = " ".join(own)
    return out


def _set_attribute(obj, key: str, value) -> None:
    # as xarray's netCDF4 backend (_set_nc_attribute): a list of strings is NC_STRING
    arr = np.asarray(value)
    if arr.dtype.kind in "US" and arr.size > 1:
        obj.setncattr_string(key, value)
    else:
        obj.setncattr(key, value)


def contents_reason(contents: NcContents) -> str | None:
    """Why :func:`write_contents` would not write ``contents`` as xarray does (None: it
    does): the rules of :func:`fast_path_reason`, for contents."""
    for name, var in [*contents.data_vars.items(), *contents.coords.items()]:
        if " " in name or "/" in name:
            return f"variable name {name!r}"
        if var.data.dtype.kind not in _KINDS or var.data.dtype.byteorder not in "=|<":
            return f"variable {name}: dtype {var.data.dtype}"
        if {"_FillValue", "coordinates", "missing_value"} & set(var.attrs):
            return f"variable {name}: an encoding attribute"
        if not all(isinstance(k, str) and _attr_ok(v) for k, v in var.attrs.items()):
            return f"variable {name}: an attribute of a type xarray encodes"
    if not all(isinstance(k, str) and _attr_ok(v) for k, v in contents.attrs.items()):
        return "a global attribute of a type xarray encodes"
    if "coordinates" in contents.attrs:
        return "a global coordinates attribute"
    dims_of = {k: v.dims for k, v in [*contents.data_vars.items(), *contents.coords.items()]}
    dims = {d for v in dims_of.values() for d in v}
    named = {c for v in _coordinates(dims_of, contents.coords).values() for c in v.split()}
    if (set(contents.coords) - dims) - named:
        return "a coordinate no variable names (xarray writes a global attribute)"
    return None


def write_dataset(ds, path: str | Path, no_fill: Iterable[str] = ()) -> None:
    """Write ``ds`` to a new NetCDF-4 file ``path`` (not atomic: see
    :func:`hsrdyna.outputs.dataset.write_netcdf`).

    Parameters
    ----------
    ds : xarray.Dataset
        The case (or any Dataset; one :func:`fast_path_reason` refuses goes through
        ``ds.to_netcdf(path, engine="netcdf4")``).
    path : path
        The file to create (overwritten if it exists).
    no_fill : iterable of str
        Variables written without a ``_FillValue`` whatever their encoding says (xarray's
        ``encoding={name: {"_FillValue": None}}``).
    """
    no_fill = frozenset(no_fill)
    if fast_path_reason(ds) is not None:
        encoding = {name: {"_FillValue": None} for name in no_fill}
        ds.to_netcdf(path, engine="netcdf4", encoding=encoding)
        return
    coords = set(ds.coords)
    variables = [
        (
            name,
            NcVar(
                var.dims,
                var.values,
                var.attrs,
                no_fill=name in no_fill or "_FillValue" in var.encoding,
            ),
        )
        for name, var in ds.variables.items()
    ]
    _write(variables, coords, ds.attrs, path)


def write_contents(contents: NcContents, path: str | Path) -> None:
    """Write a case's contents to a new NetCDF-4 file ``path``: the file
    ``write_dataset(contents.to_dataset(), path)`` writes, without building the Dataset (not
    atomic: see :func:`hsrdyna.outputs.dataset.write_case`)."""
    # no _FillValue on any coordinate, as write_netcdf
    coords = [(k, NcVar(v.dims, v.data, v.attrs, no_fill=True)) for k, v in contents.coords.items()]
    variables = [*contents.data_vars.items(), *coords]
    _write(variables, set(contents.coords), contents.attrs, path)


def _write(variables: list[tuple[str, NcVar]], coords: set, attrs: dict, path) -> None:
    """The writer: dimensions (in their order of first use), every variable and attribute,
    then the values; through netCDF-C's calls directly (:mod:`hsrdyna.outputs.nclib`) when
    it can, else through netCDF4-python (the same calls, the same file)."""
    sizes: dict[str, int] = {}
    for _, var in variables:
        for dim, n in zip(var.dims, var.data.shape, strict=True):
            sizes.setdefault(dim, n)
    coordinates = _coordinates({name: var.dims for name, var in variables}, coords)
    from hsrdyna.outputs import nclib

    lib = nclib.library()
    plan = _plan(variables, coordinates, attrs, sizes) if lib is not None else None
    if plan is not None:
        nclib.write_file(lib, path, *plan)
        return
    _write_netcdf4(variables, coordinates, attrs, sizes, path)


def _plan(
    variables: list[tuple[str, NcVar]], coordinates: dict[str, str], attrs: dict, sizes: dict
) -> tuple | None:
    """The dimensions, variables and global attributes of :func:`_write` encoded for
    :func:`hsrdyna.outputs.nclib.write_file` (None: something only netCDF4-python writes,
    e.g. a 0-d or empty variable, which it writes with ``__setitem__``)."""
    from hsrdyna.outputs.nclib import NcDefinition, encode_attribute, nc_type

    index = {dim: k for k, dim in enumerate(sizes)}
    definitions = []
    for name, var in variables:
        data = var.data
        xtype = nc_type(data.dtype)
        if xtype is None or data.ndim == 0 or data.size == 0:
            return None
        fill = None
        if data.dtype.kind == "f" and not var.no_fill:
            fill = np.full(1, np.nan, dtype=data.dtype)  # xarray's default for a float variable
        var_attrs = var.attrs
        if name in coordinates:
            var_attrs = {**var_attrs, "coordinates": coordinates[name]}
        encoded = [encode_attribute(k, v) for k, v in var_attrs.items()]
        if None in encoded:
            return None
        definitions.append(
            NcDefinition(
                name.encode("utf-8"),
                xtype,
                tuple(index[d] for d in var.dims),
                fill,
                encoded,
                np.ascontiguousarray(data),
            )
        )
    global_attrs = [encode_attribute(k, v) for k, v in attrs.items()]
    if None in global_attrs:
        return None
    dims = [(dim.encode("utf-8"), size) for dim, size in sizes.items()]
    return dims, definitions, global_attrs


def _write_netcdf4(
    variables: list[tuple[str, NcVar]], coordinates: dict[str, str], attrs: dict, sizes: dict, path
) -> None:
    """:func:`_write` through netCDF4-python."""
    import netCDF4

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
        for key, value in attrs.items():
            _set_attribute(nc, key, value)
        for nc_var, values in targets:
            _put(nc_var, values)
    finally:
        nc.close()


def _put(nc_var, values: np.ndarray) -> None:
    """``nc_var[...] = values``, the whole variable at once. netCDF4's ``__setitem__`` first
    works out the hyperslab in Python (``_StartCountStride``, about 0.1 ms a variable, a
    quarter of a case file's write); for the whole array that is start 0, count = shape,
    stride 1, which ``Variable._put`` takes directly. Falls back to ``__setitem__`` for an
    empty or 0-d array, or a netCDF4 without ``_put``."""
    put = getattr(nc_var, "_put", None)
    if put is None or values.ndim == 0 or values.size == 0:
        nc_var[...] = values
        return
    n = values.ndim
    put(
        np.ascontiguousarray(values, dtype=nc_var.dtype),
        np.zeros(n, dtype=np.intp),
        np.array(values.shape, dtype=np.intp),
        np.ones(n, dtype=np.intp),
    )
