#!/usr/bin/python3
"""Real-time mode tells the host's stalls from a silent bus (docs/sil.md, "Real-time mode").

Stops dct-plant or dct-tcu with SIGSTOP for a few ms during a --realtime run over the UDP bus
(in a private network namespace, as crash_outputs_test does) and resumes it, as a loaded host
would. A stall of either process shorter than the bench's hold (50 ms) must not become a TCU
fault: no fault in the trace, no firmware overrun, and metrics.json names the stall as the
bench's. A plant stopped for longer is lost, not late: the TCU's own timeout must then latch
(PT_CLUTCH_FAST_TIMEOUT), so the hold cannot hide a real loss.

Needs DCT_SIL_BIN_DIR; runs as root or where `unshare -rn` works.
"""
import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

from crash_outputs_test import children_of, in_private_network

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "..", "sil", "scenarios", "launch_50_flat_two.toml")
BIN = os.environ.get("DCT_SIL_BIN_DIR", "")
PT_CLUTCH_FAST_TIMEOUT = 0x11
SHORT_STALL_S = 0.02  # under the bench's 50 ms hold, over the firmware's 10 ms timeout
LONG_STALL_S = 0.3
STALL_AT_S = 1.5  # simulated time of the stall: in the slip phase (the launch starts at 0.3 s)


class RealtimeStall(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="dct-rt-stall-")

    def wait_for_sim_time(self, proc, trace, time_s, timeout_s=60.0):
        """Until the plant's trace.csv (whole lines only) has a row at or after time_s: the
        stall then falls in the launch whatever the host's load, which a fixed sleep did not."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self.assertIsNone(proc.poll(), "dct-sil ended before %g s of simulated time" % time_s)
            try:
                with open(trace, "rb") as f:
                    f.seek(max(0, os.path.getsize(trace) - 4096))
                    last = f.read().splitlines()[-1].split(b",", 1)[0]
                if float(last) >= time_s:
                    return
            except (OSError, IndexError, ValueError):
                pass  # not created yet, or only the header so far
            time.sleep(0.005)
        self.fail("the trace never reached %g s of simulated time" % time_s)

    def run_with_stall(self, process, stall_s):
        out = os.path.join(self.tmp, "%s-%d" % (process, int(stall_s * 1000)))
        proc = subprocess.Popen([os.path.join(BIN, "dct-sil"), "--scenario", SCENARIO, "--quiet",
                                 "--realtime", "--bus", "udp", "--out", out],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        deadline = time.monotonic() + 30.0
        pid = None
        while pid is None and time.monotonic() < deadline:
            pid = children_of(proc.pid).get(process)
            time.sleep(0.01)
        self.assertIsNotNone(pid, "no %s process" % process)
        self.wait_for_sim_time(proc, os.path.join(out, "trace.csv"), STALL_AT_S)
        os.kill(pid, signal.SIGSTOP)
        time.sleep(stall_s)
        os.kill(pid, signal.SIGCONT)
        output, _ = proc.communicate(timeout=120)
        with open(os.path.join(out, "metrics.json")) as f:
            metrics = json.load(f)
        with open(os.path.join(out, "trace.csv")) as f:
            faults = [(float(r["time_s"]), int(r["tcu_diagnostic_code"]))
                      for r in csv.DictReader(f) if r["tcu_fault_bool"] != "0"]
        return proc.returncode, output, metrics, faults

    def test_plant_stall_is_the_benchs(self):
        code, output, m, faults = self.run_with_stall("dct-plant", SHORT_STALL_S)
        self.assertEqual(code, 0, output)
        self.assertEqual(faults[:3], [], "a %g s plant stall became a TCU fault" % SHORT_STALL_S)
        clock = m["tcu"]["firmware_clock"]
        self.assertTrue(clock["plant_synced"], clock)
        self.assertGreaterEqual(clock["plant_holds"], 1, clock)
        self.assertGreaterEqual(clock["plant_hold_ms"], 1000 * SHORT_STALL_S - 5, clock)
        self.assertGreaterEqual(m["run"]["pacing"]["stalls"]["count"], 1, m["run"]["pacing"])
        self.assertEqual(m["tcu"]["board"]["overruns"], 0, m["tcu"]["board"])

    def test_tcu_stall_is_the_benchs(self):
        code, output, m, faults = self.run_with_stall("dct-tcu", SHORT_STALL_S)
        self.assertEqual(code, 0, output)
        self.assertEqual(faults[:3], [], "a %g s TCU stall became a TCU fault" % SHORT_STALL_S)
        clock = m["tcu"]["firmware_clock"]
        self.assertGreaterEqual(clock["tcu_stalls"], 1, clock)
        self.assertGreaterEqual(clock["longest_tcu_stall_ms"], 1000 * SHORT_STALL_S - 5, clock)
        self.assertGreaterEqual(m["tcu"]["pacing"]["stalls"]["count"], 1, m["tcu"]["pacing"])
        self.assertEqual(m["tcu"]["board"]["overruns"], 0, m["tcu"]["board"])

    def test_a_lost_plant_is_still_a_fault(self):
        code, output, m, faults = self.run_with_stall("dct-plant", LONG_STALL_S)
        self.assertTrue(faults, "a %g s silent plant latched no fault" % LONG_STALL_S)
        self.assertEqual(faults[0][1], PT_CLUTCH_FAST_TIMEOUT, faults[0])


if __name__ == "__main__":
    if not BIN:
        sys.exit("DCT_SIL_BIN_DIR is not set")
    in_private_network()
    unittest.main()
