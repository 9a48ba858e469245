"""beta of <k>(gamma) ~ gamma^-beta, from exact and from noisy synthetic ensembles."""
import numpy as np
import pytest

from postproc.ensemble import mean_and_sem, on_common_grid
from postproc.meansize_fit import fit_beta, fit_beta_ensemble

BETA = 1.3
WINDOW = (0.5, 5.0)  # the transient after gamma ~ 0.5 where the paper fits


def strains(gamma_max, step=0.01):
    """Strains as a run records them: every 0.01, with float rounding left in."""
    return step * np.arange(1, int(round(gamma_max / step)) + 1)


def noisy_runs(rng, n_runs, beta_scatter=0.1, point_noise=0.05):
    """Runs with their own prefactor, exponent and end strain, plus noise on each point."""
    runs = []
    for _ in range(n_runs):
        gamma = strains(rng.uniform(8.0, 10.0))
        beta = BETA + beta_scatter * rng.standard_normal()
        prefactor = 40.0 * np.exp(0.2 * rng.standard_normal())
        noise = np.exp(point_noise * rng.standard_normal(gamma.size))
        runs.append((gamma, prefactor * gamma**-beta * noise))
    return runs


def test_exact_power_law_is_recovered_to_rounding():
    gamma = strains(10.0)
    fit = fit_beta(gamma, 37.0 * gamma**-BETA, *WINDOW)
    # logs of exact values: only float rounding (~1e-15 per point) remains
    assert fit.beta == pytest.approx(BETA, abs=1e-9)
    assert fit.prefactor == pytest.approx(37.0, rel=1e-9)
    assert fit.stderr < 1e-9
    assert fit.n_points == np.count_nonzero((gamma >= 0.5) & (gamma <= 5.0))


def test_window_ignores_points_outside_and_non_positive_sizes():
    gamma = strains(10.0)
    mean_k = 37.0 * gamma**-BETA
    mean_k[gamma < 0.5] = 500.0        # initial plateau, outside the window
    mean_k[gamma > 5.0] *= gamma[gamma > 5.0]  # late regime, outside the window
    mean_k[300] = 0.0                  # a bad record inside the window is skipped
    fit = fit_beta(gamma, mean_k, *WINDOW)
    assert fit.beta == pytest.approx(BETA, abs=1e-9)  # rounding only, as above


def test_regression_error_matches_the_point_noise():
    rng = np.random.default_rng(1)
    gamma = strains(10.0)
    sigma = 0.05
    fit = fit_beta(gamma, gamma**-BETA * np.exp(sigma * rng.standard_normal(gamma.size)), *WINDOW)
    x = np.log(gamma[(gamma >= 0.5) & (gamma <= 5.0)])
    expected = sigma / np.sqrt(np.sum((x - x.mean()) ** 2))
    # the residual variance on 451 points (449 dof) estimates sigma^2 to ~7 % (sqrt(2/449)),
    # so the error bar is known to ~3.5 %; 15 % is four of those
    assert fit.stderr == pytest.approx(expected, rel=0.15)
    assert abs(fit.beta - BETA) < 4 * fit.stderr


def test_noisy_ensemble_error_bar_covers_the_truth():
    grid, curves = on_common_grid(noisy_runs(np.random.default_rng(2), n_runs=10))
    fit = fit_beta_ensemble(grid, curves, *WINDOW)
    assert fit.n_runs == 10 and fit.run_betas.shape == (10,)
    # error of the mean of 10 exponents scattered by 0.1: about 0.1 / sqrt(10) = 0.03
    assert 0.01 < fit.stderr < 0.06
    # 3 standard errors: a t(9) variable exceeds 3 with probability 1.5 %
    assert abs(fit.beta - BETA) < 3 * fit.stderr


def test_ensemble_error_bar_has_about_its_nominal_coverage():
    """Over 300 independent ensembles the 2-stderr bar must cover the truth about
    92 % of the time (a t distribution with 9 degrees of freedom): neither too
    small (overconfident) nor inflated."""
    rng = np.random.default_rng(3)
    covered = []
    for _ in range(300):
        grid, curves = on_common_grid(noisy_runs(rng, n_runs=10))
        fit = fit_beta_ensemble(grid, curves, *WINDOW)
        covered.append(abs(fit.beta - BETA) < 2 * fit.stderr)
    # binomial sd of the fraction is sqrt(0.92 * 0.08 / 300) = 0.016; the bounds are
    # over 4 sd away from 0.92, room for the small bias of fitting the mean curve
    assert 0.85 < np.mean(covered) < 0.985


def test_single_run_has_no_ensemble_error():
    gamma = strains(10.0)
    fit = fit_beta_ensemble(gamma, (3.0 * gamma**-BETA)[None, :], *WINDOW)
    assert fit.beta == pytest.approx(BETA, abs=1e-9)  # rounding only
    assert np.isnan(fit.stderr) and fit.n_runs == 1


def test_common_grid_is_the_first_runs_strains_inside_the_shared_range():
    runs = [(strains(9.0), strains(9.0)), (strains(10.0)[5:], 2 * strains(10.0)[5:]),
            (strains(8.5), -strains(8.5))]
    grid, stacked = on_common_grid(runs)
    np.testing.assert_array_equal(grid, strains(9.0)[5:850])  # 0.06 .. 8.50
    assert stacked.shape == (3, grid.size)
    # linear values interpolate exactly, up to rounding of the strains themselves
    np.testing.assert_allclose(stacked, [grid, 2 * grid, -grid], rtol=1e-12)
    mean, sem = mean_and_sem(stacked)
    np.testing.assert_allclose(mean, 2 * grid / 3, rtol=1e-12)
    np.testing.assert_allclose(sem, np.std([1, 2, -1], ddof=1) / np.sqrt(3) * grid, rtol=1e-12)


def test_one_run_has_nan_sem():
    mean, sem = mean_and_sem(np.array([[1.0, 2.0, 3.0]]))
    np.testing.assert_array_equal(mean, [1.0, 2.0, 3.0])
    assert np.all(np.isnan(sem))
