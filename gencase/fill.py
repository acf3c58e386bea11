"""Flood fill of lattice regions: ``fillbox``, ``fillpoint``, ``fillvoidpoint`` (spec gencase-xml.md §5.9).

Starting at the seed node, the fill spreads through face-neighbour nodes whose current label matches
``modefill`` and that lie in the allowed region (the fill box; limits excluded unless
``setboxlimitmode full``); it never crosses other particles. Iterative numpy dilation, no recursion.
"""
from __future__ import annotations

import numpy as np


def flood(allowed: np.ndarray, seed: tuple[int, int, int]) -> np.ndarray:
    """Nodes of ``allowed`` (bool grid) connected to ``seed`` through face neighbours."""
    filled = np.zeros_like(allowed)
    if not allowed[seed]:
        return filled
    filled[seed] = True
    while True:
        grown = filled.copy()
        for ax in range(allowed.ndim):
            if allowed.shape[ax] < 2:
                continue
            lo = [slice(None)] * allowed.ndim
            hi = [slice(None)] * allowed.ndim
            lo[ax], hi[ax] = slice(0, -1), slice(1, None)
            grown[tuple(lo)] |= filled[tuple(hi)]
            grown[tuple(hi)] |= filled[tuple(lo)]
        grown &= allowed
        if np.array_equal(grown, filled):
            return filled
        filled = grown


def matching(labels: np.ndarray, modes: set[str]) -> np.ndarray:
    """Nodes whose label is one of ``modes`` (void: 0, bound: > 0, fluid: < 0)."""
    m = np.zeros(labels.shape, bool)
    if "void" in modes:
        m |= labels == 0
    if "bound" in modes:
        m |= labels > 0
    if "fluid" in modes:
        m |= labels < 0
    return m
