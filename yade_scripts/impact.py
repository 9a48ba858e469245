"""Two clusters thrown at each other: yade -n -x yade_scripts/impact.py [SPEC.toml]
(make study-impact; default materials/impact.toml) -> results/impact.json.
See yade_scripts/lib/cli/impact.py.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.cli import impact  # noqa: E402

if __name__ == "__main__":
    sys.exit(impact.main(sys.argv[1:]))
