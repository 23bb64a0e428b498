"""``ppadrc bench``: centerpoint algorithms' time and proved achieved depth, side by side.

Modules: ``spec`` (the benchmark as data), ``cases`` (deterministic point sets), ``timing``,
``depth_eval`` (exact depths where affordable, else certified brackets from
``ppadrc.geometry.depth_bounds``), ``guarantee`` (claim checks and reports), ``baseline`` (LP per
call), ``crosscheck`` (data-depth and baseline ratios), ``run``, ``table`` (Markdown), ``plots``,
``cli``.
"""

from .run import SCHEMA, run_bench
from .spec import DISTRIBUTIONS, BenchSpec, validate

__all__ = ["SCHEMA", "DISTRIBUTIONS", "BenchSpec", "run_bench", "validate"]
