"""Privacy of PP-ADRC (Theorem 4, Section V): the proof's coupling, exact divergences,
auditors and the (ε, δ)-DP comparison.

Modules (one job each): ``pair`` (x̄₀, x̄₀′, δ, dist, order checks), ``inversion`` (Y ↦ X, N),
``coupling`` (the proof's noise map, built and checked on the kernel), ``variants`` (modelling
choices that break the coupling), ``exact`` (exact D_α and the bound's loosening steps),
``auditors`` (white-box, plug-in Gaussian, k-NN; estimates with one-sided bounds), ``dp``
(Lemma 6 vs tight Gaussian-DP composition, CGP→DP), ``cli`` (``ppadrc privacy ...``).
"""

from .auditors import METHODS, AuditResult, audit, paper_fit
from .coupling import CouplingReport, check_coupling
from .dp import DPReport, dp_report
from .exact import ExactResult, exact_divergence
from .pair import ConfigPair, check_order

__all__ = [
    "METHODS",
    "AuditResult",
    "ConfigPair",
    "DPReport",
    "audit",
    "dp_report",
    "paper_fit",
    "CouplingReport",
    "ExactResult",
    "check_coupling",
    "check_order",
    "exact_divergence",
]
