"""The memory allocator against the run loop's speed: glibc's malloc against jemalloc.

YADE allocates every body, interaction, geometry and physics object on its own, so on
scenes larger than the cache the run loop's speed depends on where malloc puts them.
An allocator is chosen per process (LD_PRELOAD), so each block runs in a process of its own:
every round starts, for each preset and rate, one process per allocator (glibc, jemalloc,
in turn), each timing two run-loop blocks (throughput.run_loop_block) from the scene at
gamma 0: the first from a fresh heap, the second after the first block's scene was freed,
as after a run's sync reload. Per core from CPU seconds; the ratio is the median of the
in-round ratios (jemalloc over glibc, same block). The runs' results do not depend on it:
tests/test_allocator.py.
"""
import json
import os
import statistics
import sys
import time

from postproc.base import paths
from yade_scripts.lib.bench import options
from yade_scripts.lib.run import provenance

ALLOCATORS = ("glibc", "jemalloc")
ROUNDS = 3
LOG_RATES = (-2.5, -3.5)
JSON_NAME = "allocator.json"
ENTRY = paths.YADE_SCRIPTS / "bench_alloc.py"


def environment(allocator):
    """os.environ with LD_PRELOAD naming jemalloc, or without LD_PRELOAD for glibc."""
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    if allocator == "jemalloc":
        env["LD_PRELOAD"] = str(paths.JEMALLOC)
    env["OMP_NUM_THREADS"] = "1"
    return env


def child(preset, log_rate, steps):
    """In a YADE process: two run-loop blocks; one JSON line on stdout."""
    from yade_scripts.lib.scene import scene_builder
    from yade_scripts.lib.bench import throughput
    scene = scene_builder.ensure_scene(preset, 0)
    blocks = []
    for _ in range(2):
        block = throughput.yade_block(throughput.run_loop_block, scene, steps, 10 ** log_rate)
        blocks.append({"cpu_s": block["cpu_s"], "wall_s": block["wall_s"], "steps": block["steps"]})
    disks = len(scene_builder.load_scene(scene).radii)
    print("ALLOCATOR_BLOCKS " + json.dumps({"allocator": provenance.allocator(), "disks": disks, "blocks": blocks,
                                            "load": os.getloadavg()[0]}), flush=True)


def spawn(allocator, preset, log_rate, steps):
    return options.child_answer(["-x", str(ENTRY), "--child", preset, repr(log_rate), str(steps)],
                                environment(allocator), "ALLOCATOR_BLOCKS",
                                f"bench-alloc: the {allocator} process for {preset} at 10^{log_rate} failed",
                                {"allocator": allocator})


def summarise(records):
    """Per preset and rate: median per-core rate per allocator and block, in-round ratios."""
    out = []
    for preset, log_rate in dict.fromkeys((r["preset"], r["log_rate"]) for r in records):
        mine = [r for r in records if r["preset"] == preset and r["log_rate"] == log_rate]
        row = {"preset": preset, "log_rate": log_rate, "disks": mine[0]["disks"]}
        for block in (0, 1):
            rates = {a: [r["disks"] * r["blocks"][block]["steps"] / r["blocks"][block]["cpu_s"]
                         for r in mine if r["allocator"] == a] for a in ALLOCATORS}
            ratios = [j / g for g, j in zip(rates["glibc"], rates["jemalloc"])]
            row[f"block{block + 1}"] = {**{f"{a}_disk_steps_per_s": statistics.median(rates[a]) for a in ALLOCATORS},
                                        "jemalloc_over_glibc": statistics.median(ratios),
                                        "in_round_ratios": ratios}
        out.append(row)
    return out


def main(argv):
    if argv[:1] == ["--child"]:
        child(argv[1], float(argv[2]), int(argv[3]))
        return 0
    parser = options.preset_parser("bench_alloc.py", __doc__.split("\n\n")[0], ["demo", "lite", "paper"], ROUNDS)
    parser.add_argument("--log-rates", default=",".join(str(r) for r in LOG_RATES),
                        help="log10 of the shear rates, comma-separated (default -2.5,-3.5)")
    args = parser.parse_args(argv)
    unknown = options.unknown_presets(args.presets)
    try:
        log_rates = [float(x) for x in args.log_rates.split(",") if x.strip()]
    except ValueError:
        log_rates = []
    if unknown or not log_rates or any(not r < 0 for r in log_rates) or args.rounds < 1:
        parser.error(f"give known presets ({', '.join(unknown) or 'ok'}), rates below 1 as log10 "
                     f"(--log-rates {args.log_rates!r}) and at least one round")
    from yade_scripts.lib.bench import benchmarks, throughput  # YADE's side: this driver runs under yade -x
    if not paths.JEMALLOC.exists():
        print(f"bench-alloc: {paths.JEMALLOC} is missing (Debian libjemalloc2: make deps)", file=sys.stderr)
        return 2
    records = []
    for round_ in range(args.rounds):
        for preset in args.presets:
            for log_rate in log_rates:
                for allocator in ALLOCATORS:
                    answer = spawn(allocator, preset, log_rate, throughput.BLOCK_STEPS.get(preset, 189))
                    records.append(dict(answer, preset=preset, log_rate=log_rate, round=round_))
                    rates = ", ".join(f"{answer['disks'] * b['steps'] / b['cpu_s']:.3g}" for b in answer["blocks"])
                    print(f"round {round_ + 1} {preset} 10^{log_rate} {allocator:8s}: {rates} disk-steps/s per core "
                          f"(blocks 1, 2); load {answer['load']:.1f}", file=sys.stderr, flush=True)
    rows = summarise(records)
    for row in rows:
        print(f"{row['preset']} 10^{row['log_rate']}: jemalloc / glibc {row['block1']['jemalloc_over_glibc']:.2f} "
              f"(first block), {row['block2']['jemalloc_over_glibc']:.2f} (second)", file=sys.stderr)
    target = benchmarks.write_json(JSON_NAME, {
        "rows": rows, "records": records, "rounds": args.rounds, "block_steps": throughput.BLOCK_STEPS,
        "jemalloc": str(paths.JEMALLOC), "measured": time.strftime("%Y-%m-%d %H:%M:%S"),
        "machine": throughput.machine(), "project_commit": provenance.project_commit()})
    print(f"wrote {target}", file=sys.stderr)
    return 0
