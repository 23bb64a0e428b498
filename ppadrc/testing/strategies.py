"""Public, composable Hypothesis strategies (as ``xarray.testing.strategies``).

Property checks of the paper's claims (``properties/``), the numeric proof-step checks
(``proofs_numeric/``) and the unit tests draw from here, so that every check sees the same
adversarial inputs. The strategies live in topic modules and are re-exported here:

* :mod:`ppadrc.testing.points` -- point sets (general position, degenerate, mixed magnitude);
* :mod:`ppadrc.testing.scenarios` -- scenarios and Byzantine strategies;
* :mod:`ppadrc.adversary.strategies` -- the parametrized ``linear`` adversary family.
"""

from ..adversary.strategies import linear_strategies
from .points import KINDS, point_sets, queries_for
from .scenarios import fault_strategies, scenarios

__all__ = [
    "KINDS",
    "fault_strategies",
    "linear_strategies",
    "point_sets",
    "queries_for",
    "scenarios",
]
