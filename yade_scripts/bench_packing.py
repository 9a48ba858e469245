"""Benchmark of cluster packing: yade -n -x yade_scripts/bench_packing.py [N ...] [--seed S]

Packs one fresh cluster per N (default 500 1000; never read from or written to
the cluster library) on one core, prints the wall-clock seconds and the
cluster's report, and writes results/bench_packing.json. The issue's target is
a 1000-disk cluster in under 60 s. The machine's load average is recorded with
each time, since another job on the same cores slows the packing down.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.bench import packing_speed  # noqa: E402

if __name__ == "__main__":
    packing_speed.main(sys.argv[1:])
