"""Who made a run: the project's commit and the time, recorded in every run.json and results file."""
import datetime
import subprocess
from pathlib import Path

from postproc.base import paths


def project_commit():
    try:
        commit = subprocess.run(["git", "-C", str(paths.ROOT), "rev-parse", "HEAD"], capture_output=True,
                                text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(paths.ROOT), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return commit + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def allocator():
    """The malloc this process runs with: "jemalloc" when preloaded (the Makefile does), else "glibc".
    Results do not depend on it, a run's wall time does."""
    try:
        return "jemalloc" if "libjemalloc" in Path("/proc/self/maps").read_text() else "glibc"
    except OSError:
        return "unknown"
