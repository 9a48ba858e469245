"""Verify the contact law pair by pair: yade -n -x yade_scripts/verify_contact.py [VARIANT ...]

Runs the pair checks (yade_scripts/lib/cli/verify_contact.py) for each named variant
(by default every variant they apply to), prints a table and writes
results/contact_law.json. Exits 1 if any check fails, 2 on bad input.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.cli import verify_contact  # noqa: E402

if __name__ == "__main__":
    sys.exit(verify_contact.main(sys.argv[1:]))
