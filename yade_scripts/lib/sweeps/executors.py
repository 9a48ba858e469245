"""What runs a table's lines, and what each line's folder says of it.

- make: runs/<study>/sweep.mk, one target per run folder; a line's target is its folder's stamp
  .done-gamma<gamma_max>: a raised gamma_max is a new target, and the run it starts extends the
  finished one;
- SLURM: runs/<study>/sweep.sbatch, one array task per line;
- yade-batch reads the table itself: `yade-batch TABLE yade_scripts/sweep_run.py`;
- the status of each line (done, short, started, failed, missing, differs) and the summary.
"""
import json
import shlex
from pathlib import Path

from postproc.base import paths
from postproc.base.runfolder import RunFolder
from yade_scripts.lib.run import run_config
from yade_scripts.lib.sweeps import tables

def write_makefile(table):
    """runs/<study>/sweep.mk: one target per run folder (its .done stamp), slowest first.

    `all` leaves out the lines whose run is already done (run_status): a run
    unpacked from an archive (postproc/archive.py) or finished by another
    executor is never started again, and its scene (30 000 disks for the paper
    preset) is not built for it. It leaves out the lines marked local = no too
    (meant for a cluster: sweep.sbatch has them). Their rules stay, to be made by name.
    """
    lines = sorted(tables.parse_table(table), key=lambda l: -l.steps * tables.disks_of(l.preset))
    pending = [l for l in lines if l.local and run_status(l) != "done"]
    target = tables.study_dir(table) / "sweep.mk"
    target.parent.mkdir(parents=True, exist_ok=True)
    (tables.study_dir(table) / paths.STUDY_LOGS).mkdir(exist_ok=True)
    table_arg = tables.relative(Path(table).resolve())
    out = [f"# Written by yade_scripts/sweep.py from {table_arg}; run from the repository root.",
           "YADE ?= yade", "PYTHON ?= python3", "SHELL := /bin/bash", ".SHELLFLAGS := -o pipefail -c", "",
           "all: " + " ".join(tables.relative(l.done_stamp) for l in pending), ""]
    for line in lines:
        out += [f"{tables.relative(line.done_stamp)}: {tables.relative(line.scene)}",
                f"\t$(YADE) -n -x yade_scripts/sweep_run.py {table_arg} {line.lineno} 2>&1 | tee {tables.relative(line.log_file)}"
                " | sed -un -E '/^(\\S+: gamma|sweep_run|shear)/p'", ""]
    for scene in sorted({(l.preset, l.seed) for l in lines}):
        scene_file = paths.scene_file(*scene)
        log = tables.study_dir(table) / paths.STUDY_LOGS / f"scene_{scene_file.stem}.log"
        out += [f"{tables.relative(scene_file)}:",
                f"\t$(YADE) -n -x yade_scripts/build_scene.py {scene[0]} {scene[1]} > {tables.relative(log)} 2>&1",
                f"\t$(PYTHON) -m postproc.figures.scene {tables.relative(scene_file)} >> {tables.relative(log)} 2>&1", ""]
    out.append(".PHONY: all")
    target.write_text("\n".join(out) + "\n")
    return target


def write_sbatch(table):
    """runs/<study>/sweep.sbatch: one array task per line; a requeued task resumes from its checkpoint."""
    lines = tables.parse_table(table)
    first = lines[0]
    uniform = all((l.cpus, l.time, l.mem) == (first.cpus, first.time, first.mem) for l in lines)
    target = tables.study_dir(table) / "sweep.sbatch"
    target.parent.mkdir(parents=True, exist_ok=True)
    (tables.study_dir(table) / paths.STUDY_LOGS).mkdir(exist_ok=True)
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
#SBATCH --output={shlex.quote(str(tables.study_dir(table) / 'logs'))}/slurm_%A_%a.log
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
    current = dict(tables.run_defaults(), **line.run_config())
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
    rows = [(line, run_status(line)) for line in tables.parse_table(table)]
    for line, status in rows:
        where = f"  (log {tables.relative(line.log_file)})" if status in ("failed", "started") and line.log_file.exists() else ""
        print(f"{status:8s} {line.name}{where}")
    counts = {s: sum(1 for _, st in rows if st == s) for s in STATUSES}
    print(f"{Path(table).name}: " + ", ".join(f"{counts[s]} {s}" for s in STATUSES))
    return counts["done"] == len(rows)
