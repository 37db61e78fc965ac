#!/usr/bin/python3
"""dct-fault-campaign (sil/campaign, docs/campaign.md "The fault campaign"; issue 13 part 8).

- The whole campaign (25 fault kinds x fill / slip / near lock-up x one- and two-clutch launch,
  150 cells: the 12 bench kinds, the forged and replayed wiring stand-ins (PT_CLUTCH_FAST,
  TCU_SOLENOID_CMD), the TCU killed and stopped, a second fault inside the reaction to a
  first, four faults on PT_CLUTCH_THERMAL and a real-time stop and resume of the plant)
  passes every cell: the right
  code, detected within the stated time, zero torque and current within 50 ms of the
  detection, no clutch re-closing, no torque against the brake, the jerk of every safe-state
  entry measured; its table names every cell.
- Control, so that the campaign can fail: the safe ramp held at its calibration maximum
  (SafeRampTime_s = 45 ms) breaks the 50 ms to zero torque, and those cells fail saying so.
- The judges on synthetic traces: a clutch that re-closes, a wrong code, a late detection, a
  fault before the injection and torque against the brake each fail their cell; a thermal
  fault that changed the launch, injected nothing, left a lost sensor valid, derated under a
  launch or was not received; a stand-in forgery or replay accepted, not counted, counted by
  the wrong counter, or one that changed the launch; a second fault that moved the latch or changed the currents; a
  killed TCU whose plant did not run on, cut the currents late or reached zero torque late.
- Bad options are exit 2 with one line naming the problem.

kill, stop and the real-time cells run over the UDP bus, each in a private network namespace of
its own (unshare -n; root, as in CI). Needs DCT_SIL_BIN_DIR (the build's sil/ folder, set by ctest).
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
            "output_shaft_speed_rad_s": out, "vehicle_accel_m_s2": torque / 100.0,
            "jerk_m_s3": 0.0}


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


def thermal_metrics(valid=1, c1=140.0, derated=0, factor=1.0, injected=1):
    return {"faults": {"dropped_frames": injected, "corrupted_frames": injected,
                       "frozen_frames": injected, "offset_frames": injected},
            "tcu_thermal": {"temperature_valid": valid, "clutch1_temperature_C": c1,
                            "clutch2_temperature_C": 40.0, "clutch1_derated": derated,
                            "clutch2_derated": 0, "launch_derating": factor}}


def stand_in_metrics(injected=300, wrong_mac=None, stale=0, accepted=600, sent=600,
                     not_authentic=None, replayed=0):
    return {"faults": {"forged_frames": injected, "replayed_frames": injected},
            "tcu": {"board": {"secoc": {
                "PT_CLUTCH_FAST": {"accepted": accepted, "wrong_mac":
                                   injected if wrong_mac is None else wrong_mac,
                                   "stale": stale, "wrong_length": 0, "unkeyed": 0},
                "TCU_SOLENOID_CMD": {"sent": sent}}}},
            "bridge": {"secoc_pt_clutch_fast_sent": sent, "secoc_solenoid_accepted": accepted,
                       "secoc_solenoid_not_authentic":
                       injected if not_authentic is None else not_authentic,
                       "secoc_solenoid_replayed": replayed}}


class JudgeStandIn(unittest.TestCase):
    """judge_stand_in: a forged or replayed wiring stand-in is dropped at the SIL's boundary,
    counted by its named counter, and changes nothing."""

    def setUp(self):
        self.rows = trace(1.010, 1.050)

    def judge(self, kind, m, rows=None):
        return fc.judge_stand_in(kind, self.rows if rows is None else rows, self.rows, m)[1]

    def test_every_forgery_counted_passes(self):
        self.assertEqual(self.judge("forge_stand_in_sensor", stand_in_metrics()), [])
        self.assertEqual(self.judge("forge_stand_in_drive", stand_in_metrics()), [])
        # the last two still held behind their genuine frame when the cell ends
        self.assertEqual(self.judge("forge_stand_in_sensor", stand_in_metrics(wrong_mac=298)), [])

    def test_a_forgery_accepted_fails(self):
        failures = self.judge("forge_stand_in_sensor",
                              stand_in_metrics(wrong_mac=290, accepted=610))
        self.assertTrue(any("counted by tcu.board.secoc.PT_CLUTCH_FAST.wrong_mac" in f
                            for f in failures), failures)
        self.assertIn("610 genuine frames accepted of 600 sent", failures)

    def test_a_replay_counted_as_forgery_fails(self):
        m = stand_in_metrics(not_authentic=300, replayed=0)
        failures = self.judge("replay_stand_in_drive", m)
        self.assertTrue(any("300 by other counters" in f for f in failures), failures)

    def test_too_few_injected_fails(self):
        failures = self.judge("replay_stand_in_sensor", stand_in_metrics(injected=5, stale=5,
                                                                          wrong_mac=0))
        self.assertIn("only 5 frames injected", failures)

    def test_a_launch_that_changed_fails(self):
        rows = [dict(r) for r in self.rows]
        rows[700]["solenoid1_current_A"] = 2.0
        m = stand_in_metrics()
        self.assertIn("trace differs from the clean run's",
                      self.judge("forge_stand_in_drive", m, rows))


class JudgeThermal(unittest.TestCase):
    """judge_thermal: a PT_CLUTCH_THERMAL fault must change nothing in a launch."""

    def rows(self):
        rows = trace(1.010, 1.050)
        for r in rows:
            r["clutch1_temperature_C"] = 40.0
        return rows

    def test_an_unchanged_launch_passes(self):
        rows = self.rows()
        _, failures = fc.judge_thermal("thermal_offset", rows, rows, thermal_metrics())
        self.assertEqual(failures, [])

    def test_a_launch_that_changed_fails(self):
        rows, clean = self.rows(), self.rows()
        rows[700]["clutch1_torque_Nm"] += 1.0
        _, failures = fc.judge_thermal("thermal_corrupt", rows, clean, thermal_metrics())
        self.assertIn("trace differs from the clean run's", failures)

    def test_a_fault_that_injected_nothing_fails(self):
        rows = self.rows()
        _, failures = fc.judge_thermal("thermal_freeze", rows, rows, thermal_metrics(injected=0))
        self.assertTrue(any(f.startswith("nothing injected") for f in failures), failures)

    def test_a_lost_sensor_still_valid_fails(self):
        rows = self.rows()
        _, failures = fc.judge_thermal("thermal_drop", rows, rows, thermal_metrics(valid=1))
        self.assertTrue(any("TemperatureValid 1" in f for f in failures), failures)

    def test_derating_under_a_launch_fails(self):
        rows = self.rows()
        _, failures = fc.judge_thermal("thermal_offset", rows, rows,
                                       thermal_metrics(derated=1, factor=0.9))
        self.assertTrue(any(f.startswith("derated under a launch") for f in failures), failures)

    def test_an_offset_not_received_fails(self):
        rows = self.rows()
        _, failures = fc.judge_thermal("thermal_offset", rows, rows, thermal_metrics(c1=40.0))
        self.assertTrue(any("reports clutch 1 at 40.0" in f for f in failures), failures)


class JudgeSecond(unittest.TestCase):
    """judge_second: the second fault must not change the first fault's reaction."""

    def m(self, latch_s=1.010, injected=1):
        m = metrics(latch_s)
        m["faults"] = {"corrupted_frames": injected, "forged_frames": injected}
        return m

    def test_the_first_reaction_unchanged_passes(self):
        rows = trace(1.010, 1.050)
        _, failures = fc.judge_second("second_corrupt", rows, self.m(), rows, self.m())
        self.assertEqual(failures, [])

    def test_currents_that_differ_fail(self):
        rows, ref = trace(1.010, 1.050), trace(1.010, 1.050)
        rows[1030]["solenoid1_current_A"] = 0.7
        _, failures = fc.judge_second("second_forge", rows, self.m(), ref, self.m())
        self.assertTrue(any("differ from the first fault's alone from 1.03 s" in f
                            for f in failures), failures)

    def test_a_moved_latch_fails(self):
        rows = trace(1.010, 1.050)
        _, failures = fc.judge_second("second_corrupt", rows, self.m(1.012), rows, self.m())
        self.assertTrue(any(f.startswith("latched at 1.012 s") for f in failures), failures)

    def test_a_second_fault_that_injected_nothing_fails(self):
        rows = trace(1.010, 1.050)
        _, failures = fc.judge_second("second_corrupt", rows, self.m(injected=0), rows, self.m())
        self.assertTrue(any("injected nothing" in f for f in failures), failures)


class JudgeTcuProcess(unittest.TestCase):
    """judge_tcu_process_cell on synthetic run folders: dct-tcu killed at 1.0 s."""

    def setUp(self):
        self.run = tempfile.mkdtemp(prefix="dct_fault_campaign_tcu_",
                                    dir=os.environ.get("TEST_TMPDIR") or None)

    def tearDown(self):
        shutil.rmtree(self.run, ignore_errors=True)

    def judge(self, off_s=1.010, zero_s=1.040, end_s=1.5, silent_tick=1000):
        rows = []
        for k in range(int(end_s * 1000)):
            t = k / 1000
            rows.append(row(t, torque=50.0 if t < zero_s - 1e-9 else 0.0,
                            i1=0.5 if t < off_s - 1e-9 else 0.0, phase=2))
        with open(os.path.join(self.run, "trace.csv"), "w") as f:
            f.write(",".join(rows[0]) + "\n")
            for r in rows:
                f.write(",".join(str(v) for v in r.values()) + "\n")
        m = {"outcome": "peer lost",
             "lost": {"process": "dct-tcu", "status": "killed by signal 9 (Killed)"},
             "run": {"tcu_lost": {"silent_at_tick": silent_tick, "ran_on_alone_ms": 500}}}
        with open(os.path.join(self.run, "metrics.json"), "w") as f:
            json.dump(m, f)
        r = subprocess.CompletedProcess([], 1, "", "")
        return fc.judge_tcu_process_cell("tcu_kill", 1.0, self.run, r)

    def test_a_vehicle_that_ends_safe_passes(self):
        cell, failures = self.judge()
        self.assertEqual(failures, [])
        self.assertEqual((cell["currents_off_ms"], cell["zero_ms"]), (10, 40))

    def test_currents_after_the_drive_timeout_fail(self):
        _, failures = self.judge(off_s=1.011)
        self.assertTrue(any("later than the drive's 10 ms" in f for f in failures), failures)

    def test_late_zero_torque_fails(self):
        _, failures = self.judge(zero_s=1.061)
        self.assertTrue(any("later than 60 ms" in f for f in failures), failures)

    def test_a_plant_that_did_not_run_on_fails(self):
        _, failures = self.judge(end_s=1.2)
        self.assertTrue(any("not run on alone" in f for f in failures), failures)

    def test_the_wrong_silent_tick_fails(self):
        _, failures = self.judge(silent_tick=1003)
        self.assertTrue(any("did not find the TCU silent at tick 1000" in f for f in failures),
                        failures)


class PeakJerk(unittest.TestCase):
    def test_a_step_in_acceleration(self):
        rows = [{"time_s": k / 1000, "vehicle_accel_m_s2": 1.0 if k >= 1000 else 0.0,
                 "jerk_m_s3": 1000.0 if k == 1000 else 0.0} for k in range(2000)]
        raw, filtered = fc.peak_jerk(rows, 0.9)
        self.assertEqual(raw, 1000.0)
        # A 10 Hz 2nd-order Butterworth's step response rises at most ~ 2 pi 10 / e^1 per s.
        self.assertGreater(filtered, 20.0)
        self.assertLess(filtered, 35.0)
        raw, filtered = fc.peak_jerk(rows, 1.5)  # 500 ms later: settled
        self.assertEqual(raw, 0.0)
        self.assertLess(filtered, 0.1)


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
        self.assertEqual(len(cells), len(fc.KINDS) * 3 * 2)
        self.assertEqual({c["kind"] for c in cells}, set(fc.KINDS))
        for c in cells:
            self.assertTrue(c["pass"], c)
            if c["kind"] in fc.TCU_PROCESS_KINDS:
                self.assertEqual(c["tcu_lost"]["silent_at_tick"], round(c["fault_s"] * 1000), c)
                self.assertLessEqual(c["zero_ms"], 60, c)
            elif c["kind"] in fc.REALTIME_KINDS:
                self.assertEqual(c["detected_code"], c["expected_code"], c)
                self.assertLessEqual(c["zero_after_resume_ms"], 50, c)
            elif c["expected_code"] is not None:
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
        n = len(fc.KINDS) * 3 * 2
        self.assertEqual(table.count("| pass |"), n)
        self.assertIn(f"{n} of {n} cells pass.", r.stdout)
        for c in cells:  # every safe-state entry measured for its jerk
            if (c["expected_code"] is not None or c["kind"] in fc.TCU_PROCESS_KINDS) and \
                    c["kind"] not in fc.PROCESS_KINDS:
                self.assertIsNotNone(c.get("peak_jerk_raw_m_s3"), c)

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
