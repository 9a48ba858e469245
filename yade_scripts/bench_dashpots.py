"""Cost per step of the Python dashpots: yade -n -x yade_scripts/bench_dashpots.py [PRESET ...] [--blocks N]

Stock, bond dashpots and bond + contact dashpots timed interleaved on the same
scene (yade_scripts/lib/bench/dashpot_cost.py) -> results/bench_dashpots.json.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.bench import dashpot_cost  # noqa: E402

if __name__ == "__main__":
    sys.exit(dashpot_cost.main(sys.argv[1:]))
