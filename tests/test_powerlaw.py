"""Discrete MLE of a truncated power-law exponent, on synthetic samples with known alpha.

Every test draws with a fixed seed, so it is deterministic; the tolerances are
nevertheless set from the estimator's own statistics so that they would hold
for almost any seed, i.e. they test the method and not a lucky draw.

Measured spread of alpha_hat (alpha = 11/6 on [1, 100], 4000 repeated samples
per n, seed 12345; Fisher = 1/sqrt(n Var[ln k]) from exponent_standard_error):

      n    mean    bias     std   Fisher  std/Fisher  95% range
     10   1.948  +0.114   0.476   0.325     1.46      [1.34, 3.02]  (some fits hit the bound 6)
     30   1.860  +0.026   0.211   0.188     1.12      [1.52, 2.33]
    100   1.842  +0.009   0.107   0.103     1.04      [1.65, 2.08]
    300   1.836  +0.003   0.060   0.059     1.02      [1.73, 1.96]
   1000   1.833  +0.000   0.033   0.033     1.00      [1.77, 1.90]
   5000   1.833  -0.000   0.014   0.015     0.99      [1.81, 1.86]

So below about 100 fragments in the window the estimate cannot tell 11/6
from 2 (difference 1/6) and its error bar is no longer the Fisher one; from a
few hundred on it is unbiased with the 1/sqrt(n) Fisher spread.
"""
import numpy as np
import pytest

from postproc.distribution import log_binned_pdf, pooled_sizes
from postproc.powerlaw import (bootstrap_exponent, exponent_standard_error, fit_exponent, ks_distance,
                               powerlaw_cdf, scan_k_min,
                               sample_discrete_powerlaw)

ALPHA = 11 / 6
# Two fits of the same sizes summed in another order (a permutation, per-run sums) differ by
# round-off in mean ln k, and scipy's bounded minimiser stops anywhere within
# 2 (sqrt(eps) |alpha| + xatol / 3) of the optimum: about 6e-8 at alpha ~ 2.
SAME_FIT = 1e-7
K_MIN, K_MAX = 1, 100


def draw(n, seed, k_max=K_MAX, alpha=ALPHA):
    return sample_discrete_powerlaw(alpha, K_MIN, k_max, n, np.random.default_rng(seed))


def test_sampler_follows_the_truncated_pmf():
    sizes = draw(200_000, seed=1, k_max=10)
    pmf = np.arange(1, 11) ** -ALPHA
    pmf /= pmf.sum()
    frequencies = np.bincount(sizes, minlength=11)[1:] / sizes.size
    assert sizes.min() >= 1 and sizes.max() <= 10
    # binomial standard error of a frequency is sqrt(p(1-p)/n) <= 1.2e-3; 5e-3 is > 4 of them
    np.testing.assert_allclose(frequencies, pmf, atol=5e-3)


def test_estimate_of_5000_samples_is_within_four_standard_errors():
    n = 5000
    fit = fit_exponent(draw(n, seed=2), K_MIN, K_MAX)
    se = exponent_standard_error(ALPHA, K_MIN, K_MAX, n)
    # se = 1/sqrt(n Var[ln k]) = 0.0146 for these values: the 1/sqrt(n) scale of an MLE
    assert se == pytest.approx(0.0146, abs=2e-4)
    assert fit.n_samples == n
    # 4 se: a correct estimator misses it with probability 6e-5 whatever the seed
    assert abs(fit.alpha - ALPHA) < 4 * se


def test_sample_drawn_wider_than_the_window_is_fitted_without_bias():
    # drawn on [1, 1000] but fitted on [1, 100]: inside the window it is still
    # the same power law, normalised by the finite sum over 1..100
    sizes = draw(100_000, seed=3, k_max=1000)
    fit = fit_exponent(sizes, K_MIN, K_MAX)
    assert fit.n_samples == np.count_nonzero(sizes <= K_MAX)
    se = exponent_standard_error(ALPHA, K_MIN, K_MAX, fit.n_samples)
    assert abs(fit.alpha - ALPHA) < 4 * se  # 4 se, as above
    # normalising over 1..1000 while the data were cut at 100 is the wrong model:
    # its bias (+0.05, about 15 se at this n) dwarfs the 4 se allowed above,
    # which is why the window's own finite sum is used
    wrong = fit_exponent(sizes[sizes <= K_MAX], K_MIN, 1000)
    assert wrong.alpha - ALPHA > 8 * se


def test_large_fragments_beyond_k_max_do_not_change_the_fit():
    sizes = draw(3000, seed=4)
    # surviving intact clusters of 500 and 1000 disks, as at small strain
    survivors = np.array([500] * 20 + [1000] * 20 + [250, 333, 101])
    with_survivors = np.random.default_rng(5).permutation(np.concatenate([sizes, survivors]))
    fit, reference = fit_exponent(with_survivors, K_MIN, K_MAX), fit_exponent(sizes, K_MIN, K_MAX)
    assert fit.n_samples == reference.n_samples
    assert fit.alpha == pytest.approx(reference.alpha, rel=0, abs=SAME_FIT)  # the same sizes in another order


def test_bootstrap_over_runs_covers_the_true_exponent():
    runs = np.array_split(draw(5000, seed=6, k_max=1000), 10)
    runs.append(np.array([500, 1000, 1000]))  # a run with no fragment in the window
    result = bootstrap_exponent(runs, K_MIN, K_MAX, n_boot=1000, seed=0, level=0.95)
    assert result.n_runs == 11
    assert result.n_samples == sum(np.count_nonzero(r <= K_MAX) for r in runs)
    # per-run sums of ln k against one pooled sum
    assert result.alpha == pytest.approx(fit_exponent(pooled_sizes(runs), K_MIN, K_MAX).alpha, rel=0, abs=SAME_FIT)
    assert result.low < ALPHA < result.high
    # the runs are independent here, so the interval should be about the Fisher
    # one, 2 * 1.96 se; a factor 2 either way allows for the bootstrap's own
    # noise with only 11 runs
    fisher_width = 2 * 1.96 * exponent_standard_error(ALPHA, K_MIN, K_MAX, result.n_samples)
    assert 0.5 * fisher_width < result.high - result.low < 2 * fisher_width


def test_bootstrap_is_reproducible_from_its_seed():
    runs = np.array_split(draw(2000, seed=7), 8)
    assert bootstrap_exponent(runs, K_MIN, K_MAX, n_boot=200, seed=3) == \
        bootstrap_exponent(runs, K_MIN, K_MAX, n_boot=200, seed=3)


def spread_of_estimates(n, repeats, seed):
    rng = np.random.default_rng(seed)
    return np.array([fit_exponent(sample_discrete_powerlaw(ALPHA, K_MIN, K_MAX, n, rng),
                                  K_MIN, K_MAX).alpha for _ in range(repeats)])


def test_small_samples_are_unreliable_and_large_ones_follow_fisher():
    """Where the method stops working (the table in the module docstring).

    With 1000 repeats the spread itself is known to about 1/sqrt(2 * 1000) = 2 %.
    """
    small = spread_of_estimates(30, repeats=1000, seed=8)
    # n = 30: the spread (0.21 measured) exceeds 0.15, close to the 1/6 between
    # alpha = 11/6 and alpha = 2, and exceeds the Fisher value by more than the 2 % noise
    assert small.std(ddof=1) > 0.15
    assert small.std(ddof=1) > 1.05 * exponent_standard_error(ALPHA, K_MIN, K_MAX, 30)
    large = spread_of_estimates(1000, repeats=1000, seed=9)
    # n = 1000: spread equals the Fisher prediction within 10 % (5 times the 2 % noise)
    assert large.std(ddof=1) == pytest.approx(exponent_standard_error(ALPHA, K_MIN, K_MAX, 1000),
                                              rel=0.10)
    # and the mean is unbiased to within 4 standard errors of the mean of 1000 fits
    assert abs(large.mean() - ALPHA) < 4 * large.std(ddof=1) / np.sqrt(1000)


def test_empty_window_gives_nan():
    fit = fit_exponent(np.array([200, 300]), K_MIN, K_MAX)
    assert np.isnan(fit.alpha) and fit.n_samples == 0


def test_log_binned_pdf_of_a_sample_matches_its_pmf():
    sizes = draw(100_000, seed=10)
    binned = log_binned_pdf(sizes, n_bins_per_decade=5, k_min=K_MIN, k_max=K_MAX)
    assert binned.counts.sum() == sizes.size
    lo = np.array([1, 2, 3, 4, 7, 10, 16, 26, 40, 64, 100])
    hi = np.array([1, 2, 3, 6, 9, 15, 25, 39, 63, 99, 100])
    np.testing.assert_allclose(binned.centres, np.sqrt(lo * hi), rtol=1e-15)
    # the normalisation is exact: sum(P * number of integers in the bin) = 1
    assert binned.pdf @ (hi - lo + 1) == pytest.approx(1.0, rel=1e-12)
    pmf = np.arange(1, K_MAX + 1) ** -ALPHA
    pmf /= pmf.sum()
    expected = np.array([pmf[a - 1:b].mean() for a, b in zip(lo, hi)])
    # each bin holds >= 30 samples of 100 000, so its relative error 1/sqrt(count)
    # is < 0.2; 4 of those bound the deviation, and the log-spaced middle bins do far better
    relative_error = 1 / np.sqrt(binned.counts)
    assert np.all(np.abs(binned.pdf / expected - 1) < 4 * relative_error)


# ---------------------------------------------------------------- k_min by Kolmogorov-Smirnov

def exact_counts(alpha, k_max=K_MAX, total=1_000_000):
    """Counts of k = 1..k_max proportional to k^-alpha (to rounding): a sample with a known law."""
    k = np.arange(1, k_max + 1)
    pmf = k ** -float(alpha)
    return np.round(total * pmf / pmf.sum()).astype(np.int64)


def test_powerlaw_cdf_is_the_cumulated_pmf():
    cdf = powerlaw_cdf(2.0, 1, 3)
    z = 1 + 1 / 4 + 1 / 9
    assert cdf == pytest.approx([1 / z, (1 + 1 / 4) / z, 1.0], rel=1e-12)


def test_ks_distance_is_zero_for_the_true_law_and_grows_away_from_it():
    sizes = np.repeat(np.arange(1, K_MAX + 1), exact_counts(2.0))
    assert ks_distance(sizes, 2.0, 1, K_MAX) < 1e-5                       # rounding of the counts only
    assert ks_distance(sizes, 1.8, 1, K_MAX) > 100 * ks_distance(sizes, 2.0, 1, K_MAX)
    assert np.isnan(ks_distance(sizes, 2.0, 200, 300))                      # nothing in the window


def test_ks_chooses_the_start_of_the_power_law():
    """A law k^-2 from k = 5 on, with a flat head (k = 1..4 as frequent as k = 5): k_min = 5, alpha = 2."""
    counts = exact_counts(2.0)
    counts[:4] = counts[4]
    scan = scan_k_min(np.repeat(np.arange(1, K_MAX + 1), counts), K_MAX)
    assert scan.chosen == 5
    assert scan.alpha_chosen == pytest.approx(2.0, abs=1e-3)
    assert list(scan.candidates) == list(range(1, K_MAX // 2 + 1))
    # alpha(k_min) rises towards 2 over the head, is 2 from the cut on
    assert np.all(np.diff(scan.alphas[:5]) > 0) and scan.alphas[0] < 1.2
    assert np.allclose(scan.alphas[4:20], 2.0, atol=1e-3)
    assert np.all(scan.distances[:4] > 1000 * scan.distance_chosen)


def test_alpha_of_k_min_is_flat_for_a_pure_power_law():
    """Drawn from k^-11/6 on 1..100: alpha(k_min) stays within 3 Fisher errors of 11/6 for every cut."""
    sizes = draw(20_000, seed=3)
    scan = scan_k_min(sizes, K_MAX, candidates=(1, 2, 3, 5, 10))
    for k_min, alpha, n in zip(scan.candidates, scan.alphas, scan.n_samples):
        assert abs(alpha - ALPHA) < 3 * exponent_standard_error(ALPHA, int(k_min), K_MAX, n), (k_min, alpha)
    assert scan.n_chosen == scan.n_samples[list(scan.candidates).index(scan.chosen)]


def test_a_cut_with_too_few_sizes_cannot_be_chosen():
    sizes = np.concatenate([np.ones(100, dtype=np.int64), np.full(10, 50)])
    scan = scan_k_min(sizes, K_MAX, candidates=(1, 2, 40), min_samples=50)
    assert scan.chosen == 1 and np.isnan(scan.alphas[1:]).all() and np.isnan(scan.distances[1:]).all()
    none = scan_k_min(sizes, K_MAX, candidates=(2, 40), min_samples=50)
    assert none.chosen == 0 and np.isnan(none.alpha_chosen)
