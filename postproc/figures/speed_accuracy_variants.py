"""Model variants against cost: python3 -m postproc.figures.speed_accuracy_variants runs/accuracy_variants

Draws the numbers of postproc/studies/accuracy_variants.py (figures/<study>/
speed_accuracy_variants.json, written first by python3 -m
postproc.studies.accuracy_variants): one row per rate, one panel per
observable, each variant's error against the reference over its wall time
per unit strain. Writes figures/<study>/speed_accuracy_variants.png|pdf.
"""
from postproc import plotting, text
from postproc.accuracy import ADEQUATE_SIGMAS, GAMMA_FROM, OBSERVABLES
from postproc.figures import common
from postproc.studies.accuracy_variants import STEM, result_file

LABELS = {"ln_k": r"$\ln\langle k\rangle$", "shear_stress": r"$-P^*_{xy}$", "alpha": r"$\alpha$ of $P(k)$",
          "bond_onset": r"bond onset $\gamma$"}


def short_name(variant, reference):
    """'frictvisco_check200' -> 'check200' beside the reference's family name, to keep labels small."""
    family = reference.split("_")[0] + "_"
    return variant[len(family):] if variant.startswith(family) else variant


def plot(study, result, figures):
    """One row per rate, one panel per observable: each variant's error against its wall time per unit strain."""
    rates = list(result["rates"].items())
    fig, axes = plotting.plt.subplots(len(rates), len(OBSERVABLES), figsize=(4.3 * len(OBSERVABLES), 3.6 * len(rates)),
                                      squeeze=False)
    reference, default = result["reference"], result["default"]
    for panels, (log_rate, comparison) in zip(axes, rates):
        for ax, key in zip(panels, OBSERVABLES):
            for row in comparison["rows"]:
                x = row["wall_s_per_strain"]
                if row["variant"] == reference:  # error 0: its cost as a dashed line
                    ax.axvline(x, ls="--", lw=0.8, color="grey", label=f"cost of the reference {reference}")
                    continue
                error, sigma = row[key]["error"], row[key]["uncertainty"]
                colour = "C0" if row["adequate"] else "C3"
                marker = "*" if row["variant"] == default else ("o" if row["adequate"] else "x")
                ax.errorbar(x, error, xerr=row["wall_s_per_strain_se"], fmt=marker, ms=13 if marker == "*" else 6,
                            color=colour, elinewidth=0.6)
                ax.plot(x, ADEQUATE_SIGMAS * sigma, "_", ms=14, color=colour)
                ax.annotate(short_name(row["variant"], reference), (x, error), fontsize=6,
                            xytext=(3, 2), textcoords="offset points")
            ax.set_yscale("log")  # costs lie within a factor of a few: a linear x axis reads better
            ax.set_xlabel("wall time per unit strain / s (one core, mean +- SE)")
            ax.set_ylabel(f"|error| of {LABELS[key]}")
            ax.set_title(f"{text.rate_label(float(log_rate))}: {LABELS[key]} vs {reference}", fontsize=8)
        panels[0].legend(fontsize=6)
    common.add_caption(fig, text.caption(
        study, f"transient gamma >= {GAMMA_FROM}", study.by_rate,
        extra=f"blue: adequate at that rate (every error within {ADEQUATE_SIGMAS:g} x the combined seed-to-seed "
              f"SE, the '_' tick); red x: not; star: the default {default}; cheapest variant adequate at every "
              f"rate: {result['cheapest_adequate']}; choice: {result['choice']}"))
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return common.save(fig, study.path, STEM, figures)


def main(argv=None):
    args, study = common.start(argv, __doc__.splitlines()[0])
    source = result_file(common.figures_dir(study.path, args.figures))
    written = plot(study, common.read_result(source, "postproc.studies.accuracy_variants", study.path), args.figures)
    for path in written:
        print(f"wrote {path}")
    return written


if __name__ == "__main__":
    main()
