"""The onset of fragmentation against the start of shear: python3 -m postproc.figures.onset_by_start runs/onset_start

Per rate (columns), <k>/<k>(0) and the intact bonds over their initial number
against strain, one curve per start option (mean +- SE over the seeds), with
the onset criterion and the paper's onset marked. The numbers of the study
(postproc/studies/onset.py) are in its json; this script only draws.
Writes figures/<study>/onset_by_start.png|pdf.
"""
import matplotlib.pyplot as plt

from postproc import estimates, text
from postproc.figures import common
from postproc.studies.onset import STARTS, STEM, by_start, paper_onset


def plot(study, output):
    rates = sorted(study.by_rate)
    fig, axes = plt.subplots(2, len(rates), figsize=(4.2 * len(rates), 6.4), squeeze=False, sharex=True)
    for column, log_rate in enumerate(rates):
        groups = by_start(study.by_rate[log_rate])
        for start in STARTS:
            if start not in groups:
                continue
            for row, name in enumerate(("mean_fragment_size", "intact_bonds")):
                curve = estimates.ensemble(groups[start], lambda r, c=name: r.column(c) / r.column(c)[0])
                ax = axes[row, column]
                line, = ax.plot(curve.gamma, curve.mean, label=f"{start} ({curve.n_runs} runs)")
                ax.fill_between(curve.gamma, curve.mean - curve.sem, curve.mean + curve.sem,
                                color=line.get_color(), alpha=0.25, linewidth=0)
        for row, label in enumerate((r"$\langle k\rangle / \langle k\rangle(0)$", "intact bonds / initial")):
            ax = axes[row, column]
            ax.set_yscale("log")
            ax.axvline(paper_onset(), color="0.5", linestyle=":", linewidth=1)
            if column == 0:
                ax.set_ylabel(label)
        axes[0, column].axhline(estimates.ONSET_FRACTION, color="0.5", linestyle="--", linewidth=1)
        axes[0, column].set_title(text.rate_label(log_rate))
        axes[1, column].set_xlabel(r"$\gamma$")
    widest = max(range(len(rates)), key=lambda c: len(by_start(study.by_rate[rates[c]])))
    axes[0, widest].legend(fontsize=8)  # the panel with the most starts
    common.add_caption(fig, text.caption(
        study, "gamma 0-1", study.by_rate,
        f"mean +- SE over seeds; dashed: {estimates.ONSET_FRACTION:g} of <k>(0) (the onset criterion); "
        f"dotted: gamma = {paper_onset():g}, where the paper sees <k> start to fall"))
    return common.save(fig, study.path, STEM, output)


def main(argv=None):
    args, study = common.start(argv, __doc__.splitlines()[0])
    for path in plot(study, args.figures):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
