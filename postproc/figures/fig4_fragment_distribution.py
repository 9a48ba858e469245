"""Fig. 4: fragment size distribution P(k) at gamma = 5, one set of points per rate.

Per rate the fragment sizes of all its runs' snapshots at the strain are
pooled and histogrammed on logarithmic integer bins (distribution.py), with
Poisson error bars. The legend gives the discrete maximum-likelihood exponent
of P(k) ~ k^-alpha in [--k-min, --k-max] (the paper's k <~ 100) with its 95 %
interval: the percentile interval of a bootstrap over whole runs
(powerlaw.py) joined with the asymptotic one (estimates.AlphaMeasurement.interval). The dotted
line is the paper's k^-11/6. Fragments come from the snapshot's intact bonds.
If no run reached gamma = 5, the largest snapshot strain common to all runs
is used and the title says so.
Run: python3 -m postproc.figures.fig4_fragment_distribution runs/demo
"""
import matplotlib.pyplot as plt
import numpy as np

from postproc import estimates, text
from postproc.distribution import pdf_error
from postproc.figures import common

STEM = "fig4_fragment_distribution"
PAPER_EXPONENT = 11 / 6


def add_arguments(p):
    p.add_argument("--strain", type=float, default=estimates.DISTRIBUTION_STRAIN,
                   help="strain of the snapshots (default %(default)s)")
    p.add_argument("--k-min", type=int, default=estimates.K_MIN)
    p.add_argument("--k-max", type=int, default=estimates.K_MAX)
    p.add_argument("--n-boot", type=int, default=estimates.N_BOOTSTRAP,
                   help="bootstrap resamples of the runs (default %(default)s)")


def alpha_text(m):
    if not np.isfinite(m.exponent.alpha):
        return r"$\alpha$ not measured"
    low, high = m.interval()
    return rf"$\alpha = {m.exponent.alpha:.2f}$ [{low:.2f}, {high:.2f}]"


def main(argv=None, study=None):
    args, study = common.start(argv, __doc__.splitlines()[0], add_arguments, study, scene_by_scene=True)
    strain, note = estimates.distribution_strain(study.used, args.strain)
    if strain is None:
        raise SystemExit(f"{STEM}: {note}")
    fig, ax = plt.subplots(figsize=(5.0, 4.2))
    measured, anchors = {}, []
    markers = "osD^v<>"
    for i, (log_rate, runs) in enumerate(study.by_rate.items()):
        m = estimates.measure_alpha(runs, strain, args.k_min, args.k_max, args.n_boot)
        if m is None:
            continue
        measured[log_rate] = m.runs
        pdf = m.pdf
        shown = pdf.counts > 0
        ax.errorbar(pdf.centres[shown], pdf.pdf[shown], yerr=pdf_error(pdf.pdf, pdf.counts)[shown],
                    ls="none", marker=markers[i % len(markers)], mfc="none", ms=5, capsize=2,
                    label=f"{text.rate_label(log_rate)} ({m.n_runs} runs): {alpha_text(m)}")
        if pdf.counts[0] > 0 and pdf.centres[0] == 1:
            anchors.append(pdf.pdf[0])
        e = m.exponent
        low, high = m.interval()
        print(f"{STEM}: rate {text.rate_text(log_rate)} at gamma {strain:g}: alpha = {e.alpha:.4g} "
              f"[{low:.4g}, {high:.4g}] (run bootstrap [{e.low:.4g}, {e.high:.4g}]) from {e.n_samples} fragments in [{args.k_min}, {args.k_max}], "
              f"{e.n_runs} runs")
    k = np.geomspace(1, max(args.k_max, 2), 50)
    # the guide line passes through the median P(1) of the rates (any height would do)
    ax.plot(k, (np.median(anchors) if anchors else 1.0) * k ** -PAPER_EXPONENT, "k:",
            label=r"$k^{-11/6}$ (paper)")
    ax.axvspan(args.k_min, args.k_max, color="0.9", zorder=-1, lw=0)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"fragment size $k$")
    ax.set_ylabel(r"$P(k)$")
    ax.legend(fontsize=6, loc="lower left")
    by_rate = {lr: runs for lr, runs in measured.items()}
    common.add_caption(fig, text.caption(
        study, f"gamma = {strain:g}; alpha: discrete MLE in k = {args.k_min}..{args.k_max} (shaded), "
               f"{estimates.LEVEL_TEXT} interval: run bootstrap joined with the Fisher interval", by_rate=by_rate, extra=note))
    fig.tight_layout()
    return common.save(fig, study.path, STEM, args.figures)


if __name__ == "__main__":
    main()
