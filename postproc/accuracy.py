"""Accuracy of a study's configurations against a reference one, told apart from seed noise.

Each configuration (a time step, a scene size, a model variant) is an
ensemble of runs. Four observables, up to the strain every run of the
comparison reached (its horizon): ln <k> and the shear stress -Pxy averaged
over gamma in [GAMMA_FROM, horizon], the exponent alpha of P(k) at the last
snapshot, and the onset of bond breakage (the strain where
estimates.ONSET_BROKEN_FRACTION of the bonds are broken; the horizon for a
run that does not get there), which the means from GAMMA_FROM do not see. Error = |value - reference|;
its statistical uncertainty is the SE of the two ensembles combined
(sqrt(SE^2 + SE_ref^2); for alpha, the bootstrap half-widths). A
configuration is adequate when every error is at most ADEQUATE_SIGMAS times
its uncertainty: its effect cannot be told from seed-to-seed noise.
"""
import math

import numpy as np

from postproc import estimates
from postproc.paper import PAPER
from postproc.powerlaw import bootstrap_exponent
from postproc.text import fmt

GAMMA_FROM = 0.5
ADEQUATE_SIGMAS = 2.0
# An ensemble's seed-to-seed uncertainty needs two runs: a dt with fewer (a study still running its
# seeds) gets no verdict and, where another dt of its cell has more, is not the one a reading is at.
MIN_RUNS = estimates.MIN_RUNS
OBSERVABLES = ("ln_k", "shear_stress", "alpha", "bond_onset")
# The time-step studies also judge the readings made of <k> early in a run (the claims' "<k> starts
# to fall" and the strain where it halves), which the means from GAMMA_FROM and the bond onset do
# not see: a larger dt chips disks off in the first records (make study-dt-switch).
# and the claims tables' two other readings: the kinetic share of -Pxy and the largest fragment at
# Fig. 2's strain (postproc/studies/claims.py).
K_READINGS = ("k_onset", "k_half", "kinetic_ratio", "largest_fragment")
TIME_STEP_OBSERVABLES = OBSERVABLES + K_READINGS
TEXT_LABELS = {"ln_k": "ln<k>", "shear_stress": "-Pxy", "alpha": "alpha", "bond_onset": "bond onset",
               "k_onset": "<k> below 90 %", "k_half": "<k> halved", "kinetic_ratio": "kinetic / collisional -Pxy",
               "largest_fragment": "largest fragment at gamma 1"}
K_HALF_FRACTION = 0.5
# A difference below this fraction of the values compared is round-off, and counts as none: the
# same record row's strain, step * dt * rate, differs in its last digits between time steps.
ROUND_OFF = 1e-9


def transient_mean(run, values, gamma_from=GAMMA_FROM, gamma_to=math.inf):
    gamma = run.column("gamma")
    inside = (gamma >= gamma_from - 1e-9) & (gamma <= gamma_to + 1e-9)
    return float(np.mean(values[inside])) if inside.any() else math.nan


def censored(run, strain, horizon, snap=lambda g: g):
    """strain (snap(strain) if given) where it is finite and within the horizon (and the run's end),
    else that bound: a run that does not get there reads as where it stopped being read."""
    horizon = min(horizon, run.gamma_end)
    return snap(strain) if np.isfinite(strain) and strain <= horizon else horizon


def bond_onset(run, horizon=math.inf):
    """The strain where the onset fraction of the bonds is broken, censored at the horizon."""
    return censored(run, estimates.broken_onset_strain(run.column("gamma"), estimates.broken_fraction(run)), horizon)


def k_crossing(run, fraction, horizon=math.inf):
    """The strain where <k> first falls below fraction x <k>(0), censored at the horizon, as the
    nominal strain of its record row (row k at k x record_interval: the rows of two time steps fall
    a fraction of a step apart, 1 % of the first row's strain at 10^-2.5); a crossing at the first
    record after row 0 reads as that row's strain (left-censored: "<= first row")."""
    interval = run.record_interval
    return censored(run, estimates.onset_strain(run.column("gamma"), estimates.mean_fragment_size(run), fraction),
                    horizon, lambda g: round(g / interval) * interval)


def horizon_of(runs):
    """The strain every run reached: a run shared with a longer study reads as the others."""
    return min(r.gamma_end for r in runs)


# The observables that are a mean over runs of one number per run (alpha is a fit to them all),
# each read up to a horizon: a paired comparison differences them run by run.
PER_RUN = {"ln_k": lambda r, h: transient_mean(r, np.log(estimates.mean_fragment_size(r)), gamma_to=h),
           "shear_stress": lambda r, h: transient_mean(r, estimates.shear_stress(r), gamma_to=h),
           "bond_onset": bond_onset}
def kinetic_ratio(run, horizon=math.inf):
    """<Pxy kinetic> / <Pxy - Pxy kinetic> from GAMMA_FROM to the horizon (the claims' kinetic reading)."""
    kinetic = transient_mean(run, run.column("Pxy_kinetic"), gamma_to=horizon)
    return kinetic / (transient_mean(run, run.column("Pxy"), gamma_to=horizon) - kinetic)


def largest_fragment(run, horizon=math.inf):
    """The largest fragment (disks) at Fig. 2's strain, or at the horizon where that comes first."""
    strain = min(PAPER["fig2"]["strain"], horizon, run.gamma_end)
    return float(np.interp(strain, run.column("gamma"), run.column("largest_fragment")))


K_PER_RUN = {"k_onset": lambda r, h: k_crossing(r, estimates.ONSET_FRACTION, h),
             "k_half": lambda r, h: k_crossing(r, K_HALF_FRACTION, h),
             "kinetic_ratio": kinetic_ratio, "largest_fragment": largest_fragment}


def alpha_at_last_snapshot(runs, horizon=math.inf):
    # a snapshot is named by its target strain, which a run's last record reaches to within half a record
    # (5 at dt 0.08 and 10^-2.5 is reached as 4.99997)
    slack = 0.5 * max(r.record_interval for r in runs)
    strain = min(max(g for g in r.snapshot_strains() if g <= horizon + slack) for r in runs)
    sizes = [estimates.snapshot_fragment_sizes(run, strain) for run in runs]
    fit = bootstrap_exponent(sizes, estimates.K_MIN, estimates.K_MAX, n_boot=estimates.N_BOOTSTRAP)
    return fit.alpha, 0.5 * (fit.high - fit.low) / 1.96, strain


def observables(runs, horizon=None, k_readings=False):
    """Per observable: (mean, SE) over the runs of one configuration up to the horizon (by default
    the strain all of them reached; a comparison passes the one of all its configurations);
    its wall time per strain; with k_readings also those of K_READINGS."""
    horizon = horizon_of(runs) if horizon is None else horizon
    log_k, stress, onset = (estimates.estimate_over_runs([fn(r, horizon) for r in runs])
                            for fn in PER_RUN.values())
    alpha, alpha_se, strain = alpha_at_last_snapshot(runs, horizon)
    wall = float(np.mean([r.wall_time_s / r.gamma_reached for r in runs]))
    out = {"ln_k": (log_k.value, log_k.stderr), "shear_stress": (stress.value, stress.stderr),
           "alpha": (alpha, alpha_se), "bond_onset": (onset.value, onset.stderr), "wall_s_per_strain": wall,
           "runs": len(runs), "alpha_strain": strain, "horizon": horizon}
    if k_readings:
        for key, fn in K_PER_RUN.items():
            estimate = estimates.estimate_over_runs([fn(r, horizon) for r in runs])
            out[key] = (estimate.value, estimate.stderr)
    return out


def compare_row(obs, ref, is_reference=False, keys=OBSERVABLES):
    """One configuration's errors against the reference, with their uncertainties and verdict."""
    row = {"wall_s_per_strain": obs["wall_s_per_strain"], "runs": obs["runs"]}
    ok = True
    for key in keys:
        (value, se), (ref_value, ref_se) = obs[key], ref[key]
        error = 0.0 if same_to_round_off(value, ref_value) else abs(value - ref_value)
        sigma = math.hypot(se, ref_se)
        row[key] = {"value": value, "reference": ref_value, "error": error, "uncertainty": sigma}
        if not is_reference and not error <= ADEQUATE_SIGMAS * sigma:
            ok = False
    row["adequate"] = ok
    return row


def same_to_round_off(value, reference):
    return abs(value - reference) <= ROUND_OFF * abs(reference)


def error_text(entry):
    """'error (2 SE u)' of one observable of a compared row, for the reports."""
    return f"{fmt(entry['error'], 2)} (2 SE {fmt(2 * entry['uncertainty'], 2)})"
