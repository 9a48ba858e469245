"""Figures 3, 4 and 6 at the paper's own three rates, each from the largest scene that ran it:
python3 -m postproc.study paper_rates   (make redraw-paper-rates) -> reports/paper_rates.md

The paper draws Figs. 3, 4 and 6 at gamma_dot* = 10^-2.5, 10^-3.5 and 10^-4.5 and reads Fig. 4 and
Fig. 6(b)'s second series at gamma = 5. Per model and figure rate this takes, from the committed
archives the onset table reads (onset_rate.collect: rigid-cluster start, each run once), the cell of
the scene with the most disks whose runs reach gamma = 5 at one time step (claims.one_dt: the
smallest dt that reaches it); where no scene's runs do, the cell that reaches furthest (the larger
scene on a tie), and the figures' captions name each rate's scene, dt and strain reached. The three
cells are then drawn by the study figures' own scripts (fig3, fig4, fig6: postproc/figures/paper_rates.py
reads the json this writes, which names each chosen run's archive). YADE-free.
Writes figures/paper_rates/paper_rates.json and reports/paper_rates.md.
"""
import argparse

from materials import params
from postproc import cli
from postproc.base import paths, verdicts
from postproc.studies import claims, onset_rate
from postproc.text import fmt, link, rate_text, seeds_text, table

NAME = "paper_rates"
FIGURE_RATES = (-2.5, -3.5, -4.5)   # the rates of the paper's Figs. 3, 4 and 6(a)
FIGURE_STRAIN = 5.0                 # Fig. 4's strain, Fig. 6(b)'s larger one
# the study figures drawn from the chosen cells (their scripts' STEM; postproc/figures/paper_rates.py)
FIGURE_STEMS = ("fig3_mean_fragment_size", "fig4_fragment_distribution", "fig6_shear_stress")
MODEL_FOLDERS = {"frictvisco": "today", "bond_dashpots": "dashpots"}


def result_file(figures_dir=None):
    return cli.result_file(NAME, figures_dir, NAME)


def choose(cells, model, log_rate, strain=FIGURE_STRAIN):
    """(preset, [(run, its archive)]) of the cell the figures draw at a rate, or None where no scene ran it."""
    options = []
    for (preset, m, lr), by_dt in cells.items():
        if m != model or abs(lr - log_rate) > verdicts.SAME:
            continue
        runs = claims.one_dt([r for rs in by_dt.values() for r, _ in rs.values()], strain)
        archive = {r.name: source for rs in by_dt.values() for r, source in rs.values()}
        runs = [(r, archive[r.name]) for r in runs]
        reach = claims.reach([r for r, _ in runs])
        options.append((reach >= strain, params.preset_disks(preset), reach, preset, runs))
    if not options:
        return None
    # reaching the strain first, then the most disks, then the furthest reach
    best = max(options, key=lambda o: (o[0], o[1] if o[0] else o[2], o[2] if o[0] else o[1]))
    return best[3], best[4]


def dt_verdict(preset, model, log_rate, dt, known):
    """What the time-step verdicts say of a cell's dt: 'adequate (study)', the readings it gets wrong, the
    reference dt of a study, or 'untested'."""
    if known is None:
        return "untested"
    v = verdicts.verdict_for(preset, log_rate, dt, model, known["verdicts"], params.preset_disks)
    if v is None:
        _, reference = onset_rate.inadequate_readings(preset, model, log_rate, dt, known)
        return reference or "untested"
    wrong = [known["readings"].get(k, k) for k in v["inadequate"]]
    return (f"inadequate for {', '.join(wrong)}" if wrong else "adequate") + f" ({v['study']})"


def select(sources, known=None):
    """The rows describing each model's and rate's choice, with its runs' archives and names."""
    cells = onset_rate.collect(sources)
    rows = []
    for model in MODEL_FOLDERS:
        for log_rate in FIGURE_RATES:
            pick = choose(cells, model, log_rate)
            if pick is None:
                rows.append({"model": model, "log_rate": log_rate, "preset": None})
                continue
            preset, picked = pick
            runs = [r for r, _ in picked]
            dt = float(runs[0].config["dt"])
            other = sorted({p for (p, m, lr) in cells if m == model and abs(lr - log_rate) < verdicts.SAME} - {preset})
            rows.append({"model": model, "log_rate": log_rate, "preset": preset, "dt": dt,
                         "seeds": sorted(r.seed for r in runs), "reach": min(r.gamma_reached for r in runs),
                         "disks": max(r.n_disks for r in runs), "dt_verdict": dt_verdict(preset, model, log_rate, dt, known),
                         "other_scenes": other, "runs": [[source, r.name] for r, source in picked]})
    return rows


def report_text(data, figures, output):
    rows = [[onset_rate.MODELS[r["model"]], rate_text(r["log_rate"])] + (
        ["not run"] + [""] * 6 if r["preset"] is None else
        [r["preset"], r["disks"], fmt(r["dt"]), seeds_text(r["seeds"]), fmt(r["reach"], 2), r["dt_verdict"],
         ", ".join(r["other_scenes"]) or "-"]) for r in data["rows"]]
    lines = [
        "# Figures 3, 4 and 6 at the paper's own rates", "",
        f"The paper draws Figs. 3, 4 and 6 at {', '.join(rate_text(lr) for lr in FIGURE_RATES)} and reads Fig. 4 "
        f"at gamma = {fmt(FIGURE_STRAIN)}. Per model and rate, the largest scene whose runs reach gamma = "
        f"{fmt(FIGURE_STRAIN)} (at the smallest dt that does), else the one that reaches furthest; every committed "
        f"archive the onset table reads ({', '.join(data['sources'])}), rigid-cluster start. Each figure's caption "
        "names each rate's scene, dt and strain; a rate whose runs stop short of gamma 5 is in Figs. 3 and 6(a) "
        "to the strain it reached and not in Fig. 4 or Fig. 6(b)'s gamma = 5 series. Rebuilt from the archives by "
        "`make redraw-paper-rates` (postproc/studies/paper_rates.py).", "",
        table(["model", "gamma_dot*", "scene drawn", "disks", "dt", "seeds", "reached gamma", "time-step verdict",
               "other scenes at this rate"], rows), ""]
    for model in sorted({r["model"] for r in data["rows"] if r["preset"]}, key=list(MODEL_FOLDERS).index):
        lines += [f"## {onset_rate.MODELS[model]}", ""]
        for stem in data["figure_stems"]:
            png = figures / MODEL_FOLDERS[model] / f"{stem}.png"
            lines += [f"![{stem}, {onset_rate.MODELS[model]}]({link(png, output)})"]
        lines += [""]
    return "\n".join(lines)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--figures", default=None, help=f"where the figures and the json go (default figures/{NAME})")
    p.add_argument("--output", default=None, help=f"the report (default reports/{NAME}.md)")
    args = p.parse_args(argv)
    sources = [paths.RESULTS / s for s in onset_rate.ARCHIVES if (paths.RESULTS / s).is_dir()]
    if not sources:
        raise SystemExit(f"{NAME}: none of the archives {', '.join(onset_rate.ARCHIVES)} is in results/")
    data = {"sources": [s.name for s in sources], "rows": select(sources, verdicts.read()),
            "model_folders": MODEL_FOLDERS, "figure_stems": list(FIGURE_STEMS)}
    cli.write_result_and_report(NAME, data, args.figures, args.output, report_text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
