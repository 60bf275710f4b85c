"""Analysis of mechanisms: verification against the spec's validity rules."""

from chacra.analysis.dynamics import DynamicsReport, verify_dynamics
from chacra.analysis.verify import VerifyReport, verify

__all__ = ["VerifyReport", "verify", "DynamicsReport", "verify_dynamics"]
