#!/usr/bin/python3
"""dct-campaign (sil/campaign) end to end: a small campaign on a LocalCluster of one worker and
on a real `dask-scheduler` with two `dask-worker` processes gives byte-identical rows and
summary; a crashed launch is a failed row and the campaign goes on; bad input (unknown
parameter, value outside the range, missing binary, unreachable scheduler) is one line on
stderr and a non-zero exit; an interrupted campaign (SIGINT, SIGTERM) is exit 5 and writes no
results.

Network: everything runs inside a private network namespace the test creates (unshare -n, or
unshare -rn), on its loopback; where neither is permitted, on 127.0.0.1 of the host.
Needs DCT_SIL_BIN_DIR (the build's sil/ folder, set by ctest).
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CAMPAIGN = os.path.join(ROOT, "sil", "campaign", "dct-campaign")
SCENARIOS = os.path.join(ROOT, "sil", "scenarios")
BIN = os.environ.get("DCT_SIL_BIN_DIR", os.path.join(ROOT, "build", "release", "sil"))
PY = "/usr/bin/python3"

SMALL = f"""
[campaign]
name = "small"
scenarios = ["{SCENARIOS}/launch_50_flat_two.toml", "{SCENARIOS}/launch_30_flat_one.toml"]
samples = 2
seeds = [7]
launches_per_vehicle = 2

[parameters]
"plant.clutch1.clearance_m" = {{ uniform = [1.2e-3, 1.8e-3] }}
"plant.vehicle.mass_kg" = {{ normal = [1500.0, 100.0], clip = [1388.04, 1804.45] }}
"road.grade_percent" = {{ grid = [0.0, 5.0] }}
"plant.clutch1.friction_scale" = {{ uniform = [0.8, 1.2] }}

[targets.locks]
metric = "derived.locked"
min = 1
[targets.peak_jerk]
metric = "comfort.peak_jerk_filtered_m_s3"
within_nominal = 0.25
"""
LAUNCHES = 2 * (2 * 2 * 2 + 1)  # scenarios x (grid x samples x launches + nominal)


def in_private_netns():
    """Re-runs this file inside a new network namespace with lo up; False if not permitted."""
    if os.environ.get("DCT_CAMPAIGN_TEST_NETNS"):
        return False
    env = dict(os.environ, DCT_CAMPAIGN_TEST_NETNS="1")
    for flag in ("-n", "-rn"):
        if subprocess.run(["unshare", flag, "true"], capture_output=True).returncode == 0:
            cmd = ["unshare", flag, "sh", "-c", 'ip link set lo up && exec "$@"', "sh", PY,
                   os.path.abspath(__file__)] + sys.argv[1:]
            sys.exit(subprocess.run(cmd, env=env).returncode)
    return False


def campaign(*args, check=True):
    proc = subprocess.run([PY, CAMPAIGN, *args], capture_output=True, text=True, timeout=600)
    if check and proc.returncode != 0:
        raise AssertionError(f"dct-campaign {args} exit {proc.returncode}: {proc.stderr}")
    return proc


def campaign_processes(session):
    """The processes still running (zombies aside) in a session: dct-campaign's workers and
    launches run in the session it was started in."""
    left = []
    for entry in os.listdir("/proc"):
        try:
            if not entry.isdigit() or os.getsid(int(entry)) != session:
                continue
            with open(f"/proc/{entry}/stat") as f:
                stat = f.read()
            if stat[stat.rindex(")") + 2] != "Z":
                with open(f"/proc/{entry}/cmdline", "rb") as f:
                    left.append(f.read().replace(b"\0", b" ").decode(errors="replace"))
        except OSError:  # gone meanwhile
            pass
    return left


def read(path):
    with open(path, "rb") as f:
        return f.read()


class DaskCluster:
    """A real dask-scheduler and two dask-worker processes on 127.0.0.1."""

    def __init__(self, tmp):
        self.file = os.path.join(tmp, "scheduler.json")
        self.log = log = open(os.path.join(tmp, "dask.log"), "w")
        self.procs = [subprocess.Popen(
            ["/usr/bin/dask-scheduler", "--host", "127.0.0.1", "--port", "0",
             "--no-dashboard", "--scheduler-file", self.file], stdout=log, stderr=log)]
        from distributed import Client
        client = None
        try:
            client = self._client(Client)
            for _ in range(2):
                self.procs.append(subprocess.Popen(
                    ["/usr/bin/dask-worker", "--scheduler-file", self.file, "--nthreads", "1",
                     "--host", "127.0.0.1", "--no-dashboard", "--no-nanny"],
                    stdout=log, stderr=log))
            client.wait_for_workers(2, timeout=120)
            self.address = client.scheduler.address
        except BaseException:
            self.stop()
            raise
        finally:
            if client is not None:
                client.close()

    def _client(self, client_class):
        import time
        for _ in range(3600):  # the scheduler writes its file once it listens (a loaded CI)
            if self.procs[0].poll() is not None:
                raise AssertionError("dask-scheduler exited")
            if os.path.exists(self.file) and os.path.getsize(self.file) > 0:
                return client_class(scheduler_file=self.file, timeout="60s")
            time.sleep(0.05)
        raise AssertionError("dask-scheduler wrote no scheduler file")

    def stop(self):
        for p in reversed(self.procs):
            p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self.log.close()


class CampaignTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        base = os.environ.get("TEST_TMPDIR") or None
        cls.tmp = tempfile.mkdtemp(prefix="campaign_test-", dir=base)
        cls.file = os.path.join(cls.tmp, "small.toml")
        with open(cls.file, "w") as f:
            f.write(SMALL)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_local_and_two_external_workers_give_identical_results(self):
        local = os.path.join(self.tmp, "local")
        campaign(self.file, "--bin", BIN, "--out", local, "--workers", "1", "--quiet")
        cluster = DaskCluster(self.tmp)
        try:
            remote = os.path.join(self.tmp, "remote")
            campaign(self.file, "--bin", BIN, "--out", remote, "--scheduler", cluster.address,
                     "--quiet")
        finally:
            cluster.stop()
        for name in ("launches.jsonl", "summary.json", "summary.md"):
            self.assertEqual(read(os.path.join(local, name)), read(os.path.join(remote, name)),
                             name)
        self.assertEqual(json.loads(read(os.path.join(local, "run.json")))["workers"], 1)
        self.assertEqual(json.loads(read(os.path.join(remote, "run.json")))["workers"], 2)
        rows = [json.loads(line) for line in read(os.path.join(local, "launches.jsonl")).splitlines()]
        self.assertEqual(len(rows), LAUNCHES)
        self.assertEqual([r["index"] for r in rows], list(range(LAUNCHES)))
        for r in rows:
            self.assertEqual(r["status"], "ok", r["reason"])
            self.assertIn("comfort.peak_jerk_filtered_m_s3", r["metrics"])
            self.assertNotIn("run.wall_time_s", r["metrics"])
            self.assertEqual(set(r["targets"]), {"locks", "peak_jerk"})
        varied = [r for r in rows if not r["nominal"]]
        for r in varied:
            self.assertTrue(1.2e-3 <= r["params"]["plant.clutch1.clearance_m"] <= 1.8e-3)
            self.assertTrue(1388.04 <= r["params"]["plant.vehicle.mass_kg"] <= 1804.45)
            self.assertIn(r["params"]["road.grade_percent"], (0.0, 5.0))
            self.assertTrue(0.8 <= r["params"]["plant.clutch1.friction_scale"] <= 1.2)
            # The scenario written for the launch holds the drawn value.
            text = read(os.path.join(local, "scenarios", r["id"] + ".toml")).decode()
            self.assertIn(f"clearance_m = {r['params']['plant.clutch1.clearance_m']!r}", text)
        # The same vehicle on its second launch: same parameters (no adaptation yet).
        first = {(r["scenario"], r["grid"], r["sample"]): r for r in varied if r["launch"] == 0}
        for r in varied:
            self.assertEqual(r["params"], first[(r["scenario"], r["grid"], r["sample"])]["params"])
        # The plant ran with the drawn values: friction work differs between the samples of
        # one scenario and grid point.
        work = {r["metrics"]["comfort.friction_work_J"] for r in varied
                if r["scenario"] == "launch_50_flat_two" and r["grid"] == 0}
        self.assertEqual(len(work), 2)
        # Samples differ from each other.
        self.assertGreater(len({r["params"]["plant.clutch1.clearance_m"] for r in varied}), 1)
        summary = json.loads(read(os.path.join(local, "summary.json")))
        self.assertEqual(summary["launches"], len(varied))
        for t in summary["targets"]:
            passed = sum(r["targets"][t["name"]]["pass"] for r in varied)
            self.assertEqual(t["passed"], passed)
            for w in t["worst"]:
                self.assertIn("--inproc --scenario", w["rerun"])
        self.assertTrue(os.path.exists(os.path.join(local, "plots", "convergence.png")))

    def test_crashed_launch_is_a_failed_row_and_the_campaign_goes_on(self):
        fake = os.path.join(self.tmp, "fakebin")
        os.makedirs(fake, exist_ok=True)
        os.symlink(os.path.join(BIN, "dct-plant-sim"),
                   os.path.join(fake, "dct-plant-sim"))
        script = self.write("fakebin/dct-sil", f"""#!/bin/sh
for a in "$@"; do case "$prev" in --scenario) s="$a";; esac; prev="$a"; done
if grep -q '^name = ".*__g1_seed7_s0_l1"' "$s"; then kill -SEGV $$; fi
exec {BIN}/dct-sil "$@"
""")
        os.chmod(script, 0o755)
        out = os.path.join(self.tmp, "crash")
        campaign(self.file, "--bin", fake, "--out", out, "--workers", "2", "--quiet",
                 "--no-plots")
        rows = [json.loads(line) for line in read(os.path.join(out, "launches.jsonl")).splitlines()]
        self.assertEqual(len(rows), LAUNCHES)
        failed = [r for r in rows if r["status"] != "ok"]
        self.assertEqual(len(failed), 2, [r["id"] for r in failed])  # one per scenario
        for r in failed:
            self.assertTrue(r["id"].endswith("__g1_seed7_s0_l1"))
            self.assertIn("crashed (SIGSEGV)", r["reason"])
            self.assertFalse(r["pass"])
        summary = json.loads(read(os.path.join(out, "summary.json")))
        self.assertEqual(summary["failed_launches"], 2)
        self.assertEqual(len(summary["failed"]), 2)

    def test_report_has_a_robustness_section(self):
        results = os.path.join(self.tmp, "results")
        tiny = self.write("tiny.toml", SMALL.replace("samples = 2", "samples = 1")
                          .replace("launches_per_vehicle = 2", "launches_per_vehicle = 1"))
        campaign(tiny, "--bin", BIN, "--out", os.path.join(results, "campaign-small"),
                 "--workers", "1", "--quiet")
        subprocess.run([os.path.join(BIN, "dct-sil"), "--inproc", "--quiet", "--scenario",
                        os.path.join(SCENARIOS, "launch_50_flat_two.toml"), "--out",
                        os.path.join(results, "launch_50_flat_two")], check=True, timeout=300)
        subprocess.run([PY, os.path.join(ROOT, "sil", "report", "make_report.py"), results,
                        "--no-plots"], check=True, capture_output=True, timeout=300)
        report = read(os.path.join(results, "report.md")).decode()
        summary = json.loads(read(os.path.join(results, "campaign-small", "summary.json")))
        self.assertIn("## Robustness (campaign small)", report)
        for t in summary["targets"]:
            self.assertIn(f"| {t['name']} | `{t['metric']}` |", report)
            self.assertIn(f"{t['passed']} / {summary['launches']} | "
                          f"{100.0 * t['pass_rate']:.1f} % |", report)
        self.assertIn("campaign-small/plots/distribution_locks.png", report)

    def check_error(self, args, code, *needles):
        proc = campaign(*args, check=False)
        self.assertEqual(proc.returncode, code, proc.stderr)
        lines = proc.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, proc.stderr)
        for n in needles:
            self.assertIn(n, lines[0])

    def test_bad_input_is_one_line_and_non_zero(self):
        bad = self.write("unknown.toml", SMALL.replace("plant.clutch1.clearance_m",
                                                       "plant.clutch1.no_such_thing"))
        self.check_error([bad, "--bin", BIN, "--out", os.path.join(self.tmp, "x1")], 2,
                         "parameters.plant.clutch1.no_such_thing", "unknown parameter")
        bad = self.write("range.toml", SMALL.replace("uniform = [1.2e-3, 1.8e-3]",
                                                     "uniform = [1.2e-3, 0.02]"))
        self.check_error([bad, "--bin", BIN, "--out", os.path.join(self.tmp, "x2")], 2,
                         "plant.clutch1.clearance_m", "0.02", ">= 0 .. 0.01")
        self.check_error([self.file, "--bin", os.path.join(self.tmp, "nowhere"),
                          "--out", os.path.join(self.tmp, "x3")], 2, "no dct-sil")
        self.check_error([self.file, "--bin", BIN, "--out", os.path.join(self.tmp, "x4"),
                          "--scheduler", "tcp://127.0.0.1:9", "--connect-timeout", "2"], 3,
                         "cannot reach the Dask scheduler tcp://127.0.0.1:9")
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x4", "launches.jsonl")))


    def test_numbers_must_be_finite_and_in_range(self):
        out = os.path.join(self.tmp, "not_created")
        for option, bad in (("--connect-timeout", "nan"), ("--connect-timeout", "inf"),
                            ("--connect-timeout", "1e400"), ("--connect-timeout", "-1"),
                            ("--connect-timeout", "x"), ("--workers", "0"),
                            ("--workers", "nan"), ("--bogus", "1")):
            proc = campaign(self.file, "--bin", BIN, "--out", out, option, bad, check=False)
            self.assertEqual(proc.returncode, 2, f"{option} {bad}: {proc.stderr}")
            self.assertIn(option, proc.stderr)
        self.assertFalse(os.path.exists(out))

    def test_an_interrupted_campaign_is_five_and_writes_no_results(self):
        """Ctrl-C (SIGINT to the whole process group, workers and launches included) and
        SIGTERM (to dct-campaign alone) once launches have run: exit 5, one line on stderr,
        no rows or summary in OUT, nothing left running."""
        for sig, group in ((signal.SIGINT, True), (signal.SIGTERM, False)):
            out = os.path.join(self.tmp, "interrupted_" + sig.name)
            proc = subprocess.Popen([PY, CAMPAIGN, self.file, "--bin", BIN, "--out", out,
                                     "--workers", "1", "--progress"], stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, start_new_session=True)
            try:
                progress = ""
                while f"1/{LAUNCHES} launches" not in progress:  # readiness: one launch done
                    c = proc.stderr.read(1)
                    self.assertNotEqual(c, "", f"dct-campaign ended first: {progress}")
                    progress += c
                if group:
                    os.killpg(proc.pid, sig)
                else:
                    os.kill(proc.pid, sig)
                stdout, stderr = proc.communicate(timeout=120)
            finally:
                if proc.poll() is None:
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
            self.assertEqual(proc.returncode, 5, f"{sig.name}: {stderr}")
            self.assertEqual(stderr.strip().splitlines()[-1:], ["dct-campaign: interrupted"],
                             stderr)
            self.assertNotIn("Traceback", stderr)
            self.assertNotIn("summary.md", stdout)
            self.assertEqual(sorted(os.listdir(out)), ["scenarios"], sig.name)
            # Helpers that end on their own once dct-campaign is gone (multiprocessing's
            # resource tracker) may take a moment; a launch or worker left would stay.
            deadline = time.monotonic() + 30
            while campaign_processes(proc.pid) and time.monotonic() < deadline:
                time.sleep(0.05)
            self.assertEqual(campaign_processes(proc.pid), [], sig.name)

if __name__ == "__main__":
    in_private_netns()
    unittest.main()
