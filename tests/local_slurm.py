"""A throw-away single-node SLURM on loopback, for the SLURM profile's test.

Needs Debian's ``slurmctld``, ``slurmd``, ``slurm-client`` and ``munge`` (``.ci/run``
installs them).  Everything lives in one temporary directory: its own munge key and
socket, ``slurm.conf`` (accounting off, ``MinJobAge`` raised so that ``squeue`` still
sees finished jobs), state, spool and logs.  The daemons are stopped by their process
ids on exit.

One file outside that directory: ``/etc/slurm/slurm.conf``, a link to the temporary
config for the duration of the run, removed on exit (and never written over an
existing one).  snakemake-executor-plugin-slurm-jobstep 0.6.1 removes SLURM_CONF from
the job step's environment, so the ``srun`` inside each job looks for the default path.
"""
from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "mungekey")
DEFAULT_CONF = Path("/etc/slurm/slurm.conf")


def available() -> bool:
    return all(shutil.which(d) or os.path.exists(f"/usr/sbin/{d}") for d in DAEMONS)


def _exe(name: str) -> str:
    return shutil.which(name) or f"/usr/sbin/{name}"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LocalSlurm:
    def __init__(self, root: Path, cpus: int = 2, mem_mb: int = 8000):
        self.root = Path(root)
        self.cpus, self.mem_mb = cpus, mem_mb
        self.pids: list[int] = []
        self.linked = False
        self.env = dict(os.environ, SLURM_CONF=str(self.root / "slurm.conf"))

    def _write_conf(self):
        r, host = self.root, socket.gethostname().split(".")[0]
        for d in ("state", "spool", "log", "munge"):
            (r / d).mkdir(parents=True, exist_ok=True)
        self.ctld_port = _free_port()
        (r / "slurm.conf").write_text(f"""ClusterName=vivnes-test
SlurmctldHost={host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={r}/munge/munge.socket
StateSaveLocation={r}/state
SlurmdSpoolDir={r}/spool
SlurmctldPidFile={r}/slurmctld.pid
SlurmdPidFile={r}/slurmd.pid
SlurmctldLogFile={r}/log/slurmctld.log
SlurmdLogFile={r}/log/slurmd.log
SlurmctldPort={self.ctld_port}
SlurmdPort={_free_port()}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=3600
NodeName={host} NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory={self.mem_mb} State=UNKNOWN
PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")

    def _pid(self, name: str, timeout: float = 20.0) -> int:
        path = self.root / name
        deadline = time.time() + timeout
        while time.time() < deadline:
            if path.exists() and path.read_text().strip():
                return int(path.read_text().split()[0])
            time.sleep(0.1)
        raise RuntimeError(f"{name} did not appear; logs in {self.root / 'log'}")

    def start(self) -> "LocalSlurm":
        self._write_conf()
        r = self.root
        if DEFAULT_CONF.exists() or DEFAULT_CONF.is_symlink():
            raise RuntimeError(f"{DEFAULT_CONF} exists: not starting a test cluster over a real one")
        DEFAULT_CONF.parent.mkdir(parents=True, exist_ok=True)
        DEFAULT_CONF.symlink_to(r / "slurm.conf")
        self.linked = True
        subprocess.run([_exe("mungekey"), "-c", "-f", "-k", str(r / "munge/munge.key")], check=True,
                       capture_output=True)
        os.chmod(r / "munge/munge.key", 0o600)
        subprocess.run([_exe("munged"), "--force", f"--key-file={r}/munge/munge.key",
                        f"--socket={r}/munge/munge.socket", f"--pid-file={r}/munge/munged.pid",
                        f"--log-file={r}/munge/munged.log", f"--seed-file={r}/munge/munged.seed"],
                       check=True, capture_output=True)
        self.pids.append(self._pid("munge/munged.pid"))
        conf = str(r / "slurm.conf")
        subprocess.run([_exe("slurmctld"), "-f", conf], check=True, env=self.env, capture_output=True)
        self.pids.append(self._pid("slurmctld.pid"))
        subprocess.run([_exe("slurmd"), "-f", conf], check=True, env=self.env, capture_output=True)
        self.pids.append(self._pid("slurmd.pid"))
        deadline = time.time() + 60
        while time.time() < deadline:
            out = subprocess.run([_exe("sinfo"), "-h", "-o", "%t"], env=self.env, capture_output=True,
                                 text=True).stdout.split()
            if out and all(s.startswith("idle") for s in out):
                return self
            time.sleep(0.5)
        self.stop()
        raise RuntimeError(f"the node never became idle; logs in {r / 'log'}")

    def stop(self):
        for pid in reversed(self.pids):
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        deadline = time.time() + 15
        for pid in self.pids:
            while time.time() < deadline:
                try:
                    os.kill(pid, 0)
                except ProcessLookupError:
                    break
                time.sleep(0.1)
            else:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        self.pids.clear()
        if self.linked and DEFAULT_CONF.is_symlink():
            DEFAULT_CONF.unlink()
        self.linked = False

    def __enter__(self):
        try:
            return self.start()
        except BaseException:
            self.stop()
            raise

    def __exit__(self, *exc):
        self.stop()
