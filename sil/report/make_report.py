#!/usr/bin/python3
"""The launch report: one-clutch versus two-clutch launches from SIL results.

Reads RESULTS/<scenario>/metrics.json and trace.csv (written by dct-sil), prints the
side-by-side table of the standard launch in the terminal, writes RESULTS/report.md (that
table, a table over every scenario pair, and what the two-clutch launch does and does not
improve, derived from the numbers) and PNG plots of the seed paper's figures 3 to 10 plus
jerk, both modes side by side.

Usage: /usr/bin/python3 sil/report/make_report.py RESULTS [--standard launch_50_flat]
"""

import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend choice)

RAD_S_TO_RPM = 60.0 / (2.0 * math.pi)
MODES = ("one", "two")
MODE_TITLE = {"one": "one-clutch launch", "two": "two-clutch launch"}
# A difference under this fraction of the larger value counts as "about the same".
SAME_FRACTION = 0.03


def load_run(folder):
    with open(os.path.join(folder, "metrics.json")) as f:
        metrics = json.load(f)
    columns = {}
    with open(os.path.join(folder, "trace.csv")) as f:
        reader = csv.reader(f)
        header = next(reader)
        for name in header:
            columns[name] = []
        for row in reader:
            for name, value in zip(header, row):
                columns[name].append(float(value))
    return metrics, columns


# ---------------------------------------------------------------------------------------
# The figures of the table: (label, unit, getter(metrics) -> value or None, lower_is_better)
# ---------------------------------------------------------------------------------------

def launch(m, key):
    return m["launch"].get(key)


def clutch(m, c, key):
    return m["launch"]["clutch%d" % c][key]


def scaled(value, factor):
    return None if value is None else value * factor


def max_clutch_work(m):
    return max(clutch(m, 1, "friction_work_J"), clutch(m, 2, "friction_work_J")) / 1000.0


ROWS = [
    ("time to 20 km/h", "s", lambda m: launch(m, "time_to_20_kmh_s"), True),
    ("time to 50 km/h", "s", lambda m: launch(m, "time_to_50_kmh_s"), True),
    ("slip time to lock-up (clutch 1)", "s", lambda m: launch(m, "slip_time_s"), True),
    ("engine flare (peak before lock-up - speed at the bite)", "rpm",
     lambda m: scaled(launch(m, "engine_flare_rad_s"), RAD_S_TO_RPM), True),
    ("peak engine speed before lock-up", "rpm",
     lambda m: launch(m, "peak_engine_speed_rad_s") * RAD_S_TO_RPM, True),
    ("lowest engine speed (stall margin)", "rpm",
     lambda m: launch(m, "min_engine_speed_rad_s") * RAD_S_TO_RPM, False),
    ("peak jerk", "m/s^3", lambda m: launch(m, "peak_jerk_m_s3"), True),
    ("RMS jerk (launch to lock-up + 0.5 s)", "m/s^3", lambda m: launch(m, "rms_jerk_m_s3"), True),
    ("jerk at lock-up", "m/s^3", lambda m: launch(m, "jerk_at_lockup_m_s3"), True),
    ("friction work clutch 1", "kJ", lambda m: clutch(m, 1, "friction_work_J") / 1000.0, True),
    ("friction work clutch 2", "kJ", lambda m: clutch(m, 2, "friction_work_J") / 1000.0, None),
    ("friction work, most loaded clutch", "kJ", max_clutch_work, True),
    ("friction work, both clutches", "kJ",
     lambda m: (clutch(m, 1, "friction_work_J") + clutch(m, 2, "friction_work_J")) / 1000.0,
     True),
    ("stick-slip transitions clutch 1", "-", lambda m: clutch(m, 1, "stick_slip_transitions"),
     True),
    ("stick-slip transitions clutch 2", "-", lambda m: clutch(m, 2, "stick_slip_transitions"),
     True),
    ("torsional vibration after lock-up (clutch 1 torque, RMS)", "Nm",
     lambda m: launch(m, "vibration_torque_rms_Nm"), True),
    ("vehicle acceleration ripple after lock-up (RMS)", "m/s^2",
     lambda m: launch(m, "vibration_accel_rms_m_s2"), True),
    ("pressure ripple clutch 1 (slip phase, RMS)", "kPa",
     lambda m: clutch(m, 1, "pressure_ripple_rms_Pa") / 1000.0, True),
    ("pressure ripple clutch 2 (slip phase, RMS)", "kPa",
     lambda m: clutch(m, 2, "pressure_ripple_rms_Pa") / 1000.0, None),
    ("most backward clutch 2 torque", "Nm", lambda m: clutch(m, 2, "min_torque_Nm"), None),
    ("vehicle speed at the end", "km/h", lambda m: launch(m, "final_vehicle_speed_m_s") * 3.6,
     False),
]


def fmt(value):
    if value is None:
        return "n/a"
    if isinstance(value, int) or (isinstance(value, float) and value.is_integer() and
                                   abs(value) >= 10):
        return "%d" % value
    if abs(value) >= 100:
        return "%.0f" % value
    if abs(value) >= 10:
        return "%.1f" % value
    return "%.3g" % value


def compare(one, two, lower_is_better):
    """'better', 'worse', 'same' or '' (no judgement) for the two-clutch value."""
    if lower_is_better is None:
        return ""
    if one is None and two is None:
        return ""
    if one is None:
        return "better" if lower_is_better else "worse"  # two-clutch reached it, one did not
    if two is None:
        return "worse" if lower_is_better else "better"
    scale = max(abs(one), abs(two))
    if scale == 0 or abs(two - one) <= SAME_FRACTION * scale:
        return "same"
    two_lower = two < one
    return "better" if two_lower == lower_is_better else "worse"


def side_by_side(one, two):
    rows = []
    for label, unit, get, lower in ROWS:
        a, b = get(one), get(two)
        rows.append((label, unit, a, b, compare(a, b, lower)))
    return rows


def print_table(title, rows):
    width = max(len(r[0]) for r in rows) + 2
    print("\n" + title)
    print("%-*s %-6s %12s %12s   %s" % (width, "figure", "unit", "one-clutch", "two-clutch",
                                         "two-clutch is"))
    print("-" * (width + 50))
    for label, unit, a, b, verdict in rows:
        print("%-*s %-6s %12s %12s   %s" % (width, label, unit, fmt(a), fmt(b), verdict))


def markdown_table(rows):
    lines = ["| figure | unit | one-clutch | two-clutch | two-clutch is |",
             "|---|---|---:|---:|---|"]
    for label, unit, a, b, verdict in rows:
        lines.append("| %s | %s | %s | %s | %s |" % (label, unit, fmt(a), fmt(b), verdict))
    return lines


def findings(rows):
    """Plain sentences on what the two-clutch launch improves and what it does not."""
    better = [r for r in rows if r[4] == "better"]
    worse = [r for r in rows if r[4] == "worse"]
    same = [r for r in rows if r[4] == "same"]

    def item(r):
        return "%s: %s -> %s %s" % (r[0], fmt(r[2]), fmt(r[3]), r[1])

    lines = []
    lines.append("**Improves** (%d figures):" % len(better))
    lines += ["- " + item(r) for r in better] or ["- nothing measured here"]
    lines.append("")
    lines.append("**Does not improve: worse** (%d figures):" % len(worse))
    lines += ["- " + item(r) for r in worse] or ["- none"]
    lines.append("")
    lines.append("**About the same** (within %d %%; %d figures):" % (SAME_FRACTION * 100,
                                                                     len(same)))
    lines += ["- " + item(r) for r in same] or ["- none"]
    return lines


def interpretation(rows, pairs):
    """A few sentences tying the numbers together (each states its numbers)."""
    r = {row[0]: row for row in rows}
    lines = ["**Reading the numbers:**", ""]
    total = r["friction work, both clutches"]
    most = r["friction work, most loaded clutch"]
    if total[2] and most[2] and total[3] is not None and most[3] is not None:
        lines.append(
            "- Clutch wear: the two-clutch launch spreads the heat over both clutches (most "
            "loaded clutch %+.0f %%) but dissipates %+.0f %% in total: clutch 2 slips "
            "against the slower 2nd-gear input shaft, so the torque it carries costs more slip "
            "power than on clutch 1." %
            (100 * (most[3] / most[2] - 1), 100 * (total[3] / total[2] - 1)))
    lock = r["slip time to lock-up (clutch 1)"]
    if lock[2] and lock[3]:
        lines.append("- Launch time: slip to lock-up %.2f s -> %.2f s; time to 20 km/h %s -> %s s."
                     % (lock[2], lock[3], fmt(r["time to 20 km/h"][2]),
                        fmt(r["time to 20 km/h"][3])))
    if "judder_50_flat" in pairs:
        one = load_run(pairs["judder_50_flat"]["one"])[0]
        two = load_run(pairs["judder_50_flat"]["two"])[0]
        lines.append(
            "- Judder-prone friction (negative mu-v slope, judder_50_flat): stick-slip "
            "transitions of clutch 1 %d (one-clutch) vs %d (two-clutch), clutch 2 %d vs %d; "
            "torsional vibration after lock-up %s vs %s Nm RMS; peak jerk %s vs %s m/s^3." %
            (clutch(one, 1, "stick_slip_transitions"), clutch(two, 1, "stick_slip_transitions"),
             clutch(one, 2, "stick_slip_transitions"), clutch(two, 2, "stick_slip_transitions"),
             fmt(launch(one, "vibration_torque_rms_Nm")),
             fmt(launch(two, "vibration_torque_rms_Nm")),
             fmt(launch(one, "peak_jerk_m_s3")), fmt(launch(two, "peak_jerk_m_s3"))))
    return lines


# ---------------------------------------------------------------------------------------
# Plots: the paper's figures 3..10 for both modes side by side, plus jerk
# ---------------------------------------------------------------------------------------

def plot_pair(path, title, runs, series, ylabel, right=None):
    """right: optional (column, label, scale, ylabel) on a second y axis."""
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    right_axes = []
    for ax, mode in zip(axes, MODES):
        cols = runs[mode][1]
        t = cols["time_s"]
        for column, label, scale in series:
            ax.plot(t, [v * scale for v in cols[column]], label=label, linewidth=1.2)
        handles, labels = ax.get_legend_handles_labels()
        if right is not None:
            column, label, scale, right_label = right
            ax2 = ax.twinx()
            line = ax2.plot(t, [v * scale for v in cols[column]], "k--", label=label,
                            linewidth=1.2)
            ax2.set_ylabel(right_label)
            right_axes.append(ax2)
            handles += line
            labels.append(label)
        ax.set_title(MODE_TITLE[mode])
        ax.set_xlabel("time (s)")
        ax.grid(True, alpha=0.3)
        ax.legend(handles, labels, loc="upper left", fontsize=8)
    if len(right_axes) == 2:
        top = max(a.get_ylim()[1] for a in right_axes)
        for a in right_axes:
            a.set_ylim(0, top)
    axes[0].set_ylabel(ylabel)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_figures(out_dir, runs, standard):
    pa_to_bar = 1e-5
    figures = [
        ("fig03_04_clutch1_pressure.png",
         "Figures 3 and 4: clutch 1 pressure (%s)" % standard,
         [("clutch1_pressure_Pa", "clutch 1 pressure", pa_to_bar)], "pressure (bar)"),
        ("fig05_06_clutch2_pressure.png",
         "Figures 5 and 6: clutch 2 pressure (%s)" % standard,
         [("clutch2_pressure_Pa", "clutch 2 pressure", pa_to_bar)], "pressure (bar)"),
        ("fig07_08_engine_vehicle_speed.png",
         "Figures 7 and 8: engine and vehicle speed (%s)" % standard,
         [("engine_speed_rad_s", "engine speed", 1.0),
          ("drum_speed_rad_s", "clutch drum", 1.0),
          ("hub1_speed_rad_s", "clutch 1 hub (input shaft 1)", 1.0),
          ("hub2_speed_rad_s", "clutch 2 hub (input shaft 2)", 1.0)], "speed (rad/s)"),
        ("fig09_10_clutch_torque.png",
         "Figures 9 and 10: clutch torques (%s)" % standard,
         [("clutch1_torque_Nm", "clutch 1 torque", 1.0),
          ("clutch2_torque_Nm", "clutch 2 torque", 1.0),
          ("engine_torque_Nm", "engine torque", 1.0)], "torque (Nm)"),
        ("jerk.png", "Vehicle jerk (%s)" % standard,
         [("jerk_m_s3", "jerk", 1.0)], "jerk (m/s^3)"),
        ("vehicle_speed.png", "Vehicle speed (%s)" % standard,
         [("vehicle_speed_m_s", "vehicle speed", 3.6)], "speed (km/h)"),
        ("solenoid_currents.png", "Solenoid current commands (%s)" % standard,
         [("solenoid1_current_A", "solenoid 1", 1.0),
          ("solenoid2_current_A", "solenoid 2", 1.0)], "current (A)"),
    ]
    written = []
    for name, title, series, ylabel in figures:
        right = (("vehicle_speed_m_s", "vehicle speed", 3.6, "vehicle speed (km/h)")
                 if name.startswith("fig07") else None)
        plot_pair(os.path.join(out_dir, name), title, runs, series, ylabel, right)
        written.append(name)
    return written


# ---------------------------------------------------------------------------------------

def find_pairs(results):
    pairs = {}
    for name in sorted(os.listdir(results)):
        folder = os.path.join(results, name)
        if not os.path.isfile(os.path.join(folder, "metrics.json")):
            continue
        for mode in MODES:
            suffix = "_" + mode
            if name.endswith(suffix):
                pairs.setdefault(name[: -len(suffix)], {})[mode] = folder
    return {k: v for k, v in pairs.items() if len(v) == 2}


def run_health(metrics):
    """Problems that make a run's figures untrustworthy, as text."""
    problems = []
    lk = metrics.get("run", {}).get("lockstep", {})
    if lk.get("resends", 0):
        problems.append("%d lockstep resends" % lk["resends"])
    if metrics["launch"].get("tcu_fault_seen"):
        problems.append("TCU fault latched at %.3f s" % metrics["launch"]["first_fault_s"])
    if metrics["launch"].get("lockup_s") is None:
        problems.append("clutch 1 never locked")
    return problems


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", help="folder with one sub-folder per dct-sil run")
    parser.add_argument("--standard", default="launch_50_flat",
                        help="scenario pair shown side by side and plotted")
    args = parser.parse_args()

    pairs = find_pairs(args.results)
    if args.standard not in pairs:
        sys.exit("make_report: %s has no complete %s_one / %s_two pair (found: %s)" %
                 (args.results, args.standard, args.standard, ", ".join(pairs) or "none"))
    runs = {mode: load_run(pairs[args.standard][mode]) for mode in MODES}
    rows = side_by_side(runs["one"][0], runs["two"][0])
    print_table("Standard launch %s: one-clutch vs two-clutch" % args.standard, rows)

    md = ["# Launch report: one-clutch versus two-clutch launch", ""]
    sil = runs["one"][0].get("sil", {})
    md.append("Generated by `sil/demo` from lockstep SIL runs (firmware `%s` arithmetic, bus `%s`): "
              "the TCU firmware and the plant ran as two processes that exchanged only CAN "
              "frames. Figures are defined in docs/sil.md (\"Metrics\")." %
              (sil.get("arithmetic", "?"), sil.get("bus", "?")))
    md.append("")
    md.append("## Standard launch: %s" % args.standard)
    md.append("")
    md += markdown_table(rows)
    md.append("")
    md.append("## What the two-clutch launch improves, and what it does not")
    md.append("")
    md.append("Judged from the table above (lower is better except the stall margin and the "
              "final speed; clutch 2 figures alone are not judged, since the one-clutch launch "
              "does not use clutch 2 by design):")
    md.append("")
    md += findings(rows)
    md.append("")
    md += interpretation(rows, pairs)
    md.append("")
    health = {m: run_health(runs[m][0]) for m in MODES}
    if any(health.values()):
        md.append("**Caveats of these runs:** " + "; ".join(
            "%s: %s" % (MODE_TITLE[m], ", ".join(p)) for m, p in health.items() if p) + ".")
        md.append("")

    md.append("## Every scenario pair")
    md.append("")
    keys = ["time to 20 km/h", "slip time to lock-up (clutch 1)",
            "engine flare (peak before lock-up - speed at the bite)", "peak jerk", "jerk at lock-up",
            "friction work, most loaded clutch", "stick-slip transitions clutch 1",
            "torsional vibration after lock-up (clutch 1 torque, RMS)"]
    units = {r[0]: r[1] for r in ROWS}
    md.append("| scenario | " + " | ".join("%s (%s) one / two" % (k, units[k]) for k in keys) +
              " |")
    md.append("|---|" + "---|" * len(keys))
    for name in sorted(pairs):
        one = load_run(pairs[name]["one"])[0] if name != args.standard else runs["one"][0]
        two = load_run(pairs[name]["two"])[0] if name != args.standard else runs["two"][0]
        table = {r[0]: r for r in side_by_side(one, two)}
        cells = ["%s / %s" % (fmt(table[k][2]), fmt(table[k][3])) for k in keys]
        md.append("| %s | %s |" % (name, " | ".join(cells)))
    md.append("")

    md.append("## Plots (paper's figures 3 to 10, plus jerk)")
    md.append("")
    for name in plot_figures(args.results, runs, args.standard):
        md.append("![%s](%s)" % (name, name))
        md.append("")
    with open(os.path.join(args.results, "report.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n" + "\n".join(findings(rows)))
    print("\nwrote %s" % os.path.join(args.results, "report.md"))


if __name__ == "__main__":
    main()
