"""The onset of fragmentation against the shear rate, from every committed archive:
python3 -m postproc.study onset_rate   (make redraw-onset-rate) -> reports/onset_rate.md

Reads the committed study archives of results/ (ARCHIVES), keeps the runs that start as rigid
clusters with today's model (frictvisco) or the bond dashpots (bond_dashpots, or its compiled twin:
the same physics), and per scene preset (demo, lite, paper), model, rate and reading takes the runs
at the smallest dt any archive holds for that cell whose runs all reach the reading, else those that
reach furthest (a dt of a single run only where no dt of the cell has more; a run found in two
archives counts once, as the copy that reached further). Two readings per run: the strain where
5 % of the bonds are broken and the strain where <k> falls below 90 % of <k>(0), each censored at
the strain the run reached (a run that never gets there reads as where it stopped, and the cell
says how many did). The paper puts the onset near gamma 0.5 (postproc/paper.py).
Writes figures/onset_rate/onset_rate.json and reports/onset_rate.md; the chart is
postproc/figures/onset_rate.py. YADE-free.
"""
import argparse
import math

from materials import params
from postproc import accuracy, cli, estimates
from postproc.base import paths, verdicts
from postproc.studies import claims, impact
from postproc.ensemble import mean_and_sem
from postproc.paper import PAPER
from postproc.runs import open_study
from postproc.text import fmt, link, n_runs, rate_text, table

NAME = "onset_rate"
# the committed archives that hold runs of a scene at a rate (a study of the time step included)
ARCHIVES = ("ensemble", "paper_study", "paper_study_dashpots", "paper_rungs", "paper_rungs_dashpots",
            "readings_compiled", "accuracy_dt_onset", "accuracy_dt_slow", "accuracy_dt_demo_slow",
            "accuracy_dt_demo_fast", "accuracy_dt_slowest", "accuracy_dt_slower", "accuracy_dt_paper",
            "accuracy_dt_paper_slow", "accuracy_dt_dashpots", "accuracy_dt_dashpots_lite",
            "accuracy_dt_dashpots_slow", "slow_rates", "slow_rates_dashpots")
MODELS = {"frictvisco": "today's model", "bond_dashpots": "bond dashpots"}
PRESETS = ("demo", "lite", "paper")
START = "rigid_clusters"
READINGS = {"bond_onset": "5 % of the bonds broken", "k_onset": "<k> below 90 % of <k>(0)"}


def result_file(figures_dir=None):
    return cli.result_file(NAME, figures_dir, NAME)


def model_of(variant):
    """today's model or the bond dashpots (a compiled twin as its Python one); None for the others."""
    family = verdicts.family(variant)
    return family if family in MODELS else None


def collect(sources):
    """{(preset, model, log_rate): {dt: {run name: run}}} over the archives, each run once."""
    cells = {}
    for source in sources:
        for run in open_study(source, finished_only=True).used:
            model = model_of(run.config["variant"])
            if model is None or run.preset not in PRESETS or run.config.get("start") != START:
                continue
            cell = cells.setdefault((run.preset, model, run.log_rate), {}).setdefault(float(run.config["dt"]), {})
            if run.name not in cell or run.gamma_reached > cell[run.name][0].gamma_reached:
                cell[run.name] = (run, source.name)
    return cells


def run_reading(run, key):
    """(the run's strain of the reading, whether it never got there (counted at its end), whether it was
    there by its first record (left-censored: the crossing lies somewhere before it))."""
    value = float(accuracy.PER_RUN.get(key, accuracy.K_PER_RUN.get(key))(run, math.inf))
    return (value, value >= run.gamma_end - 0.5 * run.record_interval,
            estimates.by_first_record(value, run.record_interval))


def reading(runs, key):
    """Mean, standard error, runs, how many never got there (censored at their end) and how many were
    there by their first record."""
    values, censored, first_row = [], 0, 0
    for run in runs:
        value, never, first = run_reading(run, key)
        values.append(value)
        censored += int(never)
        first_row += int(first)
    mean, se = mean_and_sem(values)
    return {"mean": float(mean), "se": float(se), "runs": len(values), "censored": censored,
            "first_row": first_row, "first_strain": float(max(r.record_interval for r in runs))}


def inadequate_readings(preset, model, log_rate, dt, known):
    """The readings of READINGS that the time-step verdicts find this cell's dt gets wrong, and the study."""
    if known is None:
        return [], None
    v = verdicts.verdict_for(preset, log_rate, dt, model, known["verdicts"], params.preset_disks)
    if v is None:     # the dt a time-step study compares the others with, at this cell
        reference = [w["study"] for w in known["verdicts"] if w["preset"] == preset and verdicts.family(w["variant"])
                     == model and abs(w["log_rate"] - log_rate) < verdicts.SAME and abs(w["reference_dt"] - dt) < verdicts.SAME]
        return [], (f"the reference dt of {reference[0]}" if reference else None)
    return [k for k in READINGS if k in v["inadequate"]], v["study"]


def chosen_reading(preset, model, log_rate, by_dt, key, known):
    """The reading of the smallest dt whose runs all reach it, else of the dt whose runs reach furthest
    (the smaller on a tie), with that dt, its runs and what the time-step verdicts say of it there; a dt
    of one run only where no dt of the cell has more (claims.ensembles)."""
    by_dt = claims.ensembles(by_dt)
    readings = {dt: reading([r for r, _ in rs.values()], key) for dt, rs in sorted(by_dt.items())}
    reach = {dt: round(min(r.gamma_end for r, _ in rs.values()), 6) for dt, rs in by_dt.items()}
    crossed = [dt for dt, e in readings.items() if e["censored"] == 0]
    dt = crossed[0] if crossed else max(readings, key=lambda d: (reach[d], -d))
    wrong, study = inadequate_readings(preset, model, log_rate, dt, known)
    return {**readings[dt], "dt": dt, "gamma_reached": reach[dt], "seeds": sorted(r.seed for r, _ in by_dt[dt].values()),
            "archives": sorted({s for _, s in by_dt[dt].values()}), "inadequate": key in wrong, "verdict_study": study}


def measure(sources, known=None):
    """One row per scene, model and rate, each reading at its own dt; known: the verdicts file's content
    (None: unmarked)."""
    rows = []
    for (preset, model, log_rate), by_dt in sorted(collect(sources).items()):
        entries = {key: chosen_reading(preset, model, log_rate, by_dt, key, known) for key in READINGS}
        rows.append({"preset": preset, "model": model, "log_rate": log_rate,
                     "dt_inadequate_for": [k for k, e in entries.items() if e["inadequate"]], **entries})
    return {"sources": [s.name for s in sources], "paper_onset": PAPER["onset"]["value"], "rows": rows,
            "crossover": {model: impact.predicted_crossovers().get(model) for model in MODELS}}


def crossover_rows(data):
    """Per scene and model with cells on both sides of its model's predicted crossover rate: the 5 %
    bond onset at the rates faster and slower than it (the impact study's prediction, checked)."""
    rows = []
    for preset in PRESETS:
        for model in MODELS:
            cross = data.get("crossover", {}).get(model)
            mine = [r for r in data["rows"] if r["preset"] == preset and r["model"] == model]
            if cross is None or not any(r["log_rate"] > cross for r in mine) or not any(r["log_rate"] < cross for r in mine):
                continue
            sides = [", ".join(f"{rate_text(r['log_rate'])}: {cell_text(r['bond_onset'])}" for r in mine
                               if (r["log_rate"] > cross) == faster) for faster in (True, False)]
            rows.append([preset, MODELS[model], f"10^{fmt(cross, 3)}", *sides])
    return rows


def crossover_text(data):
    rows = crossover_rows(data)
    known = {m: c for m, c in data.get("crossover", {}).items() if c is not None}
    if not known:
        return []
    lines = ["## The impact study's crossover, checked", "",
             "The impact study (reports/impact.md) puts the rate below which the sheared scenes' first cluster "
             "contacts stop breaking bonds at " + ", ".join(f"10^{fmt(c, 3)} ({MODELS[m]})" for m, c in known.items())
             + " (each model's impact threshold over the closing first contacts' median approach speed): faster, "
             "the first contacts chip the clusters and bonds start to break at the first contacts' strains; slower, "
             "they should not. The 5 % bond onset on either side, where a scene and model ran both:", ""]
    if rows:
        lines += [table(["scene", "model", "predicted crossover", "5 % bond onset, faster rates",
                         "5 % bond onset, slower rates"], rows), ""]
    else:
        lines += ["No scene and model has run on both sides of it yet.", ""]
    return lines


def cell_text(entry, wrong=False):
    """'0.052 +- 0.004 (5 runs)', with the runs that never got there; '(dt!)' where the dt reads it wrong."""
    if entry["censored"] == entry["runs"]:
        text = f"> {fmt(entry['mean'], 2)} ({n_runs(entry['runs'])}, none reached it)"
    elif entry.get("first_row") == entry["runs"]:
        text = f"<= {fmt(entry['first_strain'], 2)} ({n_runs(entry['runs'])}, every one by its first record)"
    elif entry.get("first_row"):
        text = (f"{fmt(entry['mean'], 2)} +- {fmt(entry['se'], 1)} ({n_runs(entry['runs'])}, {entry['first_row']} by "
                f"their first record: an upper bound)")
    else:
        text = f"{fmt(entry['mean'], 2)} +- {fmt(entry['se'], 1)}" if entry["runs"] > 1 else fmt(entry["mean"], 2)
        text += f" ({n_runs(entry['runs'])}" + (f", {entry['censored']} not reached: a lower bound)" if entry["censored"]
                                              else ")")
    return text + (" (dt!)" if wrong else "")


def entry_verdict(entry, key):
    """What the time-step studies say of one reading's dt."""
    study = entry["verdict_study"]
    if study is None:
        return "untested"
    if study.startswith("the reference dt"):
        return study
    return ("inadequate" if entry["inadequate"] else "adequate") + f" ({study})"


def verdict_text(row):
    """What the time-step studies say of the dts the cell's readings are at (one text where they agree)."""
    texts = {key: entry_verdict(row[key], key) for key in READINGS}
    if len(set(texts.values())) == 1:
        return next(iter(texts.values()))
    return "; ".join(f"{READINGS[k]}: {t}" for k, t in texts.items())


def row_field(row, field, fmt_one):
    """One field of the row's readings: one text where they agree, else each named."""
    values = {k: fmt_one(row[k][field]) for k in READINGS}
    if len(set(values.values())) == 1:
        return next(iter(values.values()))
    return ", ".join(f"{v} ({READINGS[k]})" for k, v in values.items())


def report_text(data, figures, output):
    rows = [[r["preset"], MODELS[r["model"]], rate_text(r["log_rate"]), row_field(r, "dt", fmt),
             *(cell_text(r[k], k in r["dt_inadequate_for"]) for k in READINGS), verdict_text(r),
             row_field(r, "gamma_reached", lambda g: fmt(g, 2)), row_field(r, "archives", ", ".join)]
            for r in data["rows"]]
    png = figures / f"{NAME}.png"
    return "\n".join([
        "# The onset of fragmentation against the shear rate", "",
        f"Every committed archive that holds runs of a scene at a rate ({', '.join(data['sources'])}), "
        f"rigid-cluster start, per scene, model, rate and reading the runs at the smallest dt of the cell whose "
        "runs all reach the reading, else at the dt whose runs reach furthest (the dt column names each reading's "
        "where they differ); "
        f"the paper puts the onset near gamma {fmt(data['paper_onset'])} (\"{PAPER['onset']['quote']}\"). "
        "Mean +- standard error over seeds; a run that never reaches a reading counts at the strain it "
        "reached, so a cell with such runs is a lower bound; a run there by its first record (left-censored: "
        "it crossed somewhere before) counts at that record, so a cell with such runs is an upper bound, and one "
        "where every run is says '<= the first record'. (dt!): the time-step studies find the cell's dt "
        "inadequate for that reading (results/dt_verdicts.json, `make dt-verdicts`). A rate no committed archive "
        "holds for a scene is not here. Rebuilt from the archives by `make redraw-onset-rate` "
        "(postproc/studies/onset_rate.py).", "",
        table(["scene", "model", "gamma_dot*", "dt", *READINGS.values(), "time-step verdict", "read to gamma",
               "archives"], rows), "",
        f"![onset against rate]({link(png, output)})", "", *crossover_text(data)])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--figures", default=None, help=f"where the json goes (default figures/{NAME})")
    p.add_argument("--output", default=None, help=f"the report (default reports/{NAME}.md)")
    args = p.parse_args(argv)
    sources = [paths.RESULTS / s for s in ARCHIVES if (paths.RESULTS / s).is_dir()]
    if not sources:
        raise SystemExit(f"{NAME}: none of the archives {', '.join(ARCHIVES)} is in results/")
    data = measure(sources, verdicts.read())
    cli.write_result_and_report(NAME, data, args.figures, args.output, report_text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
