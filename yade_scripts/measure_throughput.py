"""Throughput per preset: yade -n -x yade_scripts/measure_throughput.py [PRESET ...] [--steps N] [--quick]
   [--rounds R] [--no-lammps] [--venv PATH] [--dashpots-everywhere]      (make bench-throughput)

For each preset (default demo lite paper; scene seed 0, built if missing: paper ~15+ min)
times side by side and interleaved the bare YADE engine loop, the project's whole run loop,
the bond-dashpot variant's run loop (demo and lite) and the LAMMPS peer on the same scene
(installed into a throw-away venv, skipped with its reason when the wheel cannot be had);
merges the numbers into results/throughput.json {"presets": {PRESET: {...}}}, which
`make plan` reads (each table line uses its own preset's run-loop number). See
yade_scripts/lib/bench/throughput.py and lammps_peer.py.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace, where __file__ is /usr/bin/yade
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.bench import throughput  # noqa: E402

if __name__ == "__main__":
    sys.exit(throughput.main(sys.argv[1:]))
