"""Approach speeds at the first cluster contacts of a sheared scene: yade -n -x yade_scripts/approach.py [SPEC.toml]
(make study-impact; default materials/impact.toml's [approach]) -> results/impact/approach.json.
See yade_scripts/lib/cli/approach.py.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.cli import approach  # noqa: E402

if __name__ == "__main__":
    sys.exit(approach.main(sys.argv[1:]))
