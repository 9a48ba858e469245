"""Scene size against accuracy: python3 -m postproc.figures.speed_accuracy_scene runs/accuracy_scene

Draws the numbers of postproc/studies/accuracy_scene.py (figures/<study>/
speed_accuracy_scene.json, written first by python3 -m
postproc.studies.accuracy_scene): per observable, each preset's error against
the largest scene over its wall time per unit strain; the cost against the
disk count; the measured values. Writes figures/<study>/speed_accuracy_scene.png|pdf.
"""
from postproc import plotting, text
from postproc.accuracy import ADEQUATE_SIGMAS, GAMMA_FROM
from postproc.figures import common
from postproc.studies.accuracy_scene import NORMALISED, STEM, result_file, verdict_text

LABELS = {"ln_k": r"$\ln\langle k\rangle$", NORMALISED: r"$\ln(\langle k\rangle/\langle k\rangle_0)$",
          "shear_stress": r"$-P^*_{xy}$", "alpha": r"$\alpha$ of $P(k)$"}


def plot_errors(ax, result, key):
    """One panel: each non-reference preset's error against wall time per unit strain, per rate."""
    errors = []
    for log_rate, comparison in result.items():
        rows = [r for r in comparison["rows"] if r["preset"] != comparison["reference_preset"]]
        errors += [r[key]["error"] for r in rows]
        reference = next(r for r in comparison["rows"] if r["preset"] == comparison["reference_preset"])
        wall = [r["wall_s_per_strain"] for r in rows]
        line, = ax.plot(wall, [r[key]["error"] for r in rows], "o-", label=text.rate_label(log_rate))
        ax.plot(wall, [ADEQUATE_SIGMAS * r[key]["uncertainty"] for r in rows], "_:", ms=14, color=line.get_color())
        ax.axvline(reference["wall_s_per_strain"], ls="--", lw=0.8, color=line.get_color())
        for r in rows:
            ax.annotate(f"{r['preset']} ({r['disks']})", (r["wall_s_per_strain"], r[key]["error"]), fontsize=7)
    ax.set_xscale("log")
    ax.set_yscale("log" if any(e > 0 for e in errors) else "linear")   # an exact match has no log
    ax.set_xlabel("wall time per unit strain / s (one core)")
    ax.set_ylabel(f"|error| of {LABELS[key]} vs largest scene")
    ax.legend(fontsize=7)


def plot_cost(ax, result):
    """Wall time per unit strain against disks, every preset."""
    for log_rate, comparison in result.items():
        rows = comparison["rows"]
        ax.plot([r["disks"] for r in rows], [r["wall_s_per_strain"] for r in rows], "s-",
                label=text.rate_label(log_rate))
        for r in rows:
            ax.annotate(f"{r['preset']}\n{r['disk_steps_per_s']:.2g} disk-steps/s",
                        (r["disks"], r["wall_s_per_strain"]), fontsize=7)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.margins(x=0.4, y=0.2)   # room for the labels of the end points
    ax.set_xlabel("disks in the scene")
    ax.set_ylabel("wall time per unit strain / s (one core)")
    ax.legend(fontsize=7, loc="lower right")


def values_table(ax, result):
    """The measured values (mean +- SE over seeds) per rate and preset, as text."""
    lines = ["values +- SE over seeds", f"{'preset':6s} {'runs':>4s}  {'ln<k>':12s}  {'-Pxy':17s}  {'alpha':10s}"]
    for log_rate, comparison in result.items():
        lines.append(text.rate_text(log_rate))
        for r in comparison["rows"]:
            ln_k, stress, alpha = (r[k] for k in ("ln_k", "shear_stress", "alpha"))
            own = r["own_se"]
            lines.append(f"{r['preset']:6s} {r['runs']:4d}  {ln_k['value']:5.3f}+-{own['ln_k']:.3f}  "
                         f"{stress['value']:.2e}+-{own['shear_stress']:.1e}  {alpha['value']:4.2f}+-{own['alpha']:.2f}")
    ax.text(0.0, 1.0, "\n".join(lines), family="monospace", fontsize=7, va="top", transform=ax.transAxes)
    ax.set_axis_off()


def draw(study, result, args):
    fig, axes = plotting.plt.subplots(2, 3, figsize=(13, 8))
    flat = axes.ravel()
    for ax, key in zip(flat, LABELS):
        plot_errors(ax, result, key)
    plot_cost(flat[len(LABELS)], result)
    values_table(flat[len(LABELS) + 1], result)
    reference = ", ".join(sorted({v["reference_preset"] for v in result.values()}))
    common.add_caption(fig, text.caption(
        study, f"transient gamma >= {GAMMA_FROM}; alpha at the last snapshot", study.by_rate,
        extra=f"reference: the largest scene ({reference}), dashed: its wall time; dotted: {ADEQUATE_SIGMAS:g} x "
              f"the combined seed-to-seed uncertainty; {verdict_text(result)}"))
    return common.save(fig, args.study, STEM, args.figures)


def read_result(study, figures):
    """The study's json, keyed by log rate."""
    source = result_file(common.figures_dir(study.path, figures))
    data = common.read_result(source, "postproc.studies.accuracy_scene", study.path)
    return {float(k): v for k, v in data.items()}


def main(argv=None):
    args, study = common.start(argv, __doc__.splitlines()[0])
    written = draw(study, read_result(study, args.figures), args)
    for path in written:
        print(f"wrote {path}")
    return written


if __name__ == "__main__":
    main()
