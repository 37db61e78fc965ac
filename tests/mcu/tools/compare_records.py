#!/usr/bin/python3
"""Compares the outputs of two replay records (hal/replay format, docs/porting.md) step by step:
every frame sent, solenoid current and watchdog kick, and, listed apart, each NV write with the
step it happened in and its offset, length and CRC-32. The 3-byte MAC of a secured (12-byte)
frame is left out of the comparison: the bench draws its SecOC keys per run, so two recordings
of one scenario carry different MACs over the same payload.

  tests/mcu/tools/compare_records.py before.rec after.rec
Exit 0 when every output but the NV writes' steps is the same, 1 otherwise, 2 on a bad file.
"""
import argparse
import struct
import sys

FRAME = 2 + 1 + 1 + 16 + 8  # id, dlc, flags, data, timestamp


def fail(message):
    print(f"compare_records: {message}", file=sys.stderr)
    sys.exit(2)


def parse(path):
    try:
        b = open(path, "rb").read()
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    if len(b) < 32 or b[:8] != b"DCTRPLAY":
        fail(f"{path} is not a replay record (magic)")
    p = 32 + struct.unpack_from("<I", b, 20)[0]
    steps, cur = [], []
    while True:
        if p >= len(b):
            fail(f"{path} ends inside the event stream")
        t = b[p]
        p += 1
        if t == 0x10:
            cur = []
            p += 8
        elif t == 0x11:
            steps.append(cur)
        elif t == 0x20:
            p += FRAME
        elif t == 0x30:
            f = bytearray(b[p:p + FRAME + 1])
            if f[2] == 12:
                f[4 + 9:4 + 12] = b"\0\0\0"  # the MAC (docs/secoc.md): per-run keys
            cur.append(("sent", bytes(f)))
            p += FRAME + 1
        elif t == 0x31:
            cur.append(("solenoid", b[p:p + 6]))
            p += 6
        elif t == 0x32:
            cur.append(("kick", b""))
        elif t == 0x33:
            cur.append(("nv", b[p:p + 13]))
            p += 13
        elif t == 0xFF:
            return steps
        else:
            fail(f"{path}: unknown tag 0x{t:02x} at byte {p - 1}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before")
    ap.add_argument("after")
    args = ap.parse_args()
    a, b = parse(args.before), parse(args.after)
    for name, steps in (("before", a), ("after", b)):
        for k, step in enumerate(steps):
            for kind, data in step:
                if kind == "nv":
                    off, length, crc, status = struct.unpack("<IIIB", data)
                    print(f"{name}: NV write in step {k}: offset {off} length {length} "
                          f"CRC-32 0x{crc:08x} status {status}")
    others = lambda s: [o for o in s if o[0] != "nv"]
    nv = lambda steps: [o for s in steps for o in s if o[0] == "nv"]
    differ = [k for k in range(min(len(a), len(b))) if others(a[k]) != others(b[k])]
    print(f"steps {len(a)} / {len(b)}, steps whose other outputs differ: {len(differ)}"
          + (f" (first {differ[:5]})" if differ else ""))
    same_nv = nv(a) == nv(b)
    print("NV writes: same bytes (offset, length, CRC-32, status)" if same_nv
          else "NV writes: DIFFERENT")
    return 0 if len(a) == len(b) and not differ and same_nv else 1


if __name__ == "__main__":
    sys.exit(main())
