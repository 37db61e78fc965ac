#!/usr/bin/python3
"""Crash-consistent outputs (docs/sil.md, "Outputs when a run ends early").

Ends SIL runs the hard ways: kill -9 and SIGSTOP of dct-plant or dct-tcu, SIGINT and SIGTERM
of dct-sil, over the UDP bus (in a private network namespace this script enters itself, so
nothing leaves the host) and in-process. After each, every output file must parse with
Python's csv and json modules (trace.csv rows all as wide as the header, bus.log lines all
candump lines, metrics.json valid JSON), metrics.json must name the outcome and the TCU's
last state, and dct-sil must exit with the documented code.

Needs DCT_SIL_BIN_DIR (the folder of dct-sil, dct-plant, dct-tcu); runs as root or where
`unshare -rn` works.
"""
import collections
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "..", "sil", "scenarios", "launch_50_flat_two.toml")
BIN = os.environ.get("DCT_SIL_BIN_DIR", "")
EXIT_RUN_FAILED = 1
EXIT_STOPPED = 5
# A classic frame ID#data, or a CAN FD frame ID##<flags nibble>data (the SecOC-secured ones).
CANDUMP_LINE = re.compile(r"^\(\d{10}\.\d{6}\) \S+ [0-9A-F]{3}(#|##[0-9A-F])([0-9A-F]{2})*$")
SAFE_PHASE = 6

# A child of a UDP run ended hard: the line dct-sil's output holds, what metrics.json's
# lost.status says, and whether the TCU's metrics are there (a stopped child is sent SIGTERM
# and SIGCONT and finishes its files; kill -9 leaves none).
ChildEnd = collections.namedtuple("ChildEnd", "child signal output_says lost_status tcu_metrics")
CHILD_ENDS = {
    "kill_9_plant": ChildEnd("dct-plant", signal.SIGKILL, "dct-plant lost: killed by signal 9",
                             "killed by signal 9", True),
    "kill_9_tcu": ChildEnd("dct-tcu", signal.SIGKILL, "dct-tcu lost: killed by signal 9",
                           "killed by signal 9", False),
    "sigstop_plant": ChildEnd("dct-plant", signal.SIGSTOP, "dct-plant lost: silent for",
                              "stopped", True),
    "sigstop_tcu": ChildEnd("dct-tcu", signal.SIGSTOP, "the TCU went silent", "stopped", True),
}

# dct-sil itself interrupted, over the UDP bus (two processes) and in-process.
SilStop = collections.namedtuple("SilStop", "signal bus")
SIL_STOPS = {
    "sigint_sil_udp": SilStop(signal.SIGINT, ("--bus", "udp")),
    "sigterm_sil_udp": SilStop(signal.SIGTERM, ("--bus", "udp")),
    "sigint_sil_inproc": SilStop(signal.SIGINT, ("--inproc",)),
    "sigterm_sil_inproc": SilStop(signal.SIGTERM, ("--inproc",)),
}


def in_private_network():
    """Re-runs this script in a new network namespace with multicast on loopback."""
    if os.environ.get("DCT_CRASH_TEST_NETNS") == "1":
        return
    env = dict(os.environ, DCT_CRASH_TEST_NETNS="1")
    setup = "ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec \"$0\" \"$@\""
    for unshare in (["unshare", "-n"], ["unshare", "-rn"]):
        if subprocess.run(unshare + ["true"], capture_output=True).returncode != 0:
            continue
        cmd = unshare + ["/bin/sh", "-c", setup, sys.executable] + sys.argv
        os.execvpe(cmd[0], cmd, env)
    sys.exit("cannot enter a private network namespace (unshare -n / -rn)")


def children_of(pid):
    """{comm: pid} of the direct children of pid."""
    found = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                stat = f.read()
        except OSError:
            continue
        name = stat[stat.index("(") + 1:stat.rindex(")")]
        ppid = int(stat[stat.rindex(")") + 2:].split()[1])
        if ppid == pid:
            found[name] = int(entry)
    return found


class Run:
    """One dct-sil run in its own output folder."""

    def __init__(self, test, *extra):
        self.out = os.path.join(test.tmp, test.id().rsplit(".", 1)[-1])
        self.args = [os.path.join(BIN, "dct-sil"), "--scenario", SCENARIO, "--quiet",
                     "--out", self.out] + list(extra)
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True)

    def wait_for_rows(self, min_bytes=1, timeout_s=60.0):
        """Until trace.csv holds data beyond its header (the run is under way)."""
        path = os.path.join(self.out, "trace.csv")
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise AssertionError("dct-sil ended early:\n" + self.proc.stdout.read())
            try:
                if os.path.getsize(path) > min_bytes:
                    return
            except OSError:
                pass
            time.sleep(0.005)
        raise AssertionError("no trace rows within %.0f s" % timeout_s)

    def child(self, name):
        pid = children_of(self.proc.pid).get(name)
        if pid is None:
            raise AssertionError(f"{name} is not a child of dct-sil")
        return pid

    def finish(self, timeout_s=60.0):
        out, _ = self.proc.communicate(timeout=timeout_s)
        return self.proc.returncode, out


class CrashOutputs(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="dct_crash_outputs_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def check_files(self, run, output):
        """Every file parses; returns metrics.json."""
        with open(os.path.join(run.out, "trace.csv"), newline="") as f:
            data = f.read()
        self.assertTrue(data.endswith("\n"), "trace.csv ends mid-line")
        rows = list(csv.reader(data.splitlines()))
        header = rows[0]
        self.assertGreater(len(rows), 1, "no trace rows")
        for n, row in enumerate(rows[1:], start=2):
            self.assertEqual(len(row), len(header), f"trace.csv line {n}: {row}")
            float(row[0])
        with open(os.path.join(run.out, "bus.log")) as f:
            log = f.read()
        self.assertTrue(log == "" or log.endswith("\n"), "bus.log ends mid-line")
        for n, line in enumerate(log.splitlines(), start=1):
            self.assertRegex(line, CANDUMP_LINE, f"bus.log line {n}")
        leftovers = [n for n in os.listdir(run.out) if n.endswith(".tmp") or n == "tcu.json"]
        self.assertEqual(leftovers, [], "temporary files left behind")
        with open(os.path.join(run.out, "metrics.json")) as f:
            metrics = json.load(f)
        self.assertEqual(metrics["trace_rows"], len(rows) - 1, output)
        self.assertIn("tcu_last_state", metrics)
        return metrics

    def assert_safe_state_recorded(self, metrics, output):
        state = metrics["tcu_last_state"]
        self.assertEqual(state["source"], "tcu", output)
        self.assertTrue(state["safe"], state)
        self.assertEqual(state["phase"], SAFE_PHASE, state)
        self.assertTrue(state["fault_latched"], state)
        self.assertEqual(state["solenoid1_current_A"], 0.0, state)
        self.assertEqual(state["solenoid2_current_A"], 0.0, state)
        self.assertTrue(metrics["tcu"]["peer_lost"]["safe"], metrics["tcu"])

    def end_a_child(self, case):
        """Kills or stops one child of a UDP run; the survivor and dct-sil record the loss."""
        run = Run(self, "--bus", "udp", "--speed", "2")
        run.wait_for_rows()
        os.kill(run.child(case.child), case.signal)
        code, output = run.finish()
        self.assertEqual(code, EXIT_RUN_FAILED, output)
        self.assertIn(case.output_says, output)
        m = self.check_files(run, output)
        self.assertEqual(m["outcome"], "peer lost")
        self.assertEqual(m["lost"]["process"], case.child)
        self.assertIn(case.lost_status, m["lost"]["status"])
        self.assertEqual(m["tcu"] is not None, case.tcu_metrics, m["tcu"])
        if case.child == "dct-plant":  # the TCU, alone, commanded and recorded the safe state
            self.assert_safe_state_recorded(m, output)
        else:  # the plant records the last commands it applied
            self.assertEqual(m["tcu_last_state"]["source"], "plant")

    def stop_sil(self, case):
        """Interrupts dct-sil itself; the run stops cleanly with the documented code."""
        run = Run(self, *case.bus, "--speed", "2")
        run.wait_for_rows()
        run.proc.send_signal(case.signal)
        code, output = run.finish()
        self.assertEqual(code, EXIT_STOPPED, output)
        self.assertIn("dct-sil: interrupted after", output)
        m = self.check_files(run, output)
        self.assertEqual(m["outcome"], "interrupted")
        self.assertEqual(m["sil"]["stopped"], "interrupted")
        self.assertLess(m["trace_rows"], 5000)
        self.assertEqual(m["tcu_last_state"]["source"], "plant")

    def test_completed_run(self):
        run = Run(self, "--bus", "udp")
        code, output = run.finish()
        self.assertEqual(code, 0, output)
        m = self.check_files(run, output)
        self.assertEqual(m["outcome"], "completed")
        self.assertEqual(m["trace_rows"], 5000)
        self.assertEqual(m["tcu_last_state"]["source"], "plant")
        self.assertNotIn("peer_lost", m["tcu"])


# One test method a case, so that each is named in the output and has its own folder.
for _name, _case in CHILD_ENDS.items():
    setattr(CrashOutputs, "test_" + _name, lambda self, case=_case: self.end_a_child(case))
for _name, _case in SIL_STOPS.items():
    setattr(CrashOutputs, "test_" + _name, lambda self, case=_case: self.stop_sil(case))


if __name__ == "__main__":
    if not BIN:
        sys.exit("set DCT_SIL_BIN_DIR")
    in_private_network()
    unittest.main()
