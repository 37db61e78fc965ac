#!/usr/bin/python3
"""Post-link budget check for a firmware image (run by CMake after every link).

Prints arm-none-eabi-size's figures, the worst-case stack depth from GCC's call-graph
files (-fcallgraph-info=su, one .ci per object), and fails (exit 1) when flash, RAM or the
stack reservation is exceeded. Writes the figures as JSON for tests/mcu and docs/porting.md.

  flash = every allocated section loaded into FLASH (.isr_vector .text .ARM.* *_array .data)
  ram   = .data + .bss + .stack (the stack is reserved in the linker script); with --nm-tool
          the report lists RAM by symbol (where it goes: the firmware's Application object
          versus the image's harness buffers)
  firmware share = flash and RAM without the replay harness's symbols (size_by_module.py:
          the test equipment that feeds a recorded run and compares it), checked against
          --firmware-flash-budget / --firmware-ram-budget when given (the replay image)
  stack = the deepest call chain from the roots (Reset_Handler and the other handlers):
          sum of static frames along it; a call out of the compiled objects (libgcc, newlib)
          costs EXTERNAL_CALL_BYTES, an indirect call fails the check (cannot be bounded),
          except Reset_Handler's calls through .init_array (the static constructors).
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import size_by_module  # noqa: E402  (same folder)

EXTERNAL_CALL_BYTES = 64  # assumed, because libgcc soft-float and newlib mem* use < 64 B


def section_sizes(size_tool, elf):
    out = subprocess.run([size_tool, "-A", "-d", elf], check=True, capture_output=True,
                         text=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1].isdigit() and parts[0].startswith("."):
            sizes[parts[0]] = int(parts[1])
    return sizes


def ram_symbols(nm_tool, elf):
    """Where RAM goes: every .data / .bss object, largest first (demangled name, bytes)."""
    out = subprocess.run([nm_tool, "-C", "-S", "--size-sort", elf], check=True,
                         capture_output=True, text=True).stdout
    symbols = []
    for line in out.splitlines():
        parts = line.split(maxsplit=3)
        if len(parts) == 4 and parts[2] in "bBdD":
            symbols.append({"name": parts[3], "bytes": int(parts[1], 16)})
    return sorted(symbols, key=lambda x: (-x["bytes"], x["name"]))


def parse_callgraph(ci_files):
    frames, edges, dynamic = {}, {}, set()
    node_re = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
    edge_re = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
    for path in ci_files:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = node_re.search(line)
                if m:
                    title, label = m.groups()
                    b = re.search(r"\\n(\d+) bytes \((static|dynamic[^)]*)\)", label)
                    if b:
                        frames[title] = max(frames.get(title, 0), int(b.group(1)))
                        if b.group(2) != "static" and "bounded" not in b.group(2):
                            dynamic.add(title)
                    continue
                m = edge_re.search(line)
                if m:
                    edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, edges, dynamic


def worst_stack(frames, edges, roots):
    memo, problems = {}, []

    def depth(fn, stack):
        if fn in memo:
            return memo[fn]
        if fn in stack:
            problems.append("recursion through " + fn)
            return 0, [fn]
        if fn == "__indirect_call":
            if stack[-1] == "Reset_Handler":  # the static constructors in .init_array
                ctors = [c for c in frames if "_GLOBAL__sub_I" in c]
                return max((depth(c, stack) for c in ctors), default=(0, [fn]))
            problems.append("indirect call from " + stack[-1])
            return 0, [fn]
        if fn not in frames:
            return EXTERNAL_CALL_BYTES, [fn + " (external)"]
        best, best_path = 0, []
        for callee in sorted(edges.get(fn, ())):
            d, p = depth(callee, stack + [fn])
            if d > best:
                best, best_path = d, p
        memo[fn] = (frames[fn] + best, [fn] + best_path)
        return memo[fn]

    worst, path = 0, []
    for root in roots:
        if root in frames:
            d, p = depth(root, [])
            if d > worst:
                worst, path = d, p
    return worst, path, problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--size-tool", required=True)
    ap.add_argument("--ci-dir", required=True, action="append",
                    help="directory searched for *.ci files (repeatable)")
    ap.add_argument("--flash-budget", type=int, required=True, help="bytes")
    ap.add_argument("--ram-budget", type=int, required=True, help="bytes")
    ap.add_argument("--report", required=True, help="JSON output")
    ap.add_argument("--nm-tool", help="arm-none-eabi-nm: adds RAM by symbol to the report")
    ap.add_argument("--firmware-flash-budget", type=int,
                    help="bytes, for the image without its replay harness (needs --nm-tool)")
    ap.add_argument("--firmware-ram-budget", type=int,
                    help="bytes, for the image without its replay harness (needs --nm-tool)")
    args = ap.parse_args()

    print(subprocess.run([args.size_tool, args.elf], check=True, capture_output=True,
                         text=True).stdout, end="")
    s = section_sizes(args.size_tool, args.elf)
    flash_sections = [k for k in s if k in (".isr_vector", ".text", ".ARM.extab", ".ARM.exidx",
                                            ".preinit_array", ".init_array", ".fini_array",
                                            ".data")]
    flash = sum(s[k] for k in flash_sections)
    stack_reserved = s.get(".stack", 0)
    ram = s.get(".data", 0) + s.get(".bss", 0) + stack_reserved

    ci_files = sorted(f for d in args.ci_dir for f in glob.glob(d + "/**/*.ci", recursive=True))
    frames, edges, dynamic = parse_callgraph(ci_files)
    roots = [f for f in frames if f.endswith("_Handler")]  # Reset_Handler calls the image
    stack, path, problems = worst_stack(frames, edges, roots)
    problems += ["dynamic stack frame in " + f for f in sorted(dynamic)]

    report = {"elf": args.elf, "flash_bytes": flash, "ram_bytes": ram,
              "data_bytes": s.get(".data", 0), "bss_bytes": s.get(".bss", 0),
              "stack_reserved_bytes": stack_reserved, "stack_worst_bytes": stack,
              "stack_worst_path": path, "flash_budget_bytes": args.flash_budget,
              "ram_budget_bytes": args.ram_budget, "callgraph_files": len(ci_files)}
    if args.nm_tool:
        report["ram_symbols"] = ram_symbols(args.nm_tool, args.elf)
    fw_flash = fw_ram = None
    if args.firmware_flash_budget or args.firmware_ram_budget:
        if not args.nm_tool:
            sys.exit("check_budgets: --firmware-*-budget needs --nm-tool")
        by_flash, by_ram, _, _, _ = size_by_module.breakdown(args.elf, args.nm_tool,
                                                             args.size_tool)
        fw_flash = flash - by_flash.get(size_by_module.HARNESS, 0)
        fw_ram = ram - by_ram.get(size_by_module.HARNESS, 0)
        report.update({"firmware_flash_bytes": fw_flash, "firmware_ram_bytes": fw_ram,
                       "firmware_flash_budget_bytes": args.firmware_flash_budget,
                       "firmware_ram_budget_bytes": args.firmware_ram_budget,
                       "modules_flash_bytes": by_flash, "modules_ram_bytes": by_ram})
    with open(args.report, "w", encoding="utf-8") as f:
        json.dump(report, f, indent=2)

    name = args.elf.rsplit("/", 1)[-1]
    print(f"{name}: flash {flash} B of {args.flash_budget}, RAM {ram} B of {args.ram_budget} "
          f"(stack reserve {stack_reserved}), worst stack {stack} B via {' > '.join(path[:8])}")
    if args.nm_tool:
        top = ", ".join(f"{x['name']} {x['bytes']}" for x in report["ram_symbols"][:5])
        print(f"{name}: RAM by symbol (largest 5 of {len(report['ram_symbols'])}): {top}; "
              f"stack reserve {stack_reserved} for a worst {stack}")
    if fw_flash is not None:
        print(f"{name}: firmware share (without the replay harness) flash {fw_flash} B of "
              f"{args.firmware_flash_budget}, RAM {fw_ram} B of {args.firmware_ram_budget}")
    errors = []
    if args.firmware_flash_budget and fw_flash > args.firmware_flash_budget:
        errors.append(f"firmware flash {fw_flash} B exceeds the budget of "
                      f"{args.firmware_flash_budget} B")
    if args.firmware_ram_budget and fw_ram > args.firmware_ram_budget:
        errors.append(f"firmware RAM {fw_ram} B exceeds the budget of "
                      f"{args.firmware_ram_budget} B")
    if flash > args.flash_budget:
        errors.append(f"flash {flash} B exceeds the budget of {args.flash_budget} B")
    if ram > args.ram_budget:
        errors.append(f"RAM {ram} B exceeds the budget of {args.ram_budget} B")
    if stack > stack_reserved:
        errors.append(f"worst stack {stack} B exceeds the reserved {stack_reserved} B")
    if not ci_files:
        errors.append("no call-graph files (.ci) found under " + ", ".join(args.ci_dir))
    errors += problems
    for e in errors:
        print(f"{name}: BUDGET EXCEEDED: {e}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
