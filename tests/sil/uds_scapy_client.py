#!/usr/bin/python3
"""A UDS client nobody here wrote: python3-scapy's UDS layer over its ISOTPSoftSocket on a
python-can udp_multicast bus, talking to dct-tcu during a real dct-sil run (docs/diagnostics.md).

Run by uds_scapy_test (tests/sil) inside the private network namespace it creates, while
dct-sil runs the scenario it wrote: brake held until STANDSTILL_S, a launch, then
VEHICLE_STATUS (0x120) dropped at DROP_S. Prints one "PASS <sequence>" line per sequence and
exits 0, or prints "FAIL <sequence>: <why>" and exits 1. Usage:
  uds_scapy_client.py GROUP PORT
"""
import logging
import socket
import subprocess
import sys
import threading
import time

logging.getLogger("scapy.runtime").setLevel(logging.ERROR)

from scapy.config import conf  # noqa: E402

conf.contribs["CANSocket"] = {"use-python-can": True}
from scapy.contrib.automotive.uds import (  # noqa: E402
    UDS, UDS_CDTCI, UDS_DSC, UDS_ER, UDS_RDBI, UDS_RDTCI, UDS_SA, UDS_TP)
from scapy.contrib.cansocket_python_can import PythonCANSocket, SocketsPool  # noqa: E402
from scapy.contrib.isotp import ISOTPSoftSocket  # noqa: E402
import can  # noqa: E402
import msgpack  # noqa: E402

from can_values import DIAGNOSTIC, LAUNCH_PHASES, PHASE  # noqa: E402

PHYSICAL, RESPONSE, FUNCTIONAL = 0x7E1, 0x7E9, 0x7DF
VIN = b"DCTBENCH000000001"
KEY_MASK = 0x54435531  # docs/diagnostics.md: the development key
U0121_87 = (0xC1, 0x21, 0x87)  # VEHICLE_STATUS (ESP) missing message
PHASE_SAFE = PHASE["SAFE"]


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


def key_of(seed):
    x = seed ^ KEY_MASK
    return ((x << 7) | (x >> 25)) & 0xFFFFFFFF


def sniff_forever(group, port):
    """The listener process: every diagnostic frame with its receive time and the timestamp its
    sender put in the datagram (python-can's udp_multicast format, docs/can-bus.md), one line
    each. dct-tcu stamps a frame with the simulated time of its tick, which is what STmin is
    measured against in lockstep (the pacing of --speed 1 may catch up after a stall, so wall
    time between two ticks can be shorter than 1 ms)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind(("", port))
    sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                    socket.inet_aton(group) + socket.inet_aton("127.0.0.1"))
    print("READY", flush=True)
    while True:
        datagram = sock.recv(4096)
        try:
            m = msgpack.unpackb(datagram, raw=False)
            i = m["arbitration_id"]
        except Exception:  # not a frame: nothing for this listener
            continue
        if i in (PHYSICAL, RESPONSE, FUNCTIONAL):
            print("%.6f %.6f %03X %s" % (time.time(), m["timestamp"], i, bytes(m["data"]).hex()),
                  flush=True)


class Sniffer:
    """Every diagnostic frame on the bus with its receive time, from python-can's own bus in a
    process of its own (so that decoding the plant's 3000 frames/s costs the scapy client
    nothing)."""

    def __init__(self, group, port):
        self.proc = subprocess.Popen([sys.executable, __file__, "--sniff", group, str(port)],
                                     stdout=subprocess.PIPE, text=True)
        check(self.proc.stdout.readline().strip() == "READY", "the listener did not start")
        self._frames = []
        self.thread = threading.Thread(target=self.read, daemon=True)
        self.thread.start()

    def read(self):
        for line in self.proc.stdout:
            t, sent, i, d = line.split()
            self._frames.append((float(t), int(i, 16), bytes.fromhex(d), float(sent)))

    @property
    def frames(self):
        time.sleep(0.05)  # the listener's last lines
        return list(self._frames)

    def close(self):
        self.proc.kill()
        self.proc.wait()


class Client:
    """One python-can bus; one ISO-TP socket at a time listens on 0x7E9 (two would both send
    flow controls and both queue every response)."""

    def __init__(self, group, port):
        # Only the TCU's responses are queued for scapy: unfiltered, its soft socket turns every
        # one of the plant's 3000 frames/s into a packet, and on a loaded host its flow control
        # comes seconds late (after the TCU's N_Bs). The filter stays off the python-can bus
        # underneath: scapy drains that with recv(timeout=0), which returns None at the first
        # frame a filter drops, so the bus would back up.
        self.can = PythonCANSocket(interface="udp_multicast", channel=group, port=port,
                                   can_filters=[{"can_id": RESPONSE, "can_mask": 0x7FF}])
        SocketsPool.pool[self.can.can_iface.name].bus.set_filters(None)
        self.socket = None

    def isotp(self, tx_id, bs=0, stmin=0):
        if self.socket is not None:
            self.socket.close()
        self.socket = ISOTPSoftSocket(self.can, tx_id=tx_id, rx_id=RESPONSE, padding=True,
                                      bs=bs, stmin=stmin, basecls=UDS)
        return self.socket

    def close(self):
        if self.socket is not None:
            self.socket.close()
        self.can.close()


RETRIES = []  # requests sent a second time after no answer (a tester repeats once)


def ask(sock, pkt, timeout=3.0):
    r = sock.sr1(pkt, timeout=timeout, verbose=False)
    if r is None:  # on a loaded host the soft socket's flow control can miss the TCU's N_Bs
        RETRIES.append(bytes(pkt).hex())
        print("RETRY " + bytes(pkt).hex(), flush=True)
        r = sock.sr1(pkt, timeout=timeout, verbose=False)
    check(r is not None, "no response to %s (twice)" % bytes(pkt).hex())
    return r


def positive(sock, pkt, timeout=3.0):
    r = ask(sock, pkt, timeout)
    raw = bytes(r)
    check(raw[0] == bytes(pkt)[0] + 0x40,
          "request %s: got %s (%s)" % (bytes(pkt).hex(), raw.hex(), r.summary()))
    return raw


def negative(sock, pkt, nrc):
    r = ask(sock, pkt)
    raw = bytes(r)
    check(r.service == 0x7F and raw[1] == bytes(pkt)[0] and raw[2] == nrc,
          "request %s: expected 7f %02x %02x, got %s" % (bytes(pkt).hex(), bytes(pkt)[0], nrc,
                                                        raw.hex()))


def read_did(sock, did):
    raw = positive(sock, UDS() / UDS_RDBI(identifiers=[did]))
    check(raw[1:3] == did.to_bytes(2, "big"), "DID echo %s" % raw.hex())
    return raw[3:]


def eventually(get, predicate, limit_s=5.0):
    """get() until predicate(value) holds, for at most limit_s: a wait for something the TCU
    or the sniffer does asynchronously, not a fixed sleep. Returns the last value either way
    (the caller's check names what is wrong)."""
    end = time.time() + limit_s
    value = get()
    while not predicate(value) and time.time() < end:
        time.sleep(0.02)
        value = get()
    return value


def wait_until(sock, predicate, what, limit_s):
    state = eventually(lambda: read_did(sock, 0x0100), predicate, limit_s)
    if not predicate(state):
        raise Failure("timed out waiting for " + what)
    return state


def dtc_records(raw):
    """(dtc bytes, status) of a 59 02 / 59 0A response."""
    body = raw[3:]
    check(len(body) % 4 == 0, "DTC records of 4 bytes: %s" % raw.hex())
    return [(tuple(body[i:i + 3]), body[i + 3]) for i in range(0, len(body), 4)]


def run(group, port):
    client = Client(group, port)
    sniff = Sniffer(group, port)
    phys = client.isotp(PHYSICAL)
    results = []

    def sequence(name, fn):
        fn()
        results.append(name)
        print("PASS " + name, flush=True)

    try:
        def connect():
            end = time.time() + 20.0
            while time.time() < end:
                r = phys.sr1(UDS() / UDS_TP(subFunction=0), timeout=0.5, verbose=False)
                if r is not None:
                    check(bytes(r) == b"\x7e\x00", "TesterPresent: %s" % bytes(r).hex())
                    return
            raise Failure("the TCU never answered TesterPresent")
        sequence("tester-present", connect)

        def identification():
            t0 = time.time()
            check(read_did(phys, 0xF190) == VIN, "VIN")
            cfs = [sent for t, i, d, sent in sniff.frames
                   if t >= t0 and i == RESPONSE and d[0] >> 4 == 2]
            # The TCU sends a diagnostic frame only on a run without the strategy task or a
            # SecOC MAC (docs/diagnostics.md): of every 10 ms the runs 3, 5, 6, 7 and 9 after
            # the strategy run, so the next CF goes 1 ms later, or up to 4 ms across 0, 1, 2.
            check(len(cfs) == 2 and any(abs(cfs[1] - cfs[0] - n * 0.001) < 1e-6
                                        for n in (1, 2, 3, 4)),
                  "BS 0, STmin 0: the two CFs in the next runs that may send: %s" % cfs)
            check(read_did(phys, 0xF187) == b"DCT-TCU-0001", "spare part number")
            check(read_did(phys, 0xF189) == b"0.1.0", "software version")
            check(read_did(phys, 0xF197) == b"DCT LAUNCH TCU", "system name")
            check(read_did(phys, 0xF1A0) == b"\x00\x01\x00\x00", "version number, float build")
            cal = read_did(phys, 0xF1A1)
            check(len(cal) == 8 and cal[0:2] == b"\x00\x02" and cal[7] == 1,
                  "calibration record %s" % cal.hex())
            both = positive(phys, UDS() / UDS_RDBI(identifiers=[0xF190, 0xF197]))
            check(both == b"\x62\xf1\x90" + VIN + b"\xf1\x97DCT LAUNCH TCU", "two DIDs")
            state = read_did(phys, 0x0100)
            check(state[0] == PHASE["READY"] and state[2] == 0,
                  "READY without a fault: %s" % state.hex())
        sequence("read-identification", identification)

        def sessions_and_security():
            check(positive(phys, UDS() / UDS_DSC(diagnosticSessionType=3)) ==
                  b"\x50\x03\x00\x32\x01\xf4", "extended session, P2 50 ms, P2* 5000 ms")
            seed = positive(phys, UDS() / UDS_SA(securityAccessType=1))
            check(len(seed) == 6 and seed[2:] != b"\0\0\0\0", "seed %s" % seed.hex())
            negative(phys, UDS() / UDS_SA(securityAccessType=2, securityKey=b"\0\0\0\0"), 0x35)
            negative(phys, UDS() / UDS_SA(securityAccessType=2, securityKey=b"\0\0\0\0"), 0x24)
            seed = int.from_bytes(positive(phys, UDS() / UDS_SA(securityAccessType=1))[2:], "big")
            key = key_of(seed).to_bytes(4, "big")
            check(positive(phys, UDS() / UDS_SA(securityAccessType=2, securityKey=key)) ==
                  b"\x67\x02", "unlocked with the development key")
            negative(phys, UDS() / UDS_DSC(diagnosticSessionType=4), 0x12)
            negative(phys, UDS() / b"\x2e\xf1\x90", 0x11)
        sequence("session-security", sessions_and_security)

        def segmented_with_client_bs_stmin():
            slow = client.isotp(PHYSICAL, bs=2, stmin=5)
            t0 = time.time()
            raw = positive(slow, UDS() / UDS_RDTCI(reportType=0x0A), timeout=5.0)
            nonlocal phys
            phys = client.isotp(PHYSICAL)
            records = dtc_records(raw)
            check(len(records) == 40, "40 supported DTCs, got %d" % len(records))
            check(all(s in (0x50, 0x10, 0x40, 0x00) for _, s in records),
                  "no DTC failed before the fault: %s" % raw.hex())
            want_cfs = (len(raw) - 6 + 6) // 7  # the FF carries 6 bytes, a CF 7

            def sniffed():
                return [f for f in sniff.frames if f[0] >= t0]
            frames = eventually(sniffed, lambda fs: sum(
                1 for t, i, d, _ in fs if i == RESPONSE and d[0] >> 4 == 2) >= want_cfs)
            cfs = [sent for t, i, d, sent in frames if i == RESPONSE and d[0] >> 4 == 2]
            fcs = [d for t, i, d, _ in frames if i == PHYSICAL and d[0] >> 4 == 3]
            check(len(cfs) == want_cfs,
                  "%d bytes: FF + %d CFs, saw %d CFs" % (len(raw), want_cfs, len(cfs)))
            check(len(fcs) == 1 + (want_cfs - 1) // 2 and all(d[1] == 2 and d[2] == 5 for d in fcs),
                  "one FC(BS 2, STmin 5) after the FF and after every 2nd CF but the last: %s" % fcs)
            gaps = [b - a for a, b in zip(cfs, cfs[1:])]
            inside = [g for k, g in enumerate(gaps) if k % 2 == 0]  # CF pairs within a block
            # In the TCU's time (its 1 ms ticks): STmin 5 ms asked, so 5 ms or more.
            check(min(inside) >= 0.005 - 1e-6, "STmin 5 ms between CFs of a block: %s" % inside)
            print("  CF gaps within blocks (ms): " +
                  " ".join("%.1f" % (1000 * g) for g in inside), flush=True)
        sequence("segmented-bs2-stmin5", segmented_with_client_bs_stmin)

        def functional():
            # Functional requests are single frames; a segmented answer would need the tester's
            # FC on 0x7E1, so read a DID whose response is a single frame (7 bytes).
            nonlocal phys
            func = client.isotp(FUNCTIONAL)
            t0 = time.time()
            func.send(UDS() / UDS_TP(subFunction=0x80))  # suppressed: no response
            raw = positive(func, UDS() / UDS_RDBI(identifiers=[0xF1A0]))
            check(raw == b"\x62\xf1\xa0\x00\x01\x00\x00", "functional read %s" % raw.hex())
            func.send(UDS() / b"\x2e\xf1\x90\x00")  # serviceNotSupported: no NRC (functional)
            time.sleep(0.3)  # an absence (no answer) can only be seen over a window
            answers = [d for t, i, d, _ in sniff.frames if i == RESPONSE and t >= t0]
            check(len(answers) == 1, "one response (the read) to three functional requests: %s"
                  % answers)
            phys = client.isotp(PHYSICAL)
        sequence("functional-0x7DF", functional)

        def reset_at_standstill():
            runs_before = int.from_bytes(read_did(phys, 0x0110)[0:4], "big")
            check(positive(phys, UDS() / UDS_ER(resetType=1)) == b"\x51\x01", "hardReset")
            # The reset follows the positive response (ISO 14229-1): wait for the counter to
            # restart rather than for a fixed time.
            runs_after = eventually(lambda: int.from_bytes(read_did(phys, 0x0110)[0:4], "big"),
                                    lambda runs: runs < runs_before)
            check(runs_after < runs_before, "1 ms runs restarted: %d -> %d" %
                  (runs_before, runs_after))
            negative(phys, UDS() / UDS_SA(securityAccessType=1), 0x7F)  # default session again
        sequence("ecu-reset-standstill", reset_at_standstill)

        def refused_during_launch():
            wait_until(phys, lambda s: s[0] in LAUNCH_PHASES, "a launch phase", 15.0)
            negative(phys, UDS() / UDS_ER(resetType=1), 0x22)
            check(positive(phys, UDS() / UDS_DSC(diagnosticSessionType=3))[1] == 3, "extended")
            seed = int.from_bytes(positive(phys, UDS() / UDS_SA(securityAccessType=1))[2:], "big")
            positive(phys, UDS() / UDS_SA(securityAccessType=2,
                                          securityKey=key_of(seed).to_bytes(4, "big")))
            negative(phys, UDS() / UDS_DSC(diagnosticSessionType=2), 0x22)
            slip = read_did(phys, 0x0104)
            check(len(slip) == 4, "slip speeds")
        sequence("refused-during-launch", refused_during_launch)

        def dtcs_after_fault():
            state = wait_until(phys, lambda s: s[0] == PHASE_SAFE, "the safe state", 15.0)
            check(state[2] == 1 and state[3] == DIAGNOSTIC["VEHICLE_STATUS_TIMEOUT"],
                  "VEHICLE_STATUS timeout latched: %s" %
                  state.hex())
            # The fault memory records on its own slot of the 10 ms window, after the latch.
            count = eventually(
                lambda: positive(phys, UDS() / UDS_RDTCI(reportType=0x01, DTCStatusMask=0x08)),
                lambda c: c == b"\x59\x01\x7f\x01\x00\x01", 2.0)
            check(count == b"\x59\x01\x7f\x01\x00\x01", "one confirmed DTC: %s" % count.hex())
            raw = positive(phys, UDS() / UDS_RDTCI(reportType=0x02, DTCStatusMask=0x08))
            check(dtc_records(raw) == [(U0121_87, 0x2F)], "U0121-87 status 2F: %s" % raw.hex())
            check(positive(phys, UDS() / UDS_CDTCI(groupOfDTCHighByte=0xFF,
                                                   groupOfDTCMiddleByte=0xFF,
                                                   groupOfDTCLowByte=0xFF)) == b"\x54", "clear")
            negative(phys, UDS() / UDS_CDTCI(groupOfDTCHighByte=0x12, groupOfDTCMiddleByte=0x34,
                                             groupOfDTCLowByte=0x56), 0x31)
            # The fault is still there: the monitor fails it again on its next run.
            raw = eventually(
                lambda: positive(phys, UDS() / UDS_RDTCI(reportType=0x02, DTCStatusMask=0x08)),
                lambda r: dtc_records(r) == [(U0121_87, 0x2F)], 2.0)
            check(dtc_records(raw) == [(U0121_87, 0x2F)], "failed again after clear: %s" %
                  raw.hex())
        sequence("dtcs-after-fault", dtcs_after_fault)
    except Failure as e:
        print("FAIL %s: %s" % ("after " + (results[-1] if results else "start"), e), flush=True)
        t_end = time.time()
        for t, i, d, _ in sniff.frames[-24:]:  # what went over the bus last, for the reader
            print("  %8.1f ms  %03X  %s" % (1000 * (t - t_end), i, d.hex()), flush=True)
        return 1
    finally:
        sniff.close()
        client.close()
    print("requests repeated after no answer: %d" % len(RETRIES), flush=True)
    print("%d passed, 0 failed" % len(results), flush=True)
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--sniff":
        sniff_forever(sys.argv[2], int(sys.argv[3]))
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(run(sys.argv[1], int(sys.argv[2])))
