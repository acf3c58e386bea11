"""The smoothing drawn beside raw curves: a centred moving average over a fixed abscissa width.

Solver gauge rows come at every (variable) time step, so the curve is first resampled by linear
interpolation onto a uniform grid with the median spacing of the data, then averaged with a boxcar
of ``width`` (in abscissa units). Only full windows are kept (no edge padding), so the smoothed
curve is shorter than the raw one by ``width/2`` at each end. Data sampled more coarsely than
``width/3`` (e.g. one value per PART) are not smoothed at all: the result is empty.
"""
from __future__ import annotations

import numpy as np


def moving_average(x: np.ndarray, y: np.ndarray, width: float) -> tuple[np.ndarray, np.ndarray]:
    """Centred moving average of ``y(x)`` over ``width``.

    Parameters
    ----------
    x : increasing abscissae (not necessarily uniform).
    y : values at ``x``.
    width : window width in units of ``x``.

    Returns
    -------
    xs, ys : the uniform abscissae of the full windows and the averages there.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.size < 2:
        return x[:0], y[:0]
    dx = float(np.median(np.diff(x)))
    n = int(round(width / dx))
    if n % 2 == 0:
        n += 1  # odd window: the average sits on a grid point
    grid = x[0] + dx * np.arange(int(np.floor((x[-1] - x[0]) / dx)) + 1)
    if n < 3 or grid.size < n:
        return grid[:0], grid[:0]
    yg = np.interp(grid, x, y)
    ys = np.convolve(yg, np.full(n, 1.0 / n), mode="valid")
    half = n // 2
    return grid[half:grid.size - half], ys


def describe(width: float, variable: str) -> str:
    """One line naming the method, written on every figure that shows a smoothed curve."""
    return f"smoothed: centred moving average over {variable} = {width:g} (uniform resampling)"
