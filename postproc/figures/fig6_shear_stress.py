"""Fig. 6: (a) global shear stress -P*xy against strain per rate; (b) against rate at gamma = 0.5 and 5.

The rows (every 0.01 of strain) fluctuate by more than their mean, so
(a) shows each run's -Pxy averaged over consecutive blocks of --window in
gamma (estimates.block_average), then the mean over the rate's runs with SE
error bars. (b) averages each run over |gamma - gamma_0| <= window/2 around
gamma_0 = 0.5 and 5 (estimates.window_mean; a run counts only if it reaches
gamma_0), error bars = SE over runs; the dotted Bagnold guide ~ gamma_dot^2
passes through the fastest rate's gamma = 0.5 point, and the legend gives
the fitted log-log slope. A strain that no run reaches is skipped and the
caption says so. Stress in units of kn; -Pxy is positive for our shear.
Run: python3 -m postproc.figures.fig6_shear_stress runs/demo
"""
import matplotlib.pyplot as plt
import numpy as np

from postproc import estimates, text
from postproc.ensemble import mean_and_sem
from postproc.figures import common

STEM = "fig6_shear_stress"
BAGNOLD_EXPONENT = 2.0


def add_arguments(p):
    p.add_argument("--window", type=float, default=estimates.STRESS_WINDOW,
                   help="strain width of the averaging blocks and windows (default %(default)s)")
    p.add_argument("--strains", type=float, nargs="+", default=list(estimates.STRESS_STRAINS),
                   help="strains of panel (b) (default %(default)s)")


def panel_a(ax, study, window):
    for colour, (log_rate, runs) in zip(plt.cm.viridis(np.linspace(0, 0.85, len(study.by_rate))),
                                        study.by_rate.items()):
        curve = estimates.ensemble(runs, estimates.shear_stress)
        centres, blocks = estimates.block_average(curve.gamma, curve.per_run, window)
        mean, sem = mean_and_sem(blocks)
        ax.errorbar(centres, mean, yerr=np.where(np.isfinite(sem), sem, 0), color=colour, marker="o",
                    ms=3, mfc="none", capsize=2, lw=1, label=f"{text.rate_label(log_rate)} ({len(runs)} runs)")
    ax.set_xlabel(r"shear strain $\gamma$")
    ax.set_ylabel(r"shear stress $-P^*_{xy} = -P_{xy}/k_n$")
    ax.axhline(0, color="0.7", lw=0.5)
    ax.legend(fontsize=6)
    ax.set_title(f"(a) block averages over {window:g} in $\\gamma$", fontsize=8)


def slope_text(fit):
    if not np.isfinite(fit.slope):
        return "slope not measured"
    error = f" \\pm {fit.stderr:.2f}" if np.isfinite(fit.stderr) else ""
    return f"slope ${fit.slope:.2f}{error}$"


def panel_b(ax, study, strains, window):
    """Points per strain; returns the notes on skipped strains."""
    notes, anchor = [], None
    for marker, strain in zip("osD^", strains):
        points, fit = estimates.stress_vs_rate(study.by_rate, strain, window)
        if not points:
            notes.append(f"no run reached gamma = {strain:g}: that series is skipped")
            continue
        rates = 10.0 ** np.array(list(points))
        values = np.array([e.value for e in points.values()])
        errors = np.array([e.stderr for e in points.values()])
        ax.errorbar(rates, values, yerr=np.where(np.isfinite(errors), errors, 0), ls="none", marker=marker,
                    mfc="none", capsize=2, label=f"$\\gamma = {strain:g}$ ({slope_text(fit)})")
        if anchor is None and values[-1] > 0:
            anchor = (rates[-1], values[-1])
        print(f"{STEM}: gamma {strain:g}: " + ", ".join(
            f"{text.rate_text(lr)}: {e.value:.4g} +- {e.stderr:.2g} ({e.n} runs)" for lr, e in points.items())
            + f"; log-log slope {fit.slope:.3g} +- {fit.stderr:.2g}")
        if np.any(values <= 0):
            notes.append(f"non-positive mean stress at gamma = {strain:g} not drawn on log axes")
    if anchor is not None:
        rates = 10.0 ** np.array(list(study.by_rate))
        guide = np.geomspace(rates.min(), rates.max(), 20)
        ax.plot(guide, anchor[1] * (guide / anchor[0]) ** BAGNOLD_EXPONENT, "k:",
                label=r"Bagnold $\propto \dot\gamma^{*2}$")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"shear rate $\dot\gamma^*$")
    ax.set_ylabel(r"shear stress $-P^*_{xy}$")
    ax.legend(fontsize=6)
    ax.set_title(f"(b) averages over $|\\gamma - \\gamma_0| \\leq {window / 2:g}$", fontsize=8)
    return notes


def main(argv=None, study=None):
    args, study = common.start(argv, __doc__.splitlines()[0], add_arguments, study, scene_by_scene=True)
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(9.0, 4.2))
    panel_a(ax_a, study, args.window)
    notes = panel_b(ax_b, study, args.strains, args.window)
    end = max(r.gamma_end for r in study.used)
    common.add_caption(fig, text.caption(
        study, f"gamma up to {end:.3g}; error bars = SE over runs",
        extra="; ".join(notes) if notes else None), width_chars=150)
    fig.tight_layout()
    return common.save(fig, study.path, STEM, args.figures)


if __name__ == "__main__":
    main()
