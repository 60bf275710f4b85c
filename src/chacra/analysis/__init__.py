"""Analysis of mechanisms: verification against the spec's validity rules."""

from chacra.analysis.verify import VerifyReport, verify

__all__ = ["VerifyReport", "verify"]
