"""bench_packing: the library side of yade_scripts/bench_packing.py (see its docstring)."""
import json
import os
import platform
import sys
import time
from dataclasses import asdict

from materials import params
from postproc.base import paths
from yade_scripts.lib.scene import cluster_packing

USAGE = "usage: bench_packing.py [N ...] [--seed S]"
DEFAULT_SIZES = (500, 1000)
TARGET_SECONDS = {1000: 60.0}
OUTPUT = paths.RESULTS / "bench_packing.json"


def parse(argv):
    argv = list(argv)
    seed = 0
    if "--seed" in argv:
        at = argv.index("--seed")
        if at + 1 >= len(argv):
            raise params.ParameterError(USAGE)
        seed = argv[at + 1]
        del argv[at:at + 2]
    try:
        seed = int(seed)
        sizes = [int(value) for value in argv] or list(DEFAULT_SIZES)
    except ValueError:
        raise params.ParameterError(f"N and seed must be integers ({USAGE})") from None
    if seed < 0 or any(n < 2 for n in sizes):
        raise params.ParameterError(f"every N must be >= 2 and the seed >= 0 ({USAGE})")
    return sizes, seed


def threads():
    from yade import Omega
    return int(Omega().numThreads)


def bench(n_disks, seed, material, packing):
    load = os.getloadavg()[0]
    start = time.perf_counter()
    cluster = cluster_packing.pack_cluster(n_disks, seed, material, packing)
    seconds = time.perf_counter() - start
    report = asdict(cluster_packing.cluster_report(cluster, material.u))
    row = {"N": n_disks, "seed": seed, "seconds": seconds, "diameter": cluster.diameter,
           "load_average_1min_at_start": load, "report": report}
    if n_disks in TARGET_SECONDS:
        row["target_seconds"] = TARGET_SECONDS[n_disks]
        row["within_target"] = seconds < TARGET_SECONDS[n_disks]
    return row


def print_row(row):
    r = row["report"]
    target = f"  (target < {row['target_seconds']:g} s: {'ok' if row['within_target'] else 'MISSED'})" \
        if "target_seconds" in row else ""
    print(f"N = {row['N']:5d} seed {row['seed']}: {row['seconds']:6.1f} s{target}, load {row['load_average_1min_at_start']:.2f}")
    print(f"    D = {row['diameter']:.2f} d, {r['bonds']} bonds, {r['bonds_per_disk']:.3f} bonds/disk, "
          f"{r['isolated']} isolated, largest component {r['largest_component']}/{r['disks']}, "
          f"max overlap {r['max_overlap']:.2g} d, fraction {r['packing_fraction']:.4f}, "
          f"outer radius {r['outer_radius_over_half_D']:.6f} D/2", flush=True)


def main(argv):
    try:
        sizes, seed = parse(argv)
        material = params.load_material()
        packing = params.read_toml(paths.PACKING)
        n_threads = threads()
        print(f"bench_packing: {n_threads} thread(s), N = {' '.join(map(str, sizes))}, seed {seed}", flush=True)
        rows = []
        for n_disks in sizes:
            rows.append(bench(n_disks, seed, material, packing))
            print_row(rows[-1])
    except (params.ParameterError, ValueError) as error:
        print(f"bench_packing: {error}", file=sys.stderr)
        sys.exit(2)
    result = {"threads": n_threads, "machine": platform.machine(), "cpu_count": os.cpu_count(),
              "packing": packing, "runs": rows}
    paths.RESULTS.mkdir(exist_ok=True)
    tmp = OUTPUT.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(result, indent=1))
    tmp.replace(OUTPUT)
    print(f"wrote {OUTPUT.relative_to(paths.ROOT)}")
    sys.exit(0)

