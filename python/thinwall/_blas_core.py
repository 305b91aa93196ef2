"""The OpenBLAS kernel for this CPU, chosen before OpenBLAS loads (issue 9).

OpenBLAS 0.3.21 picks its kernel from the CPU's identification when it loads and reads
``OPENBLAS_CORETYPE`` only then. Some CPUs it does not know (a Sapphire Rapids Xeon in a cloud
VM, for one) get ``Prescott``, its generic SSE3 kernel, at a tenth of the speed. This module
names the kernel the CPU's feature flags call for (``/proc/cpuinfo``) and sets it only when
OpenBLAS's own choice, probed in a short child process, is a generic one.

It imports nothing of thinwall or numpy, so ``thinwall/__init__.py`` runs it first and the
Makefile runs it as a script (``python3 python/thinwall/_blas_core.py`` prints the kernel to set,
or nothing). ``THINWALL_OPENBLAS_DETECTED`` carries a probe's result to child processes (and
lets a test pretend OpenBLAS chose a generic kernel).
"""
from __future__ import annotations

import os
import subprocess
import sys

# Kernels with AVX2 or AVX-512 code, as OpenBLAS names them; on a CPU with AVX2 any other kernel
# (Prescott, Katmai, Core2, Nehalem, Sandybridge, ...) is a fall-back that leaves speed unused.
FAST_CORES = ("haswell", "zen", "skylakex", "cooperlake", "sapphirerapids")
# AVX-512 subsets OpenBLAS's SkylakeX kernels need (Cooperlake and SapphireRapids add bf16/AMX
# paths; their dgemm is SkylakeX's).
AVX512_FLAGS = ("avx512f", "avx512bw", "avx512vl", "avx512dq", "avx512cd")
PROBE_VARIABLE = "THINWALL_OPENBLAS_DETECTED"
OPENBLAS_SONAME = "libopenblas.so.0"


def cpu_features(cpuinfo: str = "/proc/cpuinfo") -> tuple[str, set[str]]:
    """(vendor id, feature flags) of the first CPU in /proc/cpuinfo; ("", set()) elsewhere."""
    vendor, flags = "", set()
    try:
        with open(cpuinfo, encoding="ascii", errors="replace") as info:
            for line in info:
                key, _, value = line.partition(":")
                key = key.strip()
                if key == "vendor_id" and not vendor:
                    vendor = value.strip()
                elif key == "flags":
                    flags = set(value.split())
                    break
    except OSError:
        pass
    return vendor, flags


def recommended_core(vendor: str, flags: set[str]) -> str:
    """The OpenBLAS kernel the feature flags call for ("" when the CPU has no AVX2)."""
    if "avx2" not in flags or "fma" not in flags:
        return ""
    if all(flag in flags for flag in AVX512_FLAGS):
        return "SkylakeX"
    return "Zen" if vendor == "AuthenticAMD" else "Haswell"


def is_generic(core: str, flags: set[str]) -> bool:
    """True when OpenBLAS's kernel ``core`` leaves the CPU's AVX2 / AVX-512 unused."""
    return "avx2" in flags and core.strip().lower() not in FAST_CORES


def probe_detected_core() -> str:
    """The kernel OpenBLAS picks on its own here, from a child process without OPENBLAS_CORETYPE."""
    if os.environ.get(PROBE_VARIABLE):
        return os.environ[PROBE_VARIABLE]
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_CORETYPE"}
    env["OPENBLAS_NUM_THREADS"] = "1"
    code = ("import ctypes; lib = ctypes.CDLL(%r); lib.openblas_get_corename.restype = ctypes.c_char_p; "
            "print(lib.openblas_get_corename().decode())" % OPENBLAS_SONAME)
    try:
        done = subprocess.run([sys.executable, "-S", "-c", code], env=env, capture_output=True,
                              text=True, timeout=60, check=False)
    except (OSError, subprocess.SubprocessError):
        return ""
    core = done.stdout.strip() if done.returncode == 0 else ""
    if core:
        os.environ[PROBE_VARIABLE] = core  # children need not probe again
    return core


def core_to_set() -> str:
    """The OPENBLAS_CORETYPE to set before OpenBLAS loads, "" when none is needed: when the
    variable is already set, the CPU has no AVX2, or OpenBLAS's own choice is not generic."""
    if os.environ.get("OPENBLAS_CORETYPE"):
        return ""
    vendor, flags = cpu_features()
    wanted = recommended_core(vendor, flags)
    if not wanted:
        return ""
    detected = probe_detected_core()
    return wanted if detected and is_generic(detected, flags) else ""


def choose_before_load() -> str:
    """Sets OPENBLAS_CORETYPE when needed (core_to_set) unless OpenBLAS is loaded already;
    returns what it set ("" for nothing)."""
    core = "" if openblas_loaded() else core_to_set()
    if core:
        os.environ["OPENBLAS_CORETYPE"] = core
    return core


def openblas_loaded() -> bool:
    """True when this process has OpenBLAS loaded already (too late to choose its kernel)."""
    try:
        with open("/proc/self/maps", encoding="ascii", errors="replace") as maps:
            return any("libopenblas" in line for line in maps)
    except OSError:
        return False


if __name__ == "__main__":
    print(core_to_set())
