"""Sweep tables: one run per line, in YADE's batch-table format, for three executors.

    python3 yade_scripts/sweep.py makefile TABLE   # runs/<study>/sweep.mk for make -j
    python3 yade_scripts/sweep.py sbatch TABLE     # runs/<study>/sweep.sbatch, a SLURM job array
    python3 yade_scripts/sweep.py summary TABLE    # done / failed / missing, exit 1 unless all done
    python3 yade_scripts/sweep.py plan TABLE results/throughput.json   # runs, steps, core-hours, disk

The study is the table's file name without suffix; run folders are
runs/<study>/<preset>_rate<log_rate>_seed<NN>_<variant>_dt<dt>_<start>_<hash>,
the hash of the run's identity (yade_scripts/lib/run_config.py: the resolved
material, variant, scene parameters and run keys), so that a changed default
gives new folders and never renames or reuses old ones. A line's make target
is its folder's stamp .done-gamma<gamma_max>: a raised gamma_max is a new
target, and the run it starts extends the finished one.
yade-batch reads the same file: `yade-batch TABLE yade_scripts/sweep_run.py`.
"""
import json
import math
import re
import shlex
import sys
import tomllib
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from materials import params
from postproc.base import paths
from postproc.base.runfolder import RunFolder
from yade_scripts.lib import run_config, scene_builder

REQUIRED = ("preset", "log_rate", "seed", "gamma_max")
OPTIONAL = ("description", "dt", "variant", "start", "cpus", "time", "mem", "local")
# local = no: a line meant for a cluster (sweep.sbatch runs it; make sweep leaves it out of `all`)
LOCAL_VALUES = ("yes", "no")
SLURM_DEFAULTS = {"cpus": "1", "time": "1-00:00:00", "mem": "2G"}
SLURM_TIME = re.compile(r"^(\d+-)?\d{1,2}:\d{2}:\d{2}$|^\d+$")
SLURM_MEM = re.compile(r"^\d+[KMGT]?$")


class TableError(ValueError):
    """A sweep table line that cannot be run."""


@dataclass(frozen=True)
class SweepLine:
    table: Path
    lineno: int
    preset: str
    log_rate: float
    seed: int
    gamma_max: float
    dt: float
    variant: str
    start: str
    cpus: int
    time: str
    mem: str
    local: bool = True

    @property
    def study(self):
        return self.table.stem

    @property
    def shear_rate(self):
        return 10.0 ** self.log_rate

    @cached_property
    def physics(self):
        """The identity of this line's run, as the run will compute it from its files."""
        defaults = run_defaults()
        keys = {"shear_rate": self.shear_rate, "dt": self.dt, "start": self.start,
                "record_interval": defaults["record_interval"], "seed": self.seed}
        material = params.load_material(run_config.resolve(defaults["material"]))
        return run_config.physics(keys, material, params.load_variant(self.variant),
                                  scene_builder.preset_scene_parameters(self.preset, self.seed))

    @cached_property
    def identity(self):
        return run_config.identity_hash(self.physics)

    @property
    def name(self):
        return (f"{self.preset}_rate{self.log_rate:+.1f}_seed{self.seed:02d}_{self.variant}_dt{self.dt:g}"
                f"_{self.start}_{self.identity}")

    @property
    def run_dir(self):
        return study_dir(self.table) / self.name

    @property
    def config_file(self):
        return study_dir(self.table) / paths.STUDY_CONFIGS / f"{self.name}.toml"

    @property
    def log_file(self):
        return study_dir(self.table) / paths.STUDY_LOGS / f"{self.name}.log"

    @property
    def done_stamp(self):
        return RunFolder(self.run_dir).done_stamp(self.gamma_max)

    @property
    def scene(self):
        return paths.scene_file(self.preset, self.seed)

    @property
    def steps(self):
        return int(round(self.gamma_max / (self.shear_rate * self.dt)))

    def run_config(self):
        """The run file's keys for this line (paths relative to the repository root)."""
        return {
            "scene": str(self.scene.relative_to(paths.ROOT)), "shear_rate": self.shear_rate,
            "gamma_max": self.gamma_max, "dt": self.dt, "variant": self.variant, "start": self.start,
            "seed": self.seed, "output": str(self.run_dir.relative_to(paths.ROOT)),
            "snapshot_strains": [g for g in run_defaults()["snapshot_strains"] if g <= self.gamma_max],
        }


def run_defaults():
    with open(paths.RUN_DEFAULTS, "rb") as handle:
        return tomllib.load(handle)


def presets():
    with open(paths.SCENE_PRESETS, "rb") as handle:
        return {k: v for k, v in tomllib.load(handle).items() if isinstance(v, dict)}


def study_dir(table):
    return paths.RUNS / Path(table).stem


def _number(text, kind, where, column):
    try:
        return kind(text)
    except ValueError:
        raise TableError(f"{where}: column '{column}' = {text!r} is not {'an integer' if kind is int else 'a number'}") from None


def parse_table(table):
    """Every line of a sweep table, checked; a bad line raises TableError naming it."""
    table = Path(table)
    try:
        raw = table.read_text().splitlines()
    except OSError as error:
        raise TableError(f"{table}: cannot read the table ({error.strerror})") from None
    cleaned = [(n, re.sub(r"\s*#.*", "", text).split()) for n, text in enumerate(raw, start=1)]
    cleaned = [(n, fields) for n, fields in cleaned if fields]
    if not cleaned:
        raise TableError(f"{table}: the table is empty")
    header_line, header = cleaned[0]
    header = [h.rstrip("!") for h in header]
    unknown = [h for h in header if h not in REQUIRED + OPTIONAL]
    if unknown:
        raise TableError(f"{table}:{header_line}: unknown column '{unknown[0]}' (known: {', '.join(REQUIRED + OPTIONAL)})")
    missing = [h for h in REQUIRED if h not in header]
    if missing:
        raise TableError(f"{table}:{header_line}: missing column '{missing[0]}'")
    defaults = run_defaults()
    known_presets = presets()
    # each variant's time step for the lines that set none, read once per table
    variant_dts = {name: params.load_variant(name).run_dt(defaults["dt"]) for name in params.variant_names()}
    lines, previous, names = [], None, {}
    for lineno, fields in cleaned[1:]:
        where = f"{table}:{lineno}"
        if len(fields) != len(header):
            raise TableError(f"{where}: {len(fields)} values for {len(header)} columns")
        values = dict(zip(header, fields))
        for key, value in values.items():
            if value == "=":
                if previous is None:
                    raise TableError(f"{where}: '=' in column '{key}' but there is no line above")
                values[key] = previous[key]
        previous = values
        if values.get("local", "yes") not in LOCAL_VALUES:
            raise TableError(f"{where}: local {values['local']!r} must be yes or no")
        variant = values.get("variant", defaults["variant"])
        if variant not in variant_dts:
            raise TableError(f"{where}: unknown variant '{variant}' (known: {', '.join(variant_dts)})")
        line = SweepLine(
            table=table, lineno=lineno, preset=values["preset"],
            log_rate=_number(values["log_rate"], float, where, "log_rate"),
            seed=_number(values["seed"], int, where, "seed"),
            gamma_max=_number(values["gamma_max"], float, where, "gamma_max"),
            dt=_number(values.get("dt", str(variant_dts[variant])), float, where, "dt"),
            variant=variant, start=values.get("start", defaults["start"]),
            cpus=_number(values.get("cpus", SLURM_DEFAULTS["cpus"]), int, where, "cpus"),
            time=values.get("time", SLURM_DEFAULTS["time"]), mem=values.get("mem", SLURM_DEFAULTS["mem"]),
            local=values.get("local", "yes") == "yes",
        )
        if line.preset not in known_presets:
            raise TableError(f"{where}: unknown preset '{line.preset}' (known: {', '.join(known_presets)})")
        if line.seed < 0 or line.gamma_max <= 0 or line.dt <= 0 or line.cpus < 1 or not math.isfinite(line.log_rate):
            raise TableError(f"{where}: seed must be >= 0, gamma_max and dt > 0, cpus >= 1")
        if not SLURM_TIME.match(line.time) or not SLURM_MEM.match(line.mem):
            raise TableError(f"{where}: time {line.time!r} or mem {line.mem!r} is not in SLURM's format")
        if line.name in names:
            raise TableError(f"{where}: same run as line {names[line.name]} ({line.name})")
        names[line.name] = lineno
        lines.append(line)
    if not lines:
        raise TableError(f"{table}: the table has a header but no run")
    return lines


def line_by_number(table, lineno):
    for line in parse_table(table):
        if line.lineno == lineno:
            return line
    raise TableError(f"{table}: no run on line {lineno}")


def disks_of(preset):
    p = presets()[preset]
    return p["n_small"] * p["N_small"] + p["n_large"] * p["N_large"]


def relative(path):
    """A path for the generated files: relative to the repository root where it lies inside."""
    path = Path(path).resolve()
    return shlex.quote(str(path.relative_to(paths.ROOT) if path.is_relative_to(paths.ROOT) else path))


def write_makefile(table):
    """runs/<study>/sweep.mk: one target per run folder (its .done stamp), slowest first.

    `all` leaves out the lines whose run is already done (run_status): a run
    unpacked from an archive (postproc/archive.py) or finished by another
    executor is never started again, and its scene (30 000 disks for the paper
    preset) is not built for it. It leaves out the lines marked local = no too
    (meant for a cluster: sweep.sbatch has them). Their rules stay, to be made by name.
    """
    lines = sorted(parse_table(table), key=lambda l: -l.steps * disks_of(l.preset))
    pending = [l for l in lines if l.local and run_status(l) != "done"]
    target = study_dir(table) / "sweep.mk"
    target.parent.mkdir(parents=True, exist_ok=True)
    (study_dir(table) / paths.STUDY_LOGS).mkdir(exist_ok=True)
    table_arg = relative(Path(table).resolve())
    out = [f"# Written by yade_scripts/sweep.py from {table_arg}; run from the repository root.",
           "YADE ?= yade", "PYTHON ?= python3", "SHELL := /bin/bash", ".SHELLFLAGS := -o pipefail -c", "",
           "all: " + " ".join(relative(l.done_stamp) for l in pending), ""]
    for line in lines:
        out += [f"{relative(line.done_stamp)}: {relative(line.scene)}",
                f"\t$(YADE) -n -x yade_scripts/sweep_run.py {table_arg} {line.lineno} 2>&1 | tee {relative(line.log_file)}"
                " | sed -un -E '/^(\\S+: gamma|sweep_run|shear)/p'", ""]
    for scene in sorted({(l.preset, l.seed) for l in lines}):
        scene_file = paths.scene_file(*scene)
        log = study_dir(table) / paths.STUDY_LOGS / f"scene_{scene_file.stem}.log"
        out += [f"{relative(scene_file)}:",
                f"\t$(YADE) -n -x yade_scripts/build_scene.py {scene[0]} {scene[1]} > {relative(log)} 2>&1",
                f"\t$(PYTHON) -m postproc.figures.scene {relative(scene_file)} >> {relative(log)} 2>&1", ""]
    out.append(".PHONY: all")
    target.write_text("\n".join(out) + "\n")
    return target


def write_sbatch(table):
    """runs/<study>/sweep.sbatch: one array task per line; a requeued task resumes from its checkpoint."""
    lines = parse_table(table)
    first = lines[0]
    uniform = all((l.cpus, l.time, l.mem) == (first.cpus, first.time, first.mem) for l in lines)
    target = study_dir(table) / "sweep.sbatch"
    target.parent.mkdir(parents=True, exist_ok=True)
    (study_dir(table) / paths.STUDY_LOGS).mkdir(exist_ok=True)
    table_path = shlex.quote(str(Path(table).resolve()))
    numbers = " ".join(str(l.lineno) for l in lines)
    resources = " ".join(f"{l.cpus}:{l.time}:{l.mem}" for l in lines)
    text = f"""#!/bin/bash
# Written by yade_scripts/sweep.py from {table_path}. Submit: sbatch {shlex.quote(str(target))}
#SBATCH --job-name={first.study}
#SBATCH --array=0-{len(lines) - 1}
#SBATCH --cpus-per-task={max(l.cpus for l in lines)}
#SBATCH --time={first.time if uniform else max(lines, key=lambda l: l.steps).time}
#SBATCH --mem={first.mem if uniform else max(lines, key=lambda l: l.steps).mem}
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output={shlex.quote(str(study_dir(table) / 'logs'))}/slurm_%A_%a.log
set -euo pipefail
cd {shlex.quote(str(paths.ROOT))}
LINES=({numbers})
# per-line resources (cpus:time:mem), for reference and for splitting the array by hand
RESOURCES=({resources})
LINE=${{LINES[$SLURM_ARRAY_TASK_ID]}}
THREADS=${{SLURM_CPUS_PER_TASK:-1}}
export OMP_NUM_THREADS=$THREADS
# jemalloc where the node has it (the results do not depend on it; a step is faster)
if [ -e {shlex.quote(str(paths.JEMALLOC))} ]; then export LD_PRELOAD={shlex.quote(str(paths.JEMALLOC))}${{LD_PRELOAD:+ $LD_PRELOAD}}; fi
exec yade -n -j "$THREADS" -x yade_scripts/sweep_run.py {table_path} "$LINE"
"""
    target.write_text(text)
    target.chmod(0o755)
    return target


STATUSES = ("done", "short", "started", "failed", "missing", "differs")


def run_status(line):
    """The line's run as its folder records it, compared with the table line:
    done (finished to the line's gamma_max), short (finished to a smaller strain:
    the next sweep extends it), started (running now, or stopped without a failure,
    e.g. killed: a folder cannot tell the two apart; the next sweep resumes it),
    failed, missing, or differs (the folder holds another run: its identity or
    recorded configuration is not the line's)."""
    folder = RunFolder(line.run_dir)
    if not folder.run_json.exists():
        return "failed" if line.log_file.exists() and line.log_file.stat().st_size else "missing"
    recorded = json.loads(folder.run_json.read_text())
    current = dict(run_defaults(), **line.run_config())
    if recorded.get("identity") != line.identity or run_config.same_run(recorded.get("config", {}), current):
        return "differs"
    status = recorded.get("status", "")
    if status == "finished":
        half_step = 0.5 * line.shear_rate * line.dt
        return "done" if recorded.get("gamma_reached", 0.0) >= line.gamma_max - half_step else "short"
    if status == "running":
        return "started"
    return "failed" if status.startswith("failed") or line.log_file.exists() else "missing"


def summary(table):
    rows = [(line, run_status(line)) for line in parse_table(table)]
    for line, status in rows:
        where = f"  (log {relative(line.log_file)})" if status in ("failed", "started") and line.log_file.exists() else ""
        print(f"{status:8s} {line.name}{where}")
    counts = {s: sum(1 for _, st in rows if st == s) for s in STATUSES}
    print(f"{Path(table).name}: " + ", ".join(f"{counts[s]} {s}" for s in STATUSES))
    return counts["done"] == len(rows)


# Disk use per run, from the formats of yade_scripts/shear_state.py: a snapshot
# holds ~19 float64 per disk (compressed ~0.7), a checkpoint ~400 bytes per disk
# (measured on the demo scene, gzip), a timeseries row ~300 bytes.
SNAPSHOT_BYTES_PER_DISK = 19 * 8 * 0.7
CHECKPOINT_BYTES_PER_DISK = 400
ROW_BYTES = 300


# per core: the whole run loop (make bench-throughput); with the plugin's collider trigger where the
# benchmark found it, as the runs of that machine use it
THROUGHPUT_KEYS = ("run_loop_plugin_disk_steps_per_s", "run_loop_disk_steps_per_s")
# per core: the run loop after a sync reload, where a run's steps past its first sync_steps are;
# compacted where the benchmark found the plugin's SceneCompactor, as the runs of that machine do
RELOADED_KEYS = ("reloaded_compacted_disk_steps_per_s", "reloaded_disk_steps_per_s")
# a dashpot variant's run loop over the stock one's, in-round (make bench-throughput), by how the
# variant adds its dashpots: the plugin's compiled laws (with its trigger, against the trigger's run
# loop) or the Python engine; both at the variant's own dt, as its lines run
VARIANT_RATIO_KEYS = {"compiled": "bond_dashpots_compiled_over_run_loop_plugin",
                      "python": "bond_dashpots_over_run_loop"}


class ThroughputError(ValueError):
    """No usable throughput in the file given to plan."""


def read_throughput(source):
    """{preset: (disks, disk-steps/s, what, disk-steps/s after a reload or None, {dashpot kind: its
    run loop over the stock one (VARIANT_RATIO_KEYS)})} from
    results/throughput.json (its "presets", each with its run-loop numbers per core), or from a
    number (every preset alike, before and after reloads)."""
    if isinstance(source, (int, float)):
        return {None: (None, float(source), "given on the command line", None, {})}
    try:
        data = json.loads(Path(source).read_text())
    except (OSError, ValueError) as error:
        raise ThroughputError(f"cannot read throughput file {source}: {error} (make bench-throughput writes it)")
    measured = {}
    for preset, entry in data.get("presets", {}).items():
        built = next((k for k in THROUGHPUT_KEYS if entry.get(k)), None)
        rate = entry.get(built) if built else None
        if rate:
            load = entry.get("load") or [[None]]
            load = load[0][0] if load and load[0] else None
            key = next((k for k in RELOADED_KEYS if entry.get(k)), None)
            reloaded = entry.get(key) if key else None
            what = (f"{preset}'s run loop per core, {entry.get('measured', '?')}"
                    + (" (the plugin's trigger)" if built == THROUGHPUT_KEYS[0] else "")
                    + (f", load {load:.1f}" if load is not None else "")
                    + (f"; after a reload {float(reloaded):.3g}" if reloaded else "")
                    + (" (compacted: the plugin)" if key == RELOADED_KEYS[0] else ""))
            ratios = entry.get("ratios") or {}
            factors = {kind: float(ratios[key]) for kind, key in VARIANT_RATIO_KEYS.items() if ratios.get(key)}
            measured[preset] = (entry.get("disks") or disks_of(preset), float(rate), what,
                                float(reloaded) if reloaded else None, factors)
    if not measured and data.get("disk_steps_per_s"):  # the file's old form: one bare-loop number
        measured["demo"] = (data.get("disks") or disks_of("demo"), float(data["disk_steps_per_s"]),
                            "the old single number (demo's bare loop): run make bench-throughput", None, {})
    if not measured:
        raise ThroughputError(f"{source} holds no run-loop throughput (make bench-throughput writes it)")
    return measured


def nearest_by_disks(preset, candidates, disks=None):
    """Of the candidate presets, the one nearest to preset in disk count (disks: a preset's count,
    by default disks_of); ties by name."""
    disks = disks or disks_of
    return min(candidates, key=lambda p: (abs(math.log(disks(p) / disks_of(preset))), p))


def nearest_measured(preset, measured, candidates=None):
    """Of the measured presets (or those of them in candidates), the one nearest to preset in disk count."""
    return nearest_by_disks(preset, candidates or measured, lambda p: measured[p][0])


def throughput_for(preset, measured):
    """(disk-steps/s, the preset it comes from, note, disk-steps/s after a reload): the preset's
    own numbers, else those of the measured preset nearest in disk count (a disk's cost grows
    with the scene), said so. Without a number after a reload, the run loop's stands for it."""
    if None in measured:
        return measured[None][1], None, measured[None][2], measured[None][1]
    if preset in measured:
        return measured[preset][1], preset, measured[preset][2], measured[preset][3] or measured[preset][1]
    disks = disks_of(preset)
    nearest = nearest_measured(preset, measured)
    return (measured[nearest][1], nearest,
            f"{preset} not measured: {nearest}'s number ({measured[nearest][0]} disks, against {disks}); "
            f"make bench-throughput PRESETS={preset} measures it", measured[nearest][3] or measured[nearest][1])


def dashpot_kind(variant):
    """"compiled" or "python" for a variant that adds the paper's dashpots (by how), else None."""
    info = params.load_variant(variant)
    return "compiled" if info.uses_compiled_laws else "python" if info.has_dashpot_engine else None


def variant_factor(kind, preset, measured):
    """(a dashpot variant's run loop over the stock one, note): the preset's own in-round ratio, else
    that of the measured preset nearest in disk count, said so; 1 when no preset has one."""
    if None in measured:
        return 1.0, "a number given on the command line: the same for every variant"
    having = [p for p in measured if kind in measured[p][4]]
    if not having:
        return 1.0, (f"not measured (make bench-throughput times it{' where the plugin is built' if kind == 'compiled' else ''}): "
                     "costed as a stock step")
    source = preset if preset in having else nearest_measured(preset, measured, having)
    return measured[source][4][kind], f"{source}'s in-round ratio" + ("" if source == preset else f", {preset} not measured")


def planned_seconds(steps, disks, fresh, reloaded, sync_steps):
    """Core seconds of a run of `steps` steps: its first sync_steps at the run loop's rate on the
    built scene, the rest at its rate after a reload (an exact_resume run reloads the scene at every
    sync point); sync_steps None: every step on the built scene (a default run keeps its scene)."""
    first = steps if sync_steps is None else min(steps, sync_steps)
    return (first / fresh + (steps - first) / reloaded) * disks


def measured_run(line):
    """(steps done, core seconds) of this line's run, from its folder in runs/ or in its study's archive
    in results/ (the recorded wall time times the threads), or None when neither holds a timed run of it."""
    for folder in (line.run_dir, paths.RESULTS / line.study / line.name):
        path = RunFolder(folder).run_json
        if not path.exists():
            continue
        try:
            info = json.loads(path.read_text())
        except ValueError:
            continue
        if info.get("identity") == line.identity and info.get("wall_time_s") and info.get("steps_done"):
            return int(info["steps_done"]), float(info["wall_time_s"]) * int(info.get("threads") or 1)
    return None


def cell_of(line):
    """The lines whose runs cost alike per step: same scene preset, rate, variant, time step and start."""
    return line.preset, line.log_rate, line.variant, line.dt, line.start


THREADS_JSON = "threads.json"  # make bench-threads


def read_thread_efficiency(path=None):
    """{preset: {threads: core efficiency}} from results/threads.json (make bench-threads), or {}."""
    try:
        data = json.loads(Path(path or paths.RESULTS / THREADS_JSON).read_text())
    except (OSError, ValueError):
        return {}
    return {preset: {int(n): float(row["efficiency"]) for n, row in entry.get("threads", {}).items()
                     if row.get("efficiency")} for preset, entry in data.get("presets", {}).items()}


def thread_efficiency(preset, threads, efficiencies):
    """(core efficiency of a run on `threads` threads, note): 1 for one thread; else the preset's
    measured value (or the nearest measured preset's), at the largest measured count <= threads,
    said so; 1 and "not measured" when nothing is measured."""
    if threads == 1:
        return 1.0, None
    having = {p: e for p, e in efficiencies.items() if any(1 < n <= threads for n in e)}
    if not having:
        return 1.0, f"{threads} threads: efficiency not measured (make bench-threads), costed as 1"
    source = preset if preset in having else nearest_by_disks(preset, having)
    count = max(n for n in having[source] if 1 < n <= threads)
    note = f"{source}'s measured efficiency at {count} threads" + ("" if source == preset else f", {preset} not measured")
    return having[source][count], note + ("" if count == threads else f" (none measured at {threads})")


def reload_every(defaults):
    """The steps between reloads of a run with these run defaults: sync_steps where exact_resume
    reloads at every sync point, None where the run keeps its scene (run_defaults.toml)."""
    return defaults["sync_steps"] if defaults.get("exact_resume", True) else None


def plan(table, throughput):
    """Print runs, steps, core-hours and disk of a table; throughput: the results/throughput.json
    path, or its read_throughput dict, or one number in disk-steps/s for every preset. Each line
    uses its own preset's run-loop numbers (or the nearest measured preset's, said so): on the
    built scene, and with exact_resume after a reload past its first sync_steps (planned_seconds).
    A line of cpus = N runs on N threads: its core-hours are the one-thread ones over the measured
    core efficiency at N threads (results/threads.json, make bench-threads).

    Lines whose runs exist (runs/ or the study's archive in results/) show their measured
    core-hours; what is left is costed at the measured rate of its cell (same preset, rate,
    variant, dt and start) where a run of the cell has one, since a step's cost depends on how
    many bonds survive, which the preset's single throughput does not see."""
    measured = throughput if isinstance(throughput, dict) else read_throughput(throughput)
    lines = parse_table(table)
    defaults = run_defaults()
    sync = reload_every(defaults)
    used = {}
    for preset in dict.fromkeys(line.preset for line in lines):
        used[preset] = throughput_for(preset, measured)
        rate, source, note, _ = used[preset]
        print(f"throughput for {preset}: {rate:.3g} disk-steps/s ({note})")
    factors = {}
    for preset, variant in dict.fromkeys((line.preset, line.variant) for line in lines):
        kind = dashpot_kind(variant)
        factors[preset, variant] = variant_factor(kind, preset, measured) if kind else (1.0, None)
        if kind:
            factor, note = factors[preset, variant]
            print(f"variant {variant} on {preset}: {factor:.3g} x the stock run loop's rate per disk-step at its "
                  f"own dt ({kind} dashpots; {note})")
    efficiencies = read_thread_efficiency()
    threads = {}
    for preset, cpus in dict.fromkeys((line.preset, line.cpus) for line in lines):
        threads[preset, cpus] = thread_efficiency(preset, cpus, efficiencies)
        if cpus > 1:
            print(f"threads for {preset} at cpus = {cpus}: core efficiency {threads[preset, cpus][0]:.3g} "
                  f"({threads[preset, cpus][1]})")
    timed = {line: measured_run(line) for line in lines}
    cell_rates = {}
    for line, run in timed.items():
        if run is not None:
            cell_rates.setdefault(cell_of(line), []).append(run[0] * disks_of(line.preset) / run[1])
    cell_rates = {cell: float(np.median(rates)) for cell, rates in cell_rates.items()}
    total_hours = total_bytes = local_hours = spent = planned_spent = left = 0.0
    print(f"{'run':40s} {'disks':>6s} {'steps':>10s} {'disk-steps/s':>12s} {'core-h':>8s} {'disk MB':>8s}"
          f" {'measured':>9s} {'left':>8s}")
    for line in lines:
        disks = disks_of(line.preset)
        factor = factors[line.preset, line.variant][0]
        fresh, reloaded = used[line.preset][0] * factor, used[line.preset][3] * factor
        efficiency = threads[line.preset, line.cpus][0]
        hours = planned_seconds(line.steps, disks, fresh, reloaded, sync) / 3600 / efficiency
        rate = line.steps * disks / (hours * 3600)  # the line's mean
        snapshots = sum(1 for g in defaults["snapshot_strains"] if g <= line.gamma_max)
        rows = line.gamma_max / defaults["record_interval"]
        size = disks * (snapshots * SNAPSHOT_BYTES_PER_DISK + CHECKPOINT_BYTES_PER_DISK) + rows * ROW_BYTES
        total_hours += hours
        total_bytes += size
        local_hours += hours if line.local else 0.0
        run = timed[line]
        steps_done, core_s = run if run is not None else (0, 0.0)
        steps_left = max(line.steps - steps_done, 0)
        line_left = steps_left * disks / cell_rates.get(cell_of(line), rate) / 3600
        if run is not None:
            spent += core_s / 3600
            planned_spent += planned_seconds(min(steps_done, line.steps), disks, fresh, reloaded, sync) / 3600 / efficiency
        left += line_left if line.local else 0.0
        print(f"{line.name:40s} {disks:6d} {line.steps:10d} {rate:12.3g} {hours:8.2f} {size / 1e6:8.1f}"
              f" {(f'{core_s / 3600:.2f}' if run else '-'):>9s} {line_left:8.2f}"
              + ("" if line.local else "  (cluster)"))
    rates = ", ".join(f"{p} {r:.3g}" + (f" ({a:.3g} after a reload)" if a != r and sync is not None else "")
                      + (f" (from {s})" if s not in (p, None) else "") for p, (r, s, _, a) in used.items())
    print(f"{Path(table).name}: {len(lines)} runs, {total_hours:.1f} core-hours at {rates} disk-steps/s, "
          f"{total_bytes / 1e9:.2f} GB")
    local = [line for line in lines if line.local]
    if len(local) < len(lines):
        print(f"{Path(table).name}: of which {len(local)} runs, {local_hours:.1f} core-hours for make sweep here; "
              f"the {len(lines) - len(local)} lines marked local = no are for a cluster (make slurm)")
    ran = sum(1 for run in timed.values() if run is not None)
    if ran:
        print(f"{Path(table).name}: {ran} runs measured, {spent:.2f} core-hours against {planned_spent:.2f} planned "
              f"for their steps ({spent / planned_spent:.2f}x); left for make sweep here: {left:.2f} core-hours, "
              f"at each cell's measured rate where it has a run ({len(cell_rates)} cells), else the plan's")
    return total_hours, total_bytes


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    commands = ("makefile", "sbatch", "summary", "plan", "names")
    if len(argv) < 2 or argv[0] not in commands or (argv[0] == "plan" and len(argv) < 3):
        print(f"usage: python3 yade_scripts/sweep.py {{{','.join(commands)}}} TABLE "
              "[plan: results/throughput.json, or one number in disk-steps/s]", file=sys.stderr)
        return 2
    command, table = argv[0], argv[1]
    try:
        if command == "makefile":
            print(write_makefile(table))
        elif command == "sbatch":
            print(write_sbatch(table))
        elif command == "summary":
            return 0 if summary(table) else 1
        elif command == "names":
            print("\n".join(line.name for line in parse_table(table)))
        else:
            try:
                throughput = float(argv[2])
            except ValueError:
                throughput = argv[2]
            plan(table, throughput)
    except (TableError, ThroughputError) as error:
        print(f"sweep: {error}", file=sys.stderr)
        return 2
    return 0

