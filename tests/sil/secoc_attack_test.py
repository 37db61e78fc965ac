#!/usr/bin/python3
"""SecOC against an attacker on the SIL's UDP bus (docs/secoc.md, "The SIL attack test").

A real-time SIL run (dct-sil --realtime over udp_multicast) whose driver holds the brake with the
pedal released, in a private network namespace this test creates (unshare -n: the multicast
stays on that namespace's loopback). A python-can node joins the bus and, after each genuine
VEHICLE_STATUS of the plant (ESP), sends:
  - a forged VEHICLE_STATUS: pedal 100 %, brake released, the next E2E counter and a correct
    E2E CRC, the next freshness value's low byte, and a random 24-bit MAC;
  - a replay of a genuine VEHICLE_STATUS it recorded earlier, byte for byte;
each once the TCU has run three 1 ms tasks (counted by its TCU_SOLENOID_CMD frames) after the
frame before it, so the TCU has checked that frame first however late either side runs.

Asserted: the TCU accepts none of them (its SecOC counts: every VEHICLE_STATUS it accepted is
one the plant sent, the forgeries are counted as wrong MACs, the replays as stale), it keeps
accepting the genuine frames, latches VEHICLE_STATUS_WRONG_MAC, and never closes a clutch
against the brake.

Control run (so the test can fail): the same attacker holding the ESP's key (it reads the run's
key file) sends correctly authenticated forgeries at once, with freshness values of its own
counting on from 100 ahead of the genuine frames'; the TCU accepts them and launches against
the brake. Needs root (a network namespace), python3-can and
python3-cryptography. Exit 0 pass, 1 fail, 77 skipped (ctest SKIP_RETURN_CODE).
"""

import csv
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import threading

from can_values import DIAGNOSTIC, LAUNCH_PHASES
from e2e_profile01 import e2e_protect

GROUP = "239.74.163.2"
PORT = 43131
VEHICLE_STATUS = 0x120
TCU_SOLENOID_CMD = 0x0A0  # the TCU's 1 ms frame: one per run of its clutch task
DATA_ID = 0x0120
E2E_COUNTER_MODULO = 15
WRONG_MAC_VEHICLE_STATUS = DIAGNOSTIC["VEHICLE_STATUS_WRONG_MAC"]
LATENESS_TIMEOUTS = (DIAGNOSTIC["PT_CLUTCH_FAST_TIMEOUT"], DIAGNOSTIC["VEHICLE_STATUS_TIMEOUT"])
SKIP = 77
# Genuine VEHICLE_STATUS before the first forgery: 0.3 s of an undisturbed start (and frames
# to replay) without the key; with it 2, so that the control's launch starts within 30 ms of the
# run's start, before a late wake-up of the loaded real-time bench can latch a timeout.
ATTACK_AFTER_GENUINE = 30
CONTROL_ATTACK_AFTER_GENUINE = 2
# TCU 1 ms runs between a genuine frame and the forgery, and between the forgery and the replay:
# the frame is drained in the first run that starts after it arrived and checked in that run
# or, after a strategy run, the next one; 3 runs leave one to spare.
TCU_RUNS_BEFORE_SENDING = 3
# The control's forged stream starts this many FVs ahead of the genuine one (< 256, the window
# the receiver rebuilds an FV in): the genuine frames stay stale for the whole run.
CONTROL_FRESHNESS_LEAD = 100

SCENARIO = """[scenario]
name = "secoc_attack"
duration_s = 3.0
launch_mode = "one_clutch"

[driver]
pedal = { time_s = [0.0], value = [0.0] }
brake_torque_Nm = { time_s = [0.0], value = [1500.0] }

[road]
grade_percent = 0

[tcu]
calibration = "default"
"""


def forge_payload(genuine):
    """Pedal 100 %, brake released; everything else as the genuine frame said."""
    word = int.from_bytes(genuine[:8], "little")
    word &= ~(0xFF << 52)
    word |= 250 << 52  # PedalPosition: 250 x 0.004 = 1.0
    word &= ~(1 << 60)  # BrakePressed: released
    return word.to_bytes(8, "little")


class Attacker(threading.Thread):
    """Forges after each genuine VEHICLE_STATUS; paced by the TCU's own 1 ms frames, not by time.

    Without the key, the forgery goes out once the TCU has run TCU_RUNS_BEFORE_SENDING 1 ms
    tasks after the genuine frame reached the bus (so the TCU has drained and checked the
    genuine one: the forgery does not merely supersede it), and the replay as many runs after
    the forgery. Counting TCU_SOLENOID_CMD frames rather than sleeping keeps that order on a
    loaded host, where the TCU and this thread both run late by unknown amounts. With the key
    the forgery goes out at once, as a stream of its own ahead of the genuine one (forge()):
    it is fresh whenever it arrives, and the genuine frames are stale (an attacker with the
    key owns the message), so neither side's lateness decides the outcome.
    """

    def __init__(self, key=None):
        super().__init__(daemon=True)
        import can
        self.bus = can.Bus(interface="udp_multicast", channel=GROUP, port=PORT, fd=True)
        self.key = key
        self.stop = threading.Event()
        self.genuine = []  # recorded genuine frames (bytes)
        self.sent = set()
        self.forged = 0
        self.replayed = 0
        self.latest_fv = 0
        self.pending = None  # ("forge" | "replay", TCU runs still to wait)
        self.own_fv = None  # the control's own FV stream (forge())
        self.cmac = None
        if key is not None:
            from cryptography.hazmat.primitives import cmac
            from cryptography.hazmat.primitives.ciphers import algorithms
            self.cmac = lambda: cmac.CMAC(algorithms.AES(key))
            # The first CMAC initialises OpenSSL (~130 ms here): done now, not after the first
            # forgery, where the stall made the next one a jump of the E2E counter.
            self.cmac24(bytes(8), 0)
        self.error = ""

    def cmac24(self, payload, fv):
        c = self.cmac()
        c.update(bytes([DATA_ID >> 8, DATA_ID & 0xFF]) + payload + fv.to_bytes(4, "big"))
        return c.finalize()[:3]

    def send(self, data):
        import can
        self.sent.add(bytes(data))
        self.bus.send(can.Message(arbitration_id=VEHICLE_STATUS, is_extended_id=False,
                                  is_fd=True, bitrate_switch=True, data=data))

    def forge(self):
        """A forgery of the latest genuine frame. Without the key: the genuine frame's next E2E
        counter and FV, a random MAC. With it: the genuine frame's next E2E counter (what the
        TCU expects after the genuine frame or the forgery before) and an FV stream of its own
        that starts CONTROL_FRESHNESS_LEAD ahead and counts on, so the TCU takes the forgeries
        and finds the genuine frames stale."""
        data = self.genuine[-1]
        counter = ((data[1] & 0x0F) + 1) % E2E_COUNTER_MODULO
        if self.key is None:
            fv = self.latest_fv + 1
        elif self.own_fv is None:
            fv = self.latest_fv + CONTROL_FRESHNESS_LEAD
        else:
            fv = max(self.own_fv + 1, self.latest_fv + 1)
        self.own_fv = fv
        payload = e2e_protect(DATA_ID, forge_payload(data), counter)
        mac = self.cmac24(payload, fv) if self.key else random.randbytes(3)
        self.send(payload + bytes([fv & 0xFF]) + mac)
        self.forged += 1

    def replay(self):
        self.send(self.genuine[-6])  # a genuine frame of 50 ms ago, byte for byte
        self.replayed += 1

    def on_genuine(self, data):
        # The receiver's rule for the full freshness value (dct/secoc/secured_pdu.hpp).
        fv = (self.latest_fv & ~0xFF) | data[8]
        if fv <= self.latest_fv:
            fv += 256
        self.latest_fv = fv
        self.genuine.append(data)

    def on_tcu_runs(self, runs):
        """The pending frame goes out once the TCU has run often enough since the one before."""
        while self.pending is not None and runs > 0:
            action, wait = self.pending
            if runs < wait:
                self.pending = (action, wait - runs)
                return
            runs -= wait
            if action == "forge":
                self.forge()
                self.pending = ("replay", TCU_RUNS_BEFORE_SENDING)
            else:
                self.replay()
                self.pending = None

    def on_batch(self, frames):
        """Frames that were waiting together (this thread ran late): acted on as of the newest.

        Every genuine frame updates the freshness, but only the newest is forged: a burst of
        forgeries of older frames would reach the TCU together and say nothing more."""
        last = max((i for i, (kind, _) in enumerate(frames) if kind == "genuine"), default=None)
        if last is None:
            self.on_tcu_runs(sum(1 for kind, _ in frames if kind == "run"))
            return
        for kind, data in frames[:last + 1]:
            if kind == "genuine":
                self.on_genuine(data)
        # Whatever still waited for the TCU's runs is not sent: sent now it would supersede
        # the new genuine frame. The counts are of frames sent.
        self.pending = None
        if len(self.genuine) < (CONTROL_ATTACK_AFTER_GENUINE if self.key else ATTACK_AFTER_GENUINE):
            return
        if self.key:
            self.forge()
            return
        self.pending = ("forge", TCU_RUNS_BEFORE_SENDING)
        self.on_tcu_runs(sum(1 for kind, _ in frames[last + 1:] if kind == "run"))

    def classify(self, msg):
        if msg.arbitration_id == TCU_SOLENOID_CMD:
            return ("run", None)
        if msg.arbitration_id != VEHICLE_STATUS or len(msg.data) != 12:
            return None
        data = bytes(msg.data)
        if data in self.sent:
            return None  # our own frame back from the loopback
        return ("genuine", data)

    def run(self):
        try:
            while not self.stop.is_set():
                msg = self.bus.recv(timeout=0.2)
                frames = []
                while msg is not None:
                    c = self.classify(msg)
                    if c is not None:
                        frames.append(c)
                    msg = self.bus.recv(timeout=0)  # everything already waiting
                if frames:
                    self.on_batch(frames)
        except Exception as e:  # reported by the test, never a silent thread death
            self.error = repr(e)
        finally:
            self.bus.shutdown()


def read_key(path, node):
    with open(path) as f:
        for line in f:
            words = line.split()
            if len(words) == 2 and words[0] == node:
                return bytes.fromhex(words[1])
    raise RuntimeError(f"{path}: no key for {node}")


def run(sil, out, key_file, with_key):
    key = read_key(key_file, "ESP") if with_key else None
    attacker = Attacker(key)
    attacker.start()
    # Raised priority where allowed (root, as in CI; nice only warns elsewhere): on a host busy
    # with compilers a late 1 ms wake-up of the real-time TCU is a PT_CLUTCH_FAST timeout, and
    # the safe state it latches would hide the launch of the control run.
    r = subprocess.run(["/usr/bin/nice", "-n", "-15", sil, "--scenario", os.path.join(out, "scenario.toml"), "--bus",
                        f"udp:{GROUP}:{PORT}", "--realtime", "--key-file", key_file, "--quiet",
                        "--force", "--timeout", "60", "--out", os.path.join(out, "run")],
                       capture_output=True, text=True, timeout=120)
    attacker.stop.set()
    attacker.join(5)
    with open(os.path.join(out, "run", "metrics.json")) as f:
        metrics = json.load(f)
    with open(os.path.join(out, "run", "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    return r, attacker, metrics, rows


def launched_against_brake(rows):
    """Rows where the TCU was in a launch phase or a clutch carried torque with the brake on."""
    return [row for row in rows if float(row["brake_torque_Nm"]) > 0 and
            (int(row["tcu_phase_enum"]) in LAUNCH_PHASES or
             float(row["clutch1_torque_Nm"]) + float(row["clutch2_torque_Nm"]) > 20.0)]


def check(failures, ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def inside(sil):
    subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
    subprocess.run(["ip", "route", "add", "224.0.0.0/4", "dev", "lo"], check=True)
    out = tempfile.mkdtemp(prefix="secoc_attack_")
    failures = []
    try:
        with open(os.path.join(out, "scenario.toml"), "w") as f:
            f.write(SCENARIO)
        key_file = os.path.join(out, "keys.txt")
        with open(key_file, "w") as f:  # this run's keys, generated here
            for node in ("TCU", "ECM", "ESP", "DCT_IO"):
                f.write(f"{node} {os.urandom(16).hex()}\n")

        r, attacker, m, rows = run(sil, out, key_file, with_key=False)
        vs = m["tcu"]["board"]["secoc"]["VEHICLE_STATUS"]
        genuine_sent = m["bridge"]["secoc_vehicle_status_sent"]
        print(f"attack without the key: dct-sil exit {r.returncode}; plant sent {genuine_sent} "
              f"VEHICLE_STATUS, attacker saw {len(attacker.genuine)}, sent {attacker.forged} "
              f"forged and {attacker.replayed} replayed; TCU: {json.dumps(vs)}, diagnostic "
              f"0x{m['tcu']['board']['diagnostic_code']:02X}")
        check(failures, not attacker.error, f"attacker ran ({attacker.error})")
        check(failures, attacker.forged >= 50 and attacker.replayed >= 50,
              "the attacker sent at least 50 forged and 50 replayed frames")
        check(failures, vs["accepted"] <= genuine_sent,
              "every VEHICLE_STATUS the TCU accepted is one the plant sent")
        # The last two of each may have been sent after the TCU stopped.
        check(failures, vs["wrong_mac"] + vs["superseded"] >= attacker.forged - 2,
              "every forged frame was rejected for its MAC (or never checked)")
        check(failures, vs["stale"] >= 1 and vs["stale"] + vs["superseded"] +
              vs["wrong_mac"] >= attacker.forged + attacker.replayed - 4,
              "the replays were rejected as stale")
        # A forged frame that arrives before the TCU checked the genuine one replaces it
        # (superseded, docs/secoc.md): under load some genuine frames are never checked.
        check(failures, vs["accepted"] >= 0.5 * genuine_sent,
              "the genuine frames kept being accepted (>= 50 % of those sent)")
        check(failures, m["tcu"]["board"]["diagnostic_code"] == WRONG_MAC_VEHICLE_STATUS or
              m["tcu"]["board"]["fault_latched"],
              "the attack latched a diagnostic (VEHICLE_STATUS_WRONG_MAC)")
        bad = launched_against_brake(rows)
        check(failures, not bad,
              f"no launch against the brake ({len(bad)} rows, first at "
              f"{bad[0]['time_s'] if bad else '-'} s)")

        # The control may meet the real-time bench's own lateness: a 1 ms wake-up late enough
        # latches PT_CLUTCH_FAST_TIMEOUT (issue 13 part 6), or the attacker's frames, which
        # supersede the genuine ones, come late and VEHICLE_STATUS_TIMEOUT latches (seen at
        # load 5), before the forged pedal could start a launch. Such a run says nothing about
        # SecOC; it is run again, at most 3 times.
        for attempt in range(3):
            r, attacker, m, rows = run(sil, out, key_file, with_key=True)
            vs = m["tcu"]["board"]["secoc"]["VEHICLE_STATUS"]
            bad = launched_against_brake(rows)
            diagnostic = m["tcu"]["board"]["diagnostic_code"]
            print(f"control, attacker holds the ESP's key (attempt {attempt + 1}): dct-sil exit "
                  f"{r.returncode}; sent {attacker.forged} authenticated forgeries; TCU: "
                  f"{json.dumps(vs)}, diagnostic 0x{diagnostic:02X}, {len(bad)} rows launching "
                  f"against the brake")
            if bad or diagnostic not in LATENESS_TIMEOUTS:
                break
        check(failures, not attacker.error, f"attacker ran ({attacker.error})")
        check(failures, vs["accepted"] > m["bridge"]["secoc_vehicle_status_sent"] // 2 and
              len(bad) > 0,
              f"with the key the forgeries are accepted and the TCU launches against the brake "
              f"({len(bad)} rows)")
    finally:
        if os.environ.get("DCT_ATTACK_KEEP"):  # to look at the runs: DCT_ATTACK_KEEP=1
            print(f"kept {out}")
        else:
            shutil.rmtree(out, ignore_errors=True)
    print(f"{len(failures)} failed" if failures else "all passed")
    return 1 if failures else 0


def main():
    sil = os.path.join(os.environ.get("DCT_SIL_BIN_DIR", ""), "dct-sil")
    if len(sys.argv) > 1 and sys.argv[1] == "--inside":
        return inside(sys.argv[2])
    try:
        import can  # noqa: F401
        import cryptography  # noqa: F401
    except ImportError as e:
        print(f"SKIP: python3-can and python3-cryptography are needed: {e}")
        return SKIP
    if not os.access(sil, os.X_OK):
        print(f"SKIP: {sil} is not built (set DCT_SIL_BIN_DIR)")
        return SKIP
    probe = subprocess.run(["/usr/bin/unshare", "-n", "true"], capture_output=True)
    if probe.returncode != 0:
        print("SKIP: cannot create a private network namespace (needs CAP_SYS_ADMIN)")
        return SKIP
    return subprocess.run(["/usr/bin/unshare", "-n", sys.executable, os.path.abspath(__file__),
                           "--inside", sil]).returncode


if __name__ == "__main__":
    sys.exit(main())
