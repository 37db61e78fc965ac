// Scenario files: the documented format loads, and every kind of bad input is rejected with a
// message that names the field.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dct/sil/scenario.hpp"

namespace dct::sil {
namespace {

constexpr const char* kGood = R"(
[scenario]
name = "launch_50_flat_two"
duration_s = 4.0
launch_mode = "two_clutch"
[driver]
pedal = { time_s = [0.0, 0.5, 0.7], value = [0.0, 0.0, 0.5] }
brake_torque_Nm = { time_s = [0.0, 0.4, 0.5], value = [1500.0, 1500.0, 0.0] }
[road]
grade_percent = 10
[tcu]
calibration = "default"
[plant.hydraulics]
damper_enabled = false
)";

std::string ErrorOf(const std::string& text) {
  return ParseScenario(text, "s.toml").error;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Scenario, LoadsTheDocumentedFields) {
  const ScenarioResult r = ParseScenario(kGood, "s.toml");
  ASSERT_TRUE(r.scenario) << r.error;
  const Scenario& s = *r.scenario;
  EXPECT_EQ(s.name, "launch_50_flat_two");
  EXPECT_EQ(s.duration_ticks(), 4000U);
  EXPECT_EQ(s.launch_mode, LaunchMode::kTwoClutch);
  EXPECT_DOUBLE_EQ(s.road_grade, 0.10);
  EXPECT_EQ(s.calibration, "default");
  EXPECT_DOUBLE_EQ(s.pedal.At(0.6), 0.25);  // halfway between 0.5 s and 0.7 s
  EXPECT_DOUBLE_EQ(s.pedal.At(9.0), 0.5);   // held after the last point
  EXPECT_DOUBLE_EQ(s.brake_torque_Nm.At(0.45), 750.0);
  ASSERT_NE(s.plant_overrides.get("hydraulics"), nullptr);
}

TEST(Scenario, ErrorsNameTheField) {
  EXPECT_NE(ErrorOf(Replace(kGood, "duration_s = 4.0", "")).find("scenario.duration_s: missing"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "duration_s = 4.0", "duration_s = -1"))
                .find("scenario.duration_s: -1 is outside"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "duration_s = 4.0", "duration_s = nan"))
                .find("scenario.duration_s: must be finite"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "0.5, 0.7]", "0.5, 0.4]"))
                .find("driver.pedal.time_s[2]: 0.4 s is not after the previous point (0.5 s)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "0.0, 0.5] }", "0.0, 1.5] }"))
                .find("driver.pedal.value[2]: 1.5 is outside 0 .. 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "0.0, 0.5] }", "0.5] }"))
                .find("driver.pedal.value: has 2 entries, time_s has 3"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "\"two_clutch\"", "\"three\""))
                .find("scenario.launch_mode: 'three' is not one of"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "grade_percent", "grade")).find("road.grade: unknown field"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "value = [1500.0,", "values = [1500.0,"))
                .find("driver.brake_torque_Nm.values: unknown field"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "value = [1500.0,", "value = [-5.0,"))
                .find("driver.brake_torque_Nm.value[0]: -5 is outside"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "name = \"launch_50_flat_two\"", "name = \"a/b\""))
                .find("scenario.name"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[scenario\n").find("s.toml:1:"), std::string::npos);
  EXPECT_NE(ErrorOf(Replace(kGood, "[driver]", "[drivers]")).find("drivers: unknown field"),
            std::string::npos);
}

TEST(Scenario, OpenLoopTableForThePlantAlone) {
  const ScenarioResult closed = ParseScenario(kGood, "s.toml");
  ASSERT_TRUE(closed.scenario) << closed.error;
  EXPECT_FALSE(closed.scenario->open_loop);
  const std::string text = std::string(kGood) + R"(
[open_loop]
clutch1_current_A = { time_s = [0.0, 1.0], value = [0.0, 1.0] }
throttle_request = 0.2
throttle_request_active = true
output_every_ms = 10
)";
  const ScenarioResult r = ParseScenario(text, "s.toml");
  ASSERT_TRUE(r.scenario) << r.error;
  ASSERT_TRUE(r.scenario->open_loop);
  const OpenLoop& o = *r.scenario->open_loop;
  EXPECT_DOUBLE_EQ(o.clutch1_current_A.At(0.25), 0.25);
  EXPECT_DOUBLE_EQ(o.clutch2_current_A.At(0.25), 0.0);  // absent: 0
  EXPECT_DOUBLE_EQ(o.throttle_request.At(3.0), 0.2);
  EXPECT_TRUE(o.throttle_request_active);
  EXPECT_EQ(o.output_every_ms, 10);
  EXPECT_NE(ErrorOf(Replace(text, "clutch1_current_A", "clutch3_current_A"))
                .find("open_loop.clutch3_current_A: unknown field"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(text, "output_every_ms = 10", "output_every_ms = 1.5"))
                .find("open_loop.output_every_ms: must be an integer 1 .. 1000"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(text, "throttle_request_active = true", "throttle_request_active = 1"))
                .find("open_loop.throttle_request_active: must be true or false"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(text, "value = [0.0, 1.0]", "value = [0.0, 4.0]"))
                .find("open_loop.clutch1_current_A.value[1]"),
            std::string::npos);
}

TEST(Scenario, MissingFileIsNamed) {
  const ScenarioResult r = LoadScenarioFile("/nonexistent/x.toml");
  EXPECT_FALSE(r.scenario);
  EXPECT_EQ(r.error, "/nonexistent/x.toml: cannot open scenario file");
}

TEST(Scenario, EveryShippedScenarioLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(DCT_SIL_SCENARIO_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    const ScenarioResult r = LoadScenarioFile(entry.path().string());
    EXPECT_TRUE(r.scenario) << r.error;
    if (r.scenario) {
      EXPECT_EQ(r.scenario->name + ".toml", entry.path().filename().string());
    }
    ++count;
  }
  EXPECT_GE(count, 13);  // 3 pedals x 2 grades x 2 modes + judder
  // The plant-alone scenarios (dct-plant-sim) are the same format, with [open_loop].
  const std::string open_loop_dir = std::string(DCT_SIL_SCENARIO_DIR) + "/open_loop";
  int open_loop_count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(open_loop_dir)) {
    const ScenarioResult r = LoadScenarioFile(entry.path().string());
    ASSERT_TRUE(r.scenario) << r.error;
    EXPECT_TRUE(r.scenario->open_loop) << entry.path();
    EXPECT_EQ(r.scenario->name + ".toml", entry.path().filename().string());
    ++open_loop_count;
  }
  EXPECT_GE(open_loop_count, 1);
}

}  // namespace
}  // namespace dct::sil
