"""Parameter sweeps over scenario fields, on local processes or a Dask cluster, into a
checkpointed Parquet store (``ppadrc sweep SPEC.json --out DIR``).

* :mod:`.spec` -- the ``ppadrc.sweep/v1`` spec: grid / random designs over dotted paths;
* :mod:`.store` -- one Parquet file per cell, written atomically, resumable;
* :mod:`.run` -- :func:`run_sweep`: local worker processes or ``dask.distributed``;
* :mod:`.results` -- :func:`load` (pandas, one row per cell), :func:`load_runs`, :func:`plot`.

Needs the ``scale`` extra (pyarrow, pandas; dask[distributed] for ``--dask``); plotting needs
``plots``. Importing this package needs neither.
"""

from .results import load, load_runs, plot
from .run import run_sweep
from .spec import load_spec

__all__ = ["load", "load_runs", "load_spec", "plot", "run_sweep"]
