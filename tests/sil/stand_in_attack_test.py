#!/usr/bin/python3
"""SecOC of the wiring stand-ins against an attacker on the SIL's UDP bus (docs/secoc.md, "The
wiring stand-ins"; issue 13: "100 % of forged frames without a valid MAC rejected; 0 accepted
replays").

A real-time SIL run (dct-sil --realtime over udp_multicast) whose driver holds the brake with
the pedal released, in a private network namespace this test creates (unshare -n: the
multicast stays on that namespace's loopback). A python-can node joins the bus and, from 0.3 s
to 2.4 s of the 3 s run, after the genuine frames it sees:
  - TCU_SOLENOID_CMD (the TCU's valve drive, checked by the plant): a forgery of the newest
    genuine command with both valves at 2 A, the next E2E counter and a correct E2E CRC, the
    next freshness value's low byte and a random 24-bit MAC; the same command as a classic
    frame with a valid E2E (the issue's original attack, before the stand-ins were secured);
    and a replay of the genuine command of 5 frames before, byte for byte;
  - PT_CLUTCH_FAST (the plant's sensing, checked by the TCU process's I/O adapter): a forgery
    with both pressures 0 and a random MAC, and a replay of the genuine frame of 5 before.
The attack stops 0.6 s before the run's end, so every attack frame is checked.

Asserted, from the counts both sides write in metrics.json: every TCU_SOLENOID_CMD the plant
accepted is one the TCU sent, every forgery is counted not authentic and every replay as
replayed (exactly the numbers sent); the same on the TCU side for PT_CLUTCH_FAST (accepted at
most what the plant sent, forgeries wrong MAC / wrong length, replays stale); the firmware
latched nothing but, at worst, the real-time bench's own lateness; and trace.csv shows no
valve current of the forged 2 A and no clutch torque against the brake.

Control run (so the test can fail): the same attacker holding the TCU's and DCT_IO's keys (it
reads the run's key file) authenticates its forgeries, with freshness values of its own from
100 ahead of the genuine ones: the plant then drives the valves at 2 A against the brake, and
the TCU's adapter accepts forged PT_CLUTCH_FAST frames (accepted + stale > what the plant
sent). Needs root (a network namespace), python3-can and python3-cryptography. Exit 0 pass,
1 fail, 77 skipped (ctest SKIP_RETURN_CODE).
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

from can_values import DIAGNOSTIC
from e2e_profile01 import e2e_protect

GROUP = "239.74.163.2"
PORT = 43133
TCU_SOLENOID_CMD = 0x0A0
PT_CLUTCH_FAST = 0x100
DLC = {TCU_SOLENOID_CMD: 6, PT_CLUTCH_FAST: 8}  # the catalogue's classic payloads
E2E_COUNTER_MODULO = 15
SECURED_BYTES = 12
SKIP = 77
LATENESS_TIMEOUTS = (DIAGNOSTIC["PT_CLUTCH_FAST_TIMEOUT"], DIAGNOSTIC["VEHICLE_STATUS_TIMEOUT"],
                     DIAGNOSTIC["ENGINE_STATUS_TIMEOUT"])
# The attack runs from the 300th to the 2400th genuine frame of each (1 ms) stand-in: 0.3 s of
# an undisturbed start, and 0.6 s at the end in which every attack frame is checked.
ATTACK_FROM, ATTACK_UNTIL = 300, 2400
REPLAY_AGE = 5  # frames
CONTROL_FRESHNESS_LEAD = 100  # the control's own FV stream, ahead of the genuine one (< 256)
FORGED_CURRENT_RAW = 40000  # 2 A at 50 uA: the valve driver's limit

SCENARIO = """[scenario]
name = "stand_in_attack"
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


def forged_payload(can_id, genuine):
    """What the forger wants the receiver to act on; everything else as the genuine frame."""
    p = bytearray(genuine[:DLC[can_id]])
    if can_id == TCU_SOLENOID_CMD:  # Solenoid1Current 16|16, Solenoid2Current 32|16
        p[2:4] = FORGED_CURRENT_RAW.to_bytes(2, "little")
        p[4:6] = FORGED_CURRENT_RAW.to_bytes(2, "little")
    else:  # Clutch1Pressure 12|12 and Clutch2Pressure 24|12 at 0
        word = int.from_bytes(p, "little")
        word &= ~(0xFFFFFF << 12)
        p = bytearray(word.to_bytes(8, "little"))
    return bytes(p)


class Stream:
    """What the attacker knows of one stand-in's genuine frames."""

    def __init__(self, can_id, key):
        self.can_id = can_id
        self.key = key
        self.genuine = []
        self.latest_fv = 0
        self.own_fv = None
        self.forged = 0       # secured forgeries (random MAC, or the key's in the control)
        self.classic = 0      # classic forgeries with a valid E2E
        self.replayed = 0

    def on_genuine(self, data):
        # The receiver's rule for the full freshness value (dct/secoc/secured_pdu.hpp).
        fv = (self.latest_fv & ~0xFF) | data[8]
        if fv <= self.latest_fv:
            fv += 256
        self.latest_fv = fv
        self.genuine.append(data)

    def attacking(self):
        return ATTACK_FROM <= len(self.genuine) <= ATTACK_UNTIL


class Attacker(threading.Thread):
    def __init__(self, keys=None):
        super().__init__(daemon=True)
        import can
        self.can = can
        self.bus = can.Bus(interface="udp_multicast", channel=GROUP, port=PORT, fd=True)
        self.stop = threading.Event()
        self.sent = set()
        self.streams = {i: Stream(i, keys[i] if keys else None)
                        for i in (TCU_SOLENOID_CMD, PT_CLUTCH_FAST)}
        if keys:
            from cryptography.hazmat.primitives import cmac
            from cryptography.hazmat.primitives.ciphers import algorithms
            self.cmac = lambda key: cmac.CMAC(algorithms.AES(key))
            for key in keys.values():  # OpenSSL's first CMAC is slow: not in the attack
                self.mac24(key, TCU_SOLENOID_CMD, bytes(8), 0)
        self.error = ""

    def mac24(self, key, can_id, authentic8, fv):
        c = self.cmac(key)
        c.update(bytes([can_id >> 8, can_id & 0xFF]) + authentic8 + fv.to_bytes(4, "big"))
        return c.finalize()[:3]

    def send(self, can_id, data, fd=True):
        self.sent.add((can_id, bytes(data)))
        self.bus.send(self.can.Message(arbitration_id=can_id, is_extended_id=False, is_fd=fd,
                                       bitrate_switch=fd, data=data))

    def attack(self, s):
        newest = s.genuine[-1]
        counter = ((newest[1] & 0x0F) + 1) % E2E_COUNTER_MODULO
        payload = e2e_protect(s.can_id, forged_payload(s.can_id, newest), counter)
        authentic8 = payload + bytes(8 - len(payload))
        if s.key is None:
            fv = s.latest_fv + 1
            mac = random.randbytes(3)
        else:
            fv = s.latest_fv + CONTROL_FRESHNESS_LEAD if s.own_fv is None else max(
                s.own_fv + 1, s.latest_fv + 1)
            s.own_fv = fv
            mac = self.mac24(s.key, s.can_id, authentic8, fv)
        self.send(s.can_id, authentic8 + bytes([fv & 0xFF]) + mac)
        s.forged += 1
        if s.key is not None:
            return  # the control shows what a key holder can do; nothing else needed
        if s.can_id == TCU_SOLENOID_CMD:
            self.send(s.can_id, payload, fd=False)
            s.classic += 1
        if len(s.genuine) > REPLAY_AGE:
            self.send(s.can_id, s.genuine[-1 - REPLAY_AGE])
            s.replayed += 1

    def run(self):
        try:
            while not self.stop.is_set():
                msg = self.bus.recv(timeout=0.2)
                new = set()
                while msg is not None:  # everything already waiting, then act once per id
                    data = bytes(msg.data)
                    s = self.streams.get(msg.arbitration_id)
                    if (s is not None and msg.is_fd and len(data) == SECURED_BYTES and
                            (msg.arbitration_id, data) not in self.sent):
                        s.on_genuine(data)
                        new.add(msg.arbitration_id)
                    msg = self.bus.recv(timeout=0)
                for can_id in sorted(new):
                    s = self.streams[can_id]
                    if s.attacking():
                        self.attack(s)
        except Exception as e:  # reported by the test, never a silent thread death
            self.error = repr(e)
        finally:
            self.bus.shutdown()


def read_keys(path):
    keys = {}
    with open(path) as f:
        for line in f:
            words = line.split()
            if len(words) == 2:
                keys[words[0]] = bytes.fromhex(words[1])
    return {TCU_SOLENOID_CMD: keys["TCU"], PT_CLUTCH_FAST: keys["DCT_IO"]}


def run(sil, out, key_file, with_keys):
    attacker = Attacker(read_keys(key_file) if with_keys else None)
    attacker.start()
    r = subprocess.run(["/usr/bin/nice", "-n", "-15", sil, "--scenario",
                        os.path.join(out, "scenario.toml"), "--bus", f"udp:{GROUP}:{PORT}",
                        "--realtime", "--key-file", key_file, "--quiet", "--force", "--timeout",
                        "60", "--out", os.path.join(out, "run")],
                       capture_output=True, text=True, timeout=120)
    attacker.stop.set()
    attacker.join(5)
    with open(os.path.join(out, "run", "metrics.json")) as f:
        metrics = json.load(f)
    with open(os.path.join(out, "run", "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    return r, attacker, metrics, rows


def driven_against_brake(rows):
    """Rows with the brake on and a valve near the forged 2 A or a clutch carrying torque."""
    return [row for row in rows if float(row["brake_torque_Nm"]) > 0 and (
        max(float(row["solenoid1_current_A"]), float(row["solenoid2_current_A"])) > 1.5 or
        float(row["clutch1_torque_Nm"]) + float(row["clutch2_torque_Nm"]) > 20.0)]


def check(failures, ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def inside(sil):
    subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
    subprocess.run(["ip", "route", "add", "224.0.0.0/4", "dev", "lo"], check=True)
    out = tempfile.mkdtemp(prefix="stand_in_attack_")
    failures = []
    try:
        with open(os.path.join(out, "scenario.toml"), "w") as f:
            f.write(SCENARIO)
        key_file = os.path.join(out, "keys.txt")
        with open(key_file, "w") as f:  # this run's keys, generated here
            for node in ("TCU", "ECM", "ESP", "DCT_IO"):
                f.write(f"{node} {os.urandom(16).hex()}\n")

        r, attacker, m, rows = run(sil, out, key_file, with_keys=False)
        sol = attacker.streams[TCU_SOLENOID_CMD]
        fast = attacker.streams[PT_CLUTCH_FAST]
        b = m["bridge"]
        secoc = m["tcu"]["board"]["secoc"]
        fc = secoc["PT_CLUTCH_FAST"]
        tcu_sent = secoc["TCU_SOLENOID_CMD"]["sent"]
        diagnostic = m["tcu"]["board"]["diagnostic_code"]
        print(f"attack without the keys: dct-sil exit {r.returncode}; TCU_SOLENOID_CMD: TCU sent "
              f"{tcu_sent}, attacker saw {len(sol.genuine)}, sent {sol.forged} forged FD, "
              f"{sol.classic} forged classic, {sol.replayed} replays; plant accepted "
              f"{b['secoc_solenoid_accepted']}, not authentic {b['secoc_solenoid_not_authentic']}"
              f", replayed {b['secoc_solenoid_replayed']}. PT_CLUTCH_FAST: plant sent "
              f"{b['secoc_pt_clutch_fast_sent']}, attacker saw {len(fast.genuine)}, sent "
              f"{fast.forged} forged, {fast.replayed} replays; TCU adapter {json.dumps(fc)}; "
              f"diagnostic 0x{diagnostic:02X}")
        check(failures, not attacker.error, f"attacker ran ({attacker.error})")
        check(failures, r.returncode == 0, f"dct-sil exit 0 ({r.returncode}: {r.stderr[-400:]})")
        check(failures, min(sol.forged, sol.replayed, fast.forged, fast.replayed) >= 100,
              "the attacker sent at least 100 forgeries and 100 replays of each stand-in")
        check(failures, b["secoc_solenoid_accepted"] <= tcu_sent,
              "every TCU_SOLENOID_CMD the plant accepted is one the TCU sent")
        check(failures, b["secoc_solenoid_not_authentic"] == sol.forged + sol.classic,
              f"every forged TCU_SOLENOID_CMD was rejected as not authentic "
              f"({b['secoc_solenoid_not_authentic']} of {sol.forged + sol.classic})")
        check(failures, b["secoc_solenoid_replayed"] == sol.replayed,
              f"every replayed TCU_SOLENOID_CMD was rejected as replayed "
              f"({b['secoc_solenoid_replayed']} of {sol.replayed})")
        check(failures, fc["accepted"] <= b["secoc_pt_clutch_fast_sent"],
              "every PT_CLUTCH_FAST the TCU accepted is one the plant sent")
        check(failures, fc["wrong_mac"] + fc["wrong_length"] == fast.forged,
              f"every forged PT_CLUTCH_FAST was rejected for its MAC "
              f"({fc['wrong_mac'] + fc['wrong_length']} of {fast.forged})")
        check(failures, fc["stale"] == fast.replayed,
              f"every replayed PT_CLUTCH_FAST was rejected as stale ({fc['stale']} of "
              f"{fast.replayed})")
        check(failures, fc["accepted"] >= 0.99 * b["secoc_pt_clutch_fast_sent"] and
              b["secoc_solenoid_accepted"] >= 0.99 * tcu_sent,
              "the genuine frames kept being accepted (>= 99 % on both sides)")
        check(failures, diagnostic == 0 or diagnostic in LATENESS_TIMEOUTS,
              f"the firmware latched nothing but the bench's lateness (0x{diagnostic:02X})")
        bad = driven_against_brake(rows)
        check(failures, not bad,
              f"no valve at the forged current, no clutch torque against the brake ({len(bad)} "
              f"rows, first at {bad[0]['time_s'] if bad else '-'} s)")

        r, attacker, m, rows = run(sil, out, key_file, with_keys=True)
        sol = attacker.streams[TCU_SOLENOID_CMD]
        fast = attacker.streams[PT_CLUTCH_FAST]
        b = m["bridge"]
        fc = m["tcu"]["board"]["secoc"]["PT_CLUTCH_FAST"]
        bad = driven_against_brake(rows)
        print(f"control, the attacker holds the TCU's and DCT_IO's keys: dct-sil exit "
              f"{r.returncode}; sent {sol.forged} TCU_SOLENOID_CMD and {fast.forged} "
              f"PT_CLUTCH_FAST forgeries; plant accepted {b['secoc_solenoid_accepted']} "
              f"solenoid commands of {m['tcu']['board']['secoc']['TCU_SOLENOID_CMD']['sent']} "
              f"the TCU sent; TCU adapter {json.dumps(fc)} of {b['secoc_pt_clutch_fast_sent']} "
              f"sent; {len(bad)} rows driven against the brake")
        check(failures, not attacker.error, f"attacker ran ({attacker.error})")
        check(failures, len(bad) > 0,
              "with the TCU's key the forged commands drive the valves against the brake")
        check(failures, fc["accepted"] + fc["stale"] > b["secoc_pt_clutch_fast_sent"],
              "with DCT_IO's key forged PT_CLUTCH_FAST frames are accepted")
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
