#!/usr/bin/python3
"""campaign_outputs' pass rate by parameter (docs/campaign.md, "Outputs") on synthetic rows:
the ranges are quartiles of the launches' values that never split equal values, a parameter
with few values gets one range per value, the rates are those of the launches inside, and the
most sensitive parameter per target is the one whose ranges' rates differ most."""
import json
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "sil",
                                "campaign"))
import campaign_outputs  # noqa: E402


def row(index, grade, mass, jerk_pass, work_pass):
    return {"index": index, "id": f"s{index}", "nominal": False, "status": "ok",
            "params": {"road.grade_percent": grade, "plant.vehicle.mass_kg": mass,
                       "name": "text values are not binned"},
            "targets": {"jerk": {"pass": jerk_pass}, "work": {"pass": work_pass}}}


class ByParameter(unittest.TestCase):
    def setUp(self):
        # Jerk fails on every launch above 5 % grade; work fails on the heavy car only.
        self.rows = [row(i, grade=float(i), mass=1400.0 if i % 2 else 1800.0,
                         jerk_pass=i <= 5, work_pass=i % 2 == 1) for i in range(16)]

    def test_quartiles_of_the_values(self):
        grade = campaign_outputs.by_parameter(self.rows, ["jerk", "work"])[1]
        self.assertEqual(grade["parameter"], "road.grade_percent")
        self.assertEqual([(b["min"], b["max"], b["launches"]) for b in grade["ranges"]],
                         [(0.0, 3.0, 4), (4.0, 7.0, 4), (8.0, 11.0, 4), (12.0, 15.0, 4)])
        self.assertEqual([b["pass_rate"]["jerk"] for b in grade["ranges"]], [1.0, 0.5, 0.0, 0.0])
        self.assertEqual(grade["spread"]["jerk"], 1.0)
        self.assertEqual(grade["spread"]["work"], 0.0)

    def test_few_values_one_range_each(self):
        mass = campaign_outputs.by_parameter(self.rows, ["jerk", "work"])[0]
        self.assertEqual(mass["parameter"], "plant.vehicle.mass_kg")
        self.assertEqual([(b["min"], b["max"], b["launches"]) for b in mass["ranges"]],
                         [(1400.0, 1400.0, 8), (1800.0, 1800.0, 8)])
        self.assertEqual([b["pass_rate"]["work"] for b in mass["ranges"]], [1.0, 0.0])

    def test_equal_values_stay_in_one_range(self):
        rows = [row(i, grade=g, mass=1500.0, jerk_pass=True, work_pass=True)
                for i, g in enumerate([1, 2, 2, 2, 2, 2, 3, 4, 5, 6])]
        ranges = campaign_outputs.by_parameter(rows, ["jerk"])[1]["ranges"]
        self.assertEqual(sum(b["launches"] for b in ranges), 10)
        self.assertEqual(sum(1 for b in ranges if b["min"] <= 2.0 <= b["max"]), 1)

    def test_most_sensitive_and_markdown(self):
        s = {"targets": [{"name": "jerk"}, {"name": "work"}],
             "by_parameter": campaign_outputs.by_parameter(self.rows, ["jerk", "work"])}
        self.assertEqual(campaign_outputs.most_sensitive(s, "jerk")["parameter"],
                         "road.grade_percent")
        self.assertEqual(campaign_outputs.most_sensitive(s, "work")["parameter"],
                         "plant.vehicle.mass_kg")
        md = "\n".join(campaign_outputs._by_parameter_markdown(s))
        self.assertIn("- jerk: most sensitive to `road.grade_percent` (100.0 % .. 0.0 %", md)
        self.assertIn("| `road.grade_percent` | 4 .. 7 | 4 | 50.0 % | 50.0 % |", md)
        self.assertIn("| `plant.vehicle.mass_kg` | 1400 | 8 | 37.5 % | 100.0 % |", md)
        json.dumps(s, allow_nan=False)  # summary.json takes it as it is


if __name__ == "__main__":
    unittest.main()
