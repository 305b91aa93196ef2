"""The BLAS kernel (issue 9): on an x86 CPU with AVX2 the library never runs one of OpenBLAS's
generic kernels (Prescott, Katmai, Core2, ...): after a plain import, in the CLI, under the
Makefile, and when numpy was imported first (then a warning naming OPENBLAS_CORETYPE is
acceptable, and checked). A mis-detecting OpenBLAS is simulated with THINWALL_OPENBLAS_DETECTED,
the probe's result, and with OPENBLAS_CORETYPE=Prescott set before numpy loads OpenBLAS."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from thinwall import _blas_core

ROOT = Path(__file__).resolve().parents[2]
VENDOR, FLAGS = _blas_core.cpu_features()
WANTED = _blas_core.recommended_core(VENDOR, FLAGS)
needs_avx2 = pytest.mark.skipif(not WANTED, reason="the CPU has no AVX2/FMA: no kernel is generic on it")
PRINT_INFO = "import json, thinwall; print(json.dumps(thinwall.blas_info()))"


def clean_env(**changes):
    """This environment without OPENBLAS_CORETYPE or a probe result, then the changes."""
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_CORETYPE", _blas_core.PROBE_VARIABLE)}
    env.update(changes)
    return env


def run_python(code, **changes):
    """(blas_info printed last by code, stderr) of a fresh interpreter."""
    done = subprocess.run([sys.executable, "-W", "always::RuntimeWarning", "-c", code], env=clean_env(**changes),
                          capture_output=True, text=True, timeout=300, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1]), done.stderr


def test_the_kernel_of_the_flags():
    assert _blas_core.recommended_core("AuthenticAMD", {"avx2", "fma"}) == "Zen"
    assert _blas_core.recommended_core("GenuineIntel", {"avx2", "fma"}) == "Haswell"
    avx512 = {"avx2", "fma", *_blas_core.AVX512_FLAGS}
    assert _blas_core.recommended_core("GenuineIntel", avx512) == "SkylakeX"
    assert _blas_core.recommended_core("GenuineIntel", {"sse3", "avx"}) == ""
    assert _blas_core.is_generic("Prescott", {"avx2"}) and _blas_core.is_generic("Core2", {"avx2"})
    assert not _blas_core.is_generic("Zen", {"avx2"}) and not _blas_core.is_generic("SkylakeX", {"avx2"})
    assert not _blas_core.is_generic("Prescott", {"sse3"}), "Prescott is right for a CPU without AVX2"


@needs_avx2
def test_import_runs_a_fast_kernel():
    info, _ = run_python(PRINT_INFO)
    assert not info["generic"] and not _blas_core.is_generic(info["core"], FLAGS), info
    assert info["recommended_core"] == WANTED and "openblas" in info["library"].lower()


@needs_avx2
def test_a_misdetected_kernel_is_replaced_before_openblas_loads():
    info, stderr = run_python(PRINT_INFO, **{_blas_core.PROBE_VARIABLE: "Prescott"})
    assert info["core"].lower() == WANTED.lower() and info["openblas_coretype"] == WANTED, info
    assert "generic" not in stderr


@needs_avx2
def test_numpy_first_runs_a_fast_kernel_or_warns():
    info, stderr = run_python("import numpy; numpy.ones((64, 64)) @ numpy.ones((64, 64)); " + PRINT_INFO)
    if info["generic"]:  # numpy's OpenBLAS did not know the CPU: too late, and said so
        assert f"OPENBLAS_CORETYPE={WANTED}" in stderr, stderr
    else:
        assert not _blas_core.is_generic(info["core"], FLAGS)


@needs_avx2
def test_numpy_first_with_a_generic_kernel_warns_naming_the_fix():
    code = ("import os, numpy; del os.environ['OPENBLAS_CORETYPE']; import warnings; "
            "warnings.simplefilter('always'); " + PRINT_INFO)
    info, stderr = run_python(code, OPENBLAS_CORETYPE="Prescott", **{_blas_core.PROBE_VARIABLE: "Prescott"})
    assert info["generic"] and info["core"] == "Prescott"
    assert "generic 'Prescott' kernel" in stderr and f"OPENBLAS_CORETYPE={WANTED}" in stderr, stderr


def _cli():
    script = Path(sys.executable).parent / "thinwall"
    return [str(script)] if script.exists() else [sys.executable, "-m", "thinwall"]


@needs_avx2
@pytest.mark.parametrize("detected", ["", "Prescott"])
def test_cli_runs_a_fast_kernel(detected):
    changes = {_blas_core.PROBE_VARIABLE: detected} if detected else {}
    done = subprocess.run(_cli() + ["info", "--system", "--json"], env=clean_env(**changes), capture_output=True,
                          text=True, timeout=300, check=True)
    blas = json.loads(done.stdout)["blas"]
    assert not blas["generic"] and not _blas_core.is_generic(blas["core"], FLAGS), blas
    assert blas["dgemm_gflops"] > 0 and blas["threads"] >= 1


@needs_avx2
def test_cli_system_text_names_the_kernel():
    done = subprocess.run(_cli() + ["info", "--system"], env=clean_env(), capture_output=True, text=True,
                          timeout=300, check=True)
    assert "kernel" in done.stdout and "GFLOP/s" in done.stdout and "GENERIC" not in done.stdout


@needs_avx2
def test_makefile_sets_the_kernel_only_when_openblas_would_not():
    def seen(**changes):
        done = subprocess.run(["make", "-s", "--no-print-directory", "-C", str(ROOT), "blas-core"],
                              env=clean_env(**changes), capture_output=True, text=True, timeout=300, check=True)
        return done.stdout.strip()
    assert seen(**{_blas_core.PROBE_VARIABLE: "Prescott"}) == f"OPENBLAS_CORETYPE={WANTED}"
    detected = _blas_core.probe_detected_core()
    if not _blas_core.is_generic(detected, FLAGS):
        assert seen() == "OPENBLAS_CORETYPE=", "OpenBLAS's own good choice is left alone"
