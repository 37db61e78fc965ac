#!/usr/bin/python3
"""Where a firmware step's instructions go: runs a replay image under QEMU with the
instruction-window plugin in profile mode and prints the functions that executed the most
instructions inside the measured windows (one window per Application::Poll()).

  tests/mcu/tools/profile.py --elf build/release/mcu-cortex-m4f/firmware/boards/dct-replay-mps2-an386.elf \
      --record /tmp/launch_float.rec --plugin build/release/tests/mcu/libdct_insn_window.so
"""
import argparse
import bisect
import os
import subprocess
import sys
import tempfile


def symbols(nm, elf):
    out = subprocess.run([nm, "-n", "-S", "-C", "--defined-only", elf], check=True,
                         capture_output=True, text=True).stdout
    syms = []
    for line in out.splitlines():
        parts = line.split(None, 3)
        if len(parts) == 4 and parts[2] in "tTwW":
            syms.append((int(parts[0], 16) & ~1, int(parts[1], 16), parts[3]))
        elif len(parts) == 3 and parts[1] in "tTwW":
            syms.append((int(parts[0], 16) & ~1, 0, parts[2]))
    syms.sort()
    return syms


def address_of(nm, elf, name):
    out = subprocess.run([nm, elf], check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[2] == name:
            return int(parts[0], 16) & ~1
    sys.exit(f"profile: {name} not found in {elf}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--record", required=True)
    ap.add_argument("--plugin", required=True)
    ap.add_argument("--machine", default="mps2-an386")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--top", type=int, default=25)
    ap.add_argument("--every", type=int, default=1,
                    help="profile only every N-th step (10 with --phase 0: the 10 ms runs)")
    ap.add_argument("--phase", type=int, default=0, help="which step of each --every group")
    args = ap.parse_args()

    begin = address_of(args.nm, args.elf, "dct_mark_begin")
    end = address_of(args.nm, args.elf, "dct_mark_end")
    with tempfile.TemporaryDirectory() as tmp:
        windows_path = os.path.join(tmp, "windows.txt")
        profile_path = os.path.join(tmp, "profile.txt")
        plugin = (f"{args.plugin},begin={begin},end={end},out={windows_path},"
                  f"profile={profile_path},profile_mod={args.every},"
                  f"profile_rem={(args.phase + 1) % args.every}")
        run = subprocess.run(["timeout", "300", args.qemu, "-M", args.machine, "-nographic",
                              "-monitor", "none", "-serial", "none", "-semihosting-config",
                              f"enable=on,target=native,arg=replay,arg={args.record}",
                              "-plugin", plugin, "-kernel", args.elf],
                             capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"profile: the replay failed (exit {run.returncode}):\n{run.stderr}")
        windows = [int(x) for x in open(windows_path, encoding="utf-8").read().split()]
        counts = {}
        for line in open(profile_path, encoding="utf-8"):
            a, c = line.split()
            counts[int(a, 16)] = int(c)

    syms = symbols(args.nm, args.elf)
    starts = [s[0] for s in syms]
    per_fn = {}
    for addr, c in counts.items():
        i = bisect.bisect_right(starts, addr) - 1
        name = syms[i][2] if i >= 0 else f"0x{addr:x}"
        per_fn[name] = per_fn.get(name, 0) + c
    steps = max(sum(1 for k in range(len(windows) - 1) if k % args.every == args.phase), 1)
    total = sum(per_fn.values())
    print(f"{steps} steps, {total} instructions in windows, {total / steps:.0f} per step")
    print(f"{'per step':>9} {'share':>6}  function")
    for name, c in sorted(per_fn.items(), key=lambda kv: -kv[1])[:args.top]:
        print(f"{c / steps:9.1f} {100.0 * c / total:5.1f}%  {name[:110]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
