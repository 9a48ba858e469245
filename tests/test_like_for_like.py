"""Like-for-like readings (postproc.estimates, postproc.studies.claims) on inputs with exact answers.

Time series are built here by hand (a Series has the two things the readings
use: column(name) and gamma_end), or from chains of disks whose fragments
postproc.base.fragments counts; the report-level tests use the synthetic studies
of postproc/synthetic_study.py, whose <k> is constant to gamma = 0.5 and then
exactly <k>(0) 0.5 / gamma, with intact bonds proportional to <k> (400 bonds
for 200 disks, rounded).
"""
import math
import os
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from postproc.synthetic_study import write_synthetic_study  # noqa: E402

from postproc import estimates, paper, report  # noqa: E402
from postproc.base.fragments import fragment_stats  # noqa: E402
from postproc.powerlaw import exponent_standard_error  # noqa: E402
from postproc.runs import open_study  # noqa: E402
from postproc.studies import claims  # noqa: E402
from postproc.text import fmt_interval  # noqa: E402


class Series:
    """A run's time series and nothing else (what the like-for-like readings read)."""

    def __init__(self, gamma, **columns):
        self.columns = {"gamma": np.asarray(gamma, dtype=float), **columns}

    def column(self, name):
        return np.asarray(self.columns[name], dtype=float)

    @property
    def gamma_end(self):
        return float(self.columns["gamma"][-1])


def grid(end, step):
    return np.round(np.arange(int(round(end / step)) + 1) * step, 10)


# ---------------------------------------------------------------- fixed strains

def test_readings_at_fixed_strains_are_exact_and_count_the_runs_that_reach_them():
    g1, g2 = grid(1.0, 0.05), grid(0.6, 0.05)
    # broken fractions 0.5 gamma and 0.3 gamma exactly; <k>/<k>(0) = 1 / (1 + gamma)
    run1 = Series(g1, intact_bonds=1000 - 500 * g1, mean_fragment_size=50 / (1 + g1))
    run2 = Series(g2, intact_bonds=1000 - 300 * g2, mean_fragment_size=40 / (1 + g2))
    broken = estimates.readings_at_strains([run1, run2], estimates.broken_fraction)
    assert list(broken) == list(estimates.FIXED_STRAINS) == [0.1, 0.2, 0.5, 1.0]
    assert broken[0.2].value == pytest.approx(0.08, rel=1e-12)        # (0.1 + 0.06) / 2
    assert broken[0.2].stderr == pytest.approx(0.02, rel=1e-12)       # |0.1 - 0.06| / 2
    assert broken[0.2].n == 2
    assert broken[1.0].n == 1 and broken[1.0].value == pytest.approx(0.5, rel=1e-12)  # run 2 stops at 0.6
    ratio = estimates.readings_at_strains([run1, run2], estimates.k_ratio, strains=(0.5,))
    assert ratio[0.5].value == pytest.approx(1 / 1.5, rel=1e-12) and ratio[0.5].stderr == pytest.approx(0, abs=1e-15)
    # between rows: linear interpolation
    assert estimates.at_strain(run1, estimates.broken_fraction, 0.125) == pytest.approx(0.0625, rel=1e-12)
    assert math.isnan(estimates.at_strain(run2, estimates.broken_fraction, 0.7))


# ---------------------------------------------------------------- the onset

def chain_scene(n_clusters, size):
    """Clusters as chains of disks: bonds (i, i + 1) inside each chain."""
    starts = np.arange(n_clusters) * size
    return [(s + i, s + i + 1) for s in starts for i in range(size - 1)]


def scene_series(n_clusters, size=50, chip_at=0.3, break_at=0.6, broken_share=0.06):
    """One disk chips off cluster 0 at chip_at; broken_share of all bonds break at break_at."""
    bonds = chain_scene(n_clusters, size)
    n_disks = n_clusters * size
    every = int(round(1 / broken_share))
    later = set(range(1, len(bonds), every))          # bond 0 is the chip's
    gamma = grid(1.0, 0.1)
    intact, mean_k = [], []
    for g in gamma:
        kept = [b for i, b in enumerate(bonds)
                if not ((g >= chip_at and i == 0) or (g >= break_at and i in later))]
        intact.append(len(kept))
        mean_k.append(fragment_stats(n_disks, np.array(kept, dtype=np.int64).reshape(-1, 2)).mean_size)
    return Series(gamma, intact_bonds=np.array(intact), mean_fragment_size=np.array(mean_k))


def test_the_broken_bond_onset_does_not_depend_on_the_number_of_clusters():
    """One chipped disk: the 10 % <k> rule fires with 4 clusters (<k> 50 -> 40), not with 40.

    The bond rule fires in neither; both fire when 6 % of the bonds break.
    """
    for n_clusters, k_rule in ((4, 0.3), (40, 0.6)):
        run = scene_series(n_clusters)
        gamma = run.column("gamma")
        assert estimates.onset_strain(gamma, run.column("mean_fragment_size")) == pytest.approx(k_rule)
        broken = estimates.broken_fraction(run)
        assert broken[3] == pytest.approx(1 / (n_clusters * 49))    # the chip: one bond of the scene
        assert estimates.broken_onset_strain(gamma, broken) == pytest.approx(0.6)
    four = scene_series(4)
    assert four.column("mean_fragment_size")[3] == pytest.approx(40.0)   # 200 disks in 5 fragments


def test_the_onset_exceeds_strictly_and_is_nan_when_never_crossed():
    gamma = grid(0.4, 0.1)
    assert estimates.broken_onset_strain(gamma, [0, 0.05, 0.051, 0.2, 0.3]) == pytest.approx(0.2)
    assert math.isnan(estimates.broken_onset_strain(gamma, [0, 0.01, 0.02, 0.03, 0.05]))


def test_kaplan_meier_median_known_answers():
    km = estimates.kaplan_meier_median
    assert km([1, 2, 3, 4], [False] * 4) == (2.0, True)               # S = 3/4, 1/2 at 2
    assert km([1, 2, 3, 4], [False, True, False, False]) == (3.0, True)  # S(3) = 3/4 x 1/2
    assert km([1, 2, 3], [True, False, True]) == (2.0, True)           # at 2: 2 at risk, S = 1/2
    assert km([2, 5, 5], [False, True, True]) == (5.0, False)          # S stays 2/3: beyond 5
    assert km([0.5, 0.5], [True, True]) == (0.5, False)
    assert math.isnan(km([], [])[0])


def falling_run(end, onset=None):
    """Broken fraction 0 until onset, then 0.5 (a run that never falls has onset None)."""
    gamma = grid(end, 0.1)
    broken = np.zeros_like(gamma) if onset is None else np.where(gamma >= onset - 1e-12, 0.5, 0.0)
    return Series(gamma, intact_bonds=1000 * (1 - broken), mean_fragment_size=50 * (1 - broken))


def test_runs_that_never_fall_are_kept_as_censored():
    runs = [falling_run(2.0, 0.4), falling_run(2.0, 0.6), falling_run(2.0)]
    onsets = estimates.broken_onsets(runs)
    assert onsets.n_runs == 3 and onsets.n_fell == 2
    assert list(onsets.censored) == [False, False, True]
    assert onsets.values == pytest.approx([0.4, 0.6, 2.0])           # the censored one at its last strain
    assert onsets.fallen.value == pytest.approx(0.5) and onsets.fallen.n == 2
    assert onsets.bound.value == pytest.approx(1.0) and onsets.bound.n == 3
    assert onsets.median == (pytest.approx(0.6), True)                 # S: 2/3 at 0.4, 1/3 at 0.6
    low, high = onsets.interval()
    assert high == math.inf and low == pytest.approx(onsets.bound.interval()[0])
    assert paper.verdict(onsets.bound.value, onsets.interval(), (0.25, 1.0)) == paper.INCONCLUSIVE
    # every run past the allowed range without falling: that is a disagreement, not a dropped rate
    never = estimates.broken_onsets([falling_run(3.0), falling_run(3.0)])
    assert never.n_fell == 0 and never.interval() == (3.0, math.inf) and never.median == (3.0, False)
    assert paper.verdict(never.bound.value, never.interval(), (0.25, 1.0)) == paper.DISAGREES
    # the 10 % <k> reading is censored alike
    assert estimates.k_onsets(runs).n_fell == 2 and estimates.k_onsets(runs).n_runs == 3
    # with every run fallen the interval is the ordinary one
    fell = estimates.broken_onsets(runs[:2])
    assert fell.interval() == fell.bound.interval() == fell.fallen.interval()


# ---------------------------------------------------------------- beta

def collapse_run(factor=1.0, beta=1.5, start=0.1, end=0.3, gamma_end=10.0):
    """<k> flat to start, k0 (start / gamma)^beta to end, flat after (a collapse before gamma = 0.5)."""
    gamma = grid(gamma_end, 0.01)
    shape = (start / np.clip(gamma, start, end)) ** beta
    return Series(gamma, mean_fragment_size=factor * 100 * shape, intact_bonds=1e6 * shape)


def test_beta_over_the_own_transient_and_over_the_paper_window():
    """A collapse of slope 1.5 over gamma 0.1..0.3, flat after: beta 1.5 over its transient, 0 over 0.5..5."""
    runs = [collapse_run(1.0), collapse_run(1.02)]
    b = estimates.measure_beta_readings(runs, paper.PAPER["beta"]["window"])
    # onset: first row where 1 - (0.1 / gamma)^1.5 > 0.05, i.e. gamma > 0.1 x 0.95^(-2/3) = 0.10348
    # plateau: ln <k> has done all but 5 % of its decay at gamma >= 0.3 (0.11 / 0.3)^0.05 = 0.2853
    assert b.transient_window == (pytest.approx(0.11), pytest.approx(0.29))
    assert b.transient.beta == pytest.approx(1.5, abs=1e-9)
    assert b.estimate_of(b.transient).stderr == pytest.approx(0, abs=1e-9)
    assert b.paper_window == (0.5, 5.0)
    assert b.paper.beta == pytest.approx(0.0, abs=1e-12)
    # a study short of gamma 5: the paper's window is cut to the strains reached
    short = estimates.measure_beta_readings([collapse_run(gamma_end=2.0)], (0.5, 5.0))
    assert short.paper_window == (0.5, 2.0)
    # a curve that never breaks has no transient
    flat = Series(grid(2.0, 0.01), mean_fragment_size=np.full(201, 50.0), intact_bonds=np.full(201, 100.0))
    window = estimates.measure_beta_readings([flat], (0.5, 5.0)).transient_window
    assert all(math.isnan(w) for w in window)


# ---------------------------------------------------------------- alpha

def test_log_binned_slope_of_exact_counts():
    k = np.arange(1, 101)
    counts = np.round(1e6 * k ** -2.0 / np.sum(k ** -2.0)).astype(np.int64)
    sizes = [np.repeat(k, counts)]
    # one integer per bin (k = 1..4): the slope is the law's, to the rounding of the counts
    assert estimates.log_binned_slope(sizes, 1, 4).slope == pytest.approx(-2.0, abs=1e-4)
    # 5 bins per decade over 1..100: the geometric bin centres leave a bias of 1e-3 for alpha = 2
    fit = estimates.log_binned_slope(sizes, 1, 100)
    assert fit.slope == pytest.approx(-2.0, abs=3e-3) and fit.n_points == 11 and fit.dof == 9


@pytest.fixture(scope="module")
def large_study(tmp_path_factory):
    """One rate, 3 runs of 20000 disks, snapshot fragments drawn from k^-11/6 on 1..100."""
    folder = tmp_path_factory.mktemp("studies") / "large"
    write_synthetic_study(folder, log_rates=(-3.0,), seeds=(0, 1, 2), n_disks=20_000, n_clusters=40,
                          n_rows=51, gamma_max=5.0, snapshot_strains=(5.0,), stress_noise=0.0)
    return open_study(folder)


def test_alpha_methods_on_a_known_law(large_study):
    m = estimates.measure_alpha_methods(large_study.by_rate[-3.0], 5.0, n_boot=50)
    alpha = 11 / 6
    n = m.fixed.exponent.n_samples
    assert n > 5000 and m.fixed.k_min == 1 and m.fixed.k_max == 100
    assert abs(m.fixed.exponent.alpha - alpha) < 4 * exponent_standard_error(alpha, 1, 100, n)
    # the KS cut is a candidate with enough fragments, and its alpha is the scan's, bit for bit (the same sizes)
    assert m.scan.chosen in m.scan.candidates and m.scan.n_chosen >= estimates.KS_MIN_SAMPLES
    assert m.ks.k_min == m.scan.chosen and m.ks.exponent.alpha == m.scan.alpha_chosen
    assert m.value == m.ks.exponent.alpha
    assert abs(m.ls_estimate.value - alpha) < 0.1
    # the verdict's interval is the union of the methods' intervals, and holds their spread
    methods = m.methods()
    low, high = m.interval()
    assert low == min(i[0] for _, i in methods.values()) and high == max(i[1] for _, i in methods.values())
    assert low <= m.spread()[0] <= m.spread()[1] <= high
    assert low < alpha < high


# ---------------------------------------------------------------- the report

SMALL = dict(log_rates=(-3.0, -2.5), seeds=(0, 1), n_disks=200, n_clusters=4, n_rows=501,
             gamma_max=5.0, snapshot_strains=(0.0, 0.5, 1.0, 5.0), stress_noise=0.0)


def report_of(folder, tmp_path):
    output = tmp_path / "R.md"
    _, found = report.main([str(folder), "--figures", str(tmp_path), "--output", str(output), "--n-boot", "20"])
    by_key = {}
    for c in found:
        by_key.setdefault(c.key, []).append(c)
    return output.read_text(), by_key


def test_report_shows_the_like_for_like_readings(tmp_path):
    folder = tmp_path / "tiny"
    write_synthetic_study(folder, **SMALL)
    text, by_key = report_of(folder, tmp_path)
    for key in ("onset", "beta", "alpha", "onset_broken", "beta_transient", "beta_paper_window", "alpha_methods"):
        assert len(by_key[key]) == 2, key                       # one row per rate, the paper's rows kept
    # bonds broken = 1 - round(400 x 0.5 / gamma) / 400 first exceeds 5 % at gamma 0.53 (200 / gamma < 379.5)
    for c in by_key["onset_broken"]:
        assert c.value == pytest.approx(0.53) and c.verdict == paper.AGREES
        assert "the paper's 10 % <k> reading: 2 of 2 runs fell: mean 0.56" in c.ours
    for key in ("beta_transient", "beta_paper_window"):
        assert all(abs(c.value - 1.0) < 1e-9 and c.verdict == paper.AGREES for c in by_key[key])
    assert "gamma 0.5..5" in by_key["beta_paper_window"][0].ours
    for c in by_key["alpha_methods"]:
        assert c.interval[0] <= c.value <= c.interval[1] and "log-binned LS" in c.ours
    assert "## Like-for-like readings" in text and "**Definition.** The onset is the first strain" in text
    # <k>/<k>(0) = 0.5 and bonds broken = 200 / 400 exactly at gamma = 1
    assert "| 10^-3 | <k>/<k>(0) | 1 ± 0 (n = 2) | 1 ± 0 (n = 2) | 1 ± 0 (n = 2) | 0.5 ± 0 (n = 2) |" in text
    assert "| 10^-3 | bonds broken, 1 - intact/intact(0) | 0 ± 0 (n = 2) | 0 ± 0 (n = 2) | 0 ± 0 (n = 2) | " \
           "0.5 ± 0 (n = 2) |" in text
    assert "| gamma_dot* | k_min = 1 | k_min = 2 | k_min = 3 | k_min = 5 | k_min = 10 | k_min = 20 |" in text
    assert "| gamma_dot* | Fig. 3 window | own transient | paper's window |" in text


def test_report_keeps_runs_that_never_fell(tmp_path):
    """Runs stopped at gamma = 0.5, before <k> falls: counted as '>= 0.5', not dropped."""
    folder = tmp_path / "early"
    write_synthetic_study(folder, **{**SMALL, "n_rows": 51, "gamma_max": 0.5, "snapshot_strains": (0.0, 0.5)})
    text, by_key = report_of(folder, tmp_path)
    for c in by_key["onset_broken"]:
        assert "0 of 2 runs fell" in c.ours and "2 run(s) never fell: >= the last strain reached (0.5, 0.5)" in c.ours
        assert c.interval == (pytest.approx(0.5), math.inf) and c.verdict == paper.INCONCLUSIVE
    assert "| 10^-3 | bonds broken > 5 % | 0 of 2 | none fell | >= 0.5 | >= 0.5, >= 0.5 | [0.5, inf) |" in text
    assert all(math.isnan(c.value) for c in by_key["beta_transient"])
    assert all(c.verdict.startswith(paper.NOT_MEASURED) for c in by_key["alpha_methods"])


def test_readings_section_is_the_readings_of_the_claims(tmp_path):
    """The report's tables and its like-for-like rows come from one compute_readings."""
    folder = tmp_path / "tiny"
    write_synthetic_study(folder, **SMALL)
    study = open_study(folder)
    readings = claims.compute_readings(study, n_boot=20)
    rows, _ = claims.compute_claims(study, 20, readings)
    onset_rows = [c for c in rows if c.key == "onset_broken"]
    assert [c.value for c in onset_rows] == [readings.broken_onsets[lr].bound.value for lr in study.by_rate]
    assert "## Like-for-like readings" in claims.readings_section(readings)


def test_verdict_of_an_interval_open_on_one_side():
    allowed = (0.25, 1.0)
    assert paper.verdict(3.0, (2.0, math.inf), allowed) == paper.DISAGREES
    assert paper.verdict(0.8, (0.5, math.inf), allowed) == paper.INCONCLUSIVE
    assert paper.verdict(0.8, (-math.inf, 0.9), allowed) == paper.INCONCLUSIVE
    assert paper.verdict(0.8, (np.nan, math.inf), allowed).startswith(paper.INCONCLUSIVE + " (no interval)")


def test_intervals_open_on_one_side_are_written_so():
    assert fmt_interval((0.5, math.inf)) == "[0.5, inf)"
    assert fmt_interval((-math.inf, 0.7)) == "(-inf, 0.7]"
    assert fmt_interval((0.5, 0.7)) == "[0.5, 0.7]" and fmt_interval((np.nan, 1.0)) == "n/a"


def test_a_rate_of_one_run_stays_out_of_a_weighted_stress_slope(monkeypatch):
    """Three rates of 5 runs on -Pxy ~ rate^0.5 with 5 % errors and a fourth of one run, 7 times low (no
    error: one seed of a slow cell so far): the slope is the three rates' weighted one, its dof theirs, and
    the claim names the rate it leaves out. Before, the one-run point turned the fit into an unweighted one
    through all four (slope ~1.2 here, its error from their scatter). With fewer than two rates of two runs,
    every point is fitted, unweighted, as before."""
    from postproc.studies import claims
    monkeypatch.setattr(estimates, "stress_at", lambda estimate, centre, width: estimate)
    on_line = {lr: estimates.Estimate(10.0 ** (0.5 * lr), 0.05 * 10.0 ** (0.5 * lr), 5, 4)
               for lr in (-4.0, -3.5, -3.0)}
    lonely = estimates.Estimate(10.0 ** (0.5 * -4.5) / 7, math.nan, 1, None)
    points, fit = estimates.stress_vs_rate({-4.5: lonely, **on_line}, 0.5)
    assert list(points) == [-4.5, -4.0, -3.5, -3.0] and estimates.fitted_rates(points) == [-4.0, -3.5, -3.0]
    assert fit.slope == pytest.approx(0.5) and fit.n_points == 3 and fit.dof == 4
    assert fit.reduced_chi2 == pytest.approx(0.0, abs=1e-20)
    assert claims.rates_fitted_text(points) == "3 rates (10^-4.5: one run, not fitted)"
    unweighted = estimates.loglog_slope(10.0 ** np.array(list(points)), [e.value for e in points.values()])
    assert unweighted.slope > 1.0
    singles = {lr: estimates.Estimate(e.value, math.nan, 1, None) for lr, e in on_line.items()}
    points, fit = estimates.stress_vs_rate({-4.5: lonely, **singles}, 0.5)
    assert estimates.fitted_rates(points) == list(points) and fit.n_points == 4 and fit.dof == 2
    assert fit.slope == pytest.approx(unweighted.slope) and claims.rates_fitted_text(points) == "4 rates"


def test_a_table_row_of_another_width_is_refused():
    # Markdown would shift such a row's cells under the wrong columns without a word
    from postproc.text import table
    assert table(["a", "b"], [[1, 2]]).splitlines()[-1] == "| 1 | 2 |"
    with pytest.raises(ValueError, match="3 cells under 2 columns"):
        table(["a", "b"], [[1, 2, 3]])


def test_a_weighted_slope_through_points_off_its_line_takes_the_residuals_error():
    """Three points with 1 % errors on log y = x but the middle one 20 % high: the weighted slope is 1,
    its error from the errors alone far too small for that scatter; with lack_of_fit the error is
    scaled by sqrt(reduced chi^2) and the interval uses the residuals' single dof. Points on the line
    keep their errors' slope error and the caller's dof; the local slopes are each pair's."""
    x = np.array([1.0, 10.0, 100.0])
    off = np.array([1.0, 12.0, 100.0])
    errors = 0.01 * off
    plain = estimates.loglog_slope(x, off, errors, dof=4)
    fitted = estimates.loglog_slope(x, off, errors, dof=4, lack_of_fit=True)
    assert fitted.slope == pytest.approx(plain.slope) and plain.dof == 4 and fitted.dof == 1
    assert fitted.reduced_chi2 > 1 and fitted.stderr == pytest.approx(plain.stderr * np.sqrt(fitted.reduced_chi2))
    on = estimates.loglog_slope(x, x, 0.01 * x, dof=4, lack_of_fit=True)
    assert on.slope == pytest.approx(1.0) and on.dof == 4 and on.reduced_chi2 == pytest.approx(0.0, abs=1e-20)
    points = {lr: estimates.Estimate(float(v), 0.01 * float(v), 5, 4) for lr, v in zip((0.0, 1.0, 2.0), off)}
    local = estimates.local_slopes(points)
    assert [(a, b) for a, b, _ in local] == [(0.0, 1.0), (1.0, 2.0)]
    assert local[0][2].value == pytest.approx(np.log10(12.0)) and local[1][2].value == pytest.approx(2 - np.log10(12.0))
    assert local[0][2].stderr == pytest.approx(np.hypot(0.01, 0.01) / np.log(10))



def test_an_onset_every_run_had_crossed_by_its_first_record_is_left_censored():
    """claims.first_row_crossing: <k> of every run below 90 % of its start at the first record after the
    start gives that record's strain (the crossing lies before it); one run crossing later gives None."""
    from types import SimpleNamespace
    gamma = np.array([0.0, 0.01, 0.02, 0.03])
    early = [np.array([100.0, 80.0, 60.0, 50.0]), np.array([100.0, 85.0, 70.0, 60.0])]
    late = early + [np.array([100.0, 95.0, 80.0, 70.0])]
    def measurement(runs):
        return SimpleNamespace(curve=SimpleNamespace(gamma=gamma, per_run=np.array(runs)))
    assert claims.first_row_crossing(measurement(early)) == 0.01
    assert claims.first_row_crossing(measurement(late)) is None


class FakeRun:
    """A run's columns and what the claims read of its record (for the kinetic and Fig. 2 claims)."""

    def __init__(self, seed, kinetic_share, largest, preset="demo"):
        self.gamma = np.linspace(0.0, 2.0, 201)
        self.columns = {"gamma": self.gamma, "Pxy": -1e-4 * np.ones(201),
                        "Pxy_kinetic": -1e-4 * kinetic_share * np.ones(201),
                        "largest_fragment": largest * np.ones(201)}
        self.seed, self.preset, self.record_interval, self.info, self.log_rate = seed, preset, 0.01, {}, -3.0
        self.partial = False

    def column(self, name):
        return self.columns[name]


def test_the_kinetic_and_fig2_claims_read_their_numbers():
    """kinetic / collisional = share / (1 - share) per run; the largest fragment over the demo scene's
    small cluster (250 disks, materials/scenes.toml): 400 disks at 10^-3 is 1.6 of one, not 'broken'."""
    from types import SimpleNamespace
    study = SimpleNamespace(by_rate={-3.0: [FakeRun(s, 0.1 + 0.001 * s, 400.0) for s in range(4)]})
    (kinetic,) = claims.claim_kinetic(study)
    shares = 0.1 + 0.001 * np.arange(4)
    assert kinetic.value == pytest.approx(np.mean(shares / (1 - shares))) and kinetic.verdict == "agrees"
    large, broken = claims.claim_fig2(study)
    assert large.verdict.startswith("not yet measured") and broken.value == pytest.approx(1.6)
    assert broken.verdict == "disagrees"


def test_each_claim_reads_a_cell_at_one_time_step(tmp_path):
    """A cell that ran short at a small dt (seeds 0, 1 to gamma 0.6) beside long runs at a larger one
    (seeds 2, 3 to gamma 5): claims read near the start take the small dt, the whole-run ones the
    large, never a mean over both; a cell with one dt reads as before, with no note."""
    folder = tmp_path / "two_dts"
    write_synthetic_study(folder, **{**SMALL, "seeds": (2, 3), "dt": 0.2})
    write_synthetic_study(folder, **{**SMALL, "log_rates": (-3.0,), "seeds": (0, 1), "n_rows": 61,
                                     "gamma_max": 0.6, "snapshot_strains": (0.0, 0.5)})
    study = open_study(folder)
    cell = study.by_rate[-3.0]
    assert {r.seed for r in claims.one_dt(cell, 0.5)} == {0, 1}
    assert {r.seed for r in claims.one_dt(cell, 1.0)} == {2, 3}          # the small dt stops at 0.6
    assert {r.seed for r in claims.one_dt(cell, claims.WHOLE_RUN)} == {2, 3}
    rows, _ = claims.compute_claims(study, n_boot=20)
    by = {(c.key, c.log_rate): c for c in rows}
    for key in ("onset", "onset_broken"):
        assert "seeds 0-1 (2 runs)" in by[key, -3.0].runs
        assert by[key, -3.0].runs.endswith("at dt 0.05 (the cell also ran at 0.2)")
    for key in ("stress_strain", "kinetic", "beta", "alpha"):
        assert "seeds 2-3 (2 runs)" in by[key, -3.0].runs
        assert by[key, -3.0].runs.endswith("at dt 0.2 (the cell also ran at 0.05)")
    assert "dt" not in by["onset", -2.5].runs and "dt" not in by["stress_strain", -2.5].runs
    # the same claims from the dt 0.2 runs alone: the whole-run rows are theirs exactly
    alone = tmp_path / "one_dt"
    write_synthetic_study(alone, **{**SMALL, "seeds": (2, 3), "dt": 0.2})
    single = {(c.key, c.log_rate): c for c in claims.compute_claims(open_study(alone), n_boot=20)[0]}
    for key in ("stress_strain", "kinetic", "beta"):
        assert by[key, -3.0].value == single[key, -3.0].value
        assert by[key, -3.0].interval == single[key, -3.0].interval


def test_a_time_step_of_one_run_is_read_only_where_no_other_has_more(tmp_path):
    """A time-step study that has run one seed at a small dt (seed 0 to gamma 0.6) beside two at the
    large one: a mean of one run has no seed-to-seed error, so the cell reads the two; alone it reads the one."""
    folder = tmp_path / "one_seed_small_dt"
    write_synthetic_study(folder, **{**SMALL, "log_rates": (-3.0,), "seeds": (2, 3), "dt": 0.2})
    write_synthetic_study(folder, **{**SMALL, "log_rates": (-3.0,), "seeds": (0,), "n_rows": 61,
                                     "gamma_max": 0.6, "snapshot_strains": (0.0, 0.5)})
    cell = open_study(folder).by_rate[-3.0]
    assert {r.seed for r in claims.one_dt(cell, 0.5)} == {2, 3}
    assert {r.seed for r in claims.one_dt([r for r in cell if r.seed == 0], 0.5)} == {0}


def test_the_large_strain_stress_rate_claim_reads_the_paper_slow_rates_only(tmp_path):
    """The paper states the gamma = 5 rate dependence for gamma_dot* <~ 10^-4: the slope there comes
    from the rates up to 10^-4 alone (the synthetic -Pxy goes as rate^0.5 exactly), the faster rates
    stand beside it; without a slow rate the claim is not measured, and says why."""
    folder = tmp_path / "slow"
    write_synthetic_study(folder, **{**SMALL, "log_rates": (-4.5, -4.0, -3.0)})
    rows, _ = claims.compute_claims(open_study(folder), n_boot=20)
    small, large = [c for c in rows if c.key == "stress_rate"]
    assert small.strain == 0.5 and "10^-3" in small.runs and "<=" not in small.claim
    assert large.strain == 5.0 and large.claim.endswith("(gamma = 5, gamma_dot* <= 10^-4)")
    assert large.value == pytest.approx(0.5, abs=1e-6)
    assert "10^-3" not in large.runs and "10^-4.5" in large.runs and "10^-4" in large.runs
    assert "the faster rates (not the claim's): 10^-3:" in large.ours
    fast = tmp_path / "fast"
    write_synthetic_study(fast, **SMALL)
    rows, _ = claims.compute_claims(open_study(fast), n_boot=20)
    large = [c for c in rows if c.key == "stress_rate"][1]
    assert large.verdict == paper.NOT_MEASURED + " (no run at gamma_dot* <= 10^-4 reaches gamma = 5)"
    assert "the faster rates (not the claim's): 10^-3:" in large.ours and large.runs == "-"


def test_a_stress_slope_does_not_depend_on_the_order_of_its_points():
    """A report and its archive must give one slope to the bit (tests/test_archive.py compares their json
    bytes): the fit's sums are exact and its logs libm's, so reversing the points changes nothing. With
    numpy's sums this differed in the last bit for 179 of these 200 point sets."""
    rng = np.random.default_rng(0)
    for _ in range(200):
        x = 10.0 ** rng.uniform(-4.5, -2.5, 5)
        y = 1e-3 * x ** 0.5 * rng.uniform(0.8, 1.2, 5)
        errors = 0.1 * y * rng.uniform(0.5, 1.5, 5)
        for args in ((x, y, errors), (x, y)):
            forward = estimates.loglog_slope(*args)
            backward = estimates.loglog_slope(*(a[::-1].copy() for a in args))
            assert (forward.slope, forward.stderr) == (backward.slope, backward.stderr)
