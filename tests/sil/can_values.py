"""The catalogue's value tables for the Python tests: docs/can-values.json, which dct-dbc
--values-json generates with the DBC (tests/can/dbc_test.cpp keeps it current), not copies."""

import json
import os

with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs",
                       "can-values.json"), encoding="utf-8") as _values:
    CAN_VALUES = json.load(_values)
PHASE = CAN_VALUES["TCU_STATUS"]["Phase"]
DIAGNOSTIC = CAN_VALUES["TCU_STATUS"]["DiagnosticCode"]
LAUNCH_PHASES = (PHASE["FILL"], PHASE["SLIP"], PHASE["SYNC"], PHASE["LOCKED"])
