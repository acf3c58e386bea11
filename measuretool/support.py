"""Interaction distance of MeasureTool and ComputeForces: ``-distinter_2h:<f>`` and ``-distinter:<d>``.

By default the kernel support is the case's 2h. ``-distinter_2h:f`` makes it f x 2h and
``-distinter:d`` makes it d; the kernel is then evaluated with h' = support / 2, so that it stays a
proper (normalised, compact) kernel over the new support [inferred: the real tools' help only says
the option sets the interaction distance].
"""
from __future__ import annotations

from dsph.kernels import KernelConstants


def interaction_kernel(h: float, dim: int, distinter_2h: float | None = None,
                       distinter: float | None = None) -> KernelConstants:
    """Kernel constants for the interaction support chosen on the command line."""
    if distinter is not None:
        h = distinter / 2.0
    elif distinter_2h is not None:
        h = h * distinter_2h
    return KernelConstants.compute(h, dim)
