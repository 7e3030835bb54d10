"""Online estimation: friction factors tracked from surface measurements as they arrive (docs/estimation.md)."""

from .online import Estimate, OnlineEstimator

__all__ = ["Estimate", "OnlineEstimator"]
