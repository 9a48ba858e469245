"""Figs. 3, 4 and 6 at the paper's three rates, each rate from the scene postproc.studies.paper_rates
chose (its json names every run's archive): python3 -m postproc.figures.paper_rates [--figures DIR]

Draws each model's chosen runs with the study figures' own scripts into figures/paper_rates/<model>/.
"""
import argparse

from postproc.base import paths
from postproc.figures import common, fig3_mean_fragment_size, fig4_fragment_distribution, fig6_shear_stress
from postproc.runs import Study, group_by_rate, open_study
from postproc.studies import paper_rates

SCRIPTS = {m.STEM: m for m in (fig3_mean_fragment_size, fig4_fragment_distribution, fig6_shear_stress)}


def runs_of(rows):
    """{model: [runs]} of the json's rows, each archive read once."""
    wanted = {}
    for row in rows:
        for archive, name in row.get("runs", []):
            wanted.setdefault(archive, set()).add(name)
    found = {}
    for archive, names in wanted.items():
        found.update({r.name: r for r in open_study(paths.RESULTS / archive, finished_only=True).used if r.name in names})
    out = {}
    for row in rows:
        out.setdefault(row["model"], []).extend(found[name] for _, name in row.get("runs", []))
    return {model: runs for model, runs in out.items() if runs}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--figures", default=None, help=f"the json's folder and the output (default figures/{paper_rates.NAME})")
    args = p.parse_args(argv)
    figures = common.figures_dir(paper_rates.NAME, args.figures)
    data = common.read_result(paper_rates.result_file(figures), "postproc.studies.paper_rates", "")
    written = []
    for model, runs in runs_of(data["rows"]).items():
        folder = figures / data["model_folders"][model]
        study = Study(paths.RESULTS / f"{paper_rates.NAME}_{data['model_folders'][model]}", runs, [], runs,
                      group_by_rate(runs), True)
        for stem in data["figure_stems"]:
            written += SCRIPTS[stem].main(["--figures", str(folder)], study=study)
    for path in written:
        print(f"wrote {path}")
    return written


if __name__ == "__main__":
    main()
