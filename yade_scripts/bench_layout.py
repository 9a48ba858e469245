"""Memory layout of a built, a loaded and a compacted scene, and their step costs:
yade -n -x yade_scripts/bench_layout.py [PRESET ...] [--steps N] [--rounds R] -> results/layout.json
(yade_scripts/lib/bench/layout.py; make bench-layout)."""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.bench import layout  # noqa: E402

if __name__ == "__main__":
    sys.exit(layout.main(sys.argv[1:]))
