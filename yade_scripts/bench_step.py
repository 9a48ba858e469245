"""Where a step goes: yade -n -x yade_scripts/bench_step.py [PRESET ...] [--steps N] -> results/step_profile.json
                    yade -n -x yade_scripts/bench_step.py [PRESET ...] --skins 0.05,0.1,0.2 -> results/collider_skin.json
                    yade -n -x yade_scripts/bench_step.py [PRESET ...] --sort-triggers [--steps N] -> results/sort_triggers.json

Per-engine shares of a step and the collider's re-sorts per 1000 steps, per scene; or the
bare loop's speed against the collider skin, or how often the collider would re-sort with a
trigger in its own unsheared frame (yade_scripts/lib/bench/step_profile.py).
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.bench import step_profile  # noqa: E402

if __name__ == "__main__":
    sys.exit(step_profile.main(sys.argv[1:]))
