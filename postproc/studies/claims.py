"""The paper's claims (postproc.paper) checked against a study of shear rates (demo, ensemble, lite, paper).

compute_claims(study) gives one Claim per claim and rate: our value, its
interval and the verdict of postproc.paper.VERDICT_RULE. Every number comes
from postproc.estimates with the figures' default parameters.
"""
import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from materials import params
from postproc import estimates
from postproc.accuracy import MIN_RUNS
from postproc.estimates import LEVEL_TEXT
from postproc.runs import group_by_rate
from postproc.paper import DISAGREES, NOT_MEASURED, PAPER, TOLERANCES, Claim, verdict
from postproc.text import fmt, fmt_interval, fmt_range, rate_text, runs_text, table


def claim_initial_size(study):
    """<k> of the first row, one value per scene (runs of one scene share their gamma = 0 state)."""
    rows = []
    paper = PAPER["initial_size"]
    paper_per_cluster = paper["disks"] / paper["clusters"]
    for preset in sorted({r.preset for r in study.used}):
        runs = [r for r in study.used if r.preset == preset]
        per_scene = {}
        for r in runs:
            per_scene.setdefault(r.scene, float(r.column("mean_fragment_size")[0]))
        estimate = estimates.estimate_over_runs(list(per_scene.values()))
        per_cluster = np.mean([r.n_disks / r.n_clusters for r in runs if r.n_disks])
        # the paper's value scaled to our clusters: its 500 is 2/3 of its 750 disks per cluster
        expected = paper["value"] * per_cluster / paper_per_cluster
        tol = TOLERANCES["approximately"]
        allowed = (expected * (1 - tol), expected * (1 + tol))
        interval = estimate.interval()
        rows.append(Claim(
            "initial_size", "initial mean fragment size <k>(0)",
            f"~ {fmt(paper['value'])} with {fmt(paper_per_cluster)} disks per cluster; scaled to our "
            f"{fmt(per_cluster)} disks per cluster: {fmt_range(allowed)}",
            allowed, estimate.value, interval,
            f"{fmt(estimate.value, 4)} ± {fmt(estimate.stderr, 2)} (SE over {estimate.n} scenes), "
            f"{fmt_interval(interval, 4)}; ratio to disks per cluster "
            f"{fmt(estimate.value / per_cluster)} (paper {fmt(paper['value'] / paper_per_cluster)}); "
            f"scene {preset}: our cluster sizes set this value",
            runs_text(runs), verdict(estimate.value, interval, allowed)))
    return rows


def onset_allowed():
    """(the paper's onset, its allowed range 'near' it, the text of the paper column)."""
    paper = PAPER["onset"]
    factor = TOLERANCES["near_factor"]
    allowed = (paper["value"] / factor, paper["value"] * factor)
    return paper, allowed, f"{fmt(paper['value'])}; near = {fmt_range(allowed)}"


def claim_onset(study, measurements):
    rows = []
    paper, allowed, paper_text = onset_allowed()
    for log_rate, m in measurements.items():
        e = m.onset_runs
        interval = e.interval()
        end = float(m.curve.gamma[-1])
        first = first_row_crossing(m)
        if first is not None:  # left-censored: every run crossed somewhere before its first record
            e, interval = estimates.Estimate(first, 0.0, e.n, e.dof), (0.0, first)
        # how far <k> has fallen where the paper sees it start: the 10 % criterion alone
        # fires on one chipped disk when a scene has few clusters (each is a fragment of size 1)
        at_paper = estimates.estimate_over_runs([np.interp(paper["value"], m.curve.gamma, k) / k[0]
                                              for k in m.curve.per_run] if end >= paper["value"] else [])
        context = (f"; at gamma = {fmt(paper['value'])} <k>/<k>(0) = {fmt(at_paper.value)} ± "
                   f"{fmt(at_paper.stderr, 2)}" if at_paper.n else "")
        v = verdict(e.value, interval, allowed)
        if not np.isfinite(m.onset):
            # never fell by 10 %: too early to say, unless the data already pass the allowed range
            v = DISAGREES if end > allowed[1] else NOT_MEASURED
        never = int(m.curve.n_runs - e.n)
        per_run = (f"every run by its first record, gamma <= {fmt(first)} (left-censored)" if first is not None
                   else f"per run {fmt(e.value)} ± {fmt(e.stderr, 2)}, {fmt_interval(interval)}")
        rows.append(Claim(
            "onset", f"<k> starts to fall near gamma ~ {fmt(paper['value'])} ({rate_text(log_rate)})",
            paper_text, allowed, e.value, interval,
            f"ensemble <k> below {fmt(estimates.ONSET_FRACTION * 100)} % of <k>(0) from gamma = {fmt(m.onset)}; "
            f"{per_run}" + context + (f"; {never} run(s) never fell by that much up to gamma = {fmt(end)}" if never else ""),
            runs_text(m.curve.runs), v, log_rate, left_censored=first is not None))
    return rows


def first_row_crossing(measurement):
    """The strain of the first record after the start where every run's <k> is already below the onset
    fraction there (the crossing lies before it: left-censored), else None."""
    gamma = measurement.curve.gamma
    if len(gamma) < 2 or len(measurement.curve.per_run) == 0:
        return None
    onsets = [estimates.onset_strain(gamma, k) for k in measurement.curve.per_run]
    first = float(gamma[1])
    return first if all(estimates.by_first_record(v, first) for v in onsets) else None


def claim_beta(study, measurements):
    rows = []
    paper = PAPER["beta"]
    for log_rate, m in measurements.items():
        e = m.estimate
        interval = e.interval()
        rows.append(Claim(
            "beta", f"<k> ~ gamma^-beta in the transient ({rate_text(log_rate)})",
            fmt_range(paper["range"]), paper["range"], e.value, interval,
            f"beta = {fmt(e.value)} ± {fmt(e.stderr, 2)} (SE over {e.n} runs), {fmt_interval(interval)}; "
            f"fit over gamma {fmt(m.window[0])}..{fmt(m.window[1])}",
            runs_text(m.curve.runs), verdict(e.value, interval, paper["range"]), log_rate))
    return rows


def alpha_allowed(log_rate):
    """(allowed range, its text) of the paper's alpha claim at a rate: steeper when fast, else ~11/6."""
    paper = PAPER["alpha"]
    if log_rate >= paper["fast_log_rate"] - 1e-9:
        allowed = (paper["value"], math.inf)
        return allowed, f"steeper than 11/6 at gamma_dot* >~ 10^{fmt(paper['fast_log_rate'])}: {fmt_range(allowed)}"
    tol = TOLERANCES["well_fitted"]
    allowed = (paper["value"] - tol, paper["value"] + tol)
    return allowed, f"11/6 = {fmt(paper['value'])} at intermediate rates: {fmt_range(allowed)}"


def claim_alpha(study, readings):
    """alpha by the MLE with the figures' fixed k_min (readings.alpha[rate].fixed)."""
    rows = []
    paper = PAPER["alpha"]
    strain, note = estimates.distribution_strain(study.used, paper["strain"])
    for log_rate, runs in study.by_rate.items():
        allowed, paper_text = alpha_allowed(log_rate)
        methods = readings.alpha[log_rate]
        m = None if methods is None else methods.fixed
        # one name whether or not the rate has the snapshot, so that studies' tables line the rows up
        name = f"P(k) ~ k^-alpha for k <~ 100 at gamma = {fmt(paper['strain'])} ({rate_text(log_rate)})"
        if m is None:
            rows.append(Claim("alpha", name, paper_text, allowed, math.nan, (math.nan, math.nan),
                              f"no snapshot at gamma = {fmt(paper['strain'])}", runs_text(runs),
                              NOT_MEASURED, log_rate, paper["strain"]))
            continue
        b = m.exponent
        interval = m.interval()
        v = verdict(b.alpha, interval, allowed)
        if strain != paper["strain"]:
            v = NOT_MEASURED + f" (gamma = {fmt(paper['strain'])} not reached)"
        rows.append(Claim(
            "alpha", name,
            paper_text, allowed, b.alpha, interval,
            f"alpha = {fmt(b.alpha)}, {fmt_interval(interval)} (MLE, k in {estimates.K_MIN}..{paper['k_max']}, "
            f"{b.n_samples} fragments; run bootstrap alone {fmt_interval((b.low, b.high))}) at gamma = {fmt(strain)}",
            runs_text(m.runs), v, log_rate, paper["strain"]))
    return rows, note


def claim_stress_strain(study):
    rows = []
    start = PAPER["stress_rate"]["strains"][0]
    tol = TOLERANCES["almost"]
    allowed = (-tol, tol)
    for log_rate, runs in study.by_rate.items():
        e, end = estimates.relative_stress_change(runs, start, estimates.STRESS_WINDOW)
        interval = e.interval()
        rows.append(Claim(
            "stress_strain", f"global -Pxy almost independent of gamma ({rate_text(log_rate)})",
            f"relative change {fmt_range(allowed)}", allowed, e.value, interval,
            f"with P = -Pxy: (P(end) - P({fmt(start)})) / P({fmt(start)}) = {fmt(e.value)} ± {fmt(e.stderr, 2)} "
            f"(SE over {e.n} runs), {fmt_interval(interval)}; windows of {fmt(estimates.STRESS_WINDOW)} in gamma, "
            f"end = gamma {fmt(end)}",
            runs_text(runs), verdict(e.value, interval, allowed) if e.n else NOT_MEASURED, log_rate))
    return rows


def stress_rate_rates(by_rate, strain):
    """(the rates a stress-rate claim at `strain` is read over, the rest, the text naming the range): every
    rate at the small strain; at the larger one the paper's slow rates only."""
    paper = PAPER["stress_rate"]
    if strain <= paper["strains"][0]:
        return by_rate, {}, ""
    slowest = paper["large_strain_max_log_rate"]
    slow = {lr: rs for lr, rs in by_rate.items() if lr <= slowest + 1e-9}
    return slow, {lr: rs for lr, rs in by_rate.items() if lr not in slow}, f", gamma_dot* <= {rate_text(slowest)}"


def claim_stress_rate(study, strains=None):
    rows = []
    paper = PAPER["stress_rate"]
    limit = TOLERANCES["much_weaker"] * paper["value"]
    allowed = (-limit, limit)
    for strain in paper["strains"] if strains is None else strains:
        read, rest, range_text = stress_rate_rates(study.by_rate, strain)
        points, fit = estimates.stress_vs_rate(read, strain, estimates.STRESS_WINDOW)
        e = fit.estimate()
        interval = e.interval()
        used = [r for lr in points for r in read[lr]
                if np.isfinite(estimates.window_mean(r, estimates.shear_stress, strain, estimates.STRESS_WINDOW))]
        if len(points) < 2:
            where = f" at {range_text[2:]}" if range_text else ""
            v = NOT_MEASURED + (f" (no run{where} reaches gamma = {fmt(strain)})" if not points else
                                f" (one rate{where})")
            # math.nan, one object: two readings of the same row compare equal
            e, interval = estimates.Estimate(math.nan, math.nan, e.n, e.dof), (math.nan, math.nan)
        else:
            v = verdict(e.value, interval, allowed)
        values = ", ".join(f"{rate_text(lr)}: {fmt(p.value)} ± {fmt(p.stderr, 2)}" for lr, p in points.items())
        fit_note = "" if fit.reduced_chi2 is None else (
            f"; reduced chi^2 {fmt(fit.reduced_chi2)}" + (" (the error scaled by its root, the residuals' dof)"
                                                          if fit.reduced_chi2 > 1 else ""))
        rows.append(Claim(
            "stress_rate", f"rate dependence of -Pxy much weaker than Bagnold (gamma = {fmt(strain)}{range_text})",
            f"Bagnold slope {fmt(paper['value'])}; much weaker: {fmt_range(allowed)}", allowed, e.value, interval,
            f"log-log slope {fmt(e.value)} ± {fmt(e.stderr, 2)}, {fmt_interval(interval)} over "
            f"{rates_fitted_text(points)}{fit_note}; -Pxy/kn: {values or 'none'}{local_slopes_text(points, limit)}"
            f"{faster_text(rest, strain)}",
            runs_text(used) or "-", v, strain=strain))
    return rows


def rates_fitted_text(points):
    """'4 rates (10^-4.5: one run, not fitted)': the rates the slope goes through (estimates.fitted_rates)."""
    fitted = estimates.fitted_rates(points)
    left = [rate_text(lr) for lr in points if lr not in fitted]
    return f"{len(fitted)} rates" + (f" ({', '.join(left)}: one run, not fitted)" if left else "")


def faster_text(rest, strain):
    """Beside a slow-rate claim: the faster rates' -Pxy at the same strain and their slope."""
    points, fit = estimates.stress_vs_rate(rest, strain, estimates.STRESS_WINDOW)
    if not points:
        return ""
    values = ", ".join(f"{rate_text(lr)}: {fmt(p.value)} ± {fmt(p.stderr, 2)}" for lr, p in points.items())
    slope = (f"; their slope {fmt(fit.estimate().value)} ± {fmt(fit.estimate().stderr, 2)}"
             if len(points) > 1 else "")
    return f". Beside it, the faster rates (not the claim's): {values}{slope}"


def local_slopes_text(points, limit):
    """The slopes between neighbouring rates, and the first pair steeper than the much-weaker limit."""
    slopes = estimates.local_slopes(points)
    if len(slopes) < 2:
        return ""
    text = "; ".join(f"{rate_text(low)}..{rate_text(high)} {fmt(e.value)} ± {fmt(e.stderr, 2)}"
                     for low, high, e in slopes)
    steep = next(((low, high) for low, high, e in slopes if e.interval()[0] > limit), None)
    where = (f"steeper than {fmt(limit)} (towards Bagnold's {fmt(PAPER['stress_rate']['value'])}) from "
             f"{rate_text(steep[0])} to {rate_text(steep[1])}" if steep else
             f"no local slope is steeper than {fmt(limit)} beyond its interval")
    return f"; local slopes: {text}; {where}"


def claim_kinetic(study):
    """Per rate: <-Pxy kinetic> / <-Pxy collisional> over gamma >= 0.5 (the stress claims' start) to the
    run's end, per run; mean and Student-t interval over runs."""
    rows = []
    start = PAPER["stress_rate"]["strains"][0]
    allowed = (0.0, TOLERANCES["much_smaller"])

    def ratio(run):
        gamma = run.column("gamma")
        window = gamma >= start - 1e-9
        if not window.any():
            return float("nan")
        kinetic = np.mean(run.column("Pxy_kinetic")[window])
        return float(kinetic / (np.mean(run.column("Pxy")[window]) - kinetic))

    for log_rate, runs in study.by_rate.items():
        e = estimates.estimate_over_runs([ratio(r) for r in runs])
        interval = e.interval() if e.n else (math.nan, math.nan)
        if not e.n:  # math.nan, one object: two readings of the same row compare equal
            e = estimates.Estimate(math.nan, math.nan, 0, None)
        rows.append(Claim(
            "kinetic", f"kinetic stress much smaller than the collisional ({rate_text(log_rate)})",
            f"kinetic / collisional -Pxy {fmt_range(allowed)}", allowed, e.value, interval,
            f"<Pxy kinetic> / <Pxy - Pxy kinetic> over gamma >= {fmt(start)}: {fmt(e.value)} ± {fmt(e.stderr, 2)} "
            f"(SE over {e.n} runs), {fmt_interval(interval)}",
            runs_text(runs), verdict(e.value, interval, allowed) if e.n else NOT_MEASURED, log_rate))
    return rows


def small_cluster(run):
    """The disks of the scene's smaller cluster: its recorded spec's N_small, else its preset's (None for
    a scene of neither, e.g. a synthetic study's)."""
    spec = run.info.get("physics", {}).get("scene", {}).get("spec") or {}
    return spec.get("N_small") or params.read_toml(params.SCENE_PRESETS).get(run.preset, {}).get("N_small")


def claim_fig2(study):
    """Fig. 2: large particles remain at 10^-4, almost all are broken at 10^-3. Read as the largest
    fragment at gamma = PAPER['fig2']['strain'] in units of the scene's small cluster, per run."""
    rows = []
    paper = PAPER["fig2"]
    strain = paper["strain"]
    cut = TOLERANCES["broken"]
    cases = ((paper["large_log_rate"], (cut, math.inf), "large fragments remain",
              f"largest fragment >= {fmt(cut)} of a small cluster"),
             (paper["broken_log_rate"], (0.0, cut), "almost all macroscopic particles broken",
              f"largest fragment < {fmt(cut)} of a small cluster"))
    for log_rate, allowed, words, paper_text in cases:
        runs = next((rs for lr, rs in study.by_rate.items() if abs(lr - log_rate) < 1e-9), [])
        sized = [(r, small_cluster(r)) for r in runs]
        runs = [r for r, n in sized if n]
        values = [np.interp(strain, r.column("gamma"), r.column("largest_fragment")) / n
                  for r, n in sized if n and r.column("gamma")[-1] >= strain - 0.5 * r.record_interval]
        e = estimates.estimate_over_runs(values)
        interval = e.interval()
        if not values:  # math.nan, one object: two readings of the same row compare equal
            e, interval = estimates.Estimate(math.nan, math.nan, 0, None), (math.nan, math.nan)
        if not runs:
            v, ours = NOT_MEASURED + f" (no run at {rate_text(log_rate)})", "no run"
        elif not values:
            v, ours = NOT_MEASURED + f" (gamma = {fmt(strain)} not reached)", "not reached"
        else:
            v = verdict(e.value, interval, allowed)
            ours = (f"largest fragment at gamma = {fmt(strain)} over the small cluster's {next(n for _, n in sized if n)} "
                    f"disks: {fmt(e.value)} ± {fmt(e.stderr, 2)} (SE over {e.n} runs), {fmt_interval(interval)}")
        rows.append(Claim("fig2", f"Fig. 2: {words} ({rate_text(log_rate)}, gamma = {fmt(strain)})", paper_text,
                          allowed, e.value, interval, ours, runs_text(runs) if runs else "-", v, log_rate,
                          strain=strain))
    return rows


# ---------------------------------------------------------------- like-for-like readings

@dataclass
class Readings:
    """The like-for-like readings of a study of rates, per rate (see estimates, like-for-like)."""
    k_ratio: dict
    broken: dict
    broken_onsets: dict
    k_onsets: dict
    beta: dict
    alpha: dict
    alpha_strain: float
    figures_beta: dict


def compute_readings(study, n_boot=estimates.N_BOOTSTRAP):
    """Readings of every rate: fixed strains, both onsets (censored), beta windows, alpha methods."""
    by_rate = study.by_rate
    strain, _ = estimates.distribution_strain(study.used, PAPER["alpha"]["strain"])
    return Readings(
        k_ratio={lr: estimates.readings_at_strains(runs, estimates.k_ratio) for lr, runs in by_rate.items()},
        broken={lr: estimates.readings_at_strains(runs, estimates.broken_fraction) for lr, runs in by_rate.items()},
        broken_onsets={lr: estimates.broken_onsets(runs) for lr, runs in by_rate.items()},
        k_onsets={lr: estimates.k_onsets(runs) for lr, runs in by_rate.items()},
        beta={lr: estimates.measure_beta_readings(runs, PAPER["beta"]["window"]) for lr, runs in by_rate.items()},
        alpha={lr: (None if strain is None else
                    estimates.measure_alpha_methods(runs, strain, PAPER["alpha"]["k_max"], n_boot))
               for lr, runs in by_rate.items()},
        alpha_strain=strain,
        figures_beta={lr: estimates.measure_beta(runs) for lr, runs in by_rate.items()})


def onset_text(onsets):
    """'2 of 3 runs fell: mean 0.5 ± 0.1 over them, Kaplan-Meier median 0.6; 1 run >= 2'."""
    text = f"{onsets.n_fell} of {onsets.n_runs} runs fell"
    if onsets.n_fell:
        f = onsets.fallen
        text += f": mean {fmt(f.value)} ± {fmt(f.stderr, 2)} over them"
    median, reached = onsets.median
    text += f", Kaplan-Meier median {'' if reached else '>= '}{fmt(median)}"
    bounds = onsets.values[onsets.censored]
    if bounds.size:
        text += f"; {bounds.size} run(s) never fell: >= the last strain reached ({', '.join(fmt(b) for b in bounds)})"
    return text


def claim_onset_like_for_like(study, readings):
    rows = []
    paper, allowed, paper_text = onset_allowed()
    f = estimates.ONSET_BROKEN_FRACTION
    for log_rate, onsets in readings.broken_onsets.items():
        e = onsets.bound
        interval = onsets.interval()
        rows.append(Claim(
            "onset_broken", f"like-for-like: bonds start to break near gamma ~ {fmt(paper['value'])} "
                            f"({rate_text(log_rate)})",
            paper_text, allowed, e.value, interval,
            f"bonds broken > {fmt(100 * f)} %: {onset_text(onsets)}; mean over all runs "
            f"{'>= ' if onsets.n_fell < onsets.n_runs else ''}{fmt(e.value)}, {fmt_interval(interval)}. "
            f"Beside it, the paper's 10 % <k> reading: {onset_text(readings.k_onsets[log_rate])}",
            runs_text(study.by_rate[log_rate]), verdict(e.value, interval, allowed), log_rate))
    return rows


def claim_beta_like_for_like(study, readings):
    rows = []
    allowed = PAPER["beta"]["range"]
    for log_rate, b in readings.beta.items():
        for key, name, window, fit in (("beta_transient", "over its own transient", b.transient_window, b.transient),
                                       ("beta_paper_window", "over the paper's window", b.paper_window, b.paper)):
            e = b.estimate_of(fit)
            interval = e.interval()
            rows.append(Claim(
                key, f"like-for-like: <k> ~ gamma^-beta {name} ({rate_text(log_rate)})",
                fmt_range(allowed), allowed, e.value, interval,
                f"beta = {fmt(e.value)} ± {fmt(e.stderr, 2)} (SE over {e.n} runs), {fmt_interval(interval)}; "
                f"gamma {fmt(window[0])}..{fmt(window[1])}",
                runs_text(b.curve.runs), verdict(e.value, interval, allowed), log_rate))
    return rows


def claim_alpha_like_for_like(study, readings):
    rows = []
    paper = PAPER["alpha"]
    for log_rate, m in readings.alpha.items():
        allowed, paper_text = alpha_allowed(log_rate)
        claim = f"like-for-like: P(k) ~ k^-alpha for k <~ 100, methods' spread ({rate_text(log_rate)})"
        if m is None:
            rows.append(Claim("alpha_methods", claim, paper_text, allowed, math.nan, (math.nan, math.nan),
                              "no snapshot", runs_text(study.by_rate[log_rate]), NOT_MEASURED, log_rate,
                              paper["strain"]))
            continue
        interval = m.interval()
        v = verdict(m.value, interval, allowed)
        if readings.alpha_strain != paper["strain"]:
            v = NOT_MEASURED + f" (gamma = {fmt(paper['strain'])} not reached)"
        scan = m.scan
        methods = "; ".join(f"{name}: {fmt(a)} {fmt_interval(i)}" for name, (a, i) in m.methods().items())
        rows.append(Claim(
            "alpha_methods", claim, paper_text, allowed, m.value, interval,
            f"alpha = {fmt(m.value)} (MLE on k >= {scan.chosen}, the k_min of least KS distance "
            f"D = {fmt(scan.distance_chosen, 2)}, {scan.n_chosen} fragments); {methods}; spread "
            f"{fmt_interval(m.spread())}; union of the intervals {fmt_interval(interval)} at gamma = "
            f"{fmt(readings.alpha_strain)}",
            runs_text(m.fixed.runs), v, log_rate, paper["strain"]))
    return rows


# ---------------------------------------------------------------- one time step per claim

WHOLE_RUN = math.inf   # a claim read over the whole run (its end, its plateau): the furthest-reaching dt


def time_steps(runs):
    """{dt: [runs]}, smallest first."""
    out = {}
    for r in runs:
        out.setdefault(float(r.config["dt"]), []).append(r)
    return dict(sorted(out.items()))


def reach(runs):
    """The strain every run of a group has reached (half a record of slack: a last record can fall a
    fraction of a step short of its target), to 6 digits: two groups run to one target reach it equally."""
    return round(min(r.gamma_reached + 0.5 * r.record_interval for r in runs), 6)


def ensembles(by_dt):
    """{dt: runs} without the dts of fewer than MIN_RUNS runs, unless no dt has as many."""
    kept = {dt: rs for dt, rs in by_dt.items() if len(rs) >= MIN_RUNS}
    return kept or by_dt


def one_dt(runs, strain):
    """The runs of one rate cut to one time step for a claim read at `strain`: the smallest dt whose runs
    all reach it, else (and for WHOLE_RUN) the dt whose runs reach furthest, the smaller on a tie; a dt
    of one run only where no dt has more (ensembles)."""
    by_dt = ensembles(time_steps(runs))
    if len(by_dt) < 2:
        return [r for rs in by_dt.values() for r in rs]
    reaching = [dt for dt, rs in by_dt.items() if reach(rs) >= strain]
    if reaching:
        return by_dt[reaching[0]]
    return by_dt[max(by_dt, key=lambda dt: (reach(by_dt[dt]), -dt))]


class ClaimViews:
    """The study seen at one time step per rate for each strain a claim is read at, with its readings.

    A cell that ran at two time steps (a short run at a small dt beside a long one at a larger dt)
    gives each claim the smallest dt that reaches the claim's strain, never a mean over both.
    """

    def __init__(self, study, n_boot, readings=None):
        self.study, self.n_boot = study, n_boot
        self._readings = {} if readings is None else {self.key(study.used): readings}
        self._studies = {}

    @staticmethod
    def key(runs):
        return tuple(sorted(r.name for r in runs))

    def at(self, strain):
        """(the study cut to one dt per rate for `strain`, its readings)."""
        runs = [r for rs in self.study.by_rate.values() for r in one_dt(rs, strain)]
        key = self.key(runs)
        if key not in self._studies:
            self._studies[key] = (self.study if key == self.key(self.study.used) else
                                  dataclasses.replace(self.study, runs=runs, skipped=[], used=runs,
                                                      by_rate=group_by_rate(runs)))
        if key not in self._readings:
            self._readings[key] = compute_readings(self._studies[key], self.n_boot)
        return self._studies[key], self._readings[key]

    def dt_note(self, view, log_rate=None):
        """'; read 10^-3 at dt 0.05 (the cell also ran at 0.2)' for each rate (or the one named) that ran
        at several time steps, naming the one the view reads; '' where every cell ran at one."""
        notes = []
        for lr, runs in self.study.by_rate.items():
            every = time_steps(runs)
            if len(every) < 2 or (log_rate is not None and lr != log_rate):
                continue
            used = sorted({float(r.config["dt"]) for r in view.by_rate.get(lr, [])})
            others = [dt for dt in every if dt not in used]
            notes.append(f"{rate_text(lr)} at dt {', '.join(fmt(dt) for dt in used)} (the cell also ran at "
                         f"{', '.join(fmt(dt) for dt in others)})")
        return "; read " + "; ".join(notes) if notes else ""


def noted(rows, views, view):
    """The rows with the time step they read named where their cell ran at several (a row that read no
    run, '-', names none)."""
    return [dataclasses.replace(row, runs=row.runs + note)
            if row.runs != "-" and (note := views.dt_note(view, row.log_rate)) else row for row in rows]


def compute_claims(study, n_boot=estimates.N_BOOTSTRAP, readings=None):
    """All rows of the claims table, and notes (e.g. the strain P(k) was measured at).

    The paper's claims as we first read them come first, then the like-for-like
    rows (keys onset_broken, beta_transient, beta_paper_window, alpha_methods)
    from readings (compute_readings(study, n_boot) when not given). Each claim reads
    each rate at one time step (ClaimViews): the smallest that reaches its strain.
    """
    views = ClaimViews(study, n_boot, readings)
    first, _ = views.at(0.0)
    early, early_readings = views.at(PAPER["onset"]["value"])
    mid, mid_readings = views.at(PAPER["alpha"]["strain"])
    late, late_readings = views.at(WHOLE_RUN)
    alpha_rows, alpha_note = claim_alpha(mid, mid_readings)
    stress_rate = []
    for strain in PAPER["stress_rate"]["strains"]:
        view = views.at(strain)[0]
        stress_rate += noted(claim_stress_rate(view, (strain,)), views, view)
    rows = (noted(claim_initial_size(first), views, first)
            + noted(claim_onset(early, early_readings.figures_beta), views, early)
            + noted(claim_beta(late, late_readings.figures_beta), views, late)
            + noted(alpha_rows, views, mid) + noted(claim_stress_strain(late), views, late) + stress_rate
            + noted(claim_kinetic(late), views, late) + noted(claim_fig2(mid), views, mid)
            + noted(claim_onset_like_for_like(early, early_readings), views, early)
            + noted(claim_beta_like_for_like(late, late_readings), views, late)
            + noted(claim_alpha_like_for_like(mid, mid_readings), views, mid))
    return rows, [n for n in (alpha_note,) if n]


# ---------------------------------------------------------------- the report's section

# the lower cuts whose alpha the report lists (alpha(k_min) of every candidate is in AlphaMethods.scan)
K_MIN_SHOWN = (1, 2, 3, 5, 10, 20)


def estimate_cell(e, digits=3):
    """'0.5 ± 0.02 (n = 3)', or 'n/a (no run reaches it)'."""
    if e.n == 0:
        return "n/a (no run reaches it)"
    return f"{fmt(e.value, digits)} ± {fmt(e.stderr, 2)} (n = {e.n})"


def fixed_strain_rows(readings):
    rows = []
    for log_rate in readings.k_ratio:
        for name, values in (("<k>/<k>(0)", readings.k_ratio[log_rate]),
                             ("bonds broken, 1 - intact/intact(0)", readings.broken[log_rate])):
            rows.append([rate_text(log_rate), name] + [estimate_cell(e) for e in values.values()])
    return rows


def onset_rows(readings):
    rows = []
    for log_rate in readings.broken_onsets:
        for name, onsets in ((f"bonds broken > {fmt(100 * estimates.ONSET_BROKEN_FRACTION)} %",
                              readings.broken_onsets[log_rate]),
                             (f"<k> < {fmt(100 * estimates.ONSET_FRACTION)} % of <k>(0) (paper's 10 % reading)",
                              readings.k_onsets[log_rate])):
            median, reached = onsets.median
            bounds = onsets.values[onsets.censored]
            rows.append([rate_text(log_rate), name, f"{onsets.n_fell} of {onsets.n_runs}",
                         estimate_cell(onsets.fallen) if onsets.n_fell else "none fell",
                         ("" if reached else ">= ") + fmt(median),
                         ", ".join(">= " + fmt(b) for b in bounds) or "none",
                         fmt_interval(onsets.interval())])
    return rows


def alpha_rows(readings):
    rows = []
    for log_rate, m in readings.alpha.items():
        if m is None:
            rows.append([rate_text(log_rate)] + ["no snapshot"] * (len(K_MIN_SHOWN) + 4))
            continue
        scan = m.scan
        by_cut = dict(zip(scan.candidates.tolist(), zip(scan.alphas, scan.distances)))
        cells = [("not scanned" if k not in by_cut else
                  f"< {estimates.KS_MIN_SAMPLES} fragments" if not np.isfinite(by_cut[k][0]) else
                  f"{fmt(by_cut[k][0])} (D {fmt(by_cut[k][1], 2)})") for k in K_MIN_SHOWN]
        ls = m.ls_estimate
        rows.append([rate_text(log_rate)] + cells + [
            f"{scan.chosen}: {fmt(scan.alpha_chosen)} (D {fmt(scan.distance_chosen, 2)}, {scan.n_chosen} fragments)",
            f"{fmt(ls.value)} ± {fmt(ls.stderr, 2)} ({ls.n} bins)",
            fmt_interval(m.spread()), fmt_interval(m.interval())])
    return rows


def beta_rows(readings):
    rows = []
    for log_rate, b in readings.beta.items():
        figures = readings.figures_beta[log_rate]
        cells = []
        for window, e in ((figures.window, figures.estimate),
                          (b.transient_window, b.estimate_of(b.transient)),
                          (b.paper_window, b.estimate_of(b.paper))):
            cells.append(f"{fmt(e.value)} ± {fmt(e.stderr, 2)} over gamma {fmt(window[0])}..{fmt(window[1])}")
        rows.append([rate_text(log_rate)] + cells)
    return rows


def readings_section(readings):
    """The Markdown of the like-for-like readings (the tables behind the like-for-like claims)."""
    strains = [f"gamma = {fmt(s)}" for s in estimates.FIXED_STRAINS]
    f = fmt(100 * estimates.ONSET_BROKEN_FRACTION)
    window = PAPER["beta"]["window"]
    return "\n".join([
        "## Like-for-like readings",
        "",
        "Readings that do not depend on how many clusters a scene has, so that a small scene can be set beside "
        "the paper's. Mean ± SE over the runs that reach a strain (n = how many).",
        "",
        "### At fixed strains",
        "",
        table(["gamma_dot*", "quantity"] + strains, fixed_strain_rows(readings)),
        "",
        "### Onset",
        "",
        f"**Definition.** The onset is the first strain at which the fraction of bonds broken, "
        f"1 - intact_bonds / intact_bonds(0), exceeds {f} %. It does not depend on the number of clusters: a "
        "chipped disk breaks two or three of the ~2.5 N bonds of N disks however they are grouped, whereas "
        "<k>/<k>(0) = clusters / fragments falls below 0.9 as soon as one disk chips off in a scene of fewer "
        "than 10 clusters (the paper's scene starts with about 60 fragments and needs about 6). The paper's "
        "10 % <k> reading is shown beside it. A run that never crosses is kept, as '>= the last strain it "
        "reached': the Kaplan-Meier median treats it as censored, and the interval of the mean onset (its "
        "lower end the Student-t bound over all runs with censored runs at their last strain) is then open "
        "above.",
        "",
        table(["gamma_dot*", "reading", "runs fell", "mean over those that fell", "Kaplan-Meier median",
               "runs that never fell", LEVEL_TEXT + " interval of the mean"], onset_rows(readings)),
        "",
        f"### Size-distribution exponent alpha at gamma = {fmt(readings.alpha_strain)}",
        "",
        f"MLE of a discrete power law on k_min..{PAPER['alpha']['k_max']} for several lower cuts k_min, with "
        "the Kolmogorov-Smirnov distance D between the sizes' CDF and the fitted one; the KS k_min is the "
        "candidate of least D (Clauset, Shalizi and Newman 2009; candidates keep at least "
        f"{estimates.KS_MIN_SAMPLES} fragments); beside them minus the slope of an ordinary least-squares line "
        f"through the log-binned P(k) ({estimates.BINS_PER_DECADE} bins per decade) over the paper's range "
        f"k = {estimates.K_MIN}..{PAPER['alpha']['k_max']}. The like-for-like verdict is on the union of the "
        "methods' intervals (MLE k_min = 1, MLE at the KS k_min, least squares), so the spread of methods "
        "counts.",
        "",
        table(["gamma_dot*"] + [f"k_min = {k}" for k in K_MIN_SHOWN]
              + ["KS k_min: alpha", "log-binned LS", "spread of methods", "union of intervals"],
              alpha_rows(readings)),
        "",
        "### Decay exponent beta",
        "",
        "beta = -d ln<k> / d ln gamma, least squares over a window (SE over runs): as in Fig. 3 (from gamma = "
        f"{fmt(estimates.BETA_FIT_START)} to the plateau); over the curve's own transient (from its onset, "
        f"bonds broken > {f} % on the mean curve, to where ln <k> has done all but "
        f"{fmt(estimates.PLATEAU_TOLERANCE)} of its remaining decay); over the paper's window (gamma "
        f"{fmt(window[0])} to {fmt(window[1])}, cut to the strains reached).",
        "",
        table(["gamma_dot*", "Fig. 3 window", "own transient", "paper's window"], beta_rows(readings)),
        "",
    ])
