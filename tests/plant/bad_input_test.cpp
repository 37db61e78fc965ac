// Bad input: parameter and scenario files with missing, negative, non-finite or unknown values
// are rejected with a message naming the field; no NaN ever leaves the plant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

#include <stdlib.h>    // mkdtemp
#include <sys/wait.h>  // WEXITSTATUS

#include "dct/plant/plant.hpp"

namespace dct::plant {
namespace {

std::string TomlError(const std::string& text) {
  const toml::table t = toml::parse(text);
  auto r = ParamsFromToml(t, DefaultParams());
  return r.ok() ? std::string("(accepted)") : r.error();
}

TEST(BadInput, DefaultParametersAreValid) {
  EXPECT_EQ(Validate(DefaultParams()), std::nullopt);
}

TEST(BadInput, ParameterFileErrorsNameTheField) {
  EXPECT_EQ(TomlError("[hydraulics]\nline_pressure_Pa = -1\n"),
            "hydraulics.line_pressure_Pa must be > 0 and <= 4e+06 (got -1)");
  EXPECT_NE(
      TomlError("[clutch1]\nmean_radius_m = nan\n").find("clutch1.mean_radius_m must be finite"),
      std::string::npos);
  EXPECT_NE(TomlError("[vehicle]\nmass_kg = inf\n").find("vehicle.mass_kg must be finite"),
            std::string::npos);
  EXPECT_EQ(TomlError("[engine]\nturbo = true\n"), "unknown parameter 'engine.turbo'");
  EXPECT_EQ(TomlError("[engine]\nidle_speed_rad_s = \"fast\"\n"),
            "engine.idle_speed_rad_s must be a number");
  EXPECT_EQ(TomlError("[clutch2]\nmu = { x = [0, 10] }\n"),
            "clutch2.mu.y is missing (an array of numbers)");
  EXPECT_NE(TomlError("[clutch1]\nmu_static = 0.05\n").find("clutch1.mu_static"),
            std::string::npos);
  EXPECT_NE(TomlError("[numerics]\nmech_substeps = 0\n").find("numerics.mech_substeps"),
            std::string::npos);
  EXPECT_EQ(TomlError("[driveline]\nk1_Nm_rad = 12000\n"), "(accepted)");
}

TEST(BadInput, InvalidParametersAreRefusedByCreate) {
  PlantParams p = DefaultParams();
  p.driveline.k5_Nm_rad = std::numeric_limits<double>::quiet_NaN();
  auto r = Plant::Create(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "driveline.k5_Nm_rad must be finite (got nan)");
}

// Every double of the outputs must be finite, whatever the inputs.
void ExpectFinite(const PlantOutputs& o) {
  const double values[] = {o.time_s,
                           o.engine_speed_rad_s,
                           o.engine_torque_estimate_Nm,
                           o.throttle_position,
                           o.drum_speed_rad_s,
                           o.input_shaft1_speed_rad_s,
                           o.input_shaft2_speed_rad_s,
                           o.output_shaft_speed_rad_s,
                           o.wheel_speed_rad_s,
                           o.clutch1_pressure_sensor_Pa,
                           o.clutch2_pressure_sensor_Pa,
                           o.vehicle_speed_m_s,
                           o.vehicle_accel_m_s2,
                           o.jerk_m_s3,
                           o.clutch1_pressure_Pa,
                           o.clutch2_pressure_Pa,
                           o.clutch1_torque_Nm,
                           o.clutch2_torque_Nm,
                           o.clutch1_slip_rad_s,
                           o.clutch2_slip_rad_s,
                           o.engine_torque_Nm,
                           o.solenoid1_coil_current_A,
                           o.solenoid2_coil_current_A,
                           o.line_pressure_Pa,
                           o.brake_torque_Nm};
  for (double v : values) ASSERT_TRUE(std::isfinite(v));
}

TEST(BadInput, NonFiniteAndOutOfRangeInputsNeverProduceNaN) {
  Plant plant(DefaultParams());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  PlantInputs bad;
  bad.solenoid1_current_A = nan;
  bad.solenoid2_current_A = inf;
  bad.throttle_request = -inf;
  bad.throttle_request_active = true;
  bad.pedal_position = nan;
  bad.brake_torque_Nm = -5.0;
  bad.road_grade = nan;
  for (int n = 0; n < 500; ++n) {
    const auto& o = plant.Advance(bad);
    EXPECT_TRUE(o.input_clamped);
    ExpectFinite(o);
  }
  // Extreme but finite: full throttle and maximum currents on both clutches (tie-up), steep hill.
  PlantInputs extreme;
  extreme.solenoid1_current_A = extreme.solenoid2_current_A = 3.27;
  extreme.pedal_position = 1.0;
  extreme.road_grade = 0.6;
  for (int n = 0; n < 3000; ++n) ExpectFinite(plant.Advance(extreme));
  EXPECT_FALSE(plant.outputs().input_clamped);
}

#ifdef DCT_PLANT_SIM
// A folder of this test process's own under TempDir (tests of several builds share /tmp).
const std::string& PrivateDir() {
  static const std::string dir = [] {
    std::string templ = ::testing::TempDir() + "dct_plant_sim_XXXXXX";
    return std::string(mkdtemp(templ.data())) + "/";
  }();
  return dir;
}

// The offline tool: a bad scenario file gets a message naming the field and a non-zero exit.
std::string RunSim(const std::string& scenario, int* status) {
  const std::string& dir = PrivateDir();
  const std::string file = dir + "bad_scenario.toml", err = dir + "bad_scenario.err";
  std::ofstream(file) << scenario;
  const std::string cmd = std::string(DCT_PLANT_SIM) + " --scenario " + file + " --out " + dir +
                          "bad_out 2> " + err + " > /dev/null";
  *status = std::system(cmd.c_str());
  std::string text, line;
  std::ifstream in(err);
  while (std::getline(in, line)) text += line + "\n";
  return text;
}

// A scenario dct-plant-sim refuses: exit status 2 (docs/sil.md) and a message with `message`.
void ExpectRefused(const std::string& scenario, const std::string& message) {
  int status = 0;
  EXPECT_NE(RunSim(scenario, &status).find(message), std::string::npos) << scenario;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << scenario;
}

TEST(BadInput, ScenarioFileErrorsNameTheField) {
  const std::string head = "[scenario]\nname = \"bad\"\n";
  const std::string driver = "[driver]\npedal = 0.3\n";
  const std::string open_loop = "[open_loop]\nclutch1_current_A = 0.5\n";
  const std::string body = driver + open_loop;
  const std::string one_s = head + "duration_s = 1\n";
  ExpectRefused(body, "scenario: missing table [scenario]");
  ExpectRefused(head + body, "scenario.duration_s: missing");
  ExpectRefused(head + "duration_s = -2\n" + body,
                "scenario.duration_s: -2 is outside 0.001 .. 600");
  ExpectRefused(one_s + "[driver]\npedal = nan\n" + open_loop,
                "driver.pedal: must be finite, got nan");
  ExpectRefused(one_s + driver, "open_loop: missing table [open_loop]");
  ExpectRefused(one_s + driver + "[open_loop]\nclutch2_current_A = 0\n",
                "open_loop.clutch1_current_A: missing");
  ExpectRefused(one_s + body + "output_every_ms = 0\n",
                "open_loop.output_every_ms: must be an integer 1 .. 1000");
  ExpectRefused(one_s + body + "throttle_request = 2\n",
                "open_loop.throttle_request: value 2 is outside 0 .. 1");
  ExpectRefused(one_s + body + "[plant.hydraulics]\nline_pressure_Pa = -3\n",
                "plant: hydraulics.line_pressure_Pa must be > 0");
  ExpectRefused(one_s + body + "[road]\ngrade_percent = 100\n",
                "road.grade_percent: 100 is outside -40 .. 40");
  ExpectRefused(one_s + body + "[profile]\npedal = 0.3\n", "profile: unknown field");
  int status = 0;
  RunSim(head + "duration_s = 0.1\n" + body, &status);
  EXPECT_EQ(status, 0);
}

// The value of column `name` in the last row of DIR/trace.csv (NaN when absent).
double LastValue(const std::string& dir, const std::string& name) {
  std::ifstream in(dir + "/trace.csv");
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line)) last = line;
  std::size_t column = 0, from = 0;
  for (std::size_t to = 0;
       (to = header.find(',', from)) != std::string::npos || from < header.size();
       from = to + 1, ++column) {
    if (to == std::string::npos) to = header.size();
    if (header.substr(from, to - from) != name) continue;
    std::size_t at = 0;
    for (std::size_t c = 0; c < column; ++c) at = last.find(',', at) + 1;
    return std::stod(last.substr(at));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The offline trace speaks the SIL's vocabulary, and --params is honoured with --scenario.
TEST(OfflineTool, TraceUsesTheSilVocabularyAndParamsApplyToScenarioRuns) {
  const std::string dir = PrivateDir() + "offline_params";
  const std::string scenario = dir + ".toml", params = dir + "_params.toml";
  std::ofstream(scenario) << "[scenario]\nname = \"offline\"\nduration_s = 0.05\n"
                             "[driver]\npedal = 0.2\n[road]\ngrade_percent = 10\n"
                             "[open_loop]\nclutch1_current_A = 0.3\n";
  std::ofstream(params) << "[hydraulics]\nline_pressure_Pa = 1.5e6\n";
  const std::string sim = std::string(DCT_PLANT_SIM) + " --scenario " + scenario;
  ASSERT_EQ(std::system((sim + " --out " + dir + "_default > /dev/null").c_str()), 0);
  ASSERT_EQ(
      std::system((sim + " --params " + params + " --out " + dir + "_params > /dev/null").c_str()),
      0);
  EXPECT_DOUBLE_EQ(LastValue(dir + "_default", "pedal_1"), 0.2);
  for (const char* name :
       {"clutch1_state_enum", "throttle_1", "solenoid1_current_A", "solenoid1_coil_current_A"}) {
    EXPECT_FALSE(std::isnan(LastValue(dir + "_default", name))) << name << " missing";
  }
  EXPECT_NEAR(LastValue(dir + "_default", "line_pressure_Pa"), 2.0e6, 1.0e5);
  EXPECT_NEAR(LastValue(dir + "_params", "line_pressure_Pa"), 1.5e6, 1.0e5);
  for (const std::string& device : {" --scenario /dev/zero --out " + dir + "_zero",
                                    std::string(" --vfs-curve --params /dev/zero")}) {
    EXPECT_NE(std::system((std::string(DCT_PLANT_SIM) + device + " > /dev/null 2>&1").c_str()), 0)
        << device << ": a device is not an input file";
  }
  EXPECT_NE(std::system((std::string(DCT_PLANT_SIM) + " --print-params --params " + params +
                         " > /dev/null 2>&1")
                            .c_str()),
            0);
}
#endif

}  // namespace
}  // namespace dct::plant
