"""Reproductions of the paper's figures (``ppadrc reproduce``) and the verification report page
(``ppadrc report``). Needs the ``plots`` extra (matplotlib); see :mod:`.reproduce`."""

from .reproduce import TARGETS, describe_targets, reproduce, select, target_names

__all__ = ["TARGETS", "describe_targets", "reproduce", "select", "target_names"]
