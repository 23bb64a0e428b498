"""``ppadrc bench``: centerpoint algorithms' time and proved achieved depth, side by side.

Modules: ``spec`` (the benchmark as data), ``cases`` (deterministic point sets), ``timing``,
``depth_eval`` (exact depths where affordable, else certified brackets from
``ppadrc.geometry.depth_bounds``), ``guarantee`` (claim checks and reports), ``baseline`` (LP per
call), ``crosscheck`` (data-depth and baseline ratios), ``run``, ``table`` (Markdown), ``plots``,
``cli``.
"""

from __future__ import annotations

import importlib
from typing import Any

#: public name -> submodule defining it (imported on first use, PEP 562: ``ppadrc --help`` and
#: subcommands that do not need this package's heavy dependencies stay quick to start)
_LAZY = {
    "SCHEMA": ".run",
    "run_bench": ".run",
    "DISTRIBUTIONS": ".spec",
    "BenchSpec": ".spec",
    "validate": ".spec",
}

__all__ = list(_LAZY)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value  # later lookups skip this hook
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
