"""The campaign's outputs: launches.jsonl (one row per launch), summary.json and summary.md
(pass rate per target, pass rate per target by each varied parameter's range, worst cases with
the command that reruns each alone) and PNG plots.
Everything written here depends only on the rows, so it is bit-identical between runs and
worker counts; timings go to run.json (see dct-campaign).
"""

import json
import math
import os
import shlex

WORST_PER_TARGET = 3
BINS_PER_PARAMETER = 4  # quartiles of the launches' values; fewer distinct values: one bin each


def evaluate(rows, targets):
    """Adds row["targets"] = {name: {"pass": bool, "value", "bound"...}} and row["pass"]."""
    nominal = {r["scenario"]: r for r in rows if r["nominal"]}
    for r in rows:
        verdicts = {}
        for t in targets:
            verdicts[t["name"]] = _judge(t, r, nominal.get(r["scenario"]))
        r["targets"] = verdicts
        r["pass"] = r["status"] == "ok" and all(v["pass"] for v in verdicts.values())


def _judge(t, row, nominal):
    if row["status"] != "ok":
        return {"pass": False, "value": None, "margin": -math.inf, "why": "launch failed"}
    value = row["metrics"].get(t["metric"])
    if not isinstance(value, (int, float)):
        return {"pass": False, "value": value, "margin": -math.inf,
                "why": f"{t['metric']} is {json.dumps(value)}"}
    value = float(value)
    margins = []
    if "min" in t:
        margins.append((value - t["min"]) / max(abs(t["min"]), 1.0))
    if "max" in t:
        margins.append((t["max"] - value) / max(abs(t["max"]), 1.0))
    out = {"value": value}
    if "within_nominal" in t:
        ref = nominal["metrics"].get(t["metric"]) if nominal and nominal["status"] == "ok" else None
        if not isinstance(ref, (int, float)) or ref == 0:
            return {"pass": False, "value": value, "margin": -math.inf,
                    "why": "no nominal value to compare with"}
        out["nominal"] = float(ref)
        rel = value / ref - 1.0
        out["relative_to_nominal"] = rel
        margins.append(t["within_nominal"] - abs(rel))
    out["margin"] = min(margins)
    out["pass"] = out["margin"] >= 0.0
    return out


def write_rows(path, rows):
    with open(path, "w") as f:
        for r in rows:
            f.write(json.dumps(_jsonable(r), allow_nan=False) + "\n")


def _jsonable(v):
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_jsonable(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def rerun_command(dct_sil, row):
    """Reruns one launch alone, from the campaign's output folder (paths relative to it, so
    the summary does not depend on where the campaign was written)."""
    scenario = os.path.join("scenarios", row["id"] + ".toml")
    rerun = os.path.join("rerun", row["id"])
    return shlex.join([dct_sil, "--inproc", "--scenario", scenario, "--out", rerun])


def summarise(campaign, rows, dct_sil):
    varied = [r for r in rows if not r["nominal"]]
    n = len(varied)
    summary = {"campaign": campaign.name, "description": campaign.description,
               "launches": n, "nominal_launches": len(rows) - n,
               "failed_launches": sum(r["status"] != "ok" for r in varied),
               "all_targets_pass_rate": _rate(sum(r["pass"] for r in varied), n),
               "targets": [], "failed": []}
    for t in campaign.targets:
        name = t["name"]
        passed = sum(r["targets"][name]["pass"] for r in varied)
        ranked = sorted(varied, key=lambda r: (r["targets"][name]["margin"], r["index"]))
        worst = [{"id": r["id"], "value": r["targets"][name].get("value"),
                  "why": r["targets"][name].get("why", ""),
                  "pass": r["targets"][name]["pass"],
                  "params": r["params"], "rerun": rerun_command(dct_sil, r)}
                 for r in ranked[:WORST_PER_TARGET]]
        bound = {k: t[k] for k in ("min", "max", "within_nominal") if k in t}
        summary["targets"].append({"name": name, "metric": t["metric"], **bound,
                                   "description": t.get("description", ""),
                                   "passed": passed, "pass_rate": _rate(passed, n),
                                   "worst": worst})
    summary["by_parameter"] = by_parameter(varied, [t["name"] for t in campaign.targets])
    for r in rows:
        if r["status"] != "ok":
            summary["failed"].append({"id": r["id"], "reason": r["reason"],
                                      "rerun": rerun_command(dct_sil, r)})
    return summary


def _bins(values):
    """Ranges that split the sorted values into BINS_PER_PARAMETER groups of (nearly) equal
    size, never splitting equal values; one bin per value when there are few distinct ones."""
    distinct = sorted(set(values))
    if len(distinct) <= BINS_PER_PARAMETER:
        return [(v, v) for v in distinct]
    ordered = sorted(values)
    bins, start = [], 0
    for k in range(1, BINS_PER_PARAMETER + 1):
        end = max(start + 1, round(k * len(ordered) / BINS_PER_PARAMETER))
        while end < len(ordered) and ordered[end] == ordered[end - 1]:
            end += 1  # equal values stay in one bin
        if start < len(ordered):
            bins.append((ordered[start], ordered[min(end, len(ordered)) - 1]))
        start = end
    return bins


def by_parameter(varied, target_names):
    """Which variation a target fails on: for each numeric parameter the launches varied, the
    pass rate of every target in each range of that parameter (quartiles of its values), and
    the spread (highest minus lowest rate) that ranks the parameters per target."""
    names = sorted({k for r in varied for k, v in r["params"].items()
                    if isinstance(v, (int, float)) and not isinstance(v, bool)})
    out = []
    for name in names:
        rows = [r for r in varied if isinstance(r["params"].get(name), (int, float))]
        ranges = []
        for lo, hi in _bins([float(r["params"][name]) for r in rows]):
            inside = [r for r in rows if lo <= float(r["params"][name]) <= hi]
            rates = {t: _rate(sum(r["targets"][t]["pass"] for r in inside), len(inside))
                     for t in target_names}
            ranges.append({"min": lo, "max": hi, "launches": len(inside), "pass_rate": rates})
        spread = {}
        for t in target_names:
            seen = [b["pass_rate"][t] for b in ranges if b["pass_rate"][t] is not None]
            spread[t] = max(seen) - min(seen) if seen else None
        out.append({"parameter": name, "ranges": ranges, "spread": spread})
    return out


def most_sensitive(s, target):
    """The parameter whose ranges' pass rates of `target` differ most, or None."""
    ranked = [p for p in s.get("by_parameter", []) if p["spread"].get(target) is not None]
    if not ranked:
        return None
    return max(ranked, key=lambda p: p["spread"][target])  # ties: the first by name


def _rate(k, n):
    return k / n if n else None


def _fmt(v):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def summary_markdown(s):
    lines = [f"# Campaign {s['campaign']}", ""]
    if s["description"]:
        lines += [s["description"], ""]
    rate = s["all_targets_pass_rate"]
    lines += [f"{s['launches']} launches (plus {s['nominal_launches']} nominal), "
              f"{s['failed_launches']} failed to run; all targets met in "
              f"{_pct(rate)} of the launches.", "",
              "| target | metric | bound | met | pass rate |", "|---|---|---|---|---|"]
    for t in s["targets"]:
        lines.append(f"| {t['name']} | `{t['metric']}` | {_bound(t)} | {t['passed']} / "
                     f"{s['launches']} | {_pct(t['pass_rate'])} |")
    lines += _by_parameter_markdown(s)
    lines += ["", "## Worst cases", "",
              "Each with the command that reruns it alone, from this folder.", ""]
    for t in s["targets"]:
        lines.append(f"### {t['name']}" + (f": {t['description']}" if t["description"] else ""))
        lines.append("")
        for w in t["worst"]:
            verdict = "met" if w["pass"] else "NOT met"
            lines.append(f"- `{w['id']}`: {_fmt(w['value'])} ({verdict}{', ' + w['why'] if w['why'] else ''})")
            lines.append(f"  `{w['rerun']}`")
        lines.append("")
    if s["failed"]:
        lines += ["## Launches that failed to run", ""]
        for f in s["failed"]:
            lines.append(f"- `{f['id']}`: {f['reason']}; rerun: `{f['rerun']}`")
        lines.append("")
    return "\n".join(lines)


def _by_parameter_markdown(s):
    params = s.get("by_parameter", [])
    if not params:
        return []
    names = [t["name"] for t in s["targets"]]
    lines = ["", "## Pass rate by parameter", "",
             "Each varied parameter's launches in four ranges of equal count (quartiles of its "
             "values); the rate of every target in each. A target's rate that changes much "
             "across a parameter's ranges says which variation it fails on.", ""]
    for t in names:
        p = most_sensitive(s, t)
        if p is not None and p["spread"][t] > 0:
            rates = [b["pass_rate"][t] for b in p["ranges"] if b["pass_rate"][t] is not None]
            lines.append(f"- {t}: most sensitive to `{p['parameter']}` "
                         f"({_pct(max(rates))} .. {_pct(min(rates))} across its ranges)")
    lines += ["", "| parameter | range | launches | " + " | ".join(names) + " |",
              "|---|---|---|" + "---|" * len(names)]
    for p in params:
        for b in p["ranges"]:
            span = _fmt(b["min"]) if b["min"] == b["max"] else f"{_fmt(b['min'])} .. {_fmt(b['max'])}"
            cells = " | ".join(_pct(b["pass_rate"][t]) for t in names)
            lines.append(f"| `{p['parameter']}` | {span} | {b['launches']} | {cells} |")
    return lines


def _pct(rate):
    return "-" if rate is None else f"{100.0 * rate:.1f} %"


def _bound(t):
    parts = []
    if "min" in t:
        parts.append(f">= {t['min']:g}")
    if "max" in t:
        parts.append(f"<= {t['max']:g}")
    if "within_nominal" in t:
        parts.append(f"within {100 * t['within_nominal']:g} % of nominal")
    return ", ".join(parts)


def write_plots(campaign, rows, plot_dir):
    """distribution_<target>.png, vs_parameters_<target>.png, convergence.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(plot_dir, exist_ok=True)
    varied = [r for r in rows if not r["nominal"] and r["status"] == "ok"]
    names = [p.name for p in campaign.parameters if p.kind != "value"]
    written = []
    for t in campaign.targets:
        values = [(r, r["metrics"].get(t["metric"])) for r in varied]
        values = [(r, float(v)) for r, v in values if isinstance(v, (int, float))]
        if not values:
            continue
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.hist([v for _, v in values], bins=30, color="tab:blue")
        for key in ("min", "max"):
            if key in t:
                ax.axvline(t[key], color="tab:red", linestyle="--", label=f"{key} {t[key]:g}")
        ax.set_xlabel(t["metric"])
        ax.set_ylabel("launches")
        ax.set_title(f"{campaign.name}: {t['name']}")
        if any(k in t for k in ("min", "max")):
            ax.legend()
        written.append(_save(fig, plot_dir, f"distribution_{t['name']}.png", plt))
        if names:
            cols = min(3, len(names))
            nrows = (len(names) + cols - 1) // cols
            fig, axes = plt.subplots(nrows, cols, figsize=(4.5 * cols, 3.2 * nrows),
                                     squeeze=False)
            for ax, name in zip(axes.flat, names):
                xs = [r["params"].get(name) for r, _ in values]
                ax.scatter(xs, [v for _, v in values], s=6,
                           c=["tab:green" if r["targets"][t["name"]]["pass"] else "tab:red"
                              for r, _ in values])
                ax.set_xlabel(name, fontsize=8)
                ax.set_ylabel(t["metric"], fontsize=8)
            for ax in list(axes.flat)[len(names):]:
                ax.set_visible(False)
            fig.suptitle(f"{campaign.name}: {t['name']} vs parameters (red: not met)")
            written.append(_save(fig, plot_dir, f"vs_parameters_{t['name']}.png", plt))
    if campaign.launches_per_vehicle > 1 and campaign.targets:
        fig, axes = plt.subplots(len(campaign.targets), 1, squeeze=False,
                                 figsize=(6, 2.8 * len(campaign.targets)))
        vehicles = {}
        for r in varied:
            vehicles.setdefault((r["scenario"], r["grid"], r["seed"], r["sample"]), []).append(r)
        for ax, t in zip(axes.flat, campaign.targets):
            for runs in list(vehicles.values())[:50]:
                pts = [(r["launch"], r["metrics"].get(t["metric"])) for r in runs]
                pts = [(x, y) for x, y in pts if isinstance(y, (int, float))]
                ax.plot([x + 1 for x, _ in pts], [y for _, y in pts], marker=".", linewidth=0.8)
            ax.set_xlabel("launch of the vehicle")
            ax.set_ylabel(t["metric"], fontsize=8)
        fig.suptitle(f"{campaign.name}: over successive launches")
        written.append(_save(fig, plot_dir, "convergence.png", plt))
    return written


def _save(fig, plot_dir, name, plt):
    fig.tight_layout()
    path = os.path.join(plot_dir, name)
    fig.savefig(path, dpi=90, metadata={"Software": None})
    plt.close(fig)
    return path
