"""The onset of fragmentation against the shear rate: python3 -m postproc.figures.onset_rate

Draws figures/onset_rate/onset_rate.json (python3 -m postproc.studies.onset_rate writes it): one
panel per reading (5 % of the bonds broken, <k> below 90 %), the onset strain against
gamma_dot* per scene (colour) and model (marker), mean +- standard error over seeds; a cell whose
runs never reached the reading is drawn as a lower bound (an arrow up), one whose dt the time-step
studies find inadequate for the reading open; the paper's onset (~0.5) dashed, the rate the impact
study predicts first contacts stop breaking bonds below dotted.
Writes figures/onset_rate/onset_rate.png|pdf.
"""
from postproc import plotting
from postproc.figures import common
from postproc.studies.onset_rate import MODELS, NAME, PRESETS, READINGS, result_file

COLOURS = dict(zip(PRESETS, ("tab:blue", "tab:orange", "tab:green")))
MARKERS = dict(zip(MODELS, ("o", "s")))
# the two models side by side at a rate, so their bars do not hide each other
SHIFT = dict(zip(MODELS, (-0.03, 0.03)))


def draw(data, figures):
    fig, axes = plotting.plt.subplots(1, len(READINGS), figsize=(5.5 * len(READINGS), 4.2), sharey=True)
    for ax, (key, label) in zip(axes, READINGS.items()):
        for preset in PRESETS:
            for model in MODELS:
                rows = [r for r in data["rows"] if r["preset"] == preset and r["model"] == model]
                for r in rows:
                    entry, x = r[key], r["log_rate"] + SHIFT[model]
                    lower = entry["censored"] == entry["runs"]
                    face = "none" if key in r["dt_inadequate_for"] else COLOURS[preset]
                    ax.errorbar(x, entry["mean"], yerr=None if lower else entry["se"], color=COLOURS[preset],
                                marker="^" if lower else MARKERS[model], mfc=face, ls="none", capsize=2)
                if rows:
                    ax.plot([], [], color=COLOURS[preset], marker=MARKERS[model], ls="none",
                            label=f"{preset}, {MODELS[model]}")
        ax.axhline(data["paper_onset"], color="k", ls="--", lw=0.8, label=f"paper: ~{data['paper_onset']:g}")
        for cross in sorted({c for c in data.get("crossover", {}).values() if c is not None}):
            ax.axvline(cross, color="0.5", ls=":", lw=1, label=f"impact crossover 10^{cross:.2f}")
        ax.set_yscale("log")
        ax.set_xlabel("log10 gamma_dot*")
        ax.set_title(label, fontsize=9)
    axes[0].set_ylabel("onset strain gamma")
    axes[-1].legend(fontsize=7, loc="lower left")
    common.add_caption(fig, "Onset of fragmentation against the shear rate, every committed archive (rigid-cluster "
                            "start, per reading the smallest dt whose runs reach it): mean +- SE over seeds; triangle: no run reached it by "
                            "its end (a lower bound); open: the cell's dt is inadequate for that reading; dotted: the impact "
                            "study's predicted crossover")
    return plotting.save(fig, figures / NAME)


def main(argv=None):
    return common.json_figure_main(argv, __doc__.splitlines()[0], NAME, result_file, "postproc.studies.onset_rate", draw)


if __name__ == "__main__":
    main()
