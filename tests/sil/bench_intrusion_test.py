#!/usr/bin/python3
"""The lockstep bench names frames that are not its peer's (docs/sil.md, "Frames that are not
the peer's").

A python-can udp_multicast node joins a lockstep dct-sil run over UDP (in a private network
namespace) and sends, during the run, frames of the plant's ids (PT_CLUTCH_FAST, SIL_SYNC),
of the TCU's ids (TCU_SOLENOID_CMD, SIL_ACK of a tick not yet sent) and of an unknown id.
Each must be counted on both sides (metrics.json run.lockstep / tcu.lockstep), logged in
bus.log, reported on stderr, and must not change the run: trace.csv is byte-identical to the
same scenario run in-process.

Needs DCT_SIL_BIN_DIR and Debian's python3-can.
"""
import json
import os
import subprocess
import sys
import tempfile
import shutil
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from crash_outputs_test import BIN, SCENARIO, in_private_network  # noqa: E402

import can  # noqa: E402

GROUP, PORT = "239.74.163.2", 43113  # dct-sil's default udp address (docs/can-bus.md)
FORGED = {  # id: payload; every one a catalogue id of the plant or the TCU
    0x100: bytes(8),                            # PT_CLUTCH_FAST (plant)
    0x6F0: bytes([0x34, 0x12, 0x03, 0, 0, 0, 0, 0]),  # SIL_SYNC tick 0x1234 (plant)
    0x0A0: bytes([0, 0, 0xFF, 0x0F, 0xFF, 0x0F]),     # TCU_SOLENOID_CMD (TCU)
    0x6F8: bytes([0xFF, 0x7F, 0, 0, 0, 0, 0, 0]),     # SIL_ACK of tick 0x7FFF (TCU)
}
UNKNOWN_ID = 0x555
ROUNDS = 100


class BenchIntrusion(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="dct_intrusion_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_foreign_frames_are_named_and_change_nothing(self):
        reference = os.path.join(self.tmp, "inproc")
        subprocess.run([os.path.join(BIN, "dct-sil"), "--scenario", SCENARIO, "--inproc",
                        "--quiet", "--out", reference], check=True)
        out = os.path.join(self.tmp, "udp")
        sil = subprocess.Popen([os.path.join(BIN, "dct-sil"), "--scenario", SCENARIO,
                                "--bus", f"udp:{GROUP}:{PORT}", "--speed", "1", "--quiet",
                                "--out", out], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
        bus = can.Bus(interface="udp_multicast", channel=GROUP, port=PORT)
        try:
            trace = os.path.join(out, "trace.csv")
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline and (
                    not os.path.exists(trace) or os.path.getsize(trace) == 0):
                self.assertIsNone(sil.poll(), "dct-sil ended before the injection")
                time.sleep(0.005)
            # 100 rounds 20 ms apart: about 2 s of the 5 s run, all before its end.
            for _ in range(ROUNDS):
                for can_id, data in FORGED.items():
                    bus.send(can.Message(arbitration_id=can_id, data=data, is_extended_id=False))
                bus.send(can.Message(arbitration_id=UNKNOWN_ID, data=b"\x01",
                                     is_extended_id=False))
                time.sleep(0.02)
            self.assertIsNone(sil.poll(), "the run ended before the injection did")
        finally:
            bus.shutdown()
        output, _ = sil.communicate(timeout=120)
        self.assertEqual(sil.returncode, 0, output)

        with open(os.path.join(out, "metrics.json")) as f:
            m = json.load(f)
        sent_known = ROUNDS * len(FORGED)
        plant, tcu = m["run"]["lockstep"], m["tcu"]["lockstep"]
        self.assertEqual(plant["second_senders"], sent_known, plant)
        self.assertEqual(plant["foreign_frames"], ROUNDS, plant)
        self.assertEqual(plant["intrusions"]["total"], sent_known + ROUNDS, plant)
        self.assertEqual(tcu["second_senders"], sent_known, tcu)
        self.assertEqual(tcu["foreign_frames"], ROUNDS, tcu)
        self.assertIn("second sender", plant["intrusions"]["first"][0])
        self.assertEqual(m["outcome"], "completed")

        # The frames are in bus.log, as a candump on the wire would have shown them.
        with open(os.path.join(out, "bus.log")) as f:
            ids = [line.split()[2].split("#")[0] for line in f]
        for can_id in list(FORGED) + [UNKNOWN_ID]:
            extra = ids.count("%03X" % can_id) - _ids_in(reference).count("%03X" % can_id)
            self.assertEqual(extra, ROUNDS, "0x%03X in bus.log" % can_id)

        # Reported on stderr by both processes.
        self.assertIn("frames on the bus were not the TCU's", output)
        self.assertIn("frames on the bus were not the plant's", output)

        # And the run is the same as without them.
        with open(os.path.join(out, "trace.csv"), "rb") as a, \
                open(os.path.join(reference, "trace.csv"), "rb") as b:
            self.assertTrue(a.read() == b.read(), "trace.csv differs from the in-process run")


def _ids_in(run):
    with open(os.path.join(run, "bus.log")) as f:
        return [line.split()[2].split("#")[0] for line in f]


if __name__ == "__main__":
    if not BIN:
        sys.exit("set DCT_SIL_BIN_DIR")
    in_private_network()
    unittest.main()
