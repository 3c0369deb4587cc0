"""The netCDF-C calls of a case file's write, made through :mod:`ctypes`.

:func:`hsrdyna.outputs.ncfile.write_contents` writes a case file with a fixed sequence of
netCDF-C calls: ``nc_create``, ``nc_set_fill(NC_NOFILL)``, ``nc_def_dim`` for each dimension,
``nc_def_var`` and ``nc_put_att`` for each variable and attribute, the global attributes,
``nc_put_vara`` for each variable (the first one leaves define mode, creating the HDF5
datasets) and ``nc_close``. netCDF4-python's ``Dataset``, ``createVariable``, ``setncatts``
and ``Variable._put`` make exactly these calls, with about 1 ms of Python around them per
case file (argument checks, inquiries after each definition, a version string parsed on every
``_put``), a fifth of the write. This module makes the same calls, in the same order, with the
same arguments, directly: the file is the same, byte for byte (``tests/test_ncfile.py``).

The library is the one netCDF4-python is linked with (found through its extension module, so
the same netCDF-C and HDF5 write the file); when it cannot be reached (another platform, a
netCDF4 built otherwise), :func:`library` returns None and the writer uses netCDF4-python.
Only what netCDF4-python writes in a known way is encoded here (:func:`encode_attribute`);
anything else goes through netCDF4-python as before.
"""

from __future__ import annotations

import ctypes
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

__all__ = ["NcDefinition", "encode_attribute", "library", "nc_type", "write_file"]

# netcdf.h
NC_CLOBBER = 0
NC_NOFILL = 0x100
NC_FORMAT_NETCDF4 = 3
NC_GLOBAL = -1
NC_CHAR = 2

#: numpy dtype (without its byte order) -> netCDF type, as netCDF4-python's ``_nptonctype``
_NC_TYPES: dict[str, int] = {
    "i1": 1,
    "u1": 7,
    "i2": 3,
    "u2": 8,
    "i4": 4,
    "u4": 9,
    "i8": 10,
    "u8": 11,
    "f4": 5,
    "f8": 6,
}

_int_p = ctypes.POINTER(ctypes.c_int)
_size_p = ctypes.POINTER(ctypes.c_size_t)
_SIGNATURES = {
    "nc_inq_libvers": (ctypes.c_char_p, ()),
    "nc_strerror": (ctypes.c_char_p, (ctypes.c_int,)),
    "nc_set_default_format": (ctypes.c_int, (ctypes.c_int, _int_p)),
    "nc_create": (ctypes.c_int, (ctypes.c_char_p, ctypes.c_int, _int_p)),
    "nc_set_fill": (ctypes.c_int, (ctypes.c_int, ctypes.c_int, _int_p)),
    "nc_def_dim": (ctypes.c_int, (ctypes.c_int, ctypes.c_char_p, ctypes.c_size_t, _int_p)),
    "nc_def_var": (
        ctypes.c_int,
        (ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_int, _int_p, _int_p),
    ),
    "nc_put_att": (
        ctypes.c_int,
        (
            ctypes.c_int,
            ctypes.c_int,
            ctypes.c_char_p,
            ctypes.c_int,
            ctypes.c_size_t,
            ctypes.c_void_p,
        ),
    ),
    "nc_put_att_text": (
        ctypes.c_int,
        (ctypes.c_int, ctypes.c_int, ctypes.c_char_p, ctypes.c_size_t, ctypes.c_char_p),
    ),
    "nc_put_att_string": (
        ctypes.c_int,
        (
            ctypes.c_int,
            ctypes.c_int,
            ctypes.c_char_p,
            ctypes.c_size_t,
            ctypes.POINTER(ctypes.c_char_p),
        ),
    ),
    "nc_put_vara": (ctypes.c_int, (ctypes.c_int, ctypes.c_int, _size_p, _size_p, ctypes.c_void_p)),
    "nc_close": (ctypes.c_int, (ctypes.c_int,)),
}

_LIBRARY: list = []  # [the library or None], once looked up


def library():
    """netCDF4-python's netCDF-C library as a :class:`ctypes.PyDLL` (the GIL held during
    each call, as the library is not thread-safe), or None when it cannot be reached.

    The symbols are looked up through netCDF4-python's extension module, whose dependencies
    include the library; its version must be netCDF4-python's ``__netcdf4libversion__``.
    """
    if not _LIBRARY:
        _LIBRARY.append(_load())
    return _LIBRARY[0]


def _load():
    try:
        import netCDF4
        import netCDF4._netCDF4 as ext

        lib = ctypes.PyDLL(ext.__file__)
        for name, (restype, argtypes) in _SIGNATURES.items():
            func = getattr(lib, name)
            func.restype = restype
            func.argtypes = argtypes
        version = (lib.nc_inq_libvers() or b"").decode(errors="replace").split(" ")[0]
        if version != str(netCDF4.__netcdf4libversion__).split(" ")[0]:
            return None
    except (ImportError, OSError, AttributeError):
        return None
    return lib


def nc_type(dtype: np.dtype) -> int | None:
    """The netCDF type of a native-endian numeric dtype (None: not one)."""
    if not dtype.isnative:
        return None
    return _NC_TYPES.get(dtype.str[1:])


def encode_attribute(key: str, value) -> tuple | None:
    """An attribute as netCDF4-python's ``setncattr`` writes it: ``(name, kind, xtype,
    payload)`` with kind ``"text"`` (ASCII text, NC_CHAR), ``"string"`` (other text, one
    NC_STRING) or ``"values"`` (a number or a 1-D numeric array, its own type); None for
    anything else (the caller then writes the file with netCDF4-python).
    """
    if type(value) in _PLAIN:  # most attributes repeat from case to case: encoded once
        return _encode_plain(key, value, type(value))
    return _encode(key, value)


#: attribute types whose encoding is remembered (exactly these: not bool, not subclasses)
_PLAIN = frozenset({str, int, float})


@lru_cache(maxsize=4096)
def _encode_plain(key: str, value, kind: type) -> tuple | None:
    out = _encode(key, value)
    if out is not None and isinstance(out[3], np.ndarray):
        out[3].setflags(write=False)  # shared by every file that has this attribute
    return out


def _encode(key: str, value) -> tuple | None:
    name = key.encode("utf-8")
    if isinstance(value, str):
        if "\x00" in value:  # numpy (netCDF4-python's path) would strip trailing NULs
            return None
        data = value.encode("utf-8")
        if value.isascii():
            return (name, "text", NC_CHAR, data or b"\x00")  # an empty text: one NUL
        return (name, "string", 0, data)
    if isinstance(value, bool | np.bool_):
        return None
    if isinstance(value, int | float | np.integer | np.floating | np.ndarray):
        arr = np.array(value)  # as netCDF4-python: a Python int is int64, a float float64
        if arr.ndim > 1:
            return None
        xtype = nc_type(arr.dtype)
        if xtype is None:
            return None
        return (name, "values", xtype, np.ascontiguousarray(arr))
    return None


@dataclass
class NcDefinition:
    """One variable to write: name, netCDF type, dimension indices (into the file's
    dimensions), ``_FillValue`` (an array of one value, or None), encoded attributes
    (:func:`encode_attribute`) and the values (contiguous, native-endian, of the variable's
    type, at least one dimension and one value)."""

    name: bytes
    xtype: int
    dims: tuple[int, ...]
    fill: np.ndarray | None
    attrs: list[tuple]
    data: np.ndarray


class NcLibError(RuntimeError):
    """A netCDF-C call failed (the message names the call and the library's reason)."""


def _check(lib, ierr: int, call: str, path: Path, name: bytes = b"") -> None:
    if ierr:
        reason = (lib.nc_strerror(ierr) or b"").decode(errors="replace")
        call = f"{call}({name.decode(errors='replace')})" if name else call
        raise NcLibError(f"{call} failed for {path}: {reason} (netCDF error {ierr})")


def _put_attribute(lib, ncid: int, varid: int, attr: tuple, path: Path) -> None:
    name, kind, xtype, payload = attr
    if kind == "text":
        ierr = lib.nc_put_att_text(ncid, varid, name, len(payload), payload)
    elif kind == "string":
        ierr = lib.nc_put_att_string(ncid, varid, name, 1, (ctypes.c_char_p * 1)(payload))
    else:
        ierr = lib.nc_put_att(ncid, varid, name, xtype, payload.size, payload.ctypes.data)
    _check(lib, ierr, "nc_put_att", path, name)


def write_file(
    lib,
    path: str | Path,
    dims: Sequence[tuple[bytes, int]],
    variables: Sequence[NcDefinition],
    global_attrs: Sequence[tuple],
) -> None:
    """Create the NetCDF-4 file ``path`` (overwritten if it exists) with these dimensions
    (name, size), variables and global attributes: the calls of netCDF4-python's
    ``Dataset(path, "w", format="NETCDF4")``, ``set_fill_off()``, ``createDimension``,
    ``createVariable(name, dtype, dims, fill_value=...)``, ``setncatts``, ``setncattr`` and
    ``Variable._put`` of the whole array, in that order, then ``close()``.

    Raises
    ------
    NcLibError
        When a call fails (the file is closed; the caller removes it).
    """
    path = Path(path)
    out = ctypes.c_int()
    ncid_p = ctypes.byref(out)
    _check(lib, lib.nc_set_default_format(NC_FORMAT_NETCDF4, ncid_p), "nc_set_default_format", path)
    ierr = lib.nc_create(str(path).encode(), NC_CLOBBER, ncid_p)
    if ierr:
        reason = (lib.nc_strerror(ierr) or b"").decode(errors="replace")
        raise OSError(ierr if ierr > 0 else 0, f"cannot create {path}: {reason}")
    ncid = out.value
    error = None
    try:
        _check(lib, lib.nc_set_fill(ncid, NC_NOFILL, ncid_p), "nc_set_fill", path)
        dimids = []
        for name, size in dims:
            _check(lib, lib.nc_def_dim(ncid, name, size, ncid_p), "nc_def_dim", path)
            dimids.append(out.value)
        varids = []
        for var in variables:
            ids = (ctypes.c_int * len(var.dims))(*[dimids[d] for d in var.dims])
            ierr = lib.nc_def_var(ncid, var.name, var.xtype, len(var.dims), ids, ncid_p)
            _check(lib, ierr, "nc_def_var", path, var.name)
            varid = out.value
            varids.append(varid)
            if var.fill is not None:
                fill = var.fill.ctypes.data
                ierr = lib.nc_put_att(ncid, varid, b"_FillValue", var.xtype, 1, fill)
                _check(lib, ierr, "nc_put_att", path, b"_FillValue")
            for attr in var.attrs:
                _put_attribute(lib, ncid, varid, attr, path)
        for attr in global_attrs:
            _put_attribute(lib, ncid, NC_GLOBAL, attr, path)
        for var, varid in zip(variables, varids, strict=True):
            shape = var.data.shape
            start = (ctypes.c_size_t * len(shape))()
            count = (ctypes.c_size_t * len(shape))(*shape)
            ierr = lib.nc_put_vara(ncid, varid, start, count, var.data.ctypes.data)
            _check(lib, ierr, "nc_put_vara", path, var.name)
    except BaseException as exc:
        error = exc
        raise
    finally:
        ierr = lib.nc_close(ncid)
        if error is None:
            _check(lib, ierr, "nc_close", path)
