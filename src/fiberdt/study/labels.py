"""How tables and text name the study's things: a module of its own,
importing nothing, so that a rule whose output shows a name depends on the
names alone (not on the plan that uses them)."""

from __future__ import annotations

#: How tables and text name each LIGGGHTS bond (the bonds of :data:`fiberdt.study.plan.LIGGGHTS_BONDS`).
LIGGGHTS_BOND_LABELS = {"composite": "composite bond", "fork": "fork's bond", "guo": "Guo's bond"}
