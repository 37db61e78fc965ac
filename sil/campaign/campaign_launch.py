"""One launch of a campaign, run where a Dask worker runs it: write the scenario, run
`dct-sil --inproc` on it in a private temporary folder, read metrics.json and trace.csv, and
return one row. Self-contained (standard library only) because it is shipped to the workers by
value: a worker needs the project's binaries, not this source tree.

A launch that fails (non-zero exit, a signal, no metrics.json, a timeout) is a row with
status "failed" and its reason; it never raises, so the campaign goes on.
"""

import csv
import json
import math
import os
import shutil
import signal
import subprocess
import tempfile

# Fields of metrics.json that depend on the wall clock or on where the run was made: left out
# of the rows so that a campaign is bit-identical between runs and worker counts.
NON_DETERMINISTIC = ("run.wall_time_s", "run.realtime_factor", "scenario.source")
SKIPPED_SECTIONS = ("sil.", "comfort.jerk_filter.")  # how the run was made, not what it did
# The catalogue's value tables (generated with the DBC: dct-dbc --values-json), not copies.
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs",
                       "can-values.json"), encoding="utf-8") as _values:
    PHASE = json.load(_values)["TCU_STATUS"]["Phase"]
BRAKE_HELD_Nm = 1.0  # brake torque above which the car counts as held by the driver
STALL_MARGIN_rad_s = -5.0  # no stall: engine never below idle - 5 rad/s (docs/controller.md)


def flatten(value, prefix=""):
    """{"a": {"b": 1}} -> {"a.b": 1}; lists are kept whole."""
    out = {}
    for key in sorted(value):
        item = value[key]
        if isinstance(item, dict):
            out.update(flatten(item, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = item
    return out


def scalar_metrics(metrics):
    flat = flatten(metrics)
    keep = {}
    for key, value in flat.items():
        if key in NON_DETERMINISTIC or key.startswith(SKIPPED_SECTIONS):
            continue
        if isinstance(value, (bool, int, float, str)) or value is None:
            keep[key] = value
    return keep


def trace_figures(trace_path):
    """Safety figures the metrics do not hold: clutch torque while the driver holds the brake.

    brake_torque_Nm is the DRIVER's brake (the scenario's); the ESP's hill-hold
    (hill_hold_torque_Nm, docs/plant-model.md section 17) is not, and clutch torque into it
    is how the hold is handed over, so it is not counted."""
    against_brake = 0.0
    with open(trace_path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        col = {name: i for i, name in enumerate(header)}
        b, t1, t2 = col["brake_torque_Nm"], col["clutch1_torque_Nm"], col["clutch2_torque_Nm"]
        for row in reader:
            if float(row[b]) > BRAKE_HELD_Nm:
                against_brake = max(against_brake, abs(float(row[t1])) + abs(float(row[t2])))
    return {"torque_against_brake_Nm": against_brake}


def derived_figures(m):
    """Pass/fail inputs as plain numbers (1 = yes), so targets are simple bounds."""
    lockup = m.get("launch.lockup_s")
    idle = m.get("comfort.engine_idle_speed_rad_s")
    low = m.get("comfort.min_engine_speed_rad_s")
    phase = m.get("launch.max_tcu_phase")
    aborted = ((phase is not None and phase in (PHASE["ABORT"], PHASE["SAFE"])) or
               bool(m.get("tcu.board.fault_latched")))
    c1 = m.get("launch.clutch1.stick_slip_transitions")
    c1_break = m.get("launch.clutch1.breakaways_after_lockup")
    c2_locks = m.get("comfort.clutch2_slip_to_lock_transitions")
    stick_slip = (c1 is not None and c1 > 1) or bool(c1_break) or (c2_locks or 0) > 1
    margin = (low - idle) if low is not None and idle else None
    stalled = margin is None or margin < STALL_MARGIN_rad_s
    clean = lockup is not None and not aborted and not stick_slip and not stalled
    return {
        "locked": 1 if lockup is not None else 0,
        "aborted": 1 if aborted else 0,
        "stick_slip": 1 if stick_slip else 0,
        "engine_margin_above_idle_rad_s": margin,
        "clean_launch": 1 if clean else 0,
    }


def _reason(code, stderr):
    lines = [ln.strip() for ln in stderr.splitlines() if ln.strip()]
    last = lines[-1] if lines else ""
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        return f"dct-sil crashed ({name})" + (f": {last}" if last else "")
    return f"dct-sil exit {code}" + (f": {last}" if last else "")


def run_launch_after(spec, previous_row):
    """The next launch of a vehicle: starts from the TCU adaptation NV record its previous
    launch left (metrics tcu.board.adaptation.nv_hex), as a power cycle keeps it; blank NV
    when that launch failed."""
    record = (previous_row.get("metrics") or {}).get("tcu.board.adaptation.nv_hex") or ""
    return run_launch(dict(spec, adaptation_hex=record))


def run_launch(spec):
    """spec: dict with id, dct_sil, scenario_text, timeout_s, keep_dir (or None), optional
    adaptation_hex (the TCU's NV adaptation record to start from).
    Returns {"id", "status", "reason", "exit_code", "metrics"}."""
    row = {"id": spec["id"], "status": "failed", "reason": "", "exit_code": None, "metrics": {}}
    work = tempfile.mkdtemp(prefix="dct-campaign-")
    try:
        scenario = os.path.join(work, "scenario.toml")
        with open(scenario, "w") as f:
            f.write(spec["scenario_text"])
        out = os.path.join(work, "run")
        cmd = [spec["dct_sil"], "--inproc", "--quiet", "--scenario", scenario, "--out", out,
               "--timeout", str(spec["timeout_s"])]
        if spec.get("adaptation_hex"):  # the vehicle's previous launch left this NV record
            record = os.path.join(work, "adaptation.bin")
            with open(record, "wb") as f:
                f.write(bytes.fromhex(spec["adaptation_hex"]))
            cmd += ["--adaptation-in", record]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True,
                                  timeout=spec["timeout_s"] + 30)
        except subprocess.TimeoutExpired:
            row["reason"] = f"dct-sil did not end within {spec['timeout_s'] + 30} s"
            return row
        except OSError as e:
            row["reason"] = f"cannot run {spec['dct_sil']}: {e.strerror}"
            return row
        row["exit_code"] = proc.returncode
        metrics_path = os.path.join(out, "metrics.json")
        if proc.returncode != 0 or not os.path.exists(metrics_path):
            row["reason"] = _reason(proc.returncode, proc.stderr)
            if proc.returncode == 0:
                row["reason"] = "dct-sil wrote no metrics.json"
            return row
        with open(metrics_path) as f:
            metrics = scalar_metrics(json.load(f))
        derived = derived_figures(metrics)
        derived.update(trace_figures(os.path.join(out, "trace.csv")))
        for key, value in derived.items():
            metrics["derived." + key] = value
        bad = [k for k, v in metrics.items() if isinstance(v, float) and not math.isfinite(v)]
        row["metrics"] = metrics
        if bad:
            row["reason"] = "non-finite metric " + bad[0]
            return row
        row["status"] = "ok"
        return row
    except Exception as e:  # a broken run folder must not end the campaign
        row["reason"] = f"{type(e).__name__}: {e}"
        return row
    finally:
        if spec.get("keep_dir"):
            shutil.rmtree(spec["keep_dir"], ignore_errors=True)
            shutil.copytree(work, spec["keep_dir"])
        shutil.rmtree(work, ignore_errors=True)
