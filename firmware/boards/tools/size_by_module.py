#!/usr/bin/python3
"""Where a firmware image's flash and RAM go, by module (docs/porting.md, "Where flash and RAM go").

  size_by_module.py --elf IMAGE.elf [--nm-tool arm-none-eabi-nm] [--size-tool arm-none-eabi-size]
                    [--markdown] [--symbols MODULE]

Every symbol nm -S lists with a size (aliases at one address counted once) is put in the first
module whose pattern its demangled name matches (MODULES below). Code inlined into a caller
counts where the caller is (the firmware's templates are mostly inlined into Application<...>
members, so "application" holds some of every module). What no symbol covers (alignment,
the vector table's padding) is "unattributed"; the stack is the linker script's reserve.
The totals equal check_budgets.py's flash and RAM figures.
"""
import argparse
import re
import subprocess
import sys

# (module, regex on the demangled name): first match wins.
MODULES = [
    ("application object (RAM)", r"^dct_image_main::app$"),
    ("replay harness (emulation test only)",
     r"dct::replay::|^\(anonymous namespace\)::(g_|PrintOutput|ReportMismatch|PaintStack)|"
     r"^dct_image_main$|^dct::board::|^dct_mark_|^g_dct_marks_|^_GLOBAL__sub_I_|"
     r"^guard variable|^dct_assert_failed$"),
    ("startup, vectors, fault handlers", r"_Handler$|^__isr_vector$|^g_dct_vectors|^vectors"),
    ("UDS + ISO-TP", r"dct::uds::|dct::isotp::|DiagnosticPort|::FillLiveData|live_scale::"),
    ("SecOC + AES/CMAC", r"dct::secoc::|dct::crypto::|::SendSecured\(|::AuthenticateOne\(|"
                         r"::LoadKeys\("),
    ("CAN catalogue + E2E", r"dct::can::|dct::bytes::|dct::hal::IsWellFormed"),
    ("calibration (specs, parsing, derived params)",
     r"kParamSpecs|DeriveParams|DeriveComfortParams|Calibration|params_detail"),
    ("adaptation", r"Adaptation|::Adapt\("),
    ("thermal", r"Thermal"),
    ("monitors, plausibility, fault reactions",
     r"Plausibility|RxMonitor|FrozenSignals|ReactionOf|FaultMemory|rx_detail|CSWTCH"),
    ("launch control (controller, PI, tables)",
     r"LaunchController|PiController|PreparedTable|TorqueToCurrent|dct::tcu::Abs<|"
     r"dct::tcu::fx::|ToScaled<"),
    ("application (scheduling, frames, init)", r"dct::tcu::"),
    ("libgcc (soft-float, 64-bit division)", r"^__"),
    ("newlib (mem*, str*)", r"^(memcpy|memset|memmove|memcmp|strlen|strcmp)$"),
    ("vtables", r"^vtable for"),
]
OTHER = "other"
FLASH_SECTIONS = (".isr_vector", ".text", ".ARM.extab", ".ARM.exidx", ".preinit_array",
                  ".init_array", ".fini_array", ".data")
RAM_SECTIONS = (".data", ".bss")


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def sections(size_tool, elf):
    out = {}
    for line in run([size_tool, "-A", "-d", elf]).splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith(".") and parts[1].isdigit():
            out[parts[0]] = (int(parts[1]), int(parts[2]))
    return out


def module_of(name):
    for module, pattern in MODULES:
        if re.search(pattern, name):
            return module
    return OTHER


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--nm-tool", default="arm-none-eabi-nm")
    ap.add_argument("--size-tool", default="arm-none-eabi-size")
    ap.add_argument("--markdown", action="store_true", help="a markdown table")
    ap.add_argument("--symbols", metavar="MODULE", help="list one module's symbols (substring)")
    args = ap.parse_args()
    try:
        secs = sections(args.size_tool, args.elf)
        nm = run([args.nm_tool, "-C", "-S", "--size-sort", args.elf])
    except (OSError, subprocess.CalledProcessError) as e:
        sys.exit(f"size_by_module: cannot read {args.elf}: {e}")
    ram_lo = min((a for s, (n, a) in secs.items() if s in RAM_SECTIONS + (".stack",)),
                 default=0x20000000)
    flash, ram, seen, symbols = {}, {}, set(), {}
    for line in nm.splitlines():
        parts = line.split(maxsplit=3)
        if len(parts) != 4:
            continue
        addr, size, kind, name = int(parts[0], 16), int(parts[1], 16), parts[2], parts[3]
        if (addr, size) in seen or size == 0:
            continue
        seen.add((addr, size))
        module = module_of(name)
        in_ram = addr >= ram_lo
        target = ram if in_ram else flash
        target[module] = target.get(module, 0) + size
        if kind in "dD":  # initialised data: its image is in flash too
            flash[module] = flash.get(module, 0) + size
        symbols.setdefault(module, []).append((size, "RAM" if in_ram else "flash", name))
    flash_total = sum(secs.get(s, (0, 0))[0] for s in FLASH_SECTIONS)
    ram_total = sum(secs.get(s, (0, 0))[0] for s in RAM_SECTIONS + (".stack",))
    stack = secs.get(".stack", (0, 0))[0]
    ram["stack reserve (linker script)"] = stack
    flash["unattributed (alignment, padding)"] = flash_total - sum(flash.values())
    ram["unattributed (alignment, padding)"] = ram_total - sum(ram.values())
    if args.symbols:
        for module, syms in symbols.items():
            if args.symbols in module:
                for size, where, name in sorted(syms, reverse=True):
                    print(f"{size:6d} {where:5s} {name}")
        return
    order = [m for m, _ in MODULES] + [OTHER, "unattributed (alignment, padding)",
                                       "stack reserve (linker script)"]
    rows = [(m, flash.get(m, 0), ram.get(m, 0)) for m in order if flash.get(m) or ram.get(m)]
    if args.markdown:
        print("| module | flash B | RAM B |")
        print("|---|---:|---:|")
        for m, f, r in rows:
            print(f"| {m} | {f} | {r} |")
        print(f"| **total** | **{flash_total}** | **{ram_total}** |")
    else:
        for m, f, r in rows:
            print(f"{m:48s} {f:7d} {r:7d}")
        print(f"{'total':48s} {flash_total:7d} {ram_total:7d}")


if __name__ == "__main__":
    main()
