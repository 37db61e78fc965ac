#!/usr/bin/python3
"""Where a firmware image's flash and RAM go, by module (docs/porting.md, "Where flash and RAM go").

  size_by_module.py --elf IMAGE.elf [--nm-tool arm-none-eabi-nm] [--size-tool arm-none-eabi-size]
                    [--markdown] [--symbols MODULE]

Every symbol nm -S lists with a size (aliases at one address counted once) is put in the first
module whose pattern its demangled name matches (MODULES below). Code inlined into a caller
counts where the caller is (the firmware's templates are mostly inlined into Application<...>
members, so "application" holds some of every module). What no symbol covers (alignment,
the vector table's padding) is "unattributed"; the stack is the linker script's reserve.
String literals have no symbol: their bytes come from the link map's .rodata*.str1.* input
sections (IMAGE.map next to the ELF, or --map). The totals equal check_budgets.py's flash and
RAM figures; the firmware share is the total without the replay harness's symbols (its string
literals have no symbol and stay in the share), the figure check_budgets.py holds to the
firmware budgets (--firmware-flash-budget, --firmware-ram-budget).
"""
import argparse
import re
import subprocess
import sys

# (module, regex on the symbol's key: its demangled qualified name without template and
# function arguments, e.g. "dct::tcu::Application::Poll"): first match wins.
MODULES = [
    ("application object (RAM)", r"^dct_image_main::app$"),
    ("replay harness (emulation test only)",
     r"^dct::replay::|^\(anon\)::(g_|PrintOutput|ReportMismatch|RecordPath|BadRecord)|"
     r"^dct_image_main$|"
     r"^dct::board::|^dct_mark_|^g_dct_marks_|^_GLOBAL__sub_I_|^guard variable|"
     r"^dct_assert_failed$"),
    ("startup, vectors, fault handlers", r"_Handler$|^\(anon\)::PaintStack$|^g_vector_table$"),
    ("UDS + ISO-TP", r"^dct::uds::|^dct::isotp::|::DiagnosticPort::|::FillLiveData$"),
    ("SecOC + AES/CMAC", r"^dct::secoc::|^dct::crypto::|::SendSecured$|::AuthenticateOne$|"
                         r"::LoadKeys$"),
    ("CAN catalogue, E2E, signal scaling",
     r"^dct::can::|^dct::bytes::|^dct::hal::IsWellFormed$|^dct::tcu::ToScaled$|"
     r"^dct::tcu::Pack|^dct::tcu::Unpack"),
    ("calibration (limits, parsing, derived params)",
     r"kParamSpecs$|kParamLimits$|DeriveParams$|DeriveComfortParams$|Calibration|params_detail"),
    ("adaptation", r"Adaptation|::Adapt$"),
    ("thermal", r"Thermal"),
    ("monitors, plausibility, fault reactions",
     r"Plausibility|RxMonitor|FrozenSignals|ReactionOf|FaultMemory|rx_detail|SafeRamp|CSWTCH"),
    ("launch control (controller, PI, tables)",
     r"LaunchController|PiController|PreparedTable|TorqueToCurrent|^dct::tcu::Abs$|"
     r"^dct::tcu::fx::"),
    ("application (scheduling, frames, init)", r"^dct::tcu::"),
    ("libgcc (soft-float, 64-bit division)", r"^__"),
    ("newlib (mem*, str*)", r"^(memcpy|memset|memmove|memcmp|strlen|strcmp)$"),
    ("vtables", r"^vtable for"),
]
OTHER = "other"
STRINGS = "string literals (no symbol: names, comments, messages)"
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


def string_bytes(map_path):
    """Bytes of merged string-literal input sections (.rodata*.str1.*) the map file lists."""
    try:
        text = open(map_path, encoding="utf-8", errors="replace").read()
    except OSError:
        return 0
    text = text.split("Linker script and memory map", 1)[-1]
    total = 0
    for m in re.finditer(r"^ \.rodata\S*\.str1\.\d+\s*\n?\s+0x[0-9a-f]+\s+0x([0-9a-f]+)\s+\S",
                         text, re.M):
        total += int(m.group(1), 16)
    return total


def key_of(name):
    """'long dct::tcu::ToScaled<X>(float) [clone .part.0]' -> 'dct::tcu::ToScaled'."""
    if name.startswith(("vtable for", "guard variable for")):
        return name
    key = re.sub(r" \[clone [^]]*\]", "", name).replace("(anonymous namespace)", "(anon)")
    previous = None
    while previous != key:  # innermost template / argument lists first
        previous = key
        key = re.sub(r"<[^<>]*>", "", key)
        key = re.sub(r"\((?!anon\))[^()]*\)", "", key)
    key = re.sub(r"::\{lambda#\d+\}$|::\{lambda\}.*$", "", key)
    key = re.sub(r"( const)+$", "", key)
    return key.split(" ")[-1] if " " in key else key


def module_of(name):
    key = key_of(name)
    for module, pattern in MODULES:
        if re.search(pattern, key):
            return module
    return OTHER


HARNESS = MODULES[1][0]
STACK = "stack reserve (linker script)"
UNATTRIBUTED = "unattributed (alignment, padding)"


def breakdown(elf, nm_tool, size_tool, map_path=None):
    """(flash by module, RAM by module, symbols by module, flash total, RAM total)."""
    secs = sections(size_tool, elf)
    nm = run([nm_tool, "-C", "-S", "--size-sort", elf])
    ram_lo = min((a for s, (n, a) in secs.items() if s in RAM_SECTIONS + (".stack",)),
                 default=0x20000000)
    entries = []
    for line in nm.splitlines():
        parts = line.split(maxsplit=3)
        if len(parts) == 4 and int(parts[1], 16) > 0:
            entries.append((int(parts[0], 16), int(parts[1], 16), parts[2], parts[3]))
    # Aliases and overlapping symbols (libgcc's __aeabi_frsub / fsub / fadd share their code)
    # count once: each byte goes to the first symbol, by address, that covers it.
    entries.sort(key=lambda e: (e[0], -e[1]))
    flash, ram, symbols, covered_to = {}, {}, {}, 0
    for addr, size, kind, name in entries:
        new_bytes = max(0, addr + size - max(addr, covered_to))
        covered_to = max(covered_to, addr + size)
        if new_bytes == 0:
            continue
        module = module_of(name)
        in_ram = addr >= ram_lo
        target = ram if in_ram else flash
        target[module] = target.get(module, 0) + new_bytes
        if kind in "dD":  # initialised data: its image is in flash too
            flash[module] = flash.get(module, 0) + new_bytes
        symbols.setdefault(module, []).append((new_bytes, "RAM" if in_ram else "flash", name))
    flash_total = sum(secs.get(s, (0, 0))[0] for s in FLASH_SECTIONS)
    ram_total = sum(secs.get(s, (0, 0))[0] for s in RAM_SECTIONS + (".stack",))
    ram[STACK] = secs.get(".stack", (0, 0))[0]
    strings = string_bytes(map_path or re.sub(r"\.elf$", "", elf) + ".map")
    if strings:
        flash[STRINGS] = strings
    flash[UNATTRIBUTED] = flash_total - sum(flash.values())
    ram[UNATTRIBUTED] = ram_total - sum(ram.values())
    return flash, ram, symbols, flash_total, ram_total


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--nm-tool", default="arm-none-eabi-nm")
    ap.add_argument("--size-tool", default="arm-none-eabi-size")
    ap.add_argument("--map", help="the link map (default: IMAGE.map next to the ELF)")
    ap.add_argument("--markdown", action="store_true", help="a markdown table")
    ap.add_argument("--symbols", metavar="MODULE", help="list one module's symbols (substring)")
    args = ap.parse_args()
    try:
        flash, ram, symbols, flash_total, ram_total = breakdown(args.elf, args.nm_tool,
                                                                args.size_tool, args.map)
    except (OSError, subprocess.CalledProcessError) as e:
        sys.exit(f"size_by_module: cannot read {args.elf}: {e}")
    if args.symbols:
        for module, syms in symbols.items():
            if args.symbols in module:
                for size, where, name in sorted(syms, reverse=True):
                    print(f"{size:6d} {where:5s} {name}")
        return
    order = [m for m, _ in MODULES] + [OTHER, STRINGS, UNATTRIBUTED, STACK]
    rows = [(m, flash.get(m, 0), ram.get(m, 0)) for m in order if flash.get(m) or ram.get(m)]
    fw_flash = flash_total - flash.get(HARNESS, 0)
    fw_ram = ram_total - ram.get(HARNESS, 0)
    if args.markdown:
        print("| module | flash B | RAM B |")
        print("|---|---:|---:|")
        for m, f, r in rows:
            print(f"| {m} | {f} | {r} |")
        print(f"| **image total** | **{flash_total}** | **{ram_total}** |")
        print(f"| **firmware share** (total - replay harness) | **{fw_flash}** | **{fw_ram}** |")
    else:
        for m, f, r in rows:
            print(f"{m:56s} {f:7d} {r:7d}")
        print(f"{'image total':56s} {flash_total:7d} {ram_total:7d}")
        print(f"{'firmware share (total - replay harness)':56s} {fw_flash:7d} {fw_ram:7d}")


if __name__ == "__main__":
    main()
