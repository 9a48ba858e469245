"""The paper scene's scale rungs: python3 -m postproc.figures.paper_scene [--figures figures/paper_scene]

Draws the scale rungs of postproc/studies/paper_scene.py (figures/paper_scene/
paper_scene.json, written first by python3 -m postproc.studies.paper_scene):
one row per model, per observable each smaller scene's error against the paper
scene over its wall time per unit strain, then the cost against the disk
count. Writes figures/paper_scene/paper_scene.png|pdf.
"""
from postproc import plotting
from postproc.accuracy import ADEQUATE_SIGMAS, GAMMA_FROM
from postproc.figures import common
from postproc.figures.speed_accuracy_scene import LABELS, plot_cost, plot_errors
from postproc.studies.paper_scene import NAME, result_file


def draw(data, figures):
    models = list(data["scales"])
    if not models:
        print(f"{result_file(figures)}: no rate with the paper scene and a smaller one: nothing to draw")
        return []
    fig, axes = plotting.plt.subplots(len(models), len(LABELS) + 1, figsize=(4 * (len(LABELS) + 1), 3.6 * len(models)),
                                      squeeze=False)
    for row, model in zip(axes, models):
        result = {float(k): v for k, v in data["scales"][model].items()}
        for ax, key in zip(row, LABELS):
            plot_errors(ax, result, key)
            ax.set_title(model, fontsize=8)
        plot_cost(row[-1], result)
        row[-1].set_title(model, fontsize=8)
    common.add_caption(fig, f"The paper scene's scale rungs ({', '.join(data['sources'])}): transient gamma >= "
                            f"{GAMMA_FROM}, alpha at the last snapshot; errors against the paper scene, dotted: "
                            f"{ADEQUATE_SIGMAS:g} x the combined seed-to-seed uncertainty, dashed: the paper "
                            "scene's wall time per unit strain")
    return plotting.save(fig, figures / NAME)


def main(argv=None):
    return common.json_figure_main(argv, __doc__.splitlines()[0], NAME, result_file, "postproc.studies.paper_scene", draw)


if __name__ == "__main__":
    main()
