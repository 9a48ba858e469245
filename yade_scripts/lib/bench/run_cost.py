"""bench_run: the library side of yade_scripts/bench_run.py (see its docstring)."""
import sys
import tempfile
from pathlib import Path

from materials import params
from postproc.base import paths
from yade_scripts.lib.bench import benchmarks
from yade_scripts.lib.scene import scene_builder
from yade_scripts.lib.sweeps import tables

STEPS = {"demo": 3162, "lite": 1264}  # the start of a run: a few seconds, 0.5 resp. 0.2 in gamma at 10^-2.5 and dt 0.05
RATES_FROM = paths.MATERIALS / "sweeps" / "demo.table"
STUDIES = ("demo", "paper")  # tables whose whole-study overhead is reported


def scheduled_event_costs(scene):
    """Seconds of one snapshot, sync reload and checkpoint of the scene sheared a little
    (the same at every rate: measured once per scene)."""
    return benchmarks.event_costs(benchmarks.bench_config(scene, Path(tempfile.mkdtemp(prefix="bench_")), 0.02))


def measure_at(scene, gamma, log_rate, defaults, repeats, event_seconds):
    """Loop times to gamma and the scheduled events' shares at one rate (defaults: the run keys, dt included)."""
    rate = 10.0 ** log_rate
    results = benchmarks.measure(scene, gamma, repeats=repeats, rate=rate, dt=defaults["dt"])
    engine, model, full = (results[k]["seconds"] for k in ("engine_only", "model", "full_run"))
    events = dict(event_seconds, startup_energy_check=results["full_run"]["seconds_in_energy_check"])
    shares = benchmarks.amortized_overhead(model / results["model"]["steps"], events, defaults, rate)
    # The rows' share from the seconds spent inside them (the difference of two loop
    # times is noisier than the rows cost itself on a shared machine).
    inside = results["full_run"]["seconds_in_rows"]
    rows = inside / (full - inside - results["full_run"]["seconds_in_energy_check"])
    results.update(log_rate=log_rate, gamma=gamma, event_seconds=events, event_overhead=shares, rows_overhead_vs_model=rows,
                   loops_difference_vs_model=full / model - 1, overhead_vs_model=rows + sum(shares.values()),
                   overhead_vs_engine_only=(full + model * sum(shares.values())) / engine - 1,
                   **split_costs(results), overhead_vs_bare=(full + model * sum(shares.values())) / bare_seconds(results) - 1)
    return results


def bare_seconds(results):
    return results["bare"]["seconds"]


def split_costs(results):
    """What the energy tracing and the broken-bond check each add to the bare engine loop."""
    bare, engine, model = bare_seconds(results), results["engine_only"]["seconds"], results["model"]["seconds"]
    return {"energy_tracing_vs_bare": engine / bare - 1, "bond_check_vs_bare": (model - engine) / bare}


def measure_whole_run(scene, log_rate, defaults, event_seconds):
    """One run to gamma 10 with the default schedule: rows, snapshots, sync reloads and
    the start-up check are timed inside the run itself; only checkpoints (one per
    checkpoint_interval_s of wall time) are charged as a share."""
    rate = 10.0 ** log_rate
    gamma = max(defaults["snapshot_strains"])
    results = benchmarks.measure(scene, gamma, repeats=1, rate=rate, snapshot_strains=defaults["snapshot_strains"],
                                 dt=defaults["dt"])
    engine, model, full = (results[k]["seconds"] for k in ("engine_only", "model", "full_run"))
    inside = results["full_run"]
    seconds = {"rows": inside["seconds_in_rows"] - inside["seconds_in_snapshots"],
               "snapshot": inside["seconds_in_snapshots"], "sync": inside["seconds_in_syncs"],
               "startup_energy_check": inside["seconds_in_energy_check"]}
    stepping = full - sum(seconds.values())
    shares = {k: v / stepping for k, v in seconds.items()}
    checkpoint = event_seconds["checkpoint"]
    shares["checkpoint"] = checkpoint / defaults["checkpoint_interval_s"]
    results.update(log_rate=log_rate, gamma=gamma, seconds_inside=dict(seconds, checkpoint=checkpoint),
                   overhead_shares=shares, overhead_vs_model=sum(shares.values()),
                   loops_difference_vs_model=full / model - 1, loops_difference_vs_engine_only=full / engine - 1,
                   **split_costs(results), overhead_vs_bare=(full + checkpoint * stepping / defaults["checkpoint_interval_s"])
                   / bare_seconds(results) - 1)
    return results


def describe_whole_run(preset, r):
    engine, model, full = (r[k]["seconds"] for k in ("engine_only", "model", "full_run"))
    seconds, shares = r["seconds_inside"], r["overhead_shares"]
    parts = ", ".join(f"{k.replace('_', ' ')} {seconds[k]:.3f} s ({100 * shares[k]:+.2f} %)" for k in shares)
    print(f"{preset} at 10^{r['log_rate']:g}, whole run to gamma {r['gamma']:g}: engine {engine:.1f} s, with bond "
          f"checks {model:.1f} s, the run {full:.1f} s ({100 * r['loops_difference_vs_model']:+.1f} %, a trajectory "
          f"of its own); inside the run: {parts} (a checkpoint: its cost per checkpoint_interval_s): recording, "
          f"fragments and checkpoints cost {100 * r['overhead_vs_model']:+.1f} % of its stepping; "
          f"{bare_text(r)}", flush=True)


def bare_text(r):
    return (f"against the bare engine loop ({r['bare']['seconds']:.2f} s, energy tracing off): energy tracing "
            f"{100 * r['energy_tracing_vs_bare']:+.1f} %, broken-bond check {100 * r['bond_check_vs_bare']:+.1f} %, "
            f"the whole run {100 * r['overhead_vs_bare']:+.1f} %")


def describe(preset, label, r):
    engine, model, full = (r[k]["seconds"] for k in ("engine_only", "model", "full_run"))
    shares, events = r["event_overhead"], r["event_seconds"]
    print(f"{preset} at 10^{r['log_rate']:g}, {label} (to gamma {r['gamma']:.3g}): engine {engine:.2f} s, with bond "
          f"checks {model:.2f} s, with rows {full:.2f} s ({100 * r['loops_difference_vs_model']:+.1f} %; inside the "
          f"rows {r['full_run']['seconds_in_rows']:.3f} s: {100 * r['rows_overhead_vs_model']:+.1f} %); start-up "
          f"energy check {events['startup_energy_check']:.3f} s once ({100 * shares['startup_energy_check']:+.2f} "
          f"% of a run to gamma 10); snapshot {events['snapshot']:.3f} s "
          f"({100 * shares['snapshot']:+.2f} %), sync {events['sync']:.3f} s ({100 * shares['sync']:+.2f} %), "
          f"checkpoint {events['checkpoint']:.3f} s ({100 * shares['checkpoint']:+.3f} %): recording, "
          f"fragments and checkpoints cost {100 * r['overhead_vs_model']:+.1f} % "
          f"({100 * r['overhead_vs_engine_only']:+.1f} % over the engine loop); {bare_text(r)}", flush=True)


def main(argv):
    """argv: presets, --dt DT (default: run_defaults.toml's), --log-rates A,B (default: the demo table's),
    --no-whole-run (only the starts of runs)."""
    argv = list(argv)
    defaults = params.read_toml(paths.RUN_DEFAULTS)
    defaults["dt"] = benchmarks.pop_option(argv, "--dt", defaults["dt"], float)
    chosen = benchmarks.pop_option(argv, "--log-rates", None)
    whole_run = "--no-whole-run" not in argv
    argv = [a for a in argv if a != "--no-whole-run"]
    presets = argv or ["demo", "lite"]
    log_rates = sorted({line.log_rate for line in tables.parse_table(RATES_FROM)} if chosen is None
                       else {float(x) for x in chosen.split(",")}, reverse=True)
    report = {"dt": defaults["dt"]}
    for preset in presets:
        scene = scene_builder.ensure_scene(preset, 0)
        report[preset] = {}
        events = scheduled_event_costs(scene)
        for log_rate in log_rates:
            window = STEPS.get(preset, STEPS["lite"]) * 10.0 ** log_rate * defaults["dt"]
            r = measure_at(scene, window, log_rate, defaults, repeats=3, event_seconds=events)
            report[preset][f"{log_rate:g}"] = r
            describe(preset, "start of a run", r)
        measured = list(report[preset].values())
        if whole_run:  # a whole run once (minutes): every share is counted inside the run, free of load changes
            r = measure_whole_run(scene, log_rates[0], defaults, events)
            report[preset][f"whole_run_{log_rates[0]:g}"] = r
            describe_whole_run(preset, r)
        for study in STUDIES:
            lines = tables.parse_table(paths.MATERIALS / "sweeps" / f"{study}.table")
            share = benchmarks.study_overhead(lines, measured, defaults)
            report[preset][f"study_{study}"] = share
            print(f"{preset}: the {study} study ({len(lines)} runs, weighted by their steps) would spend at most "
                  f"{100 * share:+.1f} % on recording, fragments and checkpoints (rows at their costliest, "
                  f"the start of a run)", flush=True)
    target = benchmarks.write_json("bench_run.json", report)
    print(f"wrote {target.relative_to(paths.ROOT)}")
    sys.exit(0)

