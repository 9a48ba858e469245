"""Onset against the first cluster touches, per run: python3 -m postproc.figures.cluster_fraction

Draws figures/cluster_fraction/cluster_fraction.json (python3 -m postproc.studies.cluster_fraction
writes it): one panel per onset reading, each run's onset against the strain by which half of its
scene's clusters have touched another, colour by cluster fraction, marker by rate, the least-squares
line of each rate; a run that never reached the reading is drawn open (a lower bound).
Writes figures/cluster_fraction/cluster_fraction.png|pdf.
"""
import numpy as np

from postproc import plotting
from postproc.figures import common
from postproc.studies.cluster_fraction import NAME, READINGS, result_file
from postproc.text import rate_label

MARKERS = ("o", "s", "D", "^")


def draw(data, figures):
    fig, axes = plotting.plt.subplots(1, len(READINGS), figsize=(5.5 * len(READINGS), 4.2))
    fractions = sorted({r["fraction"] for r in data["runs"]}, reverse=True)
    colours = dict(zip(fractions, ("tab:blue", "tab:orange", "tab:green", "tab:red")))
    rates = sorted({r["log_rate"] for r in data["runs"]})
    for ax, (key, label) in zip(axes, READINGS.items()):
        for marker, log_rate in zip(MARKERS, rates):
            for fraction in fractions:
                rs = [r for r in data["runs"] if r["log_rate"] == log_rate and r["fraction"] == fraction]
                for r in rs:
                    ax.plot(r["touch_median"], r[key], marker=marker, ls="none", color=colours[fraction],
                            mfc="none" if r[f"{key}_censored"] else colours[fraction])
                if rs:
                    ax.plot([], [], marker=marker, ls="none", color=colours[fraction],
                            label=f"{rate_label(log_rate)}, fraction {fraction:g}")
            fit = data["fits"][str(log_rate)][key]
            if np.isfinite(fit["value"]):
                x = np.array([min(r["touch_median"] for r in data["runs"]), max(r["touch_median"] for r in data["runs"])])
                ax.plot(x, fit["intercept"] + fit["value"] * x, color="0.4", lw=0.8,
                        ls="-" if marker == MARKERS[0] else "--")
        ax.set_xlabel("first touch: strain by which half the clusters touched another")
        ax.set_ylabel(f"onset: {label}")
        ax.set_title(label, fontsize=9)
    axes[-1].legend(fontsize=6)
    common.add_caption(fig, "Onset against the first cluster touches, per run (lite clusters at three cluster "
                            "fractions); lines: least squares per rate; open: never reached (a lower bound)")
    return plotting.save(fig, figures / NAME)


def main(argv=None):
    return common.json_figure_main(argv, __doc__.splitlines()[0], NAME, result_file, "postproc.studies.cluster_fraction",
                                   draw)


if __name__ == "__main__":
    main()
