"""Exponent beta of the mean fragment size decay <k>(gamma) ~ gamma^-beta.

A straight line fitted by least squares to ln <k> against ln gamma inside a
strain window [gamma_min, gamma_max] (the paper's transient after gamma ~ 0.5).
"""
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BetaFit:
    """beta, its regression standard error, the points used and the prefactor A in A gamma^-beta."""
    beta: float
    stderr: float
    n_points: int
    prefactor: float


@dataclass(frozen=True)
class EnsembleBetaFit:
    """beta of the ensemble-mean curve; stderr from the scatter of per-run betas."""
    beta: float
    stderr: float
    n_points: int
    n_runs: int
    run_betas: np.ndarray


def _window_logs(gamma, mean_k, gamma_min, gamma_max):
    """ln gamma and ln <k> of the points in the window where both logs exist."""
    gamma, mean_k = np.asarray(gamma, dtype=float), np.asarray(mean_k, dtype=float)
    if gamma.shape != mean_k.shape:
        raise ValueError(f"gamma {gamma.shape} and mean_k {mean_k.shape} differ in shape")
    keep = (gamma >= gamma_min) & (gamma <= gamma_max) & (gamma > 0) & (mean_k > 0)
    keep &= np.isfinite(mean_k)
    return np.log(gamma[keep]), np.log(mean_k[keep])


def fit_beta(gamma, mean_k, gamma_min, gamma_max):
    """Least-squares slope of ln <k> vs ln gamma over [gamma_min, gamma_max].

    Returns BetaFit; stderr is the usual slope error sqrt(s^2 / Sxx) with
    s^2 the residual variance on n - 2 degrees of freedom (nan for n = 2,
    everything nan for fewer points). Points of a time series are
    correlated, so this error is a lower bound; prefer the run scatter of
    fit_beta_ensemble when several runs exist.
    """
    x, y = _window_logs(gamma, mean_k, gamma_min, gamma_max)
    n = x.size
    if n < 2:
        nan = float("nan")
        return BetaFit(nan, nan, int(n), nan)
    dx = x - x.mean()
    sxx = dx @ dx
    slope = (dx @ (y - y.mean())) / sxx
    intercept = y.mean() - slope * x.mean()
    residuals = y - (intercept + slope * x)
    stderr = np.sqrt((residuals @ residuals) / (n - 2) / sxx) if n > 2 else float("nan")
    return BetaFit(float(-slope), float(stderr), int(n), float(np.exp(intercept)))


def fit_beta_ensemble(gamma, mean_k_per_run, gamma_min, gamma_max):
    """beta of the run-averaged <k>(gamma), with the standard error over runs.

    mean_k_per_run: (n_runs, n_gamma) on the common grid gamma (see
    ensemble.on_common_grid). The error is std(run betas, ddof=1) / sqrt(n_runs):
    runs are independent while points within a run are not. nan for one run.
    """
    curves = np.atleast_2d(np.asarray(mean_k_per_run, dtype=float))
    n_runs = curves.shape[0]
    mean_fit = fit_beta(gamma, curves.mean(axis=0), gamma_min, gamma_max)
    run_betas = np.array([fit_beta(gamma, c, gamma_min, gamma_max).beta for c in curves])
    stderr = (float(np.std(run_betas, ddof=1) / np.sqrt(n_runs)) if n_runs > 1
              else float("nan"))
    return EnsembleBetaFit(mean_fit.beta, stderr, mean_fit.n_points, n_runs, run_betas)
