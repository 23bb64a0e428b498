"""``ppadrc bench``: centerpoint algorithms' time and proved achieved depth, side by side.

Modules: ``spec`` (the benchmark as data), ``cases`` (deterministic point sets), ``timing``,
``depth_eval`` (exact depths where affordable, else certified brackets from
``ppadrc.geometry.depth_bounds``), ``guarantee`` (claim checks and reports), ``baseline`` (LP per
call), ``crosscheck`` (data-depth and baseline ratios), ``run``, ``table`` (Markdown), ``plots``,
``cli``.
"""

from __future__ import annotations

from .._lazy import lazy_getattr

#: public name -> submodule defining it (imported on first use: ``ppadrc --help`` and
#: subcommands that do not need this package's heavy dependencies stay quick to start)
_LAZY = {
    "SCHEMA": ".run",
    "run_bench": ".run",
    "DISTRIBUTIONS": ".spec",
    "BenchSpec": ".spec",
    "validate": ".spec",
}

__all__ = list(_LAZY)
__getattr__ = lazy_getattr(__name__, _LAZY)
