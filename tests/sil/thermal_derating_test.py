#!/usr/bin/python3
"""The thermal derating acts in a closed-loop launch (docs/controller.md, "Thermal derating").

hot_clutch1_50_flat_two is launch_50_flat_two with clutch 1's pack 130 K above the 40 C oil
at the start (170 C; the plant's friction does not depend on the pack temperature, so the
plant alone would repeat the nominal launch exactly). Run in-process, float and fixed-point:
- TCU_CLUTCH_THERMAL in bus.log (decoded with canmatrix from docs/dct.dbc): every 100 ms on
  ticks 77 mod 100 with a valid E2E CRC; in the nominal run nothing derated and the factor
  1.000; in the hot run clutch 1 derated and clutch 2 not, the temperature the one the last
  PT_CLUTCH_THERMAL (70 ms earlier) carried, the launch factor d_1 = 1 - clamp(T_1 - 130, 0,
  50) / 50 x 0.4 of that temperature while the TCU is in ready, and frozen at the value in
  force from the launch's start on (never changed under a launch);
- the derating's effect, against the nominal launch at the same pedal: clutch 1 (the hot one)
  does less friction work and clutch 2 more, and the launch still locks without a fault.
Without the derating the hot run's friction works equal the nominal's and this test fails.
The figures are printed (docs/controller.md quotes them).

Needs DCT_SIL_BIN_DIR and Debian's python3-can and python3-canmatrix.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from adaptation_bus_test import BIN, DB, LOG_EPOCH_S  # noqa: E402
from can_values import PHASE  # noqa: E402
from e2e_profile01 import e2e_crc  # noqa: E402
from sil_trace import first_phase_tick  # noqa: E402

import can  # noqa: E402
import canmatrix  # noqa: E402

SCENARIOS = os.path.join(HERE, "..", "..", "sil", "scenarios")
THERMAL_ID = 0x3B8  # TCU_CLUTCH_THERMAL
SENSOR_ID = 0x130  # PT_CLUTCH_THERMAL


def frames_of(bus_log, frame_id):
    """(tick in ms, payload, decoded signals) of every frame_id frame in bus.log."""
    spec = DB.frame_by_id(canmatrix.ArbitrationId(frame_id))
    frames = []
    for m in can.CanutilsLogReader(bus_log):
        if m.arbitration_id != frame_id:
            continue
        tick = round((m.timestamp - LOG_EPOCH_S) * 1000)
        frames.append((tick, bytes(m.data), spec.decode(bytes(m.data))))
    return frames


def factor_raw(temperature_raw):
    """LaunchDerating's raw value (0.001) for a clutch temperature's raw value (0.1 C from
    -40 C), the firmware's integer formula (thermal.hpp): d = 1 - clamp(T - 130, 0, 50) / 50
    x (1 - 0.6), in 1e-4, rounded to 0.001."""
    over_dC = min(max(temperature_raw - 400 - 1300, 0), 500)
    return (10000 - over_dC * 4000 // 500 + 5) // 10


class ThermalDerating(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="dct_thermal_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def run_launch(self, scenario, arithmetic):
        out = os.path.join(self.tmp, f"{scenario}_{arithmetic}")
        subprocess.run([os.path.join(BIN, "dct-sil"), "--scenario",
                        os.path.join(SCENARIOS, scenario + ".toml"), "--inproc", "--quiet",
                        "--arithmetic", arithmetic, "--out", out], check=True)
        with open(os.path.join(out, "metrics.json"), encoding="utf-8") as f:
            metrics = json.load(f)
        self.assertEqual(metrics["outcome"], "completed")
        self.assertFalse(metrics["tcu"]["board"]["fault_latched"])
        self.assertIsNotNone(metrics["launch"]["lockup_s"], scenario)
        frames = frames_of(os.path.join(out, "bus.log"), THERMAL_ID)
        duration_ms = round(metrics["scenario"]["duration_s"] * 1000)
        self.assertEqual([t for t, _, _ in frames], list(range(77, duration_ms, 100)))
        for tick, data, _ in frames:
            self.assertEqual(len(data), 7, tick)
            self.assertEqual(data[0], e2e_crc(THERMAL_ID, data), tick)
        return out, metrics, frames

    def test_a_hot_clutch_1_is_derated_and_heats_less(self):
        for arithmetic in ("float", "fixed"):
            with self.subTest(arithmetic=arithmetic):
                _, nominal, nominal_frames = self.run_launch("launch_50_flat_two", arithmetic)
                for tick, _, d in nominal_frames:
                    self.assertEqual(d["Clutch1Derated"].raw_value, 0, tick)
                    self.assertEqual(d["Clutch2Derated"].raw_value, 0, tick)
                    self.assertEqual(d["LaunchDerating"].raw_value, 1000, tick)
                out, hot, hot_frames = self.run_launch("hot_clutch1_50_flat_two", arithmetic)
                sensed = {t: d for t, _, d in frames_of(os.path.join(out, "bus.log"), SENSOR_ID)}
                self.assertEqual(sorted(sensed), list(range(7, 5000, 100)))
                # The firmware leaves READY about 2 ms before the plant sees it in TCU_STATUS.
                start = first_phase_tick(os.path.join(out, "trace.csv"),
                                         lambda p: p != PHASE["READY"]) - 2
                before = [t for t in sensed if t < start]
                self.assertTrue(before)
                in_force = factor_raw(sensed[max(before)]["Clutch1Temperature"].raw_value)
                self.assertLess(in_force, 1000)
                for tick, _, d in hot_frames:
                    self.assertEqual(d["Clutch1Derated"].raw_value, 1, tick)
                    self.assertEqual(d["Clutch2Derated"].raw_value, 0, tick)
                    self.assertEqual(d["TemperatureValid"].raw_value, 1, tick)
                    # The temperature the TCU reports is the last one it received (tick - 70).
                    self.assertEqual(d["Clutch1Temperature"].raw_value,
                                     sensed[tick - 70]["Clutch1Temperature"].raw_value, tick)
                    # In ready the derating follows each received temperature; from the
                    # launch on it is frozen at the one in force when the launch began.
                    expected = (factor_raw(d["Clutch1Temperature"].raw_value) if tick < start
                                else in_force)
                    self.assertEqual(d["LaunchDerating"].raw_value, expected, tick)
                d1 = in_force / 1000.0
                self.assertEqual(hot["tcu_thermal"]["launch_derating"], d1)
                w1_nominal = nominal["launch"]["clutch1"]["friction_work_J"]
                w1_hot = hot["launch"]["clutch1"]["friction_work_J"]
                print(f"{arithmetic}: d_1 in force {d1:.3f} (clutch 1 at "
                      f"{float(sensed[max(before)]['Clutch1Temperature'].phys_value):.1f} C); "
                      f"clutch 1 friction work {w1_nominal:.0f} J nominal -> {w1_hot:.0f} J "
                      f"({w1_hot / w1_nominal:.3f}); clutch 2 "
                      f"{nominal['launch']['clutch2']['friction_work_J']:.0f} -> "
                      f"{hot['launch']['clutch2']['friction_work_J']:.0f} J; lock-up "
                      f"{nominal['launch']['lockup_s']:.3f} -> {hot['launch']['lockup_s']:.3f} "
                      "s", file=sys.stderr)
                # The plant's friction does not depend on the pack temperature: without the
                # derating the hot launch is the nominal one and W1 is equal, not less.
                self.assertLess(w1_hot, w1_nominal)
                self.assertGreater(hot["launch"]["clutch2"]["friction_work_J"],
                                   nominal["launch"]["clutch2"]["friction_work_J"])


if __name__ == "__main__":
    if not BIN:
        sys.exit("DCT_SIL_BIN_DIR is not set (the folder of dct-sil)")
    unittest.main()
