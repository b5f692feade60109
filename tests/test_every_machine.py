"""The course's numbers depend on the seed alone: the same bits under emulations of other CPUs.

Each setting runs ``tests/portability_workload.py`` (short runs of every float-heavy agent, planner,
search and learner, hashed) in a fresh process and must give the same hashes as the default run. To
keep the test command within its budget the library-level emulations run together, as the oldest
x86-64 CPU would have them all at once, and OpenBLAS's AVX kernel on its own; with
``CRAWLERLIB_EMULATE_EACH=1`` each runs in a process of its own:

* OpenBLAS forced to another CPU family's kernel (``OPENBLAS_CORETYPE``), among those this CPU can run;
* glibc's libm without its AVX2/FMA code paths (``GLIBC_TUNABLES``), as on a CPU without FMA;
* NumPy on its baseline SIMD only, its AVX2/FMA (or AVX-512) loops turned off (``NPY_DISABLE_CPU_FEATURES``);
* one thread everywhere (numba, OpenBLAS, the course's own workers);
* numba compiling for a generic x86-64 CPU (``NUMBA_CPU_NAME=generic``): no AVX, no FMA, other vector widths.

So that an equal hash means something, the workload also computes canaries the CPU-dependent way (a
BLAS product, glibc's exp): under the emulation that targets them they must differ from the default.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest

WORKLOAD = Path(__file__).with_name("portability_workload.py")

#: OpenBLAS kernels, each with the CPU flag it needs (a kernel the CPU cannot run would crash)
OPENBLAS_KERNELS = {"Prescott": "pni", "Nehalem": "sse4_2", "Sandybridge": "avx", "Haswell": "avx2"}  # pni: SSE3
#: the name OpenBLAS reports for a forced kernel: a build without DYNAMIC_OLDER (NumPy's wheels) runs its
#: oldest SSE kernel, Katmai, for Prescott (measured: the same products, and threadpoolctl says Katmai)
REPORTED_AS = {"Prescott": ("prescott", "katmai")}


def _cpu_flags() -> set:
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return set()
    for line in text.splitlines():
        if line.startswith("flags"):
            return set(line.split(":", 1)[1].split())
    return set()


@cache
def _run(settings: tuple, names: tuple = ()) -> dict:
    env = {**os.environ, **dict(settings)}
    done = subprocess.run([sys.executable, str(WORKLOAD), *names], env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, f"the workload failed under {dict(settings)}:\n{done.stderr[-3000:]}"
    return json.loads(done.stdout)


def _numpy_dispatch() -> list:
    sys.path.insert(0, str(WORKLOAD.parent))
    from portability_workload import numpy_dispatch

    return numpy_dispatch()


def _differences(default: dict, other: dict) -> list:
    return [name for name in default["results"] if other["results"].get(name) != default["results"][name]]


#: every emulation in a process of its own (slower) instead of the old CPU's settings together; for a
#: failure's diagnosis, and once before a release: CRAWLERLIB_EMULATE_EACH=1 python -m pytest tests/test_every_machine.py
EACH = os.environ.get("CRAWLERLIB_EMULATE_EACH") == "1"


def _settings():
    flags = _cpu_flags()
    kernels = {f"OpenBLAS {kernel} kernel": {"OPENBLAS_CORETYPE": kernel} for kernel, flag in OPENBLAS_KERNELS.items()
               if flag in flags}
    others = {"glibc without AVX2/FMA": {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX"},
              "one thread": {"NUMBA_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "CRAWLERLIB_WORKERS": "1"}}
    dispatch = _numpy_dispatch()
    if dispatch:
        others["NumPy on its baseline SIMD only"] = {"NPY_DISABLE_CPU_FEATURES": " ".join(dispatch)}
    if EACH:
        return kernels | others
    # the test command's budget: the oldest x86-64 CPU in one process (BLAS's SSE3 kernel, glibc and NumPy
    # without AVX2 and FMA, one thread), and the AVX kernel without FMA on its own
    oldest = dict(kernels.get("OpenBLAS Prescott kernel", {}))
    for settings in others.values():
        oldest |= settings
    out = {"the oldest x86-64 CPU (" + ", ".join(["OpenBLAS Prescott kernel", *others] if kernels else others) + ")": oldest}
    if "OpenBLAS Sandybridge kernel" in kernels:
        out["OpenBLAS Sandybridge kernel"] = kernels["OpenBLAS Sandybridge kernel"]
    return out


@pytest.mark.skipif(sys.platform != "linux", reason="the emulations are Linux's (OpenBLAS, glibc)")
@pytest.mark.parametrize("name, settings", list(_settings().items()))
def test_every_result_is_the_same_under(name, settings):
    default, other = _run(()), _run(tuple(sorted(settings.items())))
    assert not _differences(default, other), f"under {name} these results differ: {_differences(default, other)}"
    # the emulations took: OpenBLAS reports the kernel, glibc's own exp moved, NumPy uses no SIMD target
    if "OPENBLAS_CORETYPE" in settings:
        names = REPORTED_AS.get(settings["OPENBLAS_CORETYPE"], (settings["OPENBLAS_CORETYPE"].lower(),))
        assert any(n in b.lower() for n in names for b in other["machine"]["blas"]), other["machine"]
    if "GLIBC_TUNABLES" in settings and "fma" in _cpu_flags():
        assert other["canaries"]["libm"] != default["canaries"]["libm"], "glibc's exp did not change: the emulation is void"
    if "NPY_DISABLE_CPU_FEATURES" in settings:
        assert other["machine"]["numpy_dispatch"] == [], other["machine"]
        if "avx512f" in _cpu_flags():  # NumPy's AVX-512 exp differs from its baseline one (its AVX2 one does not)
            assert other["canaries"]["numpy_simd"] != default["canaries"]["numpy_simd"], "NumPy's exp did not change"
    if "OPENBLAS_NUM_THREADS" in settings:
        assert all(b.endswith(":1") for b in other["machine"]["blas"])


def test_a_blas_kernel_of_another_cpu_changes_blas_itself():
    """The canary: BLAS's own products differ under an older kernel, so equal hashes above are evidence."""
    flags = _cpu_flags()
    if "avx2" not in flags or "pni" not in flags:
        pytest.skip("needs a CPU whose default OpenBLAS kernel differs from Prescott's")
    older = next(settings for settings in _settings().values() if settings.get("OPENBLAS_CORETYPE") == "Prescott")
    assert _run(())["canaries"]["blas"] != _run(tuple(sorted(older.items())))["canaries"]["blas"]


@pytest.mark.skipif(sys.platform != "linux", reason="numba's generic x86-64 target is tested on Linux")
def test_every_kernel_is_the_same_compiled_for_a_generic_cpu():
    """Every numba kernel with floating-point arithmetic, compiled without AVX or FMA (a fresh compile:
    numba caches per CPU name), gives the bits it gives compiled for this CPU."""
    default = _run((), ("kernels",))
    generic = _run((("NUMBA_CPU_NAME", "generic"),), ("kernels",))
    assert generic["machine"]["numba_cpu"] == "generic"
    assert not _differences(default, generic), f"compiled for a generic CPU these differ: {_differences(default, generic)}"
