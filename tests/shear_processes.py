"""Shear runs in their own one-thread YADE processes, and killing one mid-run: for the tests
that need a real process (exit codes, kill -9 and resume, byte-for-byte comparisons)."""
import os
import signal
import subprocess
import time

from postproc.base import paths

SHEAR = paths.YADE_SCRIPTS / "shear.py"


def yade_run(path, entry=SHEAR, **kwargs):
    """yade -n -x ENTRY RUN.toml, one thread: two threads sum forces in a varying order."""
    return subprocess.Popen(["yade", "-n", "-x", str(entry), str(path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=paths.ROOT,
                            env=dict(os.environ, OMP_NUM_THREADS="1"), **kwargs)


def kill_after_a_checkpoint(process, out, rows=20, timeout=120):
    """SIGKILL the run once out/ holds a checkpoint and more than `rows` timeseries lines;
    returns the lines written at the kill."""
    deadline = time.time() + timeout
    series = out / "timeseries.csv"
    while time.time() < deadline:
        written = series.read_text().count("\n") if series.exists() else 0
        if (out / "checkpoint.json").exists() and written > rows:
            break
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    return series.read_text().count("\n")
