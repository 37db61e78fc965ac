// trace.csv round trip (exact doubles) and the launch metrics on a synthetic launch whose
// figures are known by construction.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "dct/sil/bus_log.hpp"
#include "dct/sil/launch_metrics.hpp"
#include "dct/sil/trace.hpp"

namespace dct::sil {
namespace {

constexpr double kDt = 1e-3;

// A launch: pedal at 0.5 s, clutch 1 bites at 0.6 s, locks at 1.6 s; vehicle accelerates at
// a constant 2 m/s^2 from 0.6 s; one 20 m/s^3 jerk spike at 1.6 s.
std::vector<TraceRow> SyntheticLaunch() {
  std::vector<TraceRow> rows;
  for (int i = 0; i <= 4000; ++i) {
    TraceRow r;
    r.time_s = i * kDt;
    r.pedal = r.time_s >= 0.5 ? 0.5 : 0.0;
    const bool biting = r.time_s >= 0.6;
    const bool locked = r.time_s >= 1.6;
    r.clutch1_torque_Nm = biting ? 100.0 : 0.0;
    r.clutch1_slip_rad_s = biting && !locked ? 50.0 : 0.0;
    r.clutch1_state = locked ? 2 : (biting ? 1 : 0);
    r.vehicle_accel_m_s2 = biting ? 2.0 : 0.0;
    r.vehicle_speed_m_s = biting ? 2.0 * (r.time_s - 0.6) : 0.0;
    r.jerk_m_s3 = i == 1600 ? 20.0 : 0.0;
    r.engine_speed_rad_s = locked ? 150.0 : (biting ? 200.0 : 90.0);
    if (i == 1000) r.engine_speed_rad_s = 260.0;  // a flare in the middle of the slip
    r.clutch1_pressure_Pa = biting ? 5e5 + ((i % 2) != 0 ? 1e3 : -1e3) : 0.0;
    rows.push_back(r);
  }
  return rows;
}

TEST(Trace, RoundTripsExactly) {
  const std::string path = testing::TempDir() + "/trace_roundtrip.csv";
  std::vector<TraceRow> rows = SyntheticLaunch();
  rows[7].engine_speed_rad_s = 0.1 + 0.2;  // not representable in short decimal
  rows[8].jerk_m_s3 = -1.234567890123456789e-300;
  {
    TraceWriter w;
    ASSERT_TRUE(w.Open(path));
    for (const TraceRow& r : rows) w.Write(r);
    ASSERT_TRUE(w.Close());
  }
  std::string error;
  const std::vector<TraceRow> back = ReadTraceFile(path, error);
  ASSERT_EQ(back.size(), rows.size()) << error;
  EXPECT_EQ(back[7].engine_speed_rad_s, rows[7].engine_speed_rad_s);
  EXPECT_EQ(back[8].jerk_m_s3, rows[8].jerk_m_s3);
  EXPECT_EQ(back[1700].clutch1_state, 2);
  std::string header = TraceHeader();
  EXPECT_EQ(header.rfind("time_s,engine_speed_rad_s,", 0), 0U);
  std::filesystem::remove(path);
}

// A clock summed from 1 ms steps drifts off the decimal grid (0.009000000000000001 after
// nine steps); the trace prints the exact decimal of the nearest microsecond.
TEST(Trace, TimesArePrintedExactly) {
  TraceRow row;
  std::string line;
  double t = 0.0;
  for (int i = 0; i < 9; ++i) t += 1e-3;
  ASSERT_NE(t, 0.009);  // the drift this test is about
  for (const auto& [time_s, text] :
       std::vector<std::pair<double, std::string>>{{t, "0.009"},
                                                   {0.0, "0"},
                                                   {2.205, "2.205"},
                                                   {4.999000000000001, "4.999"},
                                                   {1.0000004, "1"},
                                                   {3599.9995, "3599.9995"},
                                                   {12.3456789, "12.345679"}}) {
    row.time_s = time_s;
    line.clear();
    AppendTraceLine(row, line);
    EXPECT_EQ(line.substr(0, line.find(',')), text) << time_s;
  }
}

// The writer's cache copies a column's text when its value repeats: the lines must be the
// uncached ones, through repeats, changes, -0 after 0, NaN and an int column's changes.
TEST(Trace, CachedLinesEqualUncachedOnes) {
  std::vector<TraceRow> rows(6);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].time_s = 1e-3 * static_cast<double>(i);
    rows[i].pedal = 0.5;                                          // repeats in every row
    rows[i].clutch1_slip_rad_s = i < 3 ? 12.345678901234567 : 0;  // changes once
    rows[i].tcu_phase = static_cast<int>(i % 2);                  // alternates
  }
  rows[4].clutch1_slip_rad_s = -0.0;  // same value as 0, other bits: its own text
  rows[5].engine_torque_Nm = std::nan("");
  rows[5].tcu_phase = -7;
  TraceCellCache cache;
  for (const TraceRow& row : rows) {
    std::string cached;
    std::string plain;
    AppendTraceLine(row, cached, cache);
    AppendTraceLine(row, plain);
    EXPECT_EQ(cached, plain);
  }
  std::string line;
  AppendTraceLine(rows[4], line, cache);
  EXPECT_NE(line.find(",-0,"), std::string::npos) << line;
}

TEST(LaunchMetrics, SyntheticLaunchFigures) {
  const LaunchMetrics m = ComputeLaunchMetrics(SyntheticLaunch());
  ASSERT_TRUE(m.launch_start_s && m.engagement_start_s && m.lockup_s);
  EXPECT_NEAR(*m.launch_start_s, 0.5, 1e-9);
  EXPECT_NEAR(*m.engagement_start_s, 0.6, 1e-9);
  EXPECT_NEAR(*m.lockup_s, 1.6, 1e-9);
  EXPECT_NEAR(*m.slip_time_s, 1.0, 1e-9);
  // 20 km/h = 5.556 m/s at 2 m/s^2 from 0.6 s: 3.378 s after the pedal at 0.5 s.
  ASSERT_TRUE(m.time_to_20_kmh_s);
  EXPECT_NEAR(*m.time_to_20_kmh_s, 0.1 + (20.0 / 3.6) / 2.0, 2e-3);
  EXPECT_FALSE(m.time_to_50_kmh_s);                // never reached: null, not a number
  EXPECT_NEAR(*m.engine_flare_rad_s, 60.0, 1e-9);  // 260 peak - 200 at the bite
  EXPECT_DOUBLE_EQ(m.peak_jerk_m_s3, 20.0);
  EXPECT_DOUBLE_EQ(*m.jerk_at_lockup_m_s3, 20.0);
  // Friction work: 100 Nm x 50 rad/s for 1 s.
  EXPECT_NEAR(m.clutch[0].friction_work_J, 5000.0, 5000.0 * 2e-3);
  EXPECT_EQ(m.clutch[0].stick_slip_transitions, 1);
  EXPECT_EQ(m.clutch[0].breakaways_after_lockup, 0);
  EXPECT_NEAR(m.clutch[0].pressure_ripple_rms_Pa, 1e3, 50.0);  // +-1 kPa alternating
  EXPECT_DOUBLE_EQ(m.clutch[1].friction_work_J, 0.0);
  EXPECT_NEAR(*m.vibration_torque_rms_Nm, 0.0, 1e-9);
  const nlohmann::json j = ToJson(m);
  EXPECT_TRUE(j["time_to_50_kmh_s"].is_null());
  EXPECT_EQ(j["clutch1"]["stick_slip_transitions"], 1);
}

TEST(LaunchMetrics, CountsStickSlipAfterLockup) {
  std::vector<TraceRow> rows = SyntheticLaunch();
  for (std::size_t i = 2000; i < 2400; ++i) rows[i].clutch1_state = (i / 50) % 2 == 0 ? 1 : 2;
  const LaunchMetrics m = ComputeLaunchMetrics(rows);
  EXPECT_EQ(m.clutch[0].breakaways_after_lockup, 4);
  EXPECT_EQ(m.clutch[0].stick_slip_transitions, 1 + 8);
}

TEST(BusLog, WritesCandumpLinesInOrder) {
  const std::string path = testing::TempDir() + "/bus_log_test.log";
  hal::CanFrame f;
  f.id = 0x0A0;
  f.dlc = 3;
  f.data[0] = 0xDE;
  f.data[1] = 0x0A;
  f.data[2] = 0x01;
  {
    BusLog log;
    ASSERT_TRUE(log.Open(path, "can0"));
    log.Write(f, 1'234'567);
    f.dlc = 0;
    log.Write(f, 5);
    EXPECT_EQ(log.lines(), 2U);
    ASSERT_TRUE(log.Close());
  }
  std::ifstream in(path);
  std::string a, b;
  std::getline(in, a);
  std::getline(in, b);
  EXPECT_EQ(a, "(0000000001.234567) can0 0A0#DE0A01");
  EXPECT_EQ(b, "(0000000000.000005) can0 0A0#");
  BusLog bad;
  EXPECT_FALSE(bad.Open("/nonexistent/dir/bus.log", "can0"));
  EXPECT_NE(bad.error().find("/nonexistent/dir/bus.log"), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dct::sil
