"""One BLAS thread per synthesis process, so that a seed repeats bit for bit.

OpenBLAS splits a product over threads in a way that changes the last bits of
its sums from run to run; the grasp-force QP amplifies that to ~1e-12 N. Jobs
run one per core anyway (processes, not threads), so the synthesiser asks
every OpenBLAS loaded in the process (numpy's and scipy's) for one thread,
through its C entry point found in ``/proc/self/maps``. Elsewhere (no
``/proc``, another BLAS) it does nothing; ``OPENBLAS_NUM_THREADS=1`` set
before the interpreter starts has the same effect.
"""

from __future__ import annotations

import ctypes
import functools

_SYMBOLS = ("openblas_set_num_threads", "openblas_set_num_threads64_", "scipy_openblas_set_num_threads64_",
            "scipy_openblas_set_num_threads")


@functools.lru_cache(maxsize=1)
def single_blas_thread() -> int:
    """Set every loaded OpenBLAS to one thread; returns how many libraries were set."""
    try:
        with open("/proc/self/maps", encoding="utf-8") as fh:
            paths = {line.split()[-1] for line in fh if "openblas" in line.lower() and ".so" in line}
    except OSError:
        return 0
    done = 0
    for path in sorted(paths):
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for name in _SYMBOLS:
            fn = getattr(lib, name, None)
            if fn is not None:
                fn(ctypes.c_int(1))
                done += 1
                break
    return done
