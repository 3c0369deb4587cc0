"""The compiled time-stepping kernels (numba): the packed-array interface
(:mod:`~hsrdyna.kernels.abi`), the kernel sources and their loader/ahead-of-time build
(:mod:`~hsrdyna.kernels.loader`, :mod:`~hsrdyna.kernels.build`).

This ``__init__`` imports nothing: the ahead-of-time build executes private copies of the
kernel sources and must not load numba's JIT versions through the package.
"""
