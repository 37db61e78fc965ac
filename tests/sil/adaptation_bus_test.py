#!/usr/bin/python3
"""The TCU's adaptation on the bus: TCU_ADAPTATION (0x3B0) in a SIL run's bus.log, decoded
with canmatrix from docs/dct.dbc (not with the project's own codec), against the firmware's
adaptation state that dct-sil reports (metrics.json tcu.board.adaptation; docs/controller.md,
"Adaptation").

Two launches of one vehicle (launch_50_flat_one, clutch 1 adapts at lock-up), the NV record
carried over (--adaptation-out / --adaptation-in), float and fixed-point firmware, in-process:
- a frame every 100 ms on the 57th ms of each 100 (ticks 57, 157, ...), E2E profile 01 valid
  (CRC and a counter advancing by one);
- launch 1: the calibration's values until the TCU reports LOCKED, the launch's estimate
  after it; the last frame is the firmware's final state, as the bus encodes it (kiss point
  to 1 kPa, friction factor to 0.001, launches saturating at 7);
- launch 2: the stored estimate from the first frame on, and its own at the end;
- the plant's decode (metrics.json tcu_adaptation) equals the last frame.
TCU_MU_SLOPE (0x3B4, the mu-v slope monitor) the same way: every 100 ms on the 37th ms, E2E
valid, no slope until LOCKED, the firmware's final slope estimate, judder-prone flag and
launches fitted in the last frame and in the plant's decode (metrics.json tcu_mu_slope), the
stored estimate from the second launch's first frame on.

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
from can_values import PHASE  # noqa: E402
from e2e_profile01 import e2e_crc  # noqa: E402
from sil_trace import first_phase_tick  # noqa: E402

import can  # noqa: E402
import canmatrix.formats  # noqa: E402

BIN = os.environ.get("DCT_SIL_BIN_DIR", "")
SCENARIO = os.path.join(HERE, "..", "..", "sil", "scenarios", "launch_50_flat_one.toml")
DBC = os.path.join(HERE, "..", "..", "docs", "dct.dbc")
ADAPTATION_ID = 0x3B0
LOG_EPOCH_S = 946684800  # bus.log timestamps in lockstep: 2000-01-01 plus simulated time
DB = canmatrix.formats.loadp_flat(DBC)
MU_SLOPE_ID = 0x3B4


def adaptation_frames(bus_log, frame_id=ADAPTATION_ID):
    """(tick in ms, decoded signals) of every frame_id frame in bus.log, in bus order."""
    frame = DB.frame_by_id(canmatrix.ArbitrationId(frame_id))
    frames = []
    for m in can.CanutilsLogReader(bus_log):
        if m.arbitration_id != frame_id:
            continue
        tick = round((m.timestamp - LOG_EPOCH_S) * 1000)
        decoded = {name: s.raw_value for name, s in frame.decode(bytes(m.data)).items()}
        frames.append((tick, bytes(m.data), decoded, m.is_fd))
    return frames


def slope_on_bus(clutch):
    """What TCU_MU_SLOPE carries for the firmware's (or the plant's) values of one clutch."""
    # the estimate is 1e-6 /(rad/s), the bus 1e-5 with an offset of -1024 raw: truncated
    # towards zero, as C++'s / 10
    return {"slope": int(round(clutch["mu_slope_per_rad_s"] * 1e6) / 10) + 1024,
            "prone": 1 if clutch["judder_prone"] else 0,
            "launches": min(clutch["slope_launches"], 7)}


def slope_raw_of(decoded, k):
    return {"slope": decoded[f"Clutch{k}MuSlope"], "prone": decoded[f"Clutch{k}JudderProne"],
            "launches": decoded[f"Clutch{k}SlopeLaunches"]}


def on_bus(clutch):
    """What TCU_ADAPTATION carries for the firmware's values of one clutch (raw values)."""
    return {"kiss": round(clutch["kiss_pressure_Pa"] / 1000.0),
            "friction": round(clutch["friction_factor"] * 1000.0),
            "launches": min(clutch["launches"], 7)}


def raw_of(decoded, k):
    return {"kiss": decoded[f"Clutch{k}KissPressure"],
            "friction": decoded[f"Clutch{k}FrictionFactor"],
            "launches": decoded[f"Clutch{k}AdaptedLaunches"]}


class AdaptationOnTheBus(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="dct_adaptation_bus_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def run_launch(self, arithmetic, name, nv_in=None):
        out = os.path.join(self.tmp, f"{arithmetic}_{name}")
        nv_out = out + ".nv"
        cmd = [os.path.join(BIN, "dct-sil"), "--scenario", SCENARIO, "--inproc", "--quiet",
               "--arithmetic", arithmetic, "--out", out, "--adaptation-out", nv_out]
        if nv_in:
            cmd += ["--adaptation-in", nv_in]
        subprocess.run(cmd, check=True)
        with open(os.path.join(out, "metrics.json"), encoding="utf-8") as f:
            metrics = json.load(f)
        self.assertEqual(metrics["outcome"], "completed")
        self.assertFalse(metrics["tcu"]["board"]["fault_latched"])
        return out, nv_out, metrics

    def check_frames(self, frames, metrics):
        duration_ms = round(metrics["scenario"]["duration_s"] * 1000)
        self.assertEqual([t for t, *_ in frames], list(range(57, duration_ms, 100)))
        counters = []
        for tick, data, decoded, is_fd in frames:
            self.assertFalse(is_fd, tick)
            self.assertEqual(len(data), 8, tick)
            self.assertEqual(data[0], e2e_crc(ADAPTATION_ID, data), tick)
            counters.append(decoded["Counter"])
        self.assertEqual(counters, [i % 15 for i in range(len(frames))])
        last = frames[-1][2]
        firmware = metrics["tcu"]["board"]["adaptation"]
        bridge = metrics["tcu_adaptation"]  # the plant's decode of the last frame
        for k in (1, 2):
            self.assertEqual(raw_of(last, k), on_bus(firmware[f"clutch{k}"]), k)
            self.assertEqual(raw_of(last, k), on_bus(bridge[f"clutch{k}"]), k)

    def test_two_launches_of_one_vehicle(self):
        for arithmetic in ("float", "fixed"):
            with self.subTest(arithmetic=arithmetic):
                out1, nv1, m1 = self.run_launch(arithmetic, "launch1")
                frames1 = adaptation_frames(os.path.join(out1, "bus.log"))
                self.check_frames(frames1, m1)
                a1 = m1["tcu"]["board"]["adaptation"]["clutch1"]
                self.assertEqual(a1["launches"], 1)  # the launch adapted clutch 1
                calibration = {"kiss": 200, "friction": 1000, "launches": 0}
                final1 = on_bus(a1)
                self.assertNotEqual(final1, calibration)
                locked = first_phase_tick(os.path.join(out1, "trace.csv"),
                                          lambda p: p == PHASE["LOCKED"])
                self.assertIsNotNone(locked)
                # The estimate moves when the firmware enters LOCKED, 2 ms before the plant
                # sees it in TCU_STATUS (sent on the second run after the strategy run).
                for tick, _, decoded, _ in frames1:
                    if tick < locked - 10:
                        self.assertEqual(raw_of(decoded, 1), calibration, tick)
                    elif tick >= locked:
                        self.assertEqual(raw_of(decoded, 1), final1, tick)
                    self.assertEqual(raw_of(decoded, 2), calibration, tick)  # never adapts

                out2, _, m2 = self.run_launch(arithmetic, "launch2", nv1)
                frames2 = adaptation_frames(os.path.join(out2, "bus.log"))
                self.check_frames(frames2, m2)
                self.assertEqual(raw_of(frames2[0][2], 1), final1)  # the stored record
                self.assertEqual(m2["tcu"]["board"]["adaptation"]["clutch1"]["launches"], 2)

    def check_slope_frames(self, frames, metrics):
        duration_ms = round(metrics["scenario"]["duration_s"] * 1000)
        self.assertEqual([t for t, *_ in frames], list(range(37, duration_ms, 100)))
        counters = []
        for tick, data, decoded, is_fd in frames:
            self.assertFalse(is_fd, tick)
            self.assertEqual(len(data), 6, tick)
            self.assertEqual(data[0], e2e_crc(MU_SLOPE_ID, data), tick)
            counters.append(decoded["Counter"])
        self.assertEqual(counters, [i % 15 for i in range(len(frames))])
        last = frames[-1][2]
        # what a canmatrix user reads: the physical slope (offset -0.01024 applied), within
        # the bus's 1e-5 of the firmware's estimate
        physical = DB.frame_by_id(canmatrix.ArbitrationId(MU_SLOPE_ID)).decode(frames[-1][1])
        for k in (1, 2):
            firmware = metrics["tcu"]["board"]["adaptation"][f"clutch{k}"]
            self.assertEqual(slope_raw_of(last, k), slope_on_bus(firmware), k)
            self.assertLess(abs(float(physical[f"Clutch{k}MuSlope"].phys_value) -
                                firmware["mu_slope_per_rad_s"]), 1e-5 + 1e-12, k)
            self.assertEqual(slope_raw_of(last, k),
                             slope_on_bus(metrics["tcu_mu_slope"][f"clutch{k}"]), k)

    def test_the_mu_slope_monitor_on_the_bus(self):
        for arithmetic in ("float", "fixed"):
            with self.subTest(arithmetic=arithmetic):
                out1, nv1, m1 = self.run_launch(arithmetic, "slope1")
                frames1 = adaptation_frames(os.path.join(out1, "bus.log"), MU_SLOPE_ID)
                self.check_slope_frames(frames1, m1)
                a1 = m1["tcu"]["board"]["adaptation"]["clutch1"]
                self.assertEqual(a1["slope_launches"], 1)  # the launch fitted a slope
                self.assertGreater(a1["mu_slope_per_rad_s"], 0.0)  # the nominal rising curve
                self.assertFalse(a1["judder_prone"])
                none = {"slope": 1024, "prone": 0, "launches": 0}  # raw 1024: slope 0
                locked = first_phase_tick(os.path.join(out1, "trace.csv"),
                                          lambda p: p == PHASE["LOCKED"])
                for tick, _, decoded, _ in frames1:
                    if tick < locked - 10:
                        self.assertEqual(slope_raw_of(decoded, 1), none, tick)
                    self.assertEqual(slope_raw_of(decoded, 2), none, tick)  # never adapts
                out2, _, m2 = self.run_launch(arithmetic, "slope2", nv1)
                frames2 = adaptation_frames(os.path.join(out2, "bus.log"), MU_SLOPE_ID)
                self.check_slope_frames(frames2, m2)
                self.assertEqual(slope_raw_of(frames2[0][2], 1), slope_on_bus(a1))


if __name__ == "__main__":
    if not BIN:
        sys.exit("DCT_SIL_BIN_DIR is not set (the folder of dct-sil)")
    unittest.main()
