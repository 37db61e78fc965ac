#!/usr/bin/python3
"""dct-fault-campaign (sil/campaign, docs/campaign.md "The fault campaign"; issue 13 part 8).

- The whole campaign (12 fault kinds x fill / slip / near lock-up x one- and two-clutch launch,
  72 cells) passes every cell: the right code, detected within the stated time, zero torque
  and current within 50 ms of the detection, no clutch re-closing, no torque against the
  brake; its table names every cell.
- Control, so that the campaign can fail: the safe ramp held at its calibration maximum
  (SafeRampTime_s = 45 ms) breaks the 50 ms to zero torque, and those cells fail saying so.
- The judge on synthetic traces: a clutch that re-closes, a wrong code, a late detection, a
  fault before the injection and torque against the brake each fail their cell.
- Bad options are exit 2 with one line naming the problem.

kill and stop run over the UDP bus, each in a private network namespace of its own (unshare -n;
root, as in CI). Needs DCT_SIL_BIN_DIR (the build's sil/ folder, set by ctest).
"""

import importlib.machinery
import importlib.util
import json
import os
import shutil
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = os.path.join(ROOT, "sil", "campaign", "dct-fault-campaign")
BIN = os.environ.get("DCT_SIL_BIN_DIR", os.path.join(ROOT, "build", "release", "sil"))
PY = "/usr/bin/python3"


def load_tool():
    loader = importlib.machinery.SourceFileLoader("dct_fault_campaign", TOOL)
    spec = importlib.util.spec_from_loader("dct_fault_campaign", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


fc = load_tool()


def run(*args):
    return subprocess.run([PY, TOOL, "--bin", BIN] + list(args), capture_output=True, text=True,
                          timeout=900)


def row(t, torque=0.0, i1=0.0, fault=0, code=0, brake=0.0, phase=6, out=10.0):
    return {"time_s": t, "clutch1_torque_Nm": torque, "clutch2_torque_Nm": 0.0,
            "solenoid1_current_A": i1, "solenoid2_current_A": 0.0, "tcu_fault_bool": fault,
            "tcu_diagnostic_code": code, "brake_torque_Nm": brake, "tcu_phase_enum": phase,
            "output_shaft_speed_rad_s": out}


def trace(latch_s, zero_s, code=0x11, reclose_s=None, end_s=1.5):
    """1 ms rows: torque until zero_s, the fault reported 5 ms after latch_s."""
    rows = []
    for k in range(int(end_s * 1000)):
        t = k / 1000
        on = t < zero_s - 1e-9 or (reclose_s is not None and t >= reclose_s - 1e-9)
        reported = t >= latch_s + 0.005 - 1e-9
        rows.append(row(t, torque=50.0 if on else 0.0, i1=0.5 if on else 0.0,
                        fault=1 if reported else 0, code=code if reported else 0))
    return rows


def metrics(latch_s, code=0x11):
    return {"tcu": {"board": {"fault_latched_at_s": latch_s, "diagnostic_code": code}}}


class Judge(unittest.TestCase):
    """judge_trace_cell on synthetic traces: a fault at 1.0 s, drop (0x11, stated 10 ms)."""

    def judge(self, rows, m):
        return fc.judge_trace_cell("drop", 1.0, rows, m)

    def test_a_good_reaction_passes(self):
        cell, failures = self.judge(trace(1.010, 1.050), metrics(1.010))
        self.assertEqual(failures, [])
        self.assertEqual(cell["detection_ms"], 10)
        self.assertEqual(cell["zero_after_detection_ms"], 40)

    def test_a_clutch_that_closes_again_fails(self):
        _, failures = self.judge(trace(1.010, 1.050, reclose_s=1.3), metrics(1.010))
        self.assertTrue(any(f.startswith("re-closed") for f in failures), failures)

    def test_a_wrong_code_fails(self):
        _, failures = self.judge(trace(1.010, 1.050, code=0x12), metrics(1.010, 0x12))
        self.assertTrue(any("wrong code 0x12" in f for f in failures), failures)

    def test_a_late_detection_fails(self):
        _, failures = self.judge(trace(1.011, 1.050), metrics(1.011))
        self.assertTrue(any("later than the stated 10 ms" in f for f in failures), failures)

    def test_a_late_zero_torque_fails(self):
        _, failures = self.judge(trace(1.010, 1.061), metrics(1.010))
        self.assertTrue(any("51 ms after the detection" in f for f in failures), failures)

    def test_no_detection_fails(self):
        rows = [row(k / 1000, torque=50.0, i1=0.5) for k in range(1500)]
        _, failures = self.judge(rows, {"tcu": {"board": {"fault_latched_at_s": None,
                                                          "diagnostic_code": 0}}})
        self.assertIn("not detected (no fault latched)", failures)

    def test_a_fault_before_the_injection_fails(self):
        _, failures = self.judge(trace(0.9, 1.050), metrics(0.9))
        self.assertTrue(any("before the injection" in f for f in failures), failures)

    def test_torque_against_the_brake_fails(self):
        rows = trace(1.010, 1.050)
        rows[100]["brake_torque_Nm"] = 1500.0  # 0.1 s: braked with 50 Nm on the clutch
        _, failures = self.judge(rows, metrics(1.010))
        self.assertTrue(any("with the brake on" in f for f in failures), failures)


class Campaign(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="dct_fault_campaign_",
                                    dir=os.environ.get("TEST_TMPDIR") or None)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_every_cell_is_detected_and_safe(self):
        out = os.path.join(self.tmp, "all")
        r = run("--out", out)
        print(r.stdout)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "cells.jsonl")) as f:
            cells = [json.loads(line) for line in f]
        self.assertEqual(len(cells), 12 * 3 * 2)
        self.assertEqual({c["kind"] for c in cells}, set(fc.KINDS))
        for c in cells:
            self.assertTrue(c["pass"], c)
            if c["expected_code"] is not None:
                self.assertEqual(c["detected_code"], c["expected_code"], c)
                self.assertLessEqual(c["zero_after_detection_ms"], 50, c)
        with open(os.path.join(out, "phases.json")) as f:
            phases = json.load(f)
        for mode, p in phases.items():  # each fault time inside the phase it is named for
            fill, slip = p["spans_s"]["FILL"], p["spans_s"]["SLIP"]
            self.assertTrue(fill[0] < p["fill"] < fill[1], p)
            self.assertTrue(slip[0] < p["slip"] < slip[1], p)
            self.assertTrue(p["spans_s"]["SYNC"][0] < p["near_lockup"] < p["lockup_s"], p)
        with open(os.path.join(out, "table.md")) as f:
            table = f.read()
        self.assertEqual(table.count("| pass |"), 72)
        self.assertIn("72 of 72 cells pass.", r.stdout)

    def test_a_slower_safe_ramp_fails_its_cells(self):
        out = os.path.join(self.tmp, "control")
        r = run("--out", out, "--kinds", "drop,forge_e2e", "--phases", "slip", "--modes", "one",
                "--tcu-override", "SafeRampTime_s=0.045")
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        with open(os.path.join(out, "cells.jsonl")) as f:
            cells = [json.loads(line) for line in f]
        self.assertEqual(len(cells), 2)
        for c in cells:
            self.assertFalse(c["pass"], c)
            self.assertTrue(any("after the detection, later than 50 ms" in x
                                for x in c["failures"]), c)
        self.assertIn("0 of 2 cells pass.", r.stdout)

    def test_bad_options_are_named(self):
        out = os.path.join(self.tmp, "bad")
        for args, says in ((["--kinds", "drop,melt"], "--kinds: unknown melt"),
                           (["--phases", "launch"], "--phases: unknown launch"),
                           (["--workers", "0"], "--workers 0: must be 1 .. 16"),
                           (["--tcu-override", "NoSuchParam=1", "--kinds", "drop"],
                            "tcu.overrides.NoSuchParam: not a calibration parameter")):
            r = run("--out", out, "--force", *args)
            self.assertEqual(r.returncode, 2, (args, r.stdout, r.stderr))
            self.assertIn(says, r.stderr)
        r = subprocess.run([PY, TOOL, "--bin", self.tmp, "--out", out], capture_output=True,
                           text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("no dct-sil in", r.stderr)


if __name__ == "__main__":
    unittest.main()
