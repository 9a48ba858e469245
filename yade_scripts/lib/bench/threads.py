"""OpenMP threads against the run loop: wall-time speed-up, core efficiency and reproducibility.

`yade -j N` sets YADE's OpenMP threads (the interaction loop, Newton, the collider's bounds) at
start-up, so each block runs in a process of its own: every round starts, for each preset, one
process per thread count (1, 2, ... in turn), each timing one run-loop block of a default run
(throughput.run_loop_block's loop: rows, bond checks, health checks) from the scene at gamma 0 at
10^-2.5. Wall seconds give the speed-up (the in-round ratio of the one-thread block's wall time
to the N-thread block's) and the core efficiency (speed-up / N: the share of the N cores' time
that does the one-thread work); CPU seconds show what the threads cost in all. Each process
also hashes its timeseries, so that the json says whether N threads repeat themselves from run
to run and whether they repeat the one-thread run. make plan costs a table line of cpus = N at
the measured efficiency (core-hours = one-thread core-hours / efficiency).
"""
import hashlib
import json
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

from postproc.base import paths
from yade_scripts.lib.bench import options
from yade_scripts.lib.run import provenance

THREADS = (1, 2)
ROUNDS = 3
# steps per block: about 10 s of one core (lite ~7e5, paper ~6e5 disk-steps/s)
BLOCK_STEPS = {"demo": 4032, "lite": 882, "paper": 378}
JSON_NAME = "threads.json"
ENTRY = paths.YADE_SCRIPTS / "bench_threads.py"
LOG_RATE = -2.5


def environment(threads):
    return dict(os.environ, OMP_NUM_THREADS=str(threads))


def child(preset, steps):
    """In a YADE process started with -j N: one timed run-loop block; one JSON line on stdout."""
    from yade import Omega
    from yade_scripts.lib.scene import scene_builder
    from yade_scripts.lib.bench import throughput
    scene = scene_builder.ensure_scene(preset, 0)
    folder = Path(tempfile.mkdtemp(prefix="threads_"))
    try:
        run = throughput.prepared_run(throughput.block_config(scene, folder, steps, 10 ** LOG_RATE))
        wall, cpu = throughput.wall_and_cpu(run.loop)
        series = run.timeseries.read_bytes()
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    print("THREADS_BLOCK " + json.dumps({
        "threads": Omega().numThreads, "disks": len(scene_builder.load_scene(scene).radii), "steps": steps,
        "wall_s": wall, "cpu_s": cpu, "timeseries_sha256": hashlib.sha256(series).hexdigest(),
        "load": os.getloadavg()[0]}), flush=True)


def spawn(threads, preset, steps):
    return options.child_answer(["-j", str(threads), "-x", str(ENTRY), "--child", preset, str(steps)],
                                environment(threads), "THREADS_BLOCK",
                                f"bench-threads: the {threads}-thread process for {preset} failed", {"threads": threads})


def summarise(records):
    """Per preset and thread count: median wall rate, in-round speed-up over one thread, core
    efficiency, CPU seconds per wall second, and whether the timeseries repeat."""
    out = {}
    for preset in dict.fromkeys(r["preset"] for r in records):
        mine = [r for r in records if r["preset"] == preset]
        one = {r["round"]: r for r in mine if r["threads"] == 1}
        rows = {}
        for threads in sorted({r["threads"] for r in mine}):
            these = [r for r in mine if r["threads"] == threads]
            speedups = [one[r["round"]]["wall_s"] / r["wall_s"] for r in these if r["round"] in one]
            hashes = {r["timeseries_sha256"] for r in these}
            speedup = statistics.median(speedups) if speedups else None
            rows[str(threads)] = {
                "wall_disk_steps_per_s": statistics.median(r["disks"] * r["steps"] / r["wall_s"] for r in these),
                "speedup": speedup, "in_round_speedups": speedups,
                "efficiency": speedup / threads if speedup else None,
                "cpu_s_per_wall_s": statistics.median(r["cpu_s"] / r["wall_s"] for r in these),
                "repeats_itself": len(hashes) == 1,
                "repeats_one_thread": bool(one) and hashes == {r["timeseries_sha256"] for r in one.values()},
                "runs": len(these)}
        out[preset] = {"disks": mine[0]["disks"], "block_steps": mine[0]["steps"], "threads": rows}
    return out


def main(argv):
    if argv[:1] == ["--child"]:
        child(argv[1], int(argv[2]))
        return 0
    parser = options.preset_parser("bench_threads.py", __doc__.split("\n\n")[0], ["lite", "paper"], ROUNDS)
    parser.add_argument("--threads", default=",".join(str(n) for n in THREADS),
                        help="thread counts, comma-separated (default 1,2; 1 is always timed: the speed-up's base)")
    args = parser.parse_args(argv)
    unknown = options.unknown_presets(args.presets)
    try:
        counts = sorted({1} | {int(x) for x in args.threads.split(",") if x.strip()})
    except ValueError:
        counts = []
    if unknown or not counts or counts[0] < 1 or args.rounds < 1:
        parser.error(f"give known presets ({', '.join(unknown) or 'ok'}), thread counts >= 1 "
                     f"(--threads {args.threads!r}) and at least one round")
    if counts[-1] > (os.cpu_count() or 1):
        print(f"bench-threads: {counts[-1]} threads on {os.cpu_count()} cores: the speed-up then measures "
              "oversubscription", file=sys.stderr)
    from yade_scripts.lib.bench import benchmarks, throughput  # YADE's side: this driver runs under yade -x
    records = []
    for round_ in range(args.rounds):
        for preset in args.presets:
            for threads in counts:
                answer = spawn(threads, preset, BLOCK_STEPS.get(preset, 189))
                records.append(dict(answer, preset=preset, round=round_))
                print(f"round {round_ + 1} {preset} -j {threads}: {answer['wall_s']:.2f} s wall, "
                      f"{answer['cpu_s']:.2f} s cpu, {answer['disks'] * answer['steps'] / answer['wall_s']:.3g} "
                      f"disk-steps/s wall; load {answer['load']:.1f}", file=sys.stderr, flush=True)
    presets = summarise(records)
    for preset, entry in presets.items():
        for threads, row in entry["threads"].items():
            print(f"{preset} -j {threads}: speed-up {row['speedup']:.2f}, efficiency {row['efficiency']:.2f}, "
                  f"{row['cpu_s_per_wall_s']:.2f} cpu s per wall s; timeseries the same from run to run: "
                  f"{row['repeats_itself']}, the same as one thread's: {row['repeats_one_thread']}", file=sys.stderr)
    target = benchmarks.write_json(JSON_NAME, {
        "presets": presets, "records": records, "rounds": args.rounds, "log_rate": LOG_RATE,
        "measured": time.strftime("%Y-%m-%d %H:%M:%S"), "machine": throughput.machine(),
        "yade_version": throughput.yade_version(), "project_commit": provenance.project_commit()})
    print(f"wrote {target}", file=sys.stderr)
    return 0
