"""Fig. 3: mean fragment size <k> against strain, log-log, one curve per rate.

Curve: the ensemble mean of the rate's runs with a band of one standard error
(runs on their common strains). Straight line: <k> = A gamma^-beta fitted by
least squares to ln <k> vs ln gamma of the mean curve in a window starting at
--fit-start (the paper's transient, gamma ~ 0.5) and ending where all but
--plateau-tolerance of the decay of ln <k> after the start is done (beyond it
<k> no longer changes and would bias beta to 0; see estimates.beta_window);
beta +- SE over the runs' own fits is in the legend. Run: python3 -m postproc.figures.fig3_mean_fragment_size runs/demo
"""
import matplotlib.pyplot as plt
import numpy as np

from postproc import estimates, text
from postproc.figures import common

STEM = "fig3_mean_fragment_size"


def add_arguments(p):
    p.add_argument("--fit-start", type=float, default=estimates.BETA_FIT_START,
                   help="first strain of the beta fit (default %(default)s)")
    p.add_argument("--plateau-tolerance", type=float, default=estimates.PLATEAU_TOLERANCE,
                   help="the fit ends when all but this fraction of the decay of ln <k> is done")


def beta_text(m):
    if not np.isfinite(m.fit.beta):
        return r"$\beta$ not measured (window empty)"
    error = f" \\pm {m.fit.stderr:.2f}" if np.isfinite(m.fit.stderr) else ""
    return (rf"$\beta = {m.fit.beta:.2f}{error}$, "
            rf"$\gamma \in [{m.window[0]:g}, {m.window[1]:.2g}]$")


def main(argv=None, study=None):
    args, study = common.start(argv, __doc__.splitlines()[0], add_arguments, study, scene_by_scene=True)
    fig, ax = plt.subplots(figsize=(5.0, 4.2))
    ends = []
    for colour, (log_rate, runs) in zip(plt.cm.viridis(np.linspace(0, 0.85, len(study.by_rate))),
                                        study.by_rate.items()):
        m = estimates.measure_beta(runs, args.fit_start, args.plateau_tolerance)
        g, mean, sem = m.curve.gamma, m.curve.mean, m.curve.sem
        positive = g > 0
        ax.plot(g[positive], mean[positive], color=colour,
                label=f"{text.rate_label(log_rate)} ({len(runs)} runs): {beta_text(m)}")
        if np.isfinite(sem).any():
            ax.fill_between(g[positive], np.maximum(mean - sem, 1e-3)[positive],
                            (mean + sem)[positive], color=colour, alpha=0.25, lw=0)
        if np.isfinite(m.line.beta):
            fit_g = np.geomspace(*m.window, 20)
            ax.plot(fit_g, m.line.prefactor * fit_g ** -m.line.beta, color=colour, ls="--", lw=1)
        ends.append(g[-1])
        print(f"{STEM}: rate {text.rate_text(log_rate)}: beta = {m.fit.beta:.4g} +- "
              f"{m.fit.stderr:.2g} over gamma {m.window[0]:g}..{m.window[1]:.3g} "
              f"({m.fit.n_points} points, {m.fit.n_runs} runs)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"shear strain $\gamma$")
    ax.set_ylabel(r"mean fragment size $\langle k \rangle$")
    ax.legend(fontsize=6, loc="lower left")
    common.add_caption(fig, text.caption(
        study, f"gamma up to {max(ends):.3g} (common strains of each rate's runs); band = SE over runs; "
               f"dashed = fitted gamma^-beta"))
    fig.tight_layout()
    return common.save(fig, study.path, STEM, args.figures)


if __name__ == "__main__":
    main()
