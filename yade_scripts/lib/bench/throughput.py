"""Throughput per preset: our bare engine loop, our whole run loop, the bond-dashpot variant's
run loop and the LAMMPS peer on the same scene, timed side by side and interleaved.

Entry: yade -n -x yade_scripts/measure_throughput.py [PRESET ...] (make bench-throughput).
For each preset (scene seed 0, built if missing) every round times one block of each, in
this order (A, B, C, D, A, B, C, D, ...), each block from the scene at gamma 0 with the
run's defaults (frictvisco, run_defaults.toml's dt, rigid_clusters start) at gamma_dot* = 10^-2.5, the
fastest rate of the studies, where rows are densest (--log-rate for another, written to its own json):
- bare: YADE's engines only, one O.run of the block (no broken-bond check, no rows);
  this and the next three with YADE's own collider trigger (sort_trigger "absolute"), as on
  a machine without the plugin;
- run_loop: ShearRun.loop, what a real run does per step: the broken-bond check every
  20 steps, a row every 0.01 in gamma (bond refresh, fragments, stress, health check),
  the health checks between rows. Left out as once-per-run or scheduled costs (make
  bench-run charges them: about 1 % together): row 0, the start-up energy check, sync
  reloads (every 20 000 steps), snapshots and checkpoints;
- default_run and its comparator run_loop_process: the run loop as a real run has it, one
  scene in a fresh YADE process of its own (the in-process blocks build each scene on the
  heap the block before freed, and their speed varies by up to 20 % with it);
  default_run takes two checkpoints as a default run takes them (exact_resume false: a save,
  the scene kept in memory) at a third and two thirds of its steps, run_loop_process none;
  both over PROCESS_BLOCKS times the block's steps, the checkpoints' own seconds left out
  (a run pays them once per checkpoint_interval_s: make bench-run);
- reloaded: the same loop after one sync reload (ShearRun.sync, as at every sync_steps of an
  exact_resume run, and at every resume), where most of such a run's steps are: a loaded scene lays out its bodies
  and interactions in memory otherwise than a built one (YADE loads each body's interactions
  between the bodies); without the plugin's compaction, as on a machine without the plugin;
  reloaded_unsorted: the same with sorted_reloads = false, the interactions in their saved
  order (the runs before the key); reloaded_compacted: the same with the plugin's
  SceneCompactor after the reload and its ShearFrameSortTrigger (what a run does where the
  plugin is loaded), timed only there; run_loop_plugin: run_loop with the plugin's trigger
  (a run's steps before its first reload where the plugin is loaded), timed only there;
- bond_dashpots: the same loop with the bond_dashpots variant (the Python dashpot engine,
  yade_scripts/lib/law/dashpots.py), on fewer steps (it is 15-20x dearer per step);
  bond_dashpots_compiled: the same with the plugin's compiled dashpot laws (and its trigger, as
  those runs have), timed where they are loaded, on every preset; both at their variant's dt
  (0.05), so a disk-step covers half the strain of a stock one. make plan costs the dashpot
  variants' lines by their in-round ratio to the run loop;
- lammps: the exported scene in LAMMPS (lammps_peer.py) for the bare block's steps, in
  its own process in a throw-away venv; the time is LAMMPS's own loop time. Timed at the
  neighbour skin matched to our collider's (0.1 d: "lammps") and at each skin of a scan
  ("lammps_skin<S>", 0.1-0.5 d by default): a user would run LAMMPS at its fastest skin, so
  the summary names the fastest ("lammps_best") and gives our loops against it too.
Setup (building the scene in YADE, reading the data file in LAMMPS) is outside every
block. Each block records its wall seconds, the CPU seconds of its process and the load
average when it starts. Rates are disk-steps per second: "per core" from CPU seconds
(what a core-hour plan needs; on a loaded machine the wall rate is that times the share
of a core the process got), "wall" from wall seconds; each is the median over rounds
(with the per-core range), and each ratio the median of the ratios within a round
(interleaved pairs). On this shared 2-core VM the CPU seconds of the same block still
varied up to 2x with the load (contention, steal), LAMMPS's least: compare in-round ratios.
"""
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from yade import Omega

from materials import params
from postproc.base import paths
from yade_scripts.lib.bench import benchmarks, lammps_peer, options
from yade_scripts.lib.law import contact_law
from yade_scripts.lib.run import shear_run
from yade_scripts.lib.scene import scene_builder

O = Omega()
RATE = benchmarks.BENCH_RATE
# steps per block: a few seconds of one core each (demo ~1.5e6, paper ~6e5 disk-steps/s)
BLOCK_STEPS = {"demo": 2016, "lite": 441, "paper": 189}
DASHPOT_STEPS = {"demo": 189, "lite": 63}  # paper: not timed unless asked (--dashpots-everywhere)
DASHPOT_VARIANT = "bond_dashpots"
COMPILED_DASHPOT_VARIANT = "bond_dashpots_compiled"
ROUNDS = 3
DEFAULT_VENV = paths.ROOT / "build" / "lammps_venv"  # throw-away, git-ignored with build/; not in results/
LOOPS = ("bare", "run_loop", "run_loop_process", "default_run", "reloaded", "reloaded_unsorted", "run_loop_plugin", "reloaded_compacted",
         "bond_dashpots", "bond_dashpots_compiled", "lammps")
# LAMMPS's neighbour skins timed beside the matched one (lammps_peer.SKIN), in d
SKIN_SCAN = (0.2, 0.3, 0.4, 0.5)
CHECKPOINTS = 2  # taken inside a default run's block, at equal shares of its steps
PROCESS_BLOCKS = 3  # a process block's steps, in blocks: the scene is built once per process
ENTRY = paths.YADE_SCRIPTS / "measure_throughput.py"
STOCK = {"sort_trigger": "absolute"}  # YADE's own collider trigger: the loops of a machine without the plugin
JSON_NAME = "throughput.json"


def block_config(scene, folder, steps, rate=RATE, **keys):
    """A run file for exactly `steps` steps at rate (RATE unless given) and the variant's time step,
    without the start-up energy check (once per run; make bench-run charges it) or progress lines."""
    dt = params.load_variant(keys.get("variant")).run_dt(params.default_dt())
    return benchmarks.bench_config(scene, folder, steps * rate * dt, rate, energy_check_steps=0, dt=dt, **keys)


def wall_and_cpu(action):
    start, cpu = time.perf_counter(), time.process_time()
    action()
    return time.perf_counter() - start, time.process_time() - cpu


def bare_block(config):
    run = benchmarks.ShearRun(shear_run.resolved(config))
    run.build()
    wall, cpu = wall_and_cpu(lambda: O.run(run.steps_total, True))
    run.registry.refresh()
    return {"steps": run.steps_total, "wall_s": wall, "cpu_s": cpu, "intact_bonds": len(run.registry.bonds)}


def prepared_run(config, reload=False):
    """A TimedShearRun built (and reloaded once if asked) with its row 0 written, which is once per
    run, not per step: its seconds are not counted."""
    run = benchmarks.TimedShearRun(shear_run.resolved(config))
    run.out.mkdir(parents=True, exist_ok=True)
    run.build()
    if reload:
        run.sync(checkpoint=False)
    with open(run.timeseries, "a") as handle:
        run.record(handle)
    run.inside["seconds_in_rows"] = 0.0
    return run


def loop_result(run, steps, wall, cpu, **extra):
    """A timed block of the run loop, as the summaries read it."""
    return {"steps": steps, "wall_s": wall, "cpu_s": cpu, "rows": run.state["rows"] - 1,
            "seconds_in_rows": run.inside["seconds_in_rows"], "intact_bonds": len(run.registry.bonds), **extra}


def run_loop_block(config, reload=False):
    run = prepared_run(config, reload)
    return loop_result(run, run.steps_total, *wall_and_cpu(run.loop))


def checkpointed_block(config, checkpoints):
    """The run loop to the block's end with `checkpoints` checkpoints at equal shares of its steps,
    taken as the run's mode takes them; the seconds inside them are left out of the times."""
    run = prepared_run(config)
    total, wall, cpu = run.steps_total, 0.0, 0.0
    for part in range(1, checkpoints + 2):
        run.run = run.run.with_steps_total(total * part // (checkpoints + 1))
        seconds = wall_and_cpu(run.loop)
        wall, cpu = wall + seconds[0], cpu + seconds[1]
        if part <= checkpoints:
            run.save_checkpoint()
    return loop_result(run, total, wall, cpu, checkpoints=checkpoints)


def child(preset, steps, log_rate, checkpoints):
    """In a fresh YADE process: one checkpointed block of the default run; one JSON line on stdout."""
    scene = scene_builder.ensure_scene(preset, 0)
    block = yade_block(lambda c: checkpointed_block(c, checkpoints), scene, steps, 10 ** log_rate, **STOCK)
    print("THROUGHPUT_BLOCK " + json.dumps(block), flush=True)


def process_block(preset, steps, rate, checkpoints):
    """checkpointed_block in a YADE process of its own (child), one thread."""
    return options.child_answer(["-x", str(ENTRY), "--child", preset, str(steps), repr(math.log10(rate)),
                                 str(checkpoints)], dict(os.environ, OMP_NUM_THREADS="1"), "THROUGHPUT_BLOCK",
                                f"bench-throughput: the process block of {preset} failed")


def reloaded_block(config, compacted=False):
    """The run loop after one sync reload; without the plugin's compaction unless asked
    (compacted: what a run does where the plugin is loaded, contact_law.compact_scene)."""
    saved = shear_run.compact_scene
    if not compacted:
        shear_run.compact_scene = lambda: False
    try:
        return run_loop_block(config, reload=True)
    finally:
        shear_run.compact_scene = saved


def yade_block(function, scene, steps, rate=RATE, **keys):
    """function(run config of the block) in a temporary folder, removed afterwards."""
    folder = Path(tempfile.mkdtemp(prefix="throughput_"))
    try:
        return function(block_config(scene, folder, steps, rate, **keys))
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def lammps_loop(skin):
    """The loop name of LAMMPS at this skin: "lammps" at the matched one."""
    return "lammps" if math.isclose(skin, lammps_peer.SKIN) else f"lammps_skin{skin:g}"


class LammpsSide:
    """The LAMMPS peer of one preset at one neighbour skin, or the reason it is skipped."""

    def __init__(self, python, scene, workdir, material, dt, skin=lammps_peer.SKIN, rate=RATE):
        self.peer, self.skipped = None, None
        if python is None:
            return
        Path(workdir).mkdir(parents=True, exist_ok=True)
        data = lammps_peer.write_data(scene_builder.load_scene(scene), Path(workdir) / "scene.data", rate)
        script = lammps_peer.write_input(Path(workdir) / "in.peer", data, rate, dt, material, skin=skin)
        self.peer = lammps_peer.Peer(python, script, workdir)

    def block(self, steps):
        answer = self.peer.block(steps)
        answer["lammps_wall_s"] = answer.pop("wall_s")
        # LAMMPS's loop time is the block's wall time (setup left out); CPU seconds scaled alike
        answer["wall_s"] = answer["loop_s"] if answer.get("loop_s") else answer["lammps_wall_s"]
        answer["cpu_s"] = answer["cpu_s"] * answer["wall_s"] / answer["lammps_wall_s"]
        return answer

    def close(self):
        if self.peer is not None:
            self.peer.close()


def rate_of(block, disks, key):
    return block["steps"] * disks / block[key] if block.get(key) else None


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def in_round_ratio(blocks, num, den, disks, key):
    """The median over rounds of loop num's rate over loop den's in the same round."""
    paired = []
    for round_ in sorted({b["round"] for b in blocks}):
        a = [b for b in blocks if b["loop"] == num and b["round"] == round_]
        c = [b for b in blocks if b["loop"] == den and b["round"] == round_]
        if a and c and a[0].get(key) and c[0].get(key):
            paired.append(rate_of(a[0], disks, key) / rate_of(c[0], disks, key))
    return median(paired)


def fastest_lammps(out):
    """The LAMMPS loop with the highest median per-core rate in a summary, or None."""
    timed = {loop: out[f"{loop}_disk_steps_per_s"] for loop in out.get("lammps_loops", [])
             if out.get(f"{loop}_disk_steps_per_s")}
    return max(timed, key=timed.get) if timed else None


def summarise(blocks, disks):
    """Median rates per loop (per core and wall) and median in-round ratios; the fastest LAMMPS
    skin as "lammps_best", with our loops against it."""
    lammps_loops = list(dict.fromkeys(b["loop"] for b in blocks if b["loop"].startswith("lammps")))
    loops = list(LOOPS) + [loop for loop in lammps_loops if loop not in LOOPS]
    by_loop = {loop: [b for b in blocks if b["loop"] == loop] for loop in loops}
    out = {"lammps_loops": lammps_loops}
    for loop, mine in by_loop.items():
        out[f"{loop}_disk_steps_per_s"] = median(rate_of(b, disks, "cpu_s") for b in mine)
        out[f"{loop}_disk_steps_per_s_wall"] = median(rate_of(b, disks, "wall_s") for b in mine)
        per_core = [rate_of(b, disks, "cpu_s") for b in mine if b.get("cpu_s")]
        out[f"{loop}_disk_steps_per_s_range"] = [min(per_core), max(per_core)] if per_core else None
    best = fastest_lammps(out)
    out["lammps_best_loop"] = best
    out["lammps_best_skin"] = next((b["skin"] for b in blocks if b["loop"] == best), None) if best else None
    out["lammps_best_disk_steps_per_s"] = out[f"{best}_disk_steps_per_s"] if best else None
    ratios = {}
    for num in ("run_loop", "default_run", "run_loop_process", "run_loop_plugin"):
        for kind, key in (("", "cpu_s"), ("_wall", "wall_s")):
            ratios[f"{num}_over_lammps_best{kind}"] = in_round_ratio(blocks, num, best, disks, key) if best else None
    for num, den in (("run_loop", "bare"), ("bare", "lammps"), ("run_loop", "lammps"), ("default_run", "run_loop_process"),
                     ("default_run", "lammps"), ("run_loop_process", "run_loop"), ("reloaded", "lammps"),
                     ("reloaded", "run_loop"), ("reloaded", "reloaded_unsorted"), ("reloaded_compacted", "reloaded"),
                     ("reloaded_compacted", "lammps"), ("run_loop_plugin", "run_loop"), ("run_loop_plugin", "lammps"),
                     ("bond_dashpots", "run_loop"), ("bond_dashpots_compiled", "run_loop_plugin"),
                     ("bond_dashpots_compiled", "lammps")):
        for kind, key in (("", "cpu_s"), ("_wall", "wall_s")):
            ratios[f"{num}_over_{den}{kind}"] = in_round_ratio(blocks, num, den, disks, key)
    out["ratios"] = ratios
    return out


def measure_preset(preset, rounds, steps, dashpot_steps, lammps_python, lammps_reason, material, dt, log,
                   lammps_skins=(lammps_peer.SKIN, *SKIN_SCAN), rate=RATE):
    scene = scene_builder.ensure_scene(preset, 0)
    data = scene_builder.load_scene(scene)
    disks, bonds = len(data.radii), len(data.bonds)
    workdir = Path(tempfile.mkdtemp(prefix=f"lammps_{preset}_"))
    peers = {lammps_loop(skin): (skin, LammpsSide(lammps_python, scene, workdir / lammps_loop(skin), material, dt,
                                                  skin, rate)) for skin in lammps_skins}
    skipped = lammps_reason
    plan = [("bare", lambda: yade_block(bare_block, scene, steps, rate, **STOCK)),
            ("run_loop", lambda: yade_block(run_loop_block, scene, steps, rate, **STOCK)),
            ("run_loop_process", lambda: process_block(preset, PROCESS_BLOCKS * steps, rate, 0)),
            ("default_run", lambda: process_block(preset, PROCESS_BLOCKS * steps, rate, CHECKPOINTS)),
            ("reloaded", lambda: yade_block(reloaded_block, scene, steps, rate, **STOCK)),
            ("reloaded_unsorted", lambda: yade_block(reloaded_block, scene, steps, rate, sorted_reloads=False,
                                                     **STOCK))]
    if contact_law.sort_trigger_loaded():
        plan.append(("run_loop_plugin", lambda: yade_block(run_loop_block, scene, steps, rate)))
    if contact_law.compactor_loaded():
        plan.append(("reloaded_compacted", lambda: yade_block(lambda c: reloaded_block(c, compacted=True), scene,
                                                              steps, rate)))
    if dashpot_steps:
        plan.append(("bond_dashpots", lambda: yade_block(run_loop_block, scene, dashpot_steps, rate,
                                                         variant=DASHPOT_VARIANT)))
    if contact_law.compiled_laws_loaded():
        plan.append(("bond_dashpots_compiled", lambda: yade_block(run_loop_block, scene, steps, rate,
                                                                  variant=COMPILED_DASHPOT_VARIANT)))
    for loop, (skin, side) in peers.items():
        if side.peer is not None:
            plan.append((loop, lambda side=side, skin=skin: dict(side.block(steps), skin=skin)))
    blocks, load_start = [], os.getloadavg()
    print(f"{preset}: {disks} disks, {bonds} bonds; {rounds} rounds of {', '.join(k for k, _ in plan)} "
          f"({steps} steps{f', dashpots {dashpot_steps}' if dashpot_steps else ''}); load {_load(load_start)}",
          file=log, flush=True)
    try:
        for round_ in range(rounds):
            for loop, action in plan:
                load = os.getloadavg()
                try:
                    block = action()
                except RuntimeError as error:
                    if not loop.startswith("lammps"):
                        raise
                    skipped = f"LAMMPS failed on the scene ({loop}): {error}"
                    print(f"  {loop}: {skipped}", file=log, flush=True)
                    plan = [p for p in plan if p[0] != loop]
                    continue
                block.update(loop=loop, round=round_, load=list(load))
                blocks.append(block)
                print(f"  round {round_ + 1} {loop:13s} {block['steps']:5d} steps {block['wall_s']:7.2f} s wall "
                      f"{block['cpu_s']:7.2f} s cpu: {rate_of(block, disks, 'cpu_s'):.3g} disk-steps/s per core, "
                      f"{rate_of(block, disks, 'wall_s'):.3g} wall; load {_load(load)}", file=log, flush=True)
    finally:
        for _, side in peers.values():
            side.close()
        shutil.rmtree(workdir, ignore_errors=True)
    result = {"scene": str(paths.display(scene)), "disks": disks,
              "bonds": bonds, "rounds": rounds, "block_steps": steps, "dashpot_block_steps": dashpot_steps or None,
              "dashpot_variant": DASHPOT_VARIANT, "compiled_dashpot_variant": COMPILED_DASHPOT_VARIANT,
              "lammps_skin": lammps_peer.SKIN, "lammps_skins": list(lammps_skins), **summarise(blocks, disks),
              "load": [list(load_start), list(os.getloadavg())], "blocks": blocks}
    if not contact_law.compactor_loaded():
        result["reloaded_compacted_skipped"] = contact_law.why_plugin_missing(contact_law.COMPACTOR)
    if not contact_law.sort_trigger_loaded():
        result["run_loop_plugin_skipped"] = contact_law.why_plugin_missing(contact_law.SORT_TRIGGER)
    if not contact_law.compiled_laws_loaded():
        result["bond_dashpots_compiled_skipped"] = contact_law.why_compiled_laws_missing()
    if not dashpot_steps:
        result["bond_dashpots_skipped"] = "not timed on this preset (15-20x dearer per step; --dashpots-everywhere)"
    if skipped or all(side.peer is None for _, side in peers.values()):
        result["lammps_disk_steps_per_s"] = None
        result["lammps_skipped"] = skipped or "not asked (--no-lammps)"
    return result


def _load(load):
    return "/".join(f"{x:.1f}" for x in load)


def yade_version():
    try:
        from yade import config
        return getattr(config, "version", None) or getattr(config, "revision", None)
    except ImportError:
        return None


def project_commit():
    found = subprocess.run(["git", "-C", str(paths.ROOT), "describe", "--always", "--dirty"], capture_output=True,
                           text=True)
    return found.stdout.strip() or None


def machine():
    model = None
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"node": platform.node(), "cpu": model, "cores": os.cpu_count(), "python": platform.python_version(),
            "omp_num_threads": os.environ.get("OMP_NUM_THREADS"), "yade_threads": O.numThreads}


def read_json(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return {}


def json_name(rate):
    """throughput.json at the default rate (what make plan reads); another rate has its own file."""
    if rate == RATE:
        return JSON_NAME
    return f"throughput_rate{math.log10(rate):+.1f}.json"


def run(presets, rounds=ROUNDS, steps=None, quick=False, lammps=True, venv=DEFAULT_VENV,
        dashpots_everywhere=False, lammps_skins=(lammps_peer.SKIN, *SKIN_SCAN), log=None, rate=RATE):
    """Measure each preset and merge it into results/throughput.json, or the rate's own file
    (other presets kept)."""
    import sys
    log = log or sys.stderr
    material = params.load_material()
    dt = params.default_dt()
    python, info, reason = (None, None, "not asked (--no-lammps)")
    if lammps:
        python, info, reason = lammps_peer.setup_venv(venv, log=log)
        if reason:
            print(f"lammps: skipped: {reason}", file=log, flush=True)
    name = json_name(rate)
    data = read_json(paths.RESULTS / name)
    data.setdefault("presets", {})
    for preset in presets:
        n = steps or BLOCK_STEPS.get(preset, 189)
        d = DASHPOT_STEPS.get(preset, 63 if dashpots_everywhere else 0)
        if quick:
            n, d = max(63, n // 5), (max(21, d // 3) if d else 0)
        if steps:
            d = max(20, steps // 10) if (d or dashpots_everywhere) else 0
        data["presets"][preset] = dict(
            measure_preset(preset, rounds, n, d, python, reason, material, dt, log, lammps_skins, rate),
            measured=time.strftime("%Y-%m-%d %H:%M:%S"), rate=rate, dt=dt)
        data.update(machine=machine(), yade_version=yade_version(), project_commit=project_commit(),
                    lammps=dict(info or {}, venv=str(venv), wheel=lammps_peer.WHEEL,
                                skipped=reason) if lammps else {"skipped": reason},
                    lammps_model=lammps_peer.MODEL_SUMMARY,
                    units="disk-steps per second; *_disk_steps_per_s per core (CPU seconds), *_wall per wall second")
        benchmarks.write_json(name, data)  # after each preset: a long run keeps what it has
        print(report_line(preset, data["presets"][preset]), file=log, flush=True)
    return data


def report_line(preset, p):
    def fmt(x):
        return "-" if x is None else f"{x:.3g}"
    r = p["ratios"]
    return (f"{preset}: per core bare {fmt(p['bare_disk_steps_per_s'])}, run loop {fmt(p['run_loop_disk_steps_per_s'])}, "
            f"in a process of its own {fmt(p.get('run_loop_process_disk_steps_per_s'))}, with {CHECKPOINTS} "
            f"checkpoints (the default run) {fmt(p.get('default_run_disk_steps_per_s'))} "
            f"({fmt(r.get('default_run_over_run_loop_process'))} of it), "
            f"reloaded {fmt(p['reloaded_disk_steps_per_s'])} (unsorted {fmt(p['reloaded_unsorted_disk_steps_per_s'])}, "
            f"compacted {fmt(p['reloaded_compacted_disk_steps_per_s'])}), "
            f"run loop with the plugin's trigger {fmt(p['run_loop_plugin_disk_steps_per_s'])}, "
            f"bond_dashpots {fmt(p['bond_dashpots_disk_steps_per_s'])} (compiled "
            f"{fmt(p.get('bond_dashpots_compiled_disk_steps_per_s'))}), LAMMPS {fmt(p['lammps_disk_steps_per_s'])} "
            f"disk-steps/s; run loop / LAMMPS {fmt(r['run_loop_over_lammps'])}, reloaded / LAMMPS "
            f"{fmt(r['reloaded_over_lammps'])}, compacted / LAMMPS {fmt(r['reloaded_compacted_over_lammps'])}, "
            f"plugin's trigger / LAMMPS {fmt(r['run_loop_plugin_over_lammps'])}, compiled dashpots / the "
            f"trigger's run loop {fmt(r.get('bond_dashpots_compiled_over_run_loop_plugin'))}, run loop / bare "
            f"{fmt(r['run_loop_over_bare'])}; LAMMPS at its fastest skin ({fmt(p.get('lammps_best_skin'))} d) "
            f"{fmt(p.get('lammps_best_disk_steps_per_s'))}: run loop / it {fmt(r.get('run_loop_over_lammps_best'))}, "
            f"default run / it {fmt(r.get('default_run_over_lammps_best'))}; load {_load(p['load'][0])} -> "
            f"{_load(p['load'][1])}"
            + (f"; LAMMPS skipped: {p['lammps_skipped']}" if p.get("lammps_skipped") else ""))


def _skins(text):
    """--lammps-skins: positive skins in d, the matched one first (always timed)."""
    import argparse
    try:
        skins = [float(word) for word in text.split(",") if word.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give skins in d separated by commas, e.g. 0.1,0.3") from None
    if not skins or any(not (math.isfinite(s) and s > 0) for s in skins):
        raise argparse.ArgumentTypeError(f"{text!r}: every skin must be a positive number of d")
    return tuple(dict.fromkeys([lammps_peer.SKIN] + skins))


def main(argv):
    import argparse
    if argv[:1] == ["--child"]:
        child(argv[1], int(argv[2]), float(argv[3]), int(argv[4]))
        return 0
    parser = argparse.ArgumentParser(prog="measure_throughput.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("presets", nargs="*", default=["demo", "lite", "paper"])
    parser.add_argument("--steps", type=int, help="steps per block for every preset (dashpot blocks: a tenth)")
    parser.add_argument("--quick", action="store_true", help="a fifth of the default steps, 2 rounds")
    parser.add_argument("--rounds", type=int)
    parser.add_argument("--no-lammps", action="store_true", help="leave the LAMMPS peer out")
    parser.add_argument("--venv", default=os.environ.get("LAMMPS_VENV", str(DEFAULT_VENV)),
                        help="the LAMMPS venv (made if missing; default build/lammps_venv or $LAMMPS_VENV)")
    parser.add_argument("--dashpots-everywhere", action="store_true",
                        help="also time the bond-dashpot variant on presets other than demo and lite")
    parser.add_argument("--log-rate", type=float, default=math.log10(RATE),
                        help="log10 of gamma_dot* (default -2.5, the fastest rate, what make plan reads; "
                             "another rate writes results/throughput_rate<LOG>.json)")
    parser.add_argument("--lammps-skins", type=_skins, default=(lammps_peer.SKIN, *SKIN_SCAN),
                        help="LAMMPS's neighbour skins in d, comma-separated (default 0.1,0.2,0.3,0.4,0.5: 0.1 is "
                             "our collider's, always timed; see lammps_peer.input_script)")
    args = parser.parse_args(argv)
    unknown = [p for p in args.presets if p not in params.read_toml(paths.SCENE_PRESETS)]
    if unknown:
        parser.error(f"unknown preset(s) {', '.join(unknown)}")
    if not (math.isfinite(args.log_rate) and args.log_rate < 0):
        parser.error(f"--log-rate {args.log_rate}: give log10 of a shear rate below 1, e.g. -3.5")
    rounds = args.rounds or (2 if args.quick else ROUNDS)
    run(args.presets, rounds=rounds, steps=args.steps, quick=args.quick, lammps=not args.no_lammps,
        venv=Path(args.venv), dashpots_everywhere=args.dashpots_everywhere, lammps_skins=args.lammps_skins,
        rate=RATE if math.isclose(args.log_rate, math.log10(RATE)) else 10 ** args.log_rate)
    return 0
