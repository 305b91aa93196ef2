"""The BLAS the library runs on (``tw_blas_get_info``) and the warning when it is a generic kernel."""
from __future__ import annotations

import ctypes
import os
import warnings

from . import _abi


def blas_info(dgemm_seconds: float = 0.0) -> dict:
    """Library file, OpenBLAS config, kernel in use, the kernel the CPU's flags call for,
    whether the kernel is generic, threads, and (with dgemm_seconds > 0) measured dgemm GFLOP/s."""
    info = _abi.out_struct(_abi.BlasInfo)
    _abi.lib.tw_blas_get_info(float(dgemm_seconds), ctypes.byref(info))
    return {"library": info.library.decode(), "config": info.config.decode(),
            "core": info.core.decode(), "recommended_core": info.recommended_core.decode(),
            "generic": bool(info.generic), "threads": info.threads,
            "dgemm_gflops": info.dgemm_gflops if dgemm_seconds > 0 else None,
            "openblas_coretype": os.environ.get("OPENBLAS_CORETYPE")}


def generic_blas_message(info: dict) -> str:
    """Why the kernel is generic and the fix, naming OPENBLAS_CORETYPE."""
    cause = (f"OPENBLAS_CORETYPE={info['openblas_coretype']} is set"
             if info["openblas_coretype"] else
             "OpenBLAS was loaded before thinwall (e.g. by `import numpy`) and did not recognise the CPU")
    return (f"thinwall: OpenBLAS runs its generic '{info['core']}' kernel on a CPU with AVX2/AVX-512 "
            f"({cause}); the stiffness map runs several times slower. Fix: start Python with "
            f"OPENBLAS_CORETYPE={info['recommended_core']} in the environment, or import thinwall "
            "before numpy.")


def warn_if_generic_blas() -> None:
    """Warns (RuntimeWarning) when the library's BLAS kernel is a generic one."""
    info = blas_info()
    if info["generic"]:
        warnings.warn(generic_blas_message(info), RuntimeWarning, stacklevel=3)
