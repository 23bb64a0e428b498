"""Worst-case adversaries: parametrized fault families tuned by a black-box search.

* :mod:`ppadrc.faults` holds the message rules (the six built-in kinds and the ``linear``
  family, an affine function of what the adversary observes);
* :mod:`.objectives` the registry of objectives (functions of the final values of a batch of
  runs, with one-sided confidence bounds);
* :mod:`.search` the CMA-ES search over the family's θ and the confirmatory comparison
  against the built-in strategies on fresh runs;
* :mod:`.cli` ``ppadrc attack``.
"""
