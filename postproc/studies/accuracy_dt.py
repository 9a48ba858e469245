"""Time step against accuracy: python3 -m postproc.studies.accuracy_dt runs/accuracy_dt

Reads a study whose runs differ in dt (materials/sweeps/accuracy_dt.table,
accuracy_dt_lite.table), and per rate compares each dt's ensemble with that
of the smallest dt (the reference) on the observables of postproc/accuracy.py,
the readings made of <k> early in a run included (TIME_STEP_OBSERVABLES);
the largest adequate dt is the largest up to which every dt is adequate (its
effect below seed-to-seed noise). The dt of each run is the one its run.json
records. Writes figures/<study>/speed_accuracy_dt.json (the numbers; the
chart is postproc/figures/speed_accuracy_dt.py); report_section(output)
turns it, with the critical time steps of results/stability.json (make
stability), into the Markdown of reports/<study>.md.
"""
import json
import sys

from postproc import cli, pairing
from postproc.base import paths
from postproc.accuracy import (K_PER_RUN, PER_RUN, ROUND_OFF, TEXT_LABELS, TIME_STEP_OBSERVABLES, compare_row, error_text,
                               horizon_of, observables)
from postproc.runs import group_by
from postproc.text import fmt, fmt_interval, link, table

STEM = "speed_accuracy_dt"


def result_file(figures_dir):
    """figures/<study>/speed_accuracy_dt.json."""
    return cli.result_file(STEM, figures_dir)


def reference_key(configs, main_variant):
    """(dt, variant) of the comparison's reference: the smallest dt of the main variant."""
    return min(dt for dt, variant in configs if variant == main_variant), main_variant


def compare(by_config, main_variant, references):
    """Errors against the smallest dt of the main variant, with their uncertainties, and the
    largest adequate dt (of the main variant). by_config: {(dt, variant): observables};
    references: {(dt, variant): the reference's observables read as far as that row's}."""
    mains = sorted(dt for dt, variant in by_config if variant == main_variant)
    reference = reference_key(by_config, main_variant)
    rows = []
    for dt, variant in sorted(by_config, key=lambda k: (k[1] != main_variant, k)):
        obs = by_config[(dt, variant)]
        row = dict(dt=dt, horizon=obs["horizon"],
                   **compare_row(obs, references[(dt, variant)], (dt, variant) == reference, TIME_STEP_OBSERVABLES))
        if variant != main_variant:
            row["variant"] = variant
        rows.append(row)
    main_rows = [r for r in rows if "variant" not in r]
    chosen = max(d for d in mains if all(r["adequate"] for r in main_rows if r["dt"] <= d))
    return {"reference_dt": mains[0], "rows": rows, "largest_adequate_dt": chosen}


def paired_differences(runs, reference, horizon):
    """Per observable of PER_RUN, read to the horizon: [mean of a run minus the reference's run on
    the same scene, 95 % low, high, pairs] (pairing.paired_by_scene). Signed, and without the
    scene-to-scene spread the two ensembles share."""
    read_to_horizon = {k: (lambda r, fn=fn: fn(r, horizon)) for k, fn in {**PER_RUN, **K_PER_RUN}.items()}
    return pairing.paired_by_scene(runs, reference, read_to_horizon)


def cell_name(preset, log_rate, several_presets):
    return f"{preset} {log_rate:g}" if several_presets else f"{log_rate:g}"


def cell_text(cell, comparison):
    """10^-2.5, or 'lite 10^-2.5' in a study of several presets."""
    rate = f"10^{float(comparison.get('log_rate', cell)):g}"
    return rate if " " not in cell else f"{comparison['preset']} {rate}"


def measure(study, min_gamma=None):
    """{cell: the comparison of its dts}, a cell per rate (per preset and rate when the study has
    several presets). A run of another variant than the study's most common one (an ablation at
    some dt) is a row of its own, compared with the same reference. Each row and the reference are
    read up to the strain both reached (its "horizon"): a dt whose runs go further is not cut
    short by another dt's shorter runs; the cell's horizon is the strain all its runs reached."""
    finished = [r for r in study.used if not r.partial]  # a run still going would cut every run's horizon
    if min_gamma is not None:  # a study in progress: only the runs that reached min_gamma
        finished = [r for r in finished if r.gamma_end >= min_gamma - 1e-6]
    main_variant = max(group_by(finished, lambda r: r.config["variant"]).items(), key=lambda kv: len(kv[1]))[0]
    presets = {r.preset for r in finished}
    result = {}
    for (preset, log_rate), runs in sorted(group_by(finished, lambda r: (r.preset, r.log_rate)).items()):
        configs = group_by(runs, lambda r: (r.config["dt"], r.config["variant"]))
        reference = configs[reference_key(configs, main_variant)]
        horizons = {key: min(horizon_of(rs), horizon_of(reference)) for key, rs in configs.items()}
        reference_at = {h: observables(reference, h, k_readings=True) for h in set(horizons.values())}  # once per strain
        comparison = compare({key: reference_at[horizons[key]] if rs is reference
                              else observables(rs, horizons[key], k_readings=True)
                              for key, rs in configs.items()}, main_variant,
                             {key: reference_at[horizons[key]] for key in configs})
        for row in comparison["rows"]:
            key = (row["dt"], row.get("variant", main_variant))
            if configs[key] is not reference:
                row["paired"] = paired_differences(configs[key], reference, horizons[key])
        comparison.update(log_rate=log_rate, preset=preset, horizon=horizon_of(runs))
        result[cell_name(preset, log_rate, len(presets) > 1)] = comparison
    return result


def main(argv=None):
    def add_arguments(parser):
        parser.add_argument("--min-gamma", type=float,
                            help="leave out the runs that did not reach this strain (a study in progress: "
                                 "its longer runs compared where they can be); written where --figures says")
    args, study = cli.start(argv, __doc__.splitlines()[0], add_arguments)
    if args.min_gamma is not None and args.figures is None:
        print("--min-gamma needs --figures: the study's own json holds every run", file=sys.stderr)
        return 2
    result = measure(study, args.min_gamma)
    cli.write_result(result_file(cli.figures_dir(study.path, args.figures)), result)
    for cell, comparison in result.items():
        print(f"{cell_text(cell, comparison)}: reference dt {comparison['reference_dt']:g}, "
              f"largest adequate dt {comparison['largest_adequate_dt']:g}")
    return 0


def stability_lines(source=None):
    """The critical time steps of make stability (results/stability.json) as Markdown lines."""
    source = paths.STABILITY_RESULTS if source is None else source
    if not source.exists():
        return ["Critical time steps: not measured yet (`make stability`).", ""]
    data = json.loads(source.read_text())
    rows = [[c["label"], fmt(c["measured_critical_dt"], 4), fmt(c["theory_critical_dt"], 4),
             fmt(c["relative_difference"], 2), c["criterion"]] for c in data["cases"]]
    return [f"Critical time steps ({paths.display(source)}); the runs use "
            f"dt = {fmt(data['run_default_dt'])} and, on the demo scene, refuse dt > "
            f"{fmt(data['run_refusal_dt'], 3)} (stability_fraction x the smaller of the one-contact and the "
            f"bond-network critical steps).", "",
            table(["case", "measured dt_c / t0", "theory", "relative difference", "criterion"], rows), ""]


def dt_text(row):
    """'0.2', or '0.2 (frictvisco_check1)' for a row of another variant."""
    return fmt(row["dt"]) + (f" ({row['variant']})" if "variant" in row else "")


def dt_study_lines(accuracy, output):
    """One time-step study's table from its speed_accuracy_dt.json."""
    if not accuracy.exists():
        return [f"Time step against accuracy ({accuracy.parent.name}): not measured yet (`make study-accuracy`).", ""]
    data = json.loads(accuracy.read_text())
    # a json written before the <k> readings were compared has only the others
    keys = [k for k in TIME_STEP_OBSERVABLES if all(k in r for c in data.values() for r in c["rows"])]
    rows = []
    for cell, comparison in data.items():
        for r in comparison["rows"]:
            rows.append([cell_text(cell, comparison), dt_text(r), fmt(r.get("horizon", comparison.get("horizon")), 2),
                         r["runs"], fmt(r["wall_s_per_strain"]), *(error_text(r[k]) for k in keys),
                         "yes" if r["adequate"] else "no"])
    chosen = ", ".join(f"{cell_text(k, v)}: {fmt(v['largest_adequate_dt'])}" for k, v in data.items())
    png = accuracy.with_suffix(".png")
    return [f"Time step against accuracy ({paths.display(accuracy)}): errors against the smallest "
            f"dt of each rate, each dt and the reference read up to the strain both reached (to gamma), "
            f"with twice the combined seed-to-seed standard error; largest dt whose "
            f"errors all stay within it (and all smaller dts too): {chosen}.", "",
            table(["gamma_dot*", "dt", "to gamma", "runs", "wall s per unit strain",
                   *(f"error of {TEXT_LABELS[k]}" for k in keys), "adequate"], rows), "",
            *paired_lines(data),
            f"![speed against accuracy]({link(png, output)})", ""]


def paired_text(entry):
    """'mean [low, high]'; a mean within round-off of the interval's ends (pairs of +-0.01 and
    round-off) reads 0."""
    diff, low, high, pairs = entry
    if pairs < 2:
        return "n/a"
    diff = 0.0 if abs(diff) <= ROUND_OFF * max(abs(low), abs(high)) else diff
    return f"{fmt(diff, 2)} {fmt_interval((low, high), 2)}"


def paired_lines(data):
    """The same comparisons paired by scene: each run minus the reference's run of the same seed."""
    keys = [k for k in TIME_STEP_OBSERVABLES if k in PER_RUN or k in K_PER_RUN]
    rows = [[cell_text(cell, comparison), dt_text(r), r["paired"]["ln_k"][3],
             *(paired_text(r["paired"][k]) if k in r["paired"] else "n/a" for k in keys)]
            for cell, comparison in data.items() for r in comparison["rows"] if "paired" in r]
    if not rows:
        return []
    return ["Paired by scene (each run minus the reference's run on the same scene, read to the same "
            "strain; mean and 95 % interval, Student's t; n/a where runs do not pair): an interval that "
            "excludes 0 is an effect of dt, however small against the seed noise above.", "",
            table(["gamma_dot*", "dt", "pairs", *(f"{TEXT_LABELS[k]} difference" for k in keys)], rows), ""]


def report_section(output, source, stability=None):
    """The report's section on the time step: the critical time steps, then the study's table from source."""
    return "\n".join(["## Speed and accuracy", ""] + stability_lines(stability) + dt_study_lines(source, output))


if __name__ == "__main__":
    raise SystemExit(main())
