"""The plan of a table before it runs: steps, core-hours and disk per line, from the measured
throughput of each preset (make bench-throughput) and, where runs exist, their measured cost."""
import json
from pathlib import Path

import numpy as np

from materials import params
from postproc.base import paths
from postproc.base.runfolder import RunFolder
from yade_scripts.lib.sweeps import tables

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
            measured[preset] = (entry.get("disks") or tables.disks_of(preset), float(rate), what,
                                float(reloaded) if reloaded else None, factors)
    if not measured and data.get("disk_steps_per_s"):  # the file's old form: one bare-loop number
        measured["demo"] = (data.get("disks") or tables.disks_of("demo"), float(data["disk_steps_per_s"]),
                            "the old single number (demo's bare loop): run make bench-throughput", None, {})
    if not measured:
        raise ThroughputError(f"{source} holds no run-loop throughput (make bench-throughput writes it)")
    return measured


def nearest_measured(preset, measured, candidates=None):
    """Of the measured presets (or those of them in candidates), the one nearest to preset in disk count."""
    return tables.nearest_by_disks(preset, candidates or measured, lambda p: measured[p][0])


def throughput_for(preset, measured):
    """(disk-steps/s, the preset it comes from, note, disk-steps/s after a reload): the preset's
    own numbers, else those of the measured preset nearest in disk count (a disk's cost grows
    with the scene), said so. Without a number after a reload, the run loop's stands for it."""
    if None in measured:
        return measured[None][1], None, measured[None][2], measured[None][1]
    if preset in measured:
        return measured[preset][1], preset, measured[preset][2], measured[preset][3] or measured[preset][1]
    disks = tables.disks_of(preset)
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
    """(shear steps done, consolidation steps done, core seconds) of this line's run, from its folder in
    runs/ or in its study's archive in results/ (the recorded wall time, which holds the consolidation's,
    times the threads), or None when neither holds a timed run of it."""
    for folder in (line.run_dir, paths.RESULTS / line.study / line.name):
        files = RunFolder(folder)
        if not files.readable_run_json.exists():
            continue
        try:
            info = files.info()
        except (ValueError, EOFError, OSError):
            continue
        if info.get("identity") == line.identity and info.get("wall_time_s") and info.get("steps_done"):
            consolidated = int((info.get("consolidation") or {}).get("steps") or 0)
            return int(info["steps_done"]), consolidated, float(info["wall_time_s"]) * int(info.get("threads") or 1)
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
    source = preset if preset in having else tables.nearest_by_disks(preset, having)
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
    lines = tables.parse_table(table)
    defaults = tables.run_defaults()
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
            cell_rates.setdefault(cell_of(line), []).append((run[0] + run[1]) * tables.disks_of(line.preset) / run[2])
    cell_rates = {cell: float(np.median(rates)) for cell, rates in cell_rates.items()}
    total_hours = total_bytes = local_hours = spent = planned_spent = left = 0.0
    print(f"{'run':40s} {'disks':>6s} {'steps':>10s} {'disk-steps/s':>12s} {'core-h':>8s} {'disk MB':>8s}"
          f" {'measured':>9s} {'left':>8s}")
    for line in lines:
        disks = tables.disks_of(line.preset)
        factor = factors[line.preset, line.variant][0]
        fresh, reloaded = used[line.preset][0] * factor, used[line.preset][3] * factor
        efficiency = threads[line.preset, line.cpus][0]
        planned = line.steps + line.consolidation_steps
        hours = planned_seconds(planned, disks, fresh, reloaded, sync) / 3600 / efficiency
        rate = planned * disks / (hours * 3600)  # the line's mean
        snapshots = sum(1 for g in defaults["snapshot_strains"] if g <= line.gamma_max)
        rows = line.gamma_max / defaults["record_interval"]
        size = disks * (snapshots * SNAPSHOT_BYTES_PER_DISK + CHECKPOINT_BYTES_PER_DISK) + rows * ROW_BYTES
        total_hours += hours
        total_bytes += size
        local_hours += hours if line.local else 0.0
        run = timed[line]
        steps_done, consolidated, core_s = run if run is not None else (0, 0, 0.0)
        # a run folder holds its consolidation's steps once it is over (the shear's are counted as they go)
        steps_left = max(line.steps - steps_done, 0) + (line.consolidation_steps if run is None else 0)
        line_left = steps_left * disks / cell_rates.get(cell_of(line), rate) / 3600
        if run is not None:
            spent += core_s / 3600
            planned_spent += planned_seconds(min(steps_done, line.steps) + (line.consolidation_steps if consolidated else 0),
                                             disks, fresh, reloaded, sync) / 3600 / efficiency
        left += line_left if line.local else 0.0
        print(f"{line.name:40s} {disks:6d} {planned:10d} {rate:12.3g} {hours:8.2f} {size / 1e6:8.1f}"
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
