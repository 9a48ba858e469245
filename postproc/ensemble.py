"""Ensemble averages over runs recorded on slightly different strain grids."""
import numpy as np


def on_common_grid(runs):
    """Interpolate every run onto the strains all runs cover.

    runs: list of (gamma, values); gamma increasing, values of shape
    (len(gamma),) or (len(gamma), ...) (extra axes interpolated component by
    component). The common range is [max of first strains, min of last
    strains]; the grid is the first run's strains inside it, so a run on that
    same grid is returned unchanged.
    Returns (grid, stacked) with stacked of shape (n_runs, len(grid), ...).
    """
    if not runs:
        raise ValueError("no runs to put on a common grid")
    gammas = [np.asarray(g, dtype=float) for g, _ in runs]
    for i, g in enumerate(gammas):
        if g.ndim != 1 or g.size == 0 or np.any(np.diff(g) <= 0):
            raise ValueError(f"run {i}: gamma must be a non-empty increasing 1-D array")
    low = max(g[0] for g in gammas)
    high = min(g[-1] for g in gammas)
    if low > high:
        raise ValueError(f"runs share no strain range (start {low} > end {high})")
    # strains are written every 0.01 and may carry rounding in the last digits
    tolerance = 1e-9 * max(1.0, abs(high))
    first = gammas[0]
    grid = first[(first >= low - tolerance) & (first <= high + tolerance)]
    return grid, np.stack([_interpolate(grid, g, v) for g, (_, v) in zip(gammas, runs)])


def _interpolate(grid, gamma, values):
    """Linear interpolation of values(gamma) at grid, over the first axis."""
    values = np.asarray(values, dtype=float)
    if values.shape[0] != gamma.size:
        raise ValueError(f"{values.shape[0]} values for {gamma.size} strains")
    flat = values.reshape(gamma.size, -1)
    columns = [np.interp(grid, gamma, flat[:, j]) for j in range(flat.shape[1])]
    return np.stack(columns, axis=1).reshape((grid.size,) + values.shape[1:])


def mean_and_sem(values):
    """Mean over runs (axis 0) and its standard error std(ddof=1)/sqrt(n_runs).

    The error is nan for a single run (no scatter to estimate it from).
    """
    values = np.asarray(values, dtype=float)
    n_runs = values.shape[0]
    mean = values.mean(axis=0)
    if n_runs < 2:
        return mean, np.full_like(mean, np.nan)
    return mean, values.std(axis=0, ddof=1) / np.sqrt(n_runs)
