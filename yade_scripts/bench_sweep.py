"""Parallel sweep against serial: python3 yade_scripts/bench_sweep.py (make bench-sweep) -> results/bench_sweep.json"""
import sys
from pathlib import Path

# run as a script, this file does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.bench import sweep_speed  # noqa: E402

if __name__ == "__main__":
    sys.exit(sweep_speed.main())
