"""Time step and stability: yade -n -x yade_scripts/stability_scan.py [VARIANT]

Runs yade_scripts/stability.py with materials/stability.toml for one variant
(the default of materials/variants.toml unless named):
- the pair-level scan over dt: en, et, tension and shear breaking forces, wall time;
- the critical dt, by bisection, of a binary collision, of a bonded pair (both
  modes excited, then the normal mode alone) and of dense bonded clusters under
  shear (hand-built triangular-lattice clusters, and the demo scene), each with
  its theory and what is seen past the limit.
Writes results/stability.json and results/pair_time_step.json (read by
postproc/figures/stability.py) and prints tables. One YADE job, one thread:
about 3 minutes here with two other runs sharing the two cores.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.cli import stability_scan  # noqa: E402

if __name__ == "__main__":
    stability_scan.main(sys.argv[1:])
