"""YADE in processes of its own, one thread, for the tests that need a real process (exit codes,
kill -9 and resume, byte-for-byte comparisons, another allocator): every test starts yade here."""
import os
import signal
import subprocess
import time

from postproc.base import paths

SHEAR = paths.YADE_SCRIPTS / "shear.py"


def run_yade(entry, *args, env=None, cwd=paths.ROOT, timeout=300):
    """yade -n -x ENTRY ARGS... to its end, one thread unless env says otherwise: a CompletedProcess
    with its output as text."""
    env = dict(os.environ, OMP_NUM_THREADS="1") if env is None else env
    return subprocess.run(["yade", "-n", "-x", str(entry), *map(str, args)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


def shear_lines(stderr):
    """What yade_scripts/shear.py says of itself on stderr: its 'shear: ...' lines."""
    return [line for line in stderr.splitlines() if line.startswith("shear:")]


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
