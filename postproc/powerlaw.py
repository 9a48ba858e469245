"""Exponent of a truncated discrete power law P(k) = k^-alpha / Z(alpha), k_min <= k <= k_max.

The estimate is the discrete maximum-likelihood one (not a least-squares fit
of a histogram, which is biased by the binning and by empty bins). Only sizes
inside [k_min, k_max] enter; restricted to that window a power law is still a
power law normalised by the finite sum Z(alpha) = sum_{k=k_min}^{k_max} k^-alpha,
so fragments outside it (dust below, surviving clusters above) do not bias alpha.

The log-likelihood per sample is -alpha <ln k> - ln Z(alpha): the mean of
ln k is a sufficient statistic, which makes the run bootstrap cheap.
"""
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.optimize import minimize_scalar


class ExponentFit(NamedTuple):
    """alpha_hat and the number of sizes inside [k_min, k_max] it used."""
    alpha: float
    n_samples: int


@dataclass(frozen=True)
class BootstrapExponent:
    """alpha from the pooled runs and its percentile bootstrap interval over runs."""
    alpha: float
    low: float
    high: float
    n_samples: int
    n_runs: int


def _support_logs(k_min, k_max):
    """ln k for every integer of the support, refusing an empty or non-positive one."""
    if not (1 <= k_min <= k_max):
        raise ValueError(f"need 1 <= k_min <= k_max, got {k_min}, {k_max}")
    return np.array([math.log(k) for k in range(k_min, k_max + 1)])


def _window(sizes, k_min, k_max):
    sizes = np.asarray(sizes).ravel()
    return sizes[(sizes >= k_min) & (sizes <= k_max)]


# numpy's AVX-512 log and libm's differ in the last bit (for 39 of the integers 1..199 on an AVX-512
# machine), and which one a numpy call takes can change with the memory layout: under jemalloc two reads
# of the same sizes gave alphas ~5e-8 apart. The fit's logs are libm's (math.log), and the same sizes give
# the same alpha, bit for bit, in every read.
def _log_sum(sizes):
    """(how many sizes, the sum of their ln k): libm's log of each distinct size, summed exactly, so the
    same bits whatever the sizes' order or memory."""
    values, counts = np.unique(sizes, return_counts=True)
    return int(counts.sum()), math.fsum(c * math.log(v) for v, c in zip(values.tolist(), counts.tolist()))


def _log_normaliser(log_weights):
    """ln sum exp(log_weights), shifted by their largest for range, with libm's log of the sum."""
    top = float(np.max(log_weights))
    return top + math.log(float(np.sum(np.exp(log_weights - top))))


def _mle_from_mean_log(mean_log, log_support, alpha_bounds):
    """alpha maximising -alpha * mean_log - ln Z(alpha) (per-sample log-likelihood)."""
    def negative_log_likelihood(alpha):
        return alpha * mean_log + _log_normaliser(-alpha * log_support)

    result = minimize_scalar(negative_log_likelihood, bounds=alpha_bounds,
                             method="bounded", options={"xatol": 1e-10})
    return float(result.x)


def fit_exponent(sizes, k_min, k_max, alpha_bounds=(0.0, 6.0)):
    """Discrete MLE of alpha from the sizes in [k_min, k_max].

    Returns ExponentFit(alpha, n_samples); alpha is nan with no sample in the
    window. With k_min == k_max, or all samples at k_min, the likelihood has
    no interior maximum and alpha sits at a bound.
    """
    log_support = _support_logs(k_min, k_max)
    n, log_sum = _log_sum(_window(sizes, k_min, k_max))
    if n == 0:
        return ExponentFit(float("nan"), 0)
    return ExponentFit(_mle_from_mean_log(log_sum / n, log_support, alpha_bounds), n)


def bootstrap_exponent(size_arrays_per_run, k_min, k_max, n_boot=1000, seed=0,
                       level=0.95, alpha_bounds=(0.0, 6.0)):
    """alpha of the pooled runs with a percentile interval from resampling whole runs.

    Runs, not fragments, are resampled with replacement: fragments of one run
    are correlated (they come from the same clusters and the same shear
    history), so runs are the independent units. Resamples with no size in the
    window are skipped.
    """
    log_support = _support_logs(k_min, k_max)
    # per run: number of sizes in the window and their sum of ln k
    counts, log_sums = [], []
    for sizes in size_arrays_per_run:
        n, log_sum = _log_sum(_window(sizes, k_min, k_max))
        counts.append(n)
        log_sums.append(log_sum)
    counts, log_sums = np.array(counts, dtype=float), np.array(log_sums)
    n_runs, n_samples = len(counts), int(counts.sum())
    if n_samples == 0:
        nan = float("nan")
        return BootstrapExponent(nan, nan, nan, 0, n_runs)
    alpha = _mle_from_mean_log(log_sums.sum() / n_samples, log_support, alpha_bounds)

    rng = np.random.default_rng(seed)
    picks = rng.integers(0, n_runs, size=(n_boot, n_runs))
    boot_counts, boot_sums = counts[picks].sum(axis=1), log_sums[picks].sum(axis=1)
    boot = np.array([_mle_from_mean_log(s / c, log_support, alpha_bounds)
                     for c, s in zip(boot_counts, boot_sums) if c > 0])
    tail = 50.0 * (1.0 - level)
    low, high = np.percentile(boot, [tail, 100.0 - tail])
    return BootstrapExponent(alpha, float(low), float(high), n_samples, n_runs)


def exponent_standard_error(alpha, k_min, k_max, n):
    """Asymptotic standard error of alpha_hat from n samples (inverse Fisher information).

    The Fisher information per sample is Var[ln k] under P(k), so
    se = 1 / sqrt(n Var[ln k]).
    """
    log_support = _support_logs(k_min, k_max)
    log_pmf = -alpha * log_support
    pmf = np.exp(log_pmf - _log_normaliser(log_pmf))
    mean = pmf @ log_support
    variance = pmf @ (log_support - mean) ** 2
    return float(1.0 / np.sqrt(n * variance))


def sample_discrete_powerlaw(alpha, k_min, k_max, n, rng):
    """n integers drawn from P(k) ∝ k^-alpha on k_min..k_max by inverse CDF."""
    log_support = _support_logs(k_min, k_max)
    log_pmf = -alpha * log_support
    cdf = np.cumsum(np.exp(log_pmf - _log_normaliser(log_pmf)))
    cdf[-1] = 1.0  # rounding must not leave uniforms above the last step
    return k_min + np.searchsorted(cdf, rng.random(n), side="right")


# ---------------------------------------------------------------- the lower cut k_min (Clauset et al.)

@dataclass(frozen=True)
class KMinScan:
    """alpha(k_min) and the Kolmogorov-Smirnov distance D(k_min) over the candidate lower cuts.

    chosen: the k_min of smallest D (Clauset, Shalizi and Newman 2009, SIAM
    Review 51, 661, section 3.3); alpha_chosen, D and n_samples at it.
    """
    k_max: int
    candidates: np.ndarray
    alphas: np.ndarray
    distances: np.ndarray
    n_samples: np.ndarray
    chosen: int
    alpha_chosen: float
    distance_chosen: float
    n_chosen: int


def powerlaw_cdf(alpha, k_min, k_max):
    """P(K <= k) for k = k_min..k_max under P(k) ∝ k^-alpha on that support."""
    log_pmf = -alpha * _support_logs(k_min, k_max)
    return np.cumsum(np.exp(log_pmf - _log_normaliser(log_pmf)))


def ks_distance(sizes, alpha, k_min, k_max):
    """max_k |F_empirical(k) - F_fit(k)| over k_min..k_max of the sizes in [k_min, k_max] (nan if none).

    Both CDFs are step functions jumping at the integers, so the supremum is
    reached at an integer of the support.
    """
    inside = _window(sizes, k_min, k_max)
    if inside.size == 0 or not np.isfinite(alpha):
        return float("nan")
    counts = np.bincount(inside - k_min, minlength=k_max - k_min + 1)
    empirical = np.cumsum(counts) / inside.size
    return float(np.max(np.abs(empirical - powerlaw_cdf(alpha, k_min, k_max))))


def scan_k_min(sizes, k_max, candidates=None, min_samples=50, alpha_bounds=(0.0, 6.0)):
    """alpha and D for each candidate k_min; the chosen k_min minimises D.

    candidates default to 1..k_max // 2 (a window of at least a factor 2);
    a candidate with fewer than min_samples sizes in [k_min, k_max] gets
    alpha = D = nan and cannot be chosen (too few sizes to fit, and D of a
    few sizes is small by chance). Ties go to the smallest k_min. With no
    usable candidate chosen is 0 and the rest nan.
    """
    sizes = np.asarray(sizes, dtype=np.int64).ravel()
    candidates = (np.arange(1, max(k_max // 2, 1) + 1) if candidates is None
                  else np.asarray(sorted(candidates), dtype=np.int64))
    alphas, distances, counts = [], [], []
    for k_min in candidates:
        fit = fit_exponent(sizes, int(k_min), k_max, alpha_bounds)
        usable = fit.n_samples >= max(min_samples, 1)
        alphas.append(fit.alpha if usable else np.nan)
        distances.append(ks_distance(sizes, fit.alpha, int(k_min), k_max) if usable else np.nan)
        counts.append(fit.n_samples)
    alphas, distances, counts = np.array(alphas), np.array(distances), np.array(counts)
    if not np.isfinite(distances).any():
        nan = float("nan")
        return KMinScan(k_max, candidates, alphas, distances, counts, 0, nan, nan, 0)
    best = int(np.nanargmin(distances))
    return KMinScan(k_max, candidates, alphas, distances, counts, int(candidates[best]),
                    float(alphas[best]), float(distances[best]), int(counts[best]))
