"""A single-node SLURM cluster on localhost, for the sweep executor test.

Needs Debian's slurm-wlm and munge (make test-deps, which make test runs first). Everything lives in a temporary folder; stop() ends the daemons.
"""
import os
import shutil
import socket
import subprocess
import time
from pathlib import Path

PACKAGES = ("slurm-wlm", "munge")


def ensure_installed():
    """None if the SLURM daemons are available, else the reason they are not."""
    if all(shutil.which(tool) for tool in ("slurmctld", "slurmd", "munged", "sbatch")):
        return None
    return f"{' '.join(PACKAGES)} are not installed (make test-deps installs them)"


class LocalCluster:
    def __init__(self, folder):
        self.folder = Path(folder)
        self.host = socket.gethostname().split(".")[0]
        self.conf = self.folder / "slurm.conf"
        self.env = dict(os.environ, SLURM_CONF=str(self.conf))

    def write_config(self):
        for sub in ("state", "spool", "log", "munge"):
            (self.folder / sub).mkdir(parents=True, exist_ok=True)
        cpus = os.cpu_count()
        memory_mb = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2 ** 20
        self.conf.write_text(f"""ClusterName=local
SlurmctldHost={self.host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation={self.folder}/state
SlurmdSpoolDir={self.folder}/spool
SlurmctldPidFile={self.folder}/slurmctld.pid
SlurmdPidFile={self.folder}/slurmd.pid
SlurmctldLogFile={self.folder}/log/slurmctld.log
SlurmdLogFile={self.folder}/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
NodeName={self.host} CPUs={cpus} RealMemory={memory_mb} State=UNKNOWN
PartitionName=debug Nodes={self.host} Default=YES MaxTime=INFINITE State=UP
""")

    def start_munge(self):
        key = Path("/etc/munge/munge.key")
        if not key.exists():
            subprocess.run(["mungekey", "--create", "--keyfile", str(key)], check=True)
            shutil.chown(key, "munge", "munge")
            key.chmod(0o400)
        Path("/run/munge").mkdir(exist_ok=True)
        shutil.chown("/run/munge", "munge", "munge")
        if subprocess.run(["pgrep", "-x", "munged"], capture_output=True).returncode != 0:
            subprocess.run(["runuser", "-u", "munge", "--", "munged"], check=True)

    def start(self):
        self.write_config()
        self.start_munge()
        subprocess.run(["slurmctld", "-f", str(self.conf)], check=True, env=self.env)
        subprocess.run(["slurmd", "-f", str(self.conf)], check=True, env=self.env)
        deadline = time.time() + 60
        while time.time() < deadline:
            out = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, env=self.env).stdout
            if "idle" in out:
                return
            time.sleep(1)
        raise RuntimeError(f"the local SLURM node did not become idle: {out!r}")

    def sbatch_wait(self, script, timeout):
        return subprocess.run(["sbatch", "--wait", str(script)], capture_output=True, text=True, env=self.env,
                              timeout=timeout)

    def stop(self):
        """End both daemons by their pid files: SIGTERM, then SIGKILL after 10 s."""
        pids = []
        for pid_file in ("slurmd.pid", "slurmctld.pid"):
            path = self.folder / pid_file
            if path.exists():
                try:
                    pid = int(path.read_text().strip())
                    os.kill(pid, 15)
                    pids.append(pid)
                except (ProcessLookupError, ValueError):
                    pass
        deadline = time.time() + 10
        for pid in pids:
            while time.time() < deadline and Path(f"/proc/{pid}").exists() and "zombie" not in _state(pid):
                time.sleep(0.2)
            if Path(f"/proc/{pid}").exists() and "zombie" not in _state(pid):
                os.kill(pid, 9)


def _state(pid):
    try:
        return Path(f"/proc/{pid}/status").read_text().split("State:")[1].split("\n")[0]
    except (OSError, IndexError):
        return "gone"
