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

A Dataset this writer does not cover (an encoding other than ``_FillValue``, compression,
strings, dates, booleans, a coordinate no variable names) is written by xarray, as before:
:func:`fast_path_reason` says why.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import numpy as np

__all__ = ["fast_path_reason", "write_dataset"]

#: dtypes the direct writer handles (numbers only; xarray encodes the others)
_KINDS = frozenset("fiu")
#: encoding keys the direct writer honours (``_FillValue`` only; anything else: xarray)
_ENCODING_KEYS = frozenset({"_FillValue"})


def _attr_ok(value) -> bool:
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
    named = {c for v in _coordinates(ds, coords).values() for c in v.split()}
    if (coords - set(ds.dims)) - named:
        return "a coordinate no variable names (xarray writes a global attribute)"
    return None


def _coordinates(ds, coords: set) -> dict[str, str]:
    """The ``coordinates`` attribute of each variable, as xarray derives it: the non-dimension
    coordinates whose dimensions are among the variable's, sorted, for every variable that is
    not itself a non-dimension coordinate (``xarray.conventions._encode_coordinates``)."""
    non_dim = [c for c in coords if c not in ds.dims]
    out = {}
    for name, var in ds.variables.items():
        if name in non_dim or name in var.dims:  # a coordinate itself
            continue
        own = sorted(c for c in non_dim if set(ds.variables[c].dims) <= set(var.dims))
        if own:
            out[name] = " ".join(own)
    return out


def _fill_value(name: str, var, no_fill: frozenset):
    """The ``_FillValue`` xarray writes: NaN for a floating-point variable unless its
    encoding (or ``no_fill``) says None (the coordinates: CF forbids one there)."""
    if var.dtype.kind != "f" or name in no_fill or "_FillValue" in var.encoding:
        return None  # fast_path_reason refuses any _FillValue encoding but None
    return var.dtype.type(np.nan)


def _set_attribute(obj, key: str, value) -> None:
    # as xarray's netCDF4 backend (_set_nc_attribute): a list of strings is NC_STRING
    if isinstance(value, np.ndarray) and value.dtype.kind in "US" and value.size > 1:
        obj.setncattr_string(key, value)
    else:
        obj.setncattr(key, value)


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
    import netCDF4

    coordinates = _coordinates(ds, set(ds.coords))
    nc = netCDF4.Dataset(str(path), "w", format="NETCDF4")
    try:
        nc.set_fill_off()  # every value is written below
        for dim, size in ds.sizes.items():
            nc.createDimension(dim, size)
        targets = []
        for name, var in ds.variables.items():
            nc_var = nc.createVariable(
                name, var.dtype, var.dims, fill_value=_fill_value(name, var, no_fill)
            )
            attrs = dict(var.attrs)
            if name in coordinates:
                attrs["coordinates"] = coordinates[name]
            nc_var.setncatts(attrs)
            nc_var.set_auto_maskandscale(False)
            targets.append((nc_var, var.values))
        for key, value in ds.attrs.items():
            _set_attribute(nc, key, value)
        for nc_var, values in targets:
            nc_var[...] = values
    finally:
        nc.close()
