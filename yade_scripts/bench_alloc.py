"""The allocator against speed: yade -n -x yade_scripts/bench_alloc.py [PRESET ...] [--rounds R]
   [--log-rates -2.5,-3.5]      (make bench-alloc)

For each preset (default demo lite paper) and rate, run-loop blocks in processes with glibc's
malloc and with jemalloc in turn -> results/allocator.json. See yade_scripts/lib/bench/allocator.py.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace, where __file__ is /usr/bin/yade
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.bench import allocator  # noqa: E402

if __name__ == "__main__":
    sys.exit(allocator.main(sys.argv[1:]))
