"""The analysis core: every measurement a figure shows, a study decides on or a report quotes.

Every number is computed by one function here, with the default parameters
below, so a figure, a study and a report cannot disagree. Nothing here draws
or writes text.

Conventions
- Shear stress: our flow is u_x = +gamma_dot y, for which the paper's Eq. 4
  (compression positive) gives Pxy < 0; the paper plots a positive shear
  stress, so everything here uses -Pxy (in units of kn: P*xy = Pxy / kn).
- Ensembles: the runs of one rate are put on the strains they all cover
  (ensemble.on_common_grid), so a partial run shortens its rate's curve to
  its own strain range rather than mixing different numbers of runs along it.
- Uncertainties: a standard error (SE) over runs, runs being the independent
  units; 95 % intervals use Student's t with n_runs - 1 degrees of freedom
  (Estimate.interval), since a rate has only a few runs.
"""
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

from postproc.base.fragments import fragment_stats
from postproc.distribution import log_binned_pdf, pooled_sizes
from postproc.ensemble import mean_and_sem, on_common_grid
from postproc.meansize_fit import fit_beta, fit_beta_ensemble
from postproc.powerlaw import bootstrap_exponent, exponent_standard_error, scan_k_min

# Fig. 3: the power law <k> ~ gamma^-beta is fitted from the start of the
# paper's transient (gamma ~ 0.5) to where <k> stops changing: the first
# strain at which ln <k> has completed all but PLATEAU_TOLERANCE of its decay
# from the fit start to the last strain (beyond it <k> is flat, as for
# non-crushable grains, and would pull beta towards 0). For a curve still
# falling steadily at the end this is within a few rows of the end.
BETA_FIT_START = 0.5
PLATEAU_TOLERANCE = 0.05
# the paper: "the mean size starts decreasing by around gamma = 0.5"; we take
# the strain where the ensemble <k> first falls below this fraction of its
# initial value
ONSET_FRACTION = 0.9
# Fig. 4: the paper's strain, and the power-law window k <~ 100
DISTRIBUTION_STRAIN = 5.0
K_MIN, K_MAX = 1, 100
N_BOOTSTRAP = 1000
BINS_PER_DECADE = 5
# Fig. 6: time series rows (every 0.01 of strain) are noisy; stresses are
# averaged over windows of this width in gamma
STRESS_WINDOW = 0.1
STRESS_STRAINS = (0.5, 5.0)
# Fig. 2's panels: (a) gamma 0 and (b) 1 at the slowest rate, (c) 1 at the fastest (and (d) the last snapshot)
PANEL_STRAINS = (0.0, 1.0)
# Fig. 5
FIELD_STRAIN = 1.0
FIELD_RATE = -3.0
# Like-for-like readings (the same numbers whatever the scene's number of clusters):
# <k>/<k>(0) and the fraction of bonds broken at these strains
FIXED_STRAINS = (0.1, 0.2, 0.5, 1.0)
# the onset that does not depend on the number of clusters: the first strain
# where the fraction of bonds broken, 1 - intact_bonds / intact_bonds(0),
# exceeds this. A chipped disk breaks 2 or 3 of the ~2.5 N bonds of a scene
# of N disks, whatever the clusters, while <k>/<k>(0) = clusters / fragments
# falls below 0.9 on one chipped disk when there are fewer than 10 clusters.
ONSET_BROKEN_FRACTION = 0.05
# the lower cut of P(k): candidates keep at least this many sizes in the window
KS_MIN_SAMPLES = 50
# confidence level of every interval quoted
LEVEL = 0.95
LEVEL_TEXT = f"{100 * LEVEL:g} %"


# ---------------------------------------------------------------- estimates

@dataclass(frozen=True)
class Estimate:
    """A value with its standard error; dof sets the t quantile (None: normal)."""
    value: float
    stderr: float
    n: int = 0
    dof: float = None

    def interval(self, level=LEVEL):
        """(low, high) at the given level: value -/+ t quantile x stderr (nan if unknown)."""
        if not (np.isfinite(self.value) and np.isfinite(self.stderr)):
            return (float("nan"), float("nan"))
        if self.dof is not None and self.dof < 1:
            return (float("nan"), float("nan"))
        q = (stats.norm.ppf(0.5 + level / 2) if self.dof is None
             else stats.t.ppf(0.5 + level / 2, self.dof))
        return (float(self.value - q * self.stderr), float(self.value + q * self.stderr))


def estimate_over_runs(values):
    """Mean, SE over runs and Student dof of per-run values (nan entries ignored)."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    n = values.size
    if n == 0:
        return Estimate(float("nan"), float("nan"), 0, None)
    mean, sem = mean_and_sem(values[:, None])
    return Estimate(float(mean[0]), float(sem[0]), n, n - 1)


# ---------------------------------------------------------------- time series

def shear_stress(run):
    """The shear stress -Pxy / kn of each row (positive for our shear direction)."""
    return -run.column("Pxy")


def mean_fragment_size(run):
    return run.column("mean_fragment_size")


@dataclass
class EnsembleCurve:
    """A quantity of the runs of one rate on their common strains."""
    gamma: np.ndarray
    per_run: np.ndarray
    mean: np.ndarray
    sem: np.ndarray
    runs: list = field(default_factory=list)

    @property
    def n_runs(self):
        return len(self.runs)


def ensemble(runs, quantity):
    """quantity(run) of every run on the strains all of them cover, with mean and SE."""
    grid, stacked = on_common_grid([(r.column("gamma"), quantity(r)) for r in runs])
    mean, sem = mean_and_sem(stacked)
    return EnsembleCurve(grid, stacked, mean, sem, list(runs))


def block_edges(gamma_end, width):
    """Edges 0, width, 2 width, ... covering [0, gamma_end]."""
    n = max(1, int(math.ceil(gamma_end / width - 1e-9)))
    return np.arange(n + 1) * width


def block_average(gamma, values, width):
    """Averages over consecutive strain blocks [i w, (i+1) w) (the last one closed).

    values: (..., n) along gamma. A block counts only if it holds at least half
    as many rows as the fullest block, so a last block with one or two rows
    does not appear as a noisy point. Returns (block centres = mean strain of
    their rows, block means of shape (..., n_blocks)).
    """
    gamma = np.asarray(gamma, dtype=float)
    values = np.asarray(values, dtype=float)
    n_blocks = len(block_edges(gamma[-1], width)) - 1
    # a strain a rounding error below a block edge (0.3 vs 3 x 0.1) belongs to the upper block
    index = np.clip(np.floor(gamma / width + 1e-9).astype(np.int64), 0, n_blocks - 1)
    counts = np.bincount(index, minlength=n_blocks)
    keep = np.flatnonzero(counts >= 0.5 * counts.max())
    centres = np.array([gamma[index == b].mean() for b in keep])
    means = np.stack([values[..., index == b].mean(axis=-1) for b in keep], axis=-1)
    return centres, means


def window_mean(run, quantity, centre, width):
    """Mean of quantity(run) over the rows with |gamma - centre| <= width/2, or nan.

    nan if the run stops before the centre (less half a record interval, the
    slack of the recording grid).
    """
    gamma = run.column("gamma")
    if gamma[-1] < centre - 0.5 * run.record_interval:
        return float("nan")
    inside = np.abs(gamma - centre) <= width / 2 + 1e-9
    return float(np.mean(quantity(run)[inside])) if inside.any() else float("nan")


def stress_at(runs, centre, width=STRESS_WINDOW):
    """-Pxy averaged in a strain window, as mean and SE over the runs that reach it."""
    return estimate_over_runs([window_mean(r, shear_stress, centre, width) for r in runs])


def relative_stress_change(runs, start=STRESS_STRAINS[0], width=STRESS_WINDOW):
    """Per run (P_end - P_start) / P_start of the window-averaged -Pxy, over runs.

    P_end is the average over the run's last `width` of strain. Returns
    (Estimate, end strain of the shortest run used); runs must reach
    start + width so that the two windows do not overlap.
    """
    changes, ends = [], []
    for run in runs:
        gamma = run.column("gamma")
        if gamma[-1] < start + width:
            continue
        p_start = window_mean(run, shear_stress, start, width)
        p_end = float(np.mean(shear_stress(run)[gamma >= gamma[-1] - width]))
        changes.append((p_end - p_start) / p_start)
        ends.append(gamma[-1])
    return estimate_over_runs(changes), (min(ends) if ends else float("nan"))


# An estimate over runs has a seed-to-seed error from two runs on.
MIN_RUNS = 2


@dataclass(frozen=True)
class SlopeFit:
    """Slope of log10 y vs log10 x with its standard error."""
    slope: float
    stderr: float
    intercept: float
    n_points: int
    dof: float = None
    reduced_chi2: float = None  # of a weighted fit through more than two points

    def estimate(self):
        return Estimate(self.slope, self.stderr, self.n_points, self.dof)


def loglog_slope(x, y, yerr=None, dof=None, lack_of_fit=False):
    """Least-squares slope of log10 y against log10 x.

    With finite positive errors yerr on every y, a weighted fit (weights
    1/sigma^2, sigma = yerr / (y ln 10) the error of log10 y) whose slope
    error follows from those errors; dof is then the caller's (the runs behind
    each point). lack_of_fit: where the points scatter about the line more than
    their errors allow (reduced chi^2 > 1, more than two points), the error is
    scaled by sqrt(reduced chi^2) and its dof are the residuals', n - 2: a line
    that fits badly gets the interval its residuals give. Otherwise an ordinary
    fit with the residual error (n - 2 dof; nan with two points). Points with
    y <= 0 cannot enter a log fit and are dropped.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    yerr = None if yerr is None else np.asarray(yerr, dtype=float)
    keep = (x > 0) & (y > 0) & np.isfinite(y)
    # libm's log10 and exact sums: numpy's SIMD log and its sums' order change with memory layout (the
    # last bit of a log, the order of a few additions), so the same points could give two slopes
    lx, ly = (np.array([math.log10(v) for v in a[keep]]) for a in (x, y))
    n = lx.size
    if n < 2:
        return SlopeFit(float("nan"), float("nan"), float("nan"), int(n), dof)
    if yerr is not None and np.all(np.isfinite(yerr[keep])) and np.all(yerr[keep] > 0):
        weights = (y[keep] * math.log(10) / yerr[keep]) ** 2
        total = _sum(weights)
        xw = _sum(weights * lx) / total
        yw = _sum(weights * ly) / total
        sxx = _sum(weights * (lx - xw) ** 2)
        slope = _sum(weights * (lx - xw) * (ly - yw)) / sxx
        stderr = math.sqrt(1.0 / sxx)
        reduced = _sum(weights * (ly - yw - slope * (lx - xw)) ** 2) / (n - 2) if n > 2 else None
        if lack_of_fit and reduced is not None and reduced > 1.0:
            stderr, dof = stderr * math.sqrt(reduced), n - 2
        return SlopeFit(float(slope), float(stderr), float(yw - slope * xw), int(n), dof, reduced)
    mx, my = _sum(lx) / n, _sum(ly) / n
    dx = lx - mx
    sxx = _sum(dx * dx)
    slope = _sum(dx * (ly - my)) / sxx
    intercept = my - slope * mx
    residuals = ly - intercept - slope * lx
    stderr = math.sqrt(_sum(residuals * residuals) / (n - 2) / sxx) if n > 2 else float("nan")
    return SlopeFit(float(slope), float(stderr), float(intercept), int(n), n - 2 if n > 2 else None)


def _sum(values):
    """The exactly rounded sum (math.fsum): the same whatever the order."""
    return math.fsum(values.tolist())


def stress_vs_rate(by_rate, centre, width=STRESS_WINDOW):
    """({log_rate: Estimate of -Pxy at centre}, SlopeFit of log -Pxy vs log rate).

    Rates none of whose runs reach the centre are left out. The slope goes
    through fitted_rates(points). Its dof is the smallest number of runs behind
    a fitted point, less one, unless the points lie off the line beyond their
    errors (loglog_slope's lack_of_fit).
    """
    points = {lr: stress_at(runs, centre, width) for lr, runs in by_rate.items()}
    points = {lr: e for lr, e in points.items() if e.n > 0}
    if not points:
        return points, SlopeFit(float("nan"), float("nan"), float("nan"), 0)
    log_rates = fitted_rates(points)
    fitted = [points[lr] for lr in log_rates]
    rates = 10.0 ** np.array(log_rates)
    values = np.array([e.value for e in fitted])
    errors = np.array([e.stderr for e in fitted])
    dof = min(e.n for e in fitted) - 1
    return points, loglog_slope(rates, values, errors, dof=dof if dof >= 1 else None, lack_of_fit=True)


def fitted_rates(points):
    """The rates of stress_vs_rate's points that its slope goes through: those of MIN_RUNS runs or more
    where two rates have as many. A point of one run has no error, and beside weighted points it would
    turn the whole fit into an unweighted one; with fewer than two such rates, every point (an ordinary
    fit, its error from the residuals)."""
    with_error = [lr for lr, e in points.items() if e.n >= MIN_RUNS]
    return with_error if len(with_error) >= 2 else list(points)


def local_slopes(points):
    """[(log_rate_low, log_rate_high, Estimate)]: the log-log slope of -Pxy between neighbouring rates
    (points: stress_vs_rate's), its error from the two points' (independent) standard errors."""
    rates = sorted(points)
    out = []
    for low, high in zip(rates, rates[1:]):
        a, b = points[low], points[high]
        if a.value <= 0 or b.value <= 0:
            continue
        span = high - low
        slope = (np.log10(b.value) - np.log10(a.value)) / span
        stderr = np.hypot(a.stderr / a.value, b.stderr / b.value) / np.log(10) / span
        out.append((low, high, Estimate(float(slope), float(stderr), min(a.n, b.n), min(a.n, b.n) - 1)))
    return out


# ---------------------------------------------------------------- mean fragment size

def first_strain(gamma, condition):
    """The first strain where the boolean array condition holds (nan if it never does)."""
    hits = np.flatnonzero(condition)
    return float(np.asarray(gamma)[hits[0]]) if hits.size else float("nan")


def onset_strain(gamma, mean_k, fraction=ONSET_FRACTION):
    """First strain where <k> falls below fraction x its initial value (nan if it never does)."""
    return first_strain(gamma, np.asarray(mean_k) < fraction * mean_k[0])


def by_first_record(strain, record_interval):
    """Whether a crossing read at `strain` happened by a run's first record (at one record interval
    after the start; half a record of slack for a record that falls short of its target): it then lies
    somewhere before that record (left-censored)."""
    return bool(np.isfinite(strain) and strain <= 1.5 * record_interval)


def beta_window(gamma, mean_k, fit_start=BETA_FIT_START, plateau_tolerance=PLATEAU_TOLERANCE):
    """(start, end) of the beta fit: from fit_start to where <k> reaches its plateau.

    end = the first strain >= fit_start where ln <k> - ln <k>_final is at most
    plateau_tolerance x (ln <k>(fit_start) - ln <k>_final), i.e. where all but
    that fraction of the remaining decay is done; the last strain if <k> does
    not fall after fit_start. nan if the data stop before fit_start.
    """
    gamma, log_k = np.asarray(gamma, dtype=float), np.log(np.asarray(mean_k, dtype=float))
    after = np.flatnonzero(gamma >= fit_start)
    if after.size == 0:
        return fit_start, float("nan")
    remaining = log_k[after] - log_k[-1]
    if remaining[0] <= 0:
        return fit_start, float(gamma[-1])
    done = np.flatnonzero(remaining <= plateau_tolerance * remaining[0])
    return fit_start, float(gamma[after[done[0]]])


@dataclass
class BetaMeasurement:
    """beta of one rate: the ensemble fit, the line to draw, the window and the curve."""
    fit: object
    line: object
    window: tuple
    curve: EnsembleCurve
    onset: float
    onset_runs: Estimate

    @property
    def estimate(self):
        return Estimate(self.fit.beta, self.fit.stderr, self.fit.n_runs, self.fit.n_runs - 1)


def measure_beta(runs, fit_start=BETA_FIT_START, plateau_tolerance=PLATEAU_TOLERANCE):
    """<k>(gamma) of one rate's runs, its gamma^-beta fit and the onset of its decay."""
    curve = ensemble(runs, mean_fragment_size)
    window = beta_window(curve.gamma, curve.mean, fit_start, plateau_tolerance)
    fit = fit_beta_ensemble(curve.gamma, curve.per_run, *window)
    line = fit_beta(curve.gamma, curve.mean, *window)
    onset = onset_strain(curve.gamma, curve.mean)
    onset_runs = estimate_over_runs([onset_strain(curve.gamma, k) for k in curve.per_run])
    return BetaMeasurement(fit, line, window, curve, onset, onset_runs)


# ---------------------------------------------------------------- fragment size distribution

def snapshot_fragment_sizes(run, gamma):
    """Sizes of the fragments of the run's snapshot at gamma (from its intact bonds), or None."""
    snap = run.snapshot(gamma, keys=("radii", "bonds"))
    if snap is None:
        return None
    return fragment_stats(len(snap["radii"]), snap["bonds"]).sizes()


def distribution_strain(runs, wanted=DISTRIBUTION_STRAIN):
    """(strain, note): wanted if some run has a snapshot there, else the largest common one.

    The fallback is the largest snapshot strain every run has, so that all
    rates are compared at one strain; note says so (None when wanted is used).
    """
    if any(r.nearest_snapshot_strain(wanted) is not None for r in runs):
        return wanted, None
    common = set.intersection(*(set(r.snapshot_strains()) for r in runs)) if runs else set()
    if not common:
        return None, f"no snapshot at gamma = {wanted:g} and none common to all runs"
    strain = max(common)
    return strain, f"no run reached gamma = {wanted:g}: shown at gamma = {strain:g}, the largest snapshot strain common to the runs"


@dataclass
class AlphaMeasurement:
    """P(k) of one rate at one strain: pooled log-binned pdf and the bootstrap MLE exponent."""
    strain: float
    runs: list
    sizes_per_run: list
    pdf: object
    exponent: object
    k_min: int = K_MIN
    k_max: int = K_MAX

    @property
    def n_runs(self):
        return len(self.runs)

    def interval(self, level=LEVEL):
        """The union of the run-bootstrap percentile interval and the asymptotic (Fisher) one.

        The bootstrap over runs sees run-to-run scatter but, with a handful of
        runs, has only a few distinct resamples and comes out too narrow; the
        Fisher interval alpha -/+ z se sees the finite number of fragments.
        Taking the wider of the two on each side is the honest choice.
        """
        e = self.exponent
        if not np.isfinite(e.alpha) or e.n_samples == 0:
            return (float("nan"), float("nan"))
        z = stats.norm.ppf(0.5 + level / 2)
        se = exponent_standard_error(e.alpha, self.k_min, self.k_max, e.n_samples)
        low, high = e.alpha - z * se, e.alpha + z * se
        if e.n_runs > 1:
            low, high = min(low, e.low), max(high, e.high)
        return (float(low), float(high))


def measure_alpha(runs, strain, k_min=K_MIN, k_max=K_MAX, n_boot=N_BOOTSTRAP,
                  bins_per_decade=BINS_PER_DECADE):
    """P(k) of the rate's runs that have a snapshot at strain, or None if none has."""
    with_snapshot, sizes = sizes_at_strain(runs, strain)
    if not with_snapshot:
        return None
    return alpha_from_sizes(with_snapshot, sizes, strain, k_min, k_max, n_boot, bins_per_decade)


def sizes_at_strain(runs, strain):
    """(runs that have a snapshot at strain, their fragment sizes), in the runs' order."""
    with_snapshot, sizes = [], []
    for run in runs:
        s = snapshot_fragment_sizes(run, strain)
        if s is not None:
            with_snapshot.append(run)
            sizes.append(s)
    return with_snapshot, sizes


def alpha_from_sizes(runs, sizes, strain, k_min=K_MIN, k_max=K_MAX, n_boot=N_BOOTSTRAP,
                     bins_per_decade=BINS_PER_DECADE):
    """The AlphaMeasurement of fragment sizes already read (one array per run)."""
    pooled = pooled_sizes(sizes)
    pdf = log_binned_pdf(pooled, bins_per_decade)
    exponent = bootstrap_exponent(sizes, k_min, k_max, n_boot=n_boot, level=LEVEL)
    return AlphaMeasurement(strain, list(runs), sizes, pdf, exponent, k_min, k_max)


def field_rate(by_rate, wanted=FIELD_RATE):
    """The study's log rate closest to the wanted one."""
    return min(by_rate, key=lambda lr: abs(lr - wanted))


# ---------------------------------------------------------------- like-for-like readings
#
# Readings that mean the same whatever the number of clusters in the scene, so
# that a small scene can be set beside the paper's: <k>/<k>(0) and the fraction
# of bonds broken at fixed strains; an onset from the broken bonds; onsets of
# runs that never cross kept as censored values; alpha with a chosen lower cut
# beside other methods; beta over each curve's own transient and over the
# paper's window.

def k_ratio(run):
    """<k>/<k>(0): the mean fragment size relative to the run's first row."""
    k = mean_fragment_size(run)
    return k / k[0]


def broken_fraction(run):
    """The fraction of the bonds of the first row broken since: 1 - intact_bonds / intact_bonds(0)."""
    intact = run.column("intact_bonds")
    return 1.0 - intact / intact[0]


def at_strain(run, quantity, strain):
    """quantity(run) interpolated at strain (nan if the run stops before it)."""
    gamma = run.column("gamma")
    if gamma[-1] < strain - 1e-9 * max(1.0, strain):
        return float("nan")
    return float(np.interp(strain, gamma, quantity(run)))


def readings_at_strains(runs, quantity, strains=FIXED_STRAINS):
    """{strain: Estimate over the runs that reach it} of quantity(run) at each strain."""
    return {s: estimate_over_runs([at_strain(r, quantity, s) for r in runs]) for s in strains}


def broken_onset_strain(gamma, broken, fraction=ONSET_BROKEN_FRACTION):
    """First strain where the fraction of bonds broken exceeds fraction (nan if it never does)."""
    return first_strain(gamma, np.asarray(broken) > fraction)


def kaplan_meier_median(values, censored):
    """(median, reached) of the Kaplan-Meier estimate from values, some of them censored.

    A censored value v means "the event comes after v"; at a tie the events
    come first. The median is the first event value at which the survival
    S drops to 0.5 or below; if it never does, (largest value, False): the
    median is beyond it. (nan, False) with no value.
    """
    values, censored = np.asarray(values, dtype=float), np.asarray(censored, dtype=bool)
    if values.size == 0:
        return float("nan"), False
    survival = 1.0
    for v in np.unique(values[~censored]):
        at_risk = np.count_nonzero(values >= v)
        survival *= 1.0 - np.count_nonzero((values == v) & ~censored) / at_risk
        if survival <= 0.5 + 1e-12:
            return float(v), True
    return float(values.max()), False


@dataclass(frozen=True)
class CensoredOnsets:
    """Per-run onset strains, a run that never crossed kept as '>= its last strain'.

    values: the onset of each run, or its last strain when censored.
    """
    values: np.ndarray
    censored: np.ndarray

    @property
    def n_runs(self):
        return int(self.values.size)

    @property
    def n_fell(self):
        return int(np.count_nonzero(~self.censored))

    @property
    def fallen(self):
        """Mean and SE over the runs that crossed."""
        return estimate_over_runs(self.values[~self.censored])

    @property
    def bound(self):
        """Mean and SE over every run, a censored one at its last strain.

        With no run censored this is the mean onset; otherwise a lower bound of it.
        """
        return estimate_over_runs(self.values)

    @property
    def median(self):
        """(Kaplan-Meier median, reached); not reached: the median is beyond the value."""
        return kaplan_meier_median(self.values, self.censored)

    def interval(self, level=LEVEL):
        """The interval of the mean onset: bound's, open above (to inf) if any run is censored."""
        low, high = self.bound.interval(level)
        return (low, high) if self.n_fell == self.n_runs else (low, math.inf)


def censored_onsets(runs, onset):
    """CensoredOnsets of onset(run) (a strain, or nan if it never crosses) over the runs."""
    values, censored = [], []
    for run in runs:
        g = onset(run)
        censored.append(not np.isfinite(g))
        values.append(run.gamma_end if censored[-1] else g)
    return CensoredOnsets(np.array(values, dtype=float), np.array(censored, dtype=bool))


def broken_onsets(runs, fraction=ONSET_BROKEN_FRACTION):
    """The cluster-count-free onset (bonds broken > fraction) of each run, censored."""
    return censored_onsets(runs, lambda r: broken_onset_strain(r.column("gamma"), broken_fraction(r), fraction))


def k_onsets(runs, fraction=ONSET_FRACTION):
    """The paper's 10 % reading (<k> below fraction x <k>(0)) of each run, censored."""
    return censored_onsets(runs, lambda r: onset_strain(r.column("gamma"), mean_fragment_size(r), fraction))


@dataclass
class BetaReadings:
    """beta of one rate over its own transient and over the paper's window (ensemble fits)."""
    curve: EnsembleCurve
    broken: EnsembleCurve
    transient_window: tuple
    transient: object
    paper_window: tuple
    paper: object

    @staticmethod
    def estimate_of(fit):
        return Estimate(fit.beta, fit.stderr, fit.n_runs, fit.n_runs - 1)


def transient_window(gamma, mean_k, broken, fraction=ONSET_BROKEN_FRACTION,
                     plateau_tolerance=PLATEAU_TOLERANCE):
    """(start, end) of a curve's own transient: from its broken-bond onset to its plateau.

    start: the first strain where the fraction of bonds broken exceeds
    fraction; end: where ln <k> has done all but plateau_tolerance of its
    decay from start to the last strain (beta_window's rule). (nan, nan) if
    the curve never crosses.
    """
    start = broken_onset_strain(gamma, broken, fraction)
    if not np.isfinite(start):
        return float("nan"), float("nan")
    return beta_window(gamma, mean_k, start, plateau_tolerance)


def measure_beta_readings(runs, paper_window, fraction=ONSET_BROKEN_FRACTION,
                          plateau_tolerance=PLATEAU_TOLERANCE):
    """beta = -d ln<k> / d ln gamma fitted over the transient window and over paper_window.

    The paper's window is cut to the strains the runs cover (see the window
    returned). Each fit is fit_beta_ensemble: beta of the mean curve, SE
    from the scatter of the per-run betas over the same window.
    """
    curve = ensemble(runs, mean_fragment_size)
    broken = ensemble(runs, broken_fraction)
    own = transient_window(curve.gamma, curve.mean, broken.mean, fraction, plateau_tolerance)
    paper = (paper_window[0], min(paper_window[1], float(curve.gamma[-1])))
    fits = [fit_beta_ensemble(curve.gamma, curve.per_run, *w) for w in (own, paper)]
    return BetaReadings(curve, broken, own, fits[0], paper, fits[1])


@dataclass
class AlphaMethods:
    """alpha of one rate at one strain by three methods, and the spread between them.

    fixed: the MLE with the figures' fixed lower cut (K_MIN); ks: the MLE
    with k_min chosen by Kolmogorov-Smirnov (scan: alpha and D for every
    candidate); least_squares: minus the slope of an ordinary least-squares
    line through the log-binned P(k) over k_min_ls..k_max.
    """
    fixed: AlphaMeasurement
    scan: object
    ks: AlphaMeasurement
    least_squares: SlopeFit

    @property
    def ls_estimate(self):
        s = self.least_squares
        return Estimate(-s.slope, s.stderr, s.n_points, s.dof)

    def methods(self, level=LEVEL):
        """{name: (alpha, interval)} of the methods (ks absent with no usable cut or when it is the fixed one)."""
        found = {"MLE, k_min = %d" % self.fixed.k_min: (self.fixed.exponent.alpha, self.fixed.interval(level))}
        if self.ks is not None and self.ks.k_min != self.fixed.k_min:
            found["MLE, KS k_min = %d" % self.ks.k_min] = (self.ks.exponent.alpha, self.ks.interval(level))
        found["log-binned LS"] = (self.ls_estimate.value, self.ls_estimate.interval(level))
        return found

    @property
    def value(self):
        """The KS-chosen MLE (the fixed-cut one if no cut is usable)."""
        return (self.ks or self.fixed).exponent.alpha

    def spread(self):
        """(smallest, largest) alpha of the methods."""
        values = [v for v, _ in self.methods().values() if np.isfinite(v)]
        return (min(values), max(values)) if values else (float("nan"), float("nan"))

    def interval(self, level=LEVEL):
        """The union of the methods' intervals: a verdict on it takes the spread of methods into account.

        A method without an interval (nan) widens it to (-inf, inf) on that side rather than being ignored.
        """
        intervals = [i for _, i in self.methods(level).values()]
        lows, highs = [i[0] for i in intervals], [i[1] for i in intervals]
        low = -math.inf if any(not np.isfinite(v) for v in lows) else min(lows)
        high = math.inf if any(not np.isfinite(v) for v in highs) else max(highs)
        return (float(low), float(high))


def log_binned_slope(sizes, k_min=K_MIN, k_max=K_MAX, bins_per_decade=BINS_PER_DECADE):
    """Ordinary least-squares slope of log P(k) against log k over the non-empty log bins of k_min..k_max."""
    pdf = log_binned_pdf(pooled_sizes(sizes), bins_per_decade, k_min, k_max)
    keep = pdf.counts > 0
    return loglog_slope(pdf.centres[keep], pdf.pdf[keep])


def measure_alpha_methods(runs, strain, k_max=K_MAX, n_boot=N_BOOTSTRAP, candidates=None,
                          min_samples=KS_MIN_SAMPLES, bins_per_decade=BINS_PER_DECADE):
    """AlphaMethods of the rate's runs with a snapshot at strain, or None if none has."""
    with_snapshot, sizes = sizes_at_strain(runs, strain)
    if not with_snapshot:
        return None
    fixed = alpha_from_sizes(with_snapshot, sizes, strain, K_MIN, k_max, n_boot, bins_per_decade)
    scan = scan_k_min(pooled_sizes(sizes), k_max, candidates, min_samples)
    ks = (alpha_from_sizes(with_snapshot, sizes, strain, scan.chosen, k_max, n_boot, bins_per_decade)
          if scan.chosen else None)
    return AlphaMethods(fixed, scan, ks, log_binned_slope(sizes, K_MIN, k_max, bins_per_decade))
