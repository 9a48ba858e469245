"""Parallel sweep against serial (make bench-sweep, yade_scripts/bench_sweep.py).

Writes two copies of a four-run demo table (gamma_dot* = 10^-2.5, gamma = 0.5,
seeds 0-3), runs `make sweep` on one with -j1 and on the other with -j2, in
one command, and prints the ratio of the wall times. Scenes are built first,
so that both time the shear runs only. Study folders are removed afterwards.
"""
import json
import shutil
import subprocess
import time

from postproc.base import paths
from yade_scripts.lib.sweeps import tables

LINES = "preset  log_rate  seed  gamma_max\n" + "".join(f"demo  -2.5  {seed}  0.5\n" for seed in range(4))


def timed_sweep(table, jobs):
    start = time.perf_counter()
    subprocess.run(["make", "--no-print-directory", f"-j{jobs}", "sweep", f"TABLE={table}"], cwd=paths.ROOT,
                   check=True, capture_output=True)
    return time.perf_counter() - start


def main():
    table_files = {}
    for jobs in (1, 2):
        table = paths.RESULTS / f"bench_sweep_j{jobs}.table"
        paths.RESULTS.mkdir(exist_ok=True)
        table.write_text(LINES)
        table_files[jobs] = table
    try:
        for line in tables.parse_table(table_files[1]):
            if not line.scene.exists():
                subprocess.run(["yade", "-n", "-x", "yade_scripts/build_scene.py", line.preset, str(line.seed)],
                               cwd=paths.ROOT, check=True, capture_output=True)
        serial = timed_sweep(table_files[1], 1)
        parallel = timed_sweep(table_files[2], 2)
    finally:
        for table in table_files.values():
            shutil.rmtree(tables.study_dir(table), ignore_errors=True)
            table.unlink(missing_ok=True)
    ratio = parallel / serial
    result = {"serial_s": serial, "parallel_j2_s": parallel, "ratio": ratio, "runs": 4}
    (paths.RESULTS / "bench_sweep.json").write_text(json.dumps(result, indent=1))
    print(f"four demo runs: serial {serial:.1f} s, make -j2 {parallel:.1f} s, ratio {ratio:.2f} (target <= 0.55)")
    return 0

