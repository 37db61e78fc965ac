"""Reading dct-sil's trace.csv in the Python SIL tests (columns: docs/sil.md)."""


def first_phase_tick(trace_csv, holds):
    """The first tick (ms) at which the plant's view of TCU_STATUS.Phase (tcu_phase_enum)
    satisfies holds(phase), or None."""
    with open(trace_csv, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        t, ph = header.index("time_s"), header.index("tcu_phase_enum")
        for line in f:
            cells = line.split(",")
            if holds(int(cells[ph])):
                return round(float(cells[t]) * 1000)
    return None
