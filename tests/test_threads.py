"""Each process sizes its thread pools to the cores it owns, before torch loads."""

import json
import os
import subprocess
import sys

import pytest

from starter_kit.threads import CpuConfigError, owned_cpus
from starter_kit_schedule.trainer.share import Proc, run_case

pytestmark = pytest.mark.serial  # thread pools and trainings side by side: alone on the machine

PROBE = """
import json, os, sys
import starter_kit                      # sets the thread environment
import torch                            # reads it at load
from starter_kit import make_env

env = make_env("vbot_navigation_section001", num_envs=2, seed=0)
print(json.dumps({"omp": os.environ["OMP_NUM_THREADS"], "wait": os.environ["OMP_WAIT_POLICY"],
                  "torch": torch.get_num_threads(), "batch": env.physics.batch.nthread}))
"""


def probe(**env):
    base = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "MOTRIX_CPUS")}  # pool sizes inherited
    out = subprocess.run([sys.executable, "-c", PROBE], env={**base, **env}, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_pools_follow_the_owned_cores():
    cores = len(os.sched_getaffinity(0))
    assert probe() == {"omp": str(cores), "wait": "PASSIVE", "torch": cores, "batch": cores}
    assert probe(MOTRIX_CPUS="1") == {"omp": "1", "wait": "PASSIVE", "torch": 1, "batch": 1}
    # a child told it owns one core resizes the pools its parent sized for two
    assert probe(MOTRIX_CPUS="1", OMP_NUM_THREADS="2", MKL_NUM_THREADS="2")["torch"] == 1
    # what the user set explicitly is kept
    assert probe(MOTRIX_CPUS="1", OMP_WAIT_POLICY="ACTIVE")["wait"] == "ACTIVE"


def test_owned_cpus_reads_motrix_cpus(monkeypatch):
    cores = len(os.sched_getaffinity(0))
    monkeypatch.setenv("MOTRIX_CPUS", "1")
    assert owned_cpus() == 1
    monkeypatch.setenv("MOTRIX_CPUS", str(cores + 5))
    assert owned_cpus() == cores  # never more than the affinity allows
    for bad in ("0", "-2", "two", "1.5"):
        monkeypatch.setenv("MOTRIX_CPUS", bad)
        with pytest.raises(CpuConfigError, match=f"MOTRIX_CPUS='{bad}'"):
            owned_cpus()


def test_a_sharing_case_measures_its_trainings_and_stops_its_busy_loop():
    before = {p for p in os.listdir("/proc") if p.isdigit()}
    rates = run_case([Proc("train", cpus=1), Proc("hog")], num_envs=16, iterations=2, hog_seconds=300)
    assert len(rates) == 1 and rates[0] > 0
    leftover = []
    for pid in {p for p in os.listdir("/proc") if p.isdigit()} - before:
        try:
            cmd = open(f"/proc/{pid}/cmdline").read()
        except OSError:
            continue
        if "while time.time() < end" in cmd:
            leftover.append(pid)
    assert not leftover
