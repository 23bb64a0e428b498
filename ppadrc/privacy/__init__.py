"""Privacy of PP-ADRC (Theorem 4, Section V): the proof's coupling, exact divergences,
auditors and the (ε, δ)-DP comparison.

Modules (one job each): ``pair`` (x̄₀, x̄₀′, δ, dist, order checks), ``inversion`` (Y ↦ X, N),
``coupling`` (the proof's noise map, built and checked on the kernel), ``variants`` (modelling
choices that break the coupling), ``exact`` (exact D_α and the bound's loosening steps),
``auditors`` (white-box, plug-in Gaussian, k-NN; estimates with one-sided bounds), ``dp``
(Lemma 6 vs tight Gaussian-DP composition, CGP→DP), ``cli`` (``ppadrc privacy ...``).
"""

from __future__ import annotations

from .._lazy import lazy_getattr

#: public name -> submodule defining it (imported on first use: ``ppadrc --help`` and
#: subcommands that do not need this package's heavy dependencies stay quick to start)
_LAZY = {
    "METHODS": ".auditors",
    "AuditResult": ".auditors",
    "audit": ".auditors",
    "paper_fit": ".auditors",
    "CouplingReport": ".coupling",
    "check_coupling": ".coupling",
    "DPReport": ".dp",
    "dp_report": ".dp",
    "ExactResult": ".exact",
    "exact_divergence": ".exact",
    "ConfigPair": ".pair",
    "check_order": ".pair",
}

__all__ = list(_LAZY)
__getattr__ = lazy_getattr(__name__, _LAZY)
