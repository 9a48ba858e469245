"""Switching the time step during a run: yade -n -x yade_scripts/dt_switch.py [SPEC.toml]
(make study-dt-switch; default materials/dt_switch.toml) -> results/dt_switch.json.
See yade_scripts/lib/cli/dt_switch.py.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.cli import dt_switch  # noqa: E402

if __name__ == "__main__":
    sys.exit(dt_switch.main(sys.argv[1:]))
