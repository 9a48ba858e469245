"""The paper-scene study, both models and three scales: python3 -m postproc.studies.paper_scene [STUDY ...]

make study-paper runs the paper's scene (30 000 disks) with today's model
(paper_study) and with the paper's bond dashpots (paper_study_dashpots,
compiled law), and the same lines on the demo and lite scenes (paper_rungs,
paper_rungs_dashpots); make study-slow the paper's slow rates on lite and the
paper scene (slow_rates, slow_rates_dashpots). This module reads those studies as one (by default
their committed archives in results/, those present; the time-step studies on
these scenes, CLAIM_STUDIES, join the claims and the models' baselines only) and writes
figures/paper_scene/paper_scene.json and reports/paper_scene.md:
- the paper's claims for each model and scene (postproc.studies.claims),
- the two models side by side: the dashpot model's mean minus today's model's
  at the same scene and rate, with a 95 % Welch and a paired interval, on the quantities of
  the readings study (postproc.studies.readings),
- the scale rungs: each smaller scene's errors against the paper scene, with
  its cost per unit strain (postproc.studies.accuracy_scene).
The figures 2-6 at the paper's scale are in each model's own report
(reports/paper_study.md, reports/paper_study_dashpots.md).
"""
import argparse
import dataclasses
import fnmatch
import math
from pathlib import Path

from postproc import cli, estimates
from postproc.base import paths
from postproc.paper import NOT_MEASURED
from postproc.runs import Study, group_by, group_by_rate, newest_finish, open_study, usable_runs
from postproc.studies import accuracy_scene, claims, readings
from postproc.text import fmt, fmt_interval, link, rate_text, seeds_text, table

NAME = "paper_scene"
STUDIES = ("paper_study", "paper_study_dashpots", "paper_rungs", "paper_rungs_dashpots", "slow_rates",
           "slow_rates_dashpots")
# time-step studies of today's model on these scenes and rates: their runs join the claims' cells only,
# where each claim reads a cell at the smallest dt that reaches its strain (claims.ClaimViews), and give
# the side-by-side models their baseline at the dashpot cells' dt (readings.measure's alternates)
CLAIM_STUDIES = ("accuracy_dt_paper", "accuracy_dt_paper_slow", "accuracy_dt_slow", "accuracy_dt_demo_slow",
                 "accuracy_dt_demo_fast")
TIME_STEP_PATTERN = "accuracy_dt*"
REFERENCE_PRESET = "paper"


def result_file(figures_dir=None):
    """figures/paper_scene/paper_scene.json (or in the given figures folder)."""
    return cli.result_file(NAME, figures_dir, NAME)


def default_sources():
    """The archives of the paper-scene studies (and their time-step studies) that exist in results/."""
    return [paths.RESULTS / s for s in STUDIES + CLAIM_STUDIES if (paths.RESULTS / s).is_dir()]


def claims_only(source):
    """Whether a source folder is a time-step study, whose runs only the claims read."""
    return fnmatch.fnmatchcase(Path(source).name, TIME_STEP_PATTERN)


def merged(sources, finished_only=False):
    """The runs of several study folders read as one study named paper_scene."""
    runs, skipped = [], []
    for source in sources:
        study = open_study(source, finished_only)
        runs += study.runs
        skipped += study.skipped
    used = usable_runs(runs, finished_only)
    return Study(paths.RESULTS / NAME, runs, skipped, used, group_by_rate(used), finished_only)


def subset(study, runs):
    return Study(study.path, runs, [], runs, group_by_rate(runs), study.finished_only)


def cells(study):
    """{model: {preset: [runs]}}, presets by increasing disk count."""
    out = {}
    for model, runs in group_by(study.used, readings.arm_of).items():
        by_preset = group_by(runs, lambda r: r.preset)
        out[model] = dict(sorted(by_preset.items(), key=lambda kv: max(r.n_disks for r in kv[1])))
    return out


# ---------------------------------------------------------------- measurements

def run_rows(study):
    """Per model, scene and rate: runs, seeds, time steps, strains reached and wall time (one core per run)."""
    rows = []
    for model, by_preset in cells(study).items():
        for preset, runs in by_preset.items():
            for log_rate, rs in group_by_rate(runs).items():
                wall = [r.wall_time_s for r in rs]
                rows.append({"model": model, "preset": preset, "log_rate": log_rate, "runs": len(rs),
                             "partial": sum(r.partial for r in rs), "seeds": [r.seed for r in rs],
                             "disks": max(r.n_disks for r in rs), "dt": sorted({float(r.config["dt"]) for r in rs}),
                             "gamma_reached": [min(r.gamma_reached for r in rs), max(r.gamma_reached for r in rs)],
                             "core_hours": sum(wall) / 3600, "minutes_per_run": sum(wall) / len(wall) / 60})
    return rows


def with_time_steps(runs, extra):
    """The runs of a cell and the time-step runs of the same model and scene; where one run is in both
    (the same identity, so the same rows to the shorter one's end), the one that reaches further."""
    if not runs:
        return []
    model, preset = readings.arm_of(runs[0]), runs[0].preset
    by_name = {}
    for r in list(runs) + [r for r in extra if readings.arm_of(r) == model and r.preset == preset]:
        if r.name not in by_name or r.gamma_reached > by_name[r.name].gamma_reached:
            by_name[r.name] = r
    return list(by_name.values())


def claim_rows(study, n_boot, extra=()):
    """{model: {preset: [the claims table's rows as dicts]}}, each cell with its time-step runs (extra)."""
    return {model: {preset: [dataclasses.asdict(c) for c in
                             claims.compute_claims(subset(study, with_time_steps(runs, extra)), n_boot)[0]]
                    for preset, runs in by_preset.items()}
            for model, by_preset in cells(study).items()}


def scale_rungs(study):
    """{model: {log_rate: accuracy_scene.compare(...)}} where the paper scene and a smaller one both ran."""
    out = {}
    for model, runs in group_by(study.used, readings.arm_of).items():
        for log_rate, rs in group_by_rate(runs).items():
            by_preset = accuracy_scene.by_preset(rs)
            if REFERENCE_PRESET in by_preset and len(by_preset) > 1:
                measured = {p: accuracy_scene.scene_measurements(prs) for p, prs in by_preset.items()}
                out.setdefault(model, {})[str(log_rate)] = accuracy_scene.compare(measured)
    return out


def seconds_per_t0(runs):
    """Wall seconds per unit of simulated time t0 over runs (one core each)."""
    return sum(r.wall_time_s for r in runs) / sum(r.gamma_reached / r.rate for r in runs)


def timed_paper_runs(study):
    """{model: {log_rate: [runs]}} of the paper-scene runs with a wall time and some strain."""
    paper_runs = [r for r in study.used if r.preset == REFERENCE_PRESET
                  and math.isfinite(r.wall_time_s) and r.gamma_reached > 0]
    return {model: group_by_rate(runs) for model, runs in group_by(paper_runs, readings.arm_of).items()}


def missing_costs(study):
    """{model: {log_rate: cost}} for the paper-scene rates another model ran and this one did not.

    The cost of one run to the strain the other model's runs reached, at this model's own measured
    speed on the paper scene (wall seconds per unit of simulated time t0 over its runs at the rate
    nearest the missing one, whose dt the missing lines share: a step costs more at slower rates,
    where more bonds survive, so the nearest rate's speed is the least optimistic one measured):
    what a reader needs to see why a cell is empty.
    """
    every_rate = group_by_rate([r for r in study.used if r.preset == REFERENCE_PRESET])
    out = {}
    for model, have in timed_paper_runs(study).items():
        for log_rate, rs in every_rate.items():
            if log_rate in have:
                continue
            nearest = min(have, key=lambda lr: (abs(lr - log_rate), lr))
            gamma = max(r.gamma_reached for r in rs)
            out.setdefault(model, {})[str(log_rate)] = {
                "gamma": gamma, "core_hours_per_run": seconds_per_t0(have[nearest]) * gamma / 10 ** log_rate / 3600,
                "from_rates": [nearest]}
    return out


def paper_speeds(study):
    """{model: {log_rate: {"gamma": the strain every run reached, "seconds_per_t0": ...}}} on the paper scene.

    What it costs to extend a cell's runs (gamma_max is not in a run's identity) to a strain a claim needs.
    """
    return {model: {str(log_rate): {"gamma": min(r.gamma_reached for r in rs), "seconds_per_t0": seconds_per_t0(rs)}
                    for log_rate, rs in by_rate.items()}
            for model, by_rate in timed_paper_runs(study).items()}


def measure(study, sources, n_boot=estimates.N_BOOTSTRAP, extra=None):
    """extra: the time-step studies' merged runs (the claims read them beside the cells' own)."""
    extra_runs = extra.used if extra is not None else []
    return {"sources": [str(paths.display(Path(s).resolve())) for s in sources],
            "newest_finish": newest_finish(study), "runs_read": len(study.runs), "runs_used": len(study.used),
            "runs": run_rows(study), "claims_only_runs": run_rows(extra) if extra is not None else [],
            "claims": claim_rows(study, n_boot, extra_runs), "not_run": missing_costs(study),
            "speeds": paper_speeds(study),
            # every section groups by readings.arm_of: today's model, or a run's variant by its name
            "models": readings.measure(study, extra_runs), "scales": scale_rungs(study)}


# ---------------------------------------------------------------- report

def value_cell(claim):
    """'0.31 [0.24, 0.38]: agrees' (the value and its interval as the claims table has them)."""
    value = claim["value"]
    if claim.get("left_censored"):
        return f"<= {fmt(value)} (every run by its first record): {claim['verdict']}"
    number = f"{fmt(value)} {fmt_interval(claim['interval'])}" if value is not None and math.isfinite(value) else "n/a"
    return f"{number}: {claim['verdict']}"


def not_run_cell(cost):
    """'not run: ~1.5 core-hours per run to gamma 5 (at the speed of its 10^-2.5 runs)', or 'not run'."""
    if cost is None:
        return "not run"
    rates = ", ".join(rate_text(r) for r in cost["from_rates"])
    return (f"not run: ~{fmt(cost['core_hours_per_run'])} core-hours per run to gamma {fmt(cost['gamma'])} "
            f"(at the speed of its {rates} runs)")


def short_cell(claim, speeds):
    """'not measured: 10^-3 runs end at gamma 2, ~4.1 more core-hours per run to gamma 5', or the plain cell.

    For a claim not measured because it is read at a strain some of the paper-scene runs it needs do
    not reach: what extending them would cost at their own measured speed.
    """
    strain = claim.get("strain")
    if strain is None or "no run at" in claim["verdict"]:   # not short: no run at the rates the claim reads
        return value_cell(claim)
    rates = [str(claim["log_rate"])] if claim["log_rate"] is not None else list(speeds)
    # a run's last record can fall a fraction of a step short of its target
    short = [(lr, speeds[lr]) for lr in rates if lr in speeds and speeds[lr]["gamma"] < strain * (1 - 1e-4)]
    if not short:
        return value_cell(claim)
    parts = [f"{rate_text(float(lr))} runs end at gamma {fmt(s['gamma'])}, ~"
             f"{fmt(s['seconds_per_t0'] * (strain - s['gamma']) / 10 ** float(lr) / 3600)} more core-hours per run "
             f"to gamma {fmt(strain)}" for lr, s in short]
    return "not measured: " + "; ".join(parts)


def smaller_scene_cell(by_preset, name):
    """'lite scene: 0.05 [0.02, 0.08]: disagrees' from the largest smaller scene that measured the claim, or None."""
    for preset in reversed([p for p in by_preset if p != REFERENCE_PRESET]):
        claim = next((c for c in by_preset[preset] if c["claim"] == name), None)
        if claim is not None and claim["value"] is not None and math.isfinite(claim["value"]) \
                and not claim["verdict"].startswith(NOT_MEASURED):
            return f"{preset} scene: {value_cell(claim)}"
    return None


def claims_section(data):
    """Claims at the paper's scale for both models, then every scene's verdicts."""
    models = list(data["claims"])
    paper = {m: {c["claim"]: c for c in data["claims"][m].get(REFERENCE_PRESET, [])} for m in models}
    names = list(dict.fromkeys(name for m in models for name in paper[m]))
    lines = ["## The claims at the paper's scale, both models", "",
             "Each cell: our value, its 95 % interval and the verdict (the rule and the allowed ranges are those "
             "of the per-model reports). Where the paper scene did not run a cell or its runs stop short of the "
             "strain a claim needs, the cell says what running it would cost and gives the largest smaller "
             "scene's value where that scene measured it.", ""]
    if names:
        def cell(m, name):
            claim = paper[m].get(name)
            if claim is None:
                log_rate = next(paper[x][name]["log_rate"] for x in models if name in paper[x])
                text = not_run_cell(data["not_run"].get(m, {}).get(str(log_rate)))
            elif claim["verdict"].startswith(NOT_MEASURED):
                text = short_cell(claim, data["speeds"].get(m, {}))
            else:
                return value_cell(claim)
            smaller = smaller_scene_cell(data["claims"][m], name)
            return f"{text}; {smaller}" if smaller else text
        rows = [[name, next(paper[m][name]["paper"] for m in models if name in paper[m])]
                + [cell(m, name) for m in models] for name in names]
        lines += [table(["claim", "paper (allowed range)", *models], rows), ""]
    else:
        lines += ["No paper-scene run yet.", ""]
    header, columns = ["claim"], []
    for m in models:
        for preset in data["claims"][m]:
            header.append(f"{m}: {preset}")
            columns.append({c["claim"]: c["verdict"] for c in data["claims"][m][preset]})
    every = list(dict.fromkeys(name for col in columns for name in col))
    lines += ["## What each scene gets right", "",
              "The verdict on each claim for each model and scene (the demo and lite scenes run the paper "
              "scene's lines: same rates, time steps and strains).", "",
              table(header, [[name] + [col.get(name, "-") for col in columns] for name in every]), ""]
    return lines


def models_section(data):
    """The dashpot model minus today's model, per scene and rate (the readings study's effect tables)."""
    models = data["models"]
    lines = ["## The two models side by side", ""]
    if not any(cell for rates in models["effects"].values() for cell in rates.values()):
        return lines + ["Only one model has run so far.", ""]
    lines += [f"The bond-dashpot model (the arm) against {models['baseline']} (the baseline). " + readings.EFFECT_RULE
              + " An onset of a run that never reaches its threshold counts at the run's last strain. Where a "
              "dashpot cell and today's model's cell ran at different time steps, the baseline names its dt, "
              "read from the time-step studies' runs of today's model at the dashpot cells' dt where they "
              "reach the quantity (" + ", ".join(CLAIM_STUDIES) + "), else from its own cell, and a comparison "
              "across two time steps says so.", ""]
    return lines + readings.effect_tables(models)


def scales_section(data, figures, output):
    lines = ["## The scale rungs: speed against accuracy", ""]
    if not data["scales"]:
        return lines + ["Needs the paper scene and a smaller one at the same rate and model.", ""]
    lines += [f"Each scene's transient means (gamma >= {fmt(accuracy_scene.GAMMA_FROM)}) and alpha at its last "
              "snapshot against the paper scene's, with twice the combined seed-to-seed standard error "
              "(postproc.studies.accuracy_scene): a scene is adequate when ln<k>, -Pxy, alpha and the bond onset "
              f"({fmt(100 * estimates.ONSET_BROKEN_FRACTION)} % of the bonds broken) all stay within it. "
              "Cost: wall time per unit strain of one run on one core, the runs two at a time on this "
              "2-core machine. The clusters of the demo scene are half the size (250/500 disks), which "
              "ln(<k>/<k>_0) removes from ln<k>. The last two columns are the onset strain (<k> first below "
              f"{fmt(100 * estimates.ONSET_FRACTION)} % of <k>(0)) and <k>/<k>(0) at the paper's onset, "
              "mean +- SE.", ""]
    for model, result in data["scales"].items():
        lines += [f"### {model}", "",
                  table(accuracy_scene.report_headers(), accuracy_scene.report_rows(result)), ""]
    lines += [f"![Scale rungs: error against the paper scene over cost]({link(Path(figures) / f'{NAME}.png', output)})", ""]
    return lines


def run_row(r):
    return [r["model"], r["preset"], rate_text(r["log_rate"]), r["disks"], r["runs"], r["partial"],
            seeds_text(r["seeds"]), ", ".join(fmt(dt) for dt in r["dt"]),
            f"{fmt(r['gamma_reached'][0])}..{fmt(r['gamma_reached'][1])}",
            fmt(r["core_hours"]), fmt(r["minutes_per_run"])]


def runs_section(data):
    rows = [run_row(r) for r in data["runs"]]
    return ["## Runs", "",
            "The two models are compared at the same scene, rate and seeds; dt is the time step of the "
            "cell's runs (dt 0.2 only where the time-step studies found it adequate, docs/performance.md).", "",
            table(["model", "scene", "gamma_dot*", "disks", "runs", "partial", "seeds", "dt", "gamma reached",
                   "core-hours", "wall min per run"], rows), ""] + claims_only_section(data)


def claims_only_section(data):
    """The time-step studies' runs, which only the claims read (each claim at one dt per cell)."""
    rows = data.get("claims_only_runs") or []
    if not rows:
        return []
    return ["The time-step studies' runs on these scenes (" + ", ".join(CLAIM_STUDIES) + "): the claims read "
            "them beside the cells above, each claim a cell at the smallest dt whose runs reach the claim's "
            "strain (its runs column names the dt where a cell has two); nothing else in this report does.", "",
            table(["model", "scene", "gamma_dot*", "disks", "runs", "partial", "seeds", "dt", "gamma reached",
                   "core-hours", "wall min per run"], [run_row(r) for r in rows]), ""]


def report_text(data, figures, output):
    sources = " ".join(data["sources"])
    return "\n".join([
        "# The paper's scene: both models, three scales", "",
        f"Made by `python3 -m postproc.studies.paper_scene {sources}` (the newest run finished "
        f"{data['newest_finish']}); every number below is computed from those run folders. "
        f"{data['runs_read']} runs read, {data['runs_used']} used. The figures 2-6 of the paper scene are in "
        "the per-model reports: [today's model](paper_study.md), [bond dashpots](paper_study_dashpots.md).", "",
        *runs_section(data), *claims_section(data), *models_section(data), *scales_section(data, figures, output)])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("studies", nargs="*", help="study folders (default: the archives in results/ of " +
                   ", ".join(STUDIES) + ")")
    p.add_argument("--figures", default=None, help=f"where the json goes (default figures/{NAME})")
    p.add_argument("--output", default=None, help=f"the report (default reports/{NAME}.md)")
    p.add_argument("--finished-only", action="store_true")
    p.add_argument("--n-boot", type=int, default=estimates.N_BOOTSTRAP)
    args = p.parse_args(argv)
    sources = [Path(s) for s in args.studies] or default_sources()
    missing = [str(s) for s in sources if not s.is_dir()]
    if missing or not sources:
        raise SystemExit(f"paper_scene: no study folder {', '.join(missing) or 'in results/ (' + ', '.join(STUDIES) + ')'}")
    steps = [s for s in sources if claims_only(s)]
    study = merged([s for s in sources if not claims_only(s)], args.finished_only)
    if not study.used:
        raise SystemExit(f"paper_scene: no usable run in {', '.join(map(str, sources))}")
    data = measure(study, sources, args.n_boot, merged(steps, args.finished_only) if steps else None)
    output = cli.write_result_and_report(NAME, data, args.figures, args.output, report_text)
    return output


if __name__ == "__main__":
    main()
