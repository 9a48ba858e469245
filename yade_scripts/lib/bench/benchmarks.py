"""Throughput of the shear run: the bare engine loop against the full run.

Shared by measure_throughput.py (for `make plan`) and bench_run.py (`make bench-run`).
"""
import json
import math
import shutil
import tempfile
import time
from pathlib import Path

from yade import Omega

from postproc.base import paths
from yade_scripts.lib.law.bond_registry import cohesive_law
from yade_scripts.lib.run import run_config, shear_run
from yade_scripts.lib.run.shear_run import ShearRun, resolved
from yade_scripts.lib.sweeps import planner

O = Omega()
BENCH_RATE = 10 ** -2.5


def bench_config(scene, out, gamma_max, rate=BENCH_RATE, **keys):
    """A run file in out/ for scene, without snapshots or progress lines: the loop then
    times rows and fragments; snapshots, syncs and checkpoints are timed apart (events)."""
    lines = {"scene": str(scene), "shear_rate": rate, "gamma_max": gamma_max, "output": str(out / "run"),
             "snapshot_strains": [], "progress_interval_s": 1e9, **keys}
    path = out / "bench.toml"
    path.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in lines.items()))
    return run_config.load_run_config(path)


def engine_loop(config, with_bond_checks=True, trace_energy=True):
    """Seconds for the run's steps with YADE's engines only: one O.run, or, with the
    broken-bond check (part of the contact model), steps in chunks between checks.
    trace_energy=False turns the cohesive law's energy tracing off: the bare engine
    loop (the broken-bond check reads that tracing, so a run cannot do without it)."""
    run = ShearRun(resolved(config))
    run.build()
    cohesive_law().traceEnergy = trace_energy
    start = time.perf_counter()
    if not with_bond_checks:
        O.run(run.steps_total, True)
    else:
        done = 0
        while done < run.steps_total:
            chunk = min(run.check_steps, run.steps_total - done)
            shear_run.steps(chunk)
            done += chunk
            run.registry.update_if_sheared()
    return time.perf_counter() - start, run.steps_total, len(O.bodies), {}


def timed(method, add):
    """method, with its seconds passed to add(seconds) after each call."""
    def wrapper(*args, **kwargs):
        start = time.perf_counter()
        try:
            return method(*args, **kwargs)
        finally:
            add(time.perf_counter() - start)
    return wrapper


class TimedShearRun(ShearRun):
    """A ShearRun that adds up the seconds spent in rows and health checks, in the
    start-up energy check (once per run, not per row), in snapshots (taken inside
    rows, and counted there too) and in sync reloads: a direct account of the
    overhead, free of the machine's load changes between loops."""

    def __init__(self, run):
        super().__init__(run)
        self.inside = {"seconds_in_rows": 0.0, "seconds_in_energy_check": 0.0, "seconds_in_snapshots": 0.0,
                       "seconds_in_syncs": 0.0}
        self.record = timed(self.record, lambda s: self._add("seconds_in_rows", s))
        self.quick_health_check = timed(self.quick_health_check, lambda s: self._add("seconds_in_rows", s))
        self.write_snapshot = timed(self.write_snapshot, lambda s: self._add("seconds_in_snapshots", s))
        self.sync = timed(self.sync, lambda s: self._add("seconds_in_syncs", s))

    def _add(self, key, seconds):
        self.inside[key] += seconds

    def build(self):
        super().build()
        if self.energy_check is not None:
            self.energy_check.step = timed(self.energy_check.step, lambda s: self._add("seconds_in_energy_check", s))


def full_run(config):
    """Seconds for the same steps with a row every record interval (bond refresh,
    fragments, stress, health check) and the run's loop bookkeeping; also the
    seconds spent inside the rows and the start-up check, and the rows written."""
    run = TimedShearRun(resolved(config))
    run.out.mkdir(parents=True, exist_ok=True)
    run.build()
    start = time.perf_counter()
    run.loop()
    return time.perf_counter() - start, run.steps_total, len(O.bodies), dict(run.inside, rows=run.state["rows"])


def event_costs(config, repeats=3):
    """Seconds of one snapshot, one sync reload and one checkpoint of the sheared scene
    (best of repeats); the run pays them on a schedule, not at every row."""
    run = ShearRun(resolved(config))
    run.out.mkdir(parents=True, exist_ok=True)
    run.build()
    run.loop()
    costs = {"snapshot": math.inf, "sync": math.inf, "checkpoint": math.inf}
    actions = {"snapshot": lambda: run.write_snapshot(run.config.gamma_max, run.gamma()),
               "sync": lambda: run.sync(checkpoint=False), "checkpoint": lambda: run.sync(checkpoint=True)}
    for _ in range(repeats):
        for label, action in actions.items():
            start = time.perf_counter()
            action()
            costs[label] = min(costs[label], time.perf_counter() - start)
    return costs


def sync_share(events, defaults, seconds_per_step):
    """A sync reload's cost over the stepping between two of them; 0 for a default run, which keeps
    its scene (planner.reload_every)."""
    every = planner.reload_every(defaults)
    return 0.0 if every is None else events["sync"] / (every * seconds_per_step)


def amortized_overhead(seconds_per_step, events, defaults, rate):
    """Each event's cost as a fraction of the stepping time between two of its occurrences
    in a run at this rate with the default schedule (run_defaults.toml)."""
    snapshot_strains = defaults["snapshot_strains"]
    steps_per_run = max(snapshot_strains) / (rate * defaults["dt"])
    return {
        "startup_energy_check": events["startup_energy_check"] / (steps_per_run * seconds_per_step),
        "snapshot": events["snapshot"] * len(snapshot_strains) / (steps_per_run * seconds_per_step),
        "sync": sync_share(events, defaults, seconds_per_step),
        "checkpoint": events["checkpoint"] / defaults["checkpoint_interval_s"],
    }


def measure(scene, gamma_max, repeats=1, rate=BENCH_RATE, **keys):
    """Best-of-repeats times of the four loops on one scene, side by side (keys: more
    run-file keys, e.g. snapshot_strains).

    The repeats are interleaved (bare, engine, model, full, bare, ...), so that a
    change in the machine's load hits the four alike: bare is YADE's engines with
    the energy tracing off, engine_only with it on, model adds the broken-bond check,
    full_run is the run's whole loop.
    """
    loops = (("bare", lambda c: engine_loop(c, False, False)), ("engine_only", lambda c: engine_loop(c, False)),
             ("model", engine_loop), ("full_run", full_run))
    results = {}
    for _ in range(repeats):
        for label, function in loops:
            folder = Path(tempfile.mkdtemp(prefix="bench_"))
            try:
                seconds, steps, disks, inside = function(bench_config(scene, folder, gamma_max, rate, **keys))
            finally:
                shutil.rmtree(folder, ignore_errors=True)
            if label not in results or seconds < results[label]["seconds"]:
                results[label] = dict(inside, seconds=seconds, steps=steps, disks=disks,
                                      disk_steps_per_s=steps * disks / seconds)
    return results


def pop_int_option(args, flag, default):
    """The integer after flag in args (removed from args with it), or default."""
    return pop_option(args, flag, default, int)


def pop_option(args, flag, default, kind=str):
    """kind(the word after flag in args) (both removed from args), or default."""
    if flag not in args:
        return default
    k = args.index(flag)
    value = kind(args[k + 1])
    del args[k:k + 2]
    return value


def write_json(name, data):
    paths.RESULTS.mkdir(exist_ok=True)
    target = paths.RESULTS / name
    target.write_text(json.dumps(data, indent=1))
    return target


def study_overhead(lines, measured, defaults):
    """Overhead of a whole study (sweep-table lines), weighted by each run's steps.

    From one scene's measurements at several rates: the costliest row (seconds
    inside a row per second of stepping, times steps per row, is rate-free),
    the events' costs, and the seconds per step. Each run then pays its rows,
    snapshots, syncs and checkpoints at its own rate and length.
    """
    row_cost = max(m["full_run"]["seconds_in_rows"] / m["full_run"]["rows"] for m in measured)
    step_s = min(m["model"]["seconds"] / m["model"]["steps"] for m in measured)
    events = {k: min(m["event_seconds"][k] for m in measured)
              for k in ("startup_energy_check", "snapshot", "sync", "checkpoint")}
    total_steps = weighted = 0.0
    for line in lines:
        steps_per_row = max(1, round(defaults["record_interval"] / (line.shear_rate * defaults["dt"])))
        steps = line.gamma_max / (line.shear_rate * defaults["dt"])
        snapshots = sum(1 for g in defaults["snapshot_strains"] if g <= line.gamma_max)
        share = (row_cost / (steps_per_row * step_s) + sync_share(events, defaults, step_s)
                 + (snapshots * events["snapshot"] + events["startup_energy_check"]) / (steps * step_s)
                 + events["checkpoint"] / defaults["checkpoint_interval_s"])
        total_steps += steps
        weighted += share * steps
    return weighted / total_steps
