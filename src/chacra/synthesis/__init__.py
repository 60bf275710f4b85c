"""Synthesis: connectors, trimmers and propagators for a twice-posed character (§4, §5)."""

from chacra.synthesis.assembly import assemble
from chacra.synthesis.design import DesignOptions, Structure, synthesize
from chacra.synthesis.feasibility import Feasibility, feasibility
from chacra.synthesis.report import ConnectionReport, DesignReport, design, design_with_report

__all__ = ["DesignOptions", "Structure", "synthesize", "assemble", "ConnectionReport", "DesignReport",
           "design", "design_with_report", "Feasibility", "feasibility"]
