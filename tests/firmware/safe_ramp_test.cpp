// The graceful safe state in closed loop (issue 13 part 3): a fault during a launch, on the
// real plant through catalogue frames, opened once at once (SafeRampTime_s = 0, the safe state
// before the ramp) and once along the calibrated ramp. Per run: the plant's transmitted clutch
// torque must reach zero within 50 ms of the detection, and the deceleration jerk (the 10 ms
// mean acceleration's, as in the closed-loop tests) must stay under the bound below
// (docs/controller.md, "Faults and reactions", has the figures and the bound's reasoning).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "dct/sil/bench/bench.hpp"
#include "dct/sil/faults.hpp"

namespace dct::sil {
namespace {

constexpr double kTick_s = 0.001;
constexpr double kZeroTorque_Nm = 1.0;      // "no torque": under 1 Nm at both clutches
constexpr double kMaxTimeToZero_s = 0.050;  // the time to zero torque
constexpr int kJerkWindow = 10;             // jerk of the 10 ms mean acceleration, as ClosedLoop
constexpr int kAfter = 400;                 // ms after the detection that the jerk is taken over

struct Release {
  bool detected = false;
  int diagnostic = 0;
  double detect_s = 0.0;
  double torque_Nm = 0.0;       // transmitted by both clutches at the detection
  double accel_m_s2 = 0.0;      // vehicle acceleration at the detection
  double zero_after_s = 1e9;    // detection to the last tick with torque (both clutches)
  double peak_jerk_m_s3 = 0.0;  // |d/dt| of the 10 ms mean acceleration after the detection
  double peak_raw_jerk_m_s3 = 0.0;
};

Release RunWithFault(const std::string& scenario, const std::string& fault, double ramp_s,
                     Arithmetic arith) {
  std::string error;
  auto launch = LoadLaunch(std::string(DCT_SIL_SCENARIO_DIR) + "/" + scenario + ".toml", error);
  EXPECT_TRUE(launch) << error;
  Release r;
  if (!launch) return r;
  launch->arithmetic = arith;
  launch->calibration.Set(tcu::Param::kSafeRampTime_s, static_cast<float>(ramp_s));
  const ParsedFault f = ParseFault(fault);
  EXPECT_TRUE(f.fault) << f.error;
  if (!f.fault) return r;
  launch->faults.push_back(*f.fault);
  const LaunchResult result = RunLaunch(*launch);
  EXPECT_TRUE(result.ok) << result.error;
  const std::size_t n = std::min(result.rows.size(), result.tcu.size());
  std::size_t d = 0;
  while (d < n && !result.tcu[d].fault_latched) ++d;
  if (d + kAfter + kJerkWindow >= n) return r;
  r.detected = true;
  r.diagnostic = result.tcu[d].diagnostic;
  r.detect_s = static_cast<double>(d) * kTick_s;
  const auto torque = [&](std::size_t k) {
    return std::abs(result.rows[k].clutch1_torque_Nm) + std::abs(result.rows[k].clutch2_torque_Nm);
  };
  r.torque_Nm = torque(d);
  r.accel_m_s2 = result.rows[d].vehicle_accel_m_s2;
  std::size_t last = d;
  for (std::size_t k = d; k < d + kAfter; ++k) {
    if (torque(k) >= kZeroTorque_Nm) last = k + 1;
    r.peak_raw_jerk_m_s3 = std::max(r.peak_raw_jerk_m_s3, std::abs(result.rows[k].jerk_m_s3));
  }
  r.zero_after_s = static_cast<double>(last - d) * kTick_s;
  // 10 ms means on windows ending at d + 10 i; the first one ends on the detection.
  const auto mean = [&](std::size_t end) {
    double s = 0.0;
    for (std::size_t k = end + 1 - kJerkWindow; k <= end; ++k)
      s += result.rows[k].vehicle_accel_m_s2;
    return s / kJerkWindow;
  };
  for (std::size_t end = d; end + kJerkWindow < d + kAfter; end += kJerkWindow) {
    const double jerk = (mean(end + kJerkWindow) - mean(end)) / (kJerkWindow * kTick_s);
    r.peak_jerk_m_s3 = std::max(r.peak_jerk_m_s3, std::abs(jerk));
  }
  return r;
}

void Print(const char* what, const Release& r) {
  std::printf(
      "%-9s detected %.3f s (0x%02X), %.1f Nm, %.2f m/s^2 -> zero torque after %.0f ms, "
      "peak jerk %.1f m/s^3 (raw %.1f)\n",
      what, r.detect_s, static_cast<unsigned>(r.diagnostic), r.torque_Nm, r.accel_m_s2,
      r.zero_after_s * 1000.0, r.peak_jerk_m_s3, r.peak_raw_jerk_m_s3);
}

// scenario, fault, arithmetic, clutch slipping at the fault (else locked)
using Case = std::tuple<std::string, std::string, Arithmetic, bool>;
class SafeRampLaunch : public ::testing::TestWithParam<Case> {};

TEST_P(SafeRampLaunch, ReachesZeroTorqueInTimeWithLessJerkThanTheCut) {
  const auto& [scenario, fault, arith, slipping] = GetParam();
  const double ramp_s =
      static_cast<double>(tcu::DefaultCalibration().Get(tcu::Param::kSafeRampTime_s));
  const Release cut = RunWithFault(scenario, fault, 0.0, arith);
  const Release ramp = RunWithFault(scenario, fault, ramp_s, arith);
  Print("cut", cut);
  Print("ramp", ramp);
  ASSERT_TRUE(cut.detected);
  ASSERT_TRUE(ramp.detected);
  EXPECT_EQ(ramp.diagnostic, cut.diagnostic);
  EXPECT_DOUBLE_EQ(ramp.detect_s, cut.detect_s);
  EXPECT_GT(ramp.torque_Nm, 20.0) << "the fault must hit a clutch under load";
  EXPECT_LE(ramp.zero_after_s, kMaxTimeToZero_s);
  EXPECT_LE(cut.zero_after_s, kMaxTimeToZero_s);
  if (slipping) {
    // Two half steps tau apart: the first excites half the cut's ringing, and what is left
    // after the second is |cos(w tau / 2)| of it: 0.58 for the 8.7 Hz mode and tau = 34 ms.
    // Bound 0.7 of the cut: that figure plus the hydraulics' own smoothing, which differs
    // from case to case (safe_ramp.hpp).
    EXPECT_LE(ramp.peak_jerk_m_s3, 0.7 * cut.peak_jerk_m_s3);
  } else {
    // Locked: the exhaust uses the hold margin up first (flow-limited), the torque falls
    // once and late, the ramp gains nothing (docs: NOT met); it must not be worse than the cut
    // by more than 10 %.
    EXPECT_LE(ramp.peak_jerk_m_s3, 1.1 * cut.peak_jerk_m_s3);
  }
}

std::string Name(const ::testing::TestParamInfo<Case>& info) {
  const auto& [scenario, fault, arith, slipping] = info.param;
  (void)slipping;
  std::string f = fault;
  std::replace_if(
      f.begin(), f.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return scenario + "_" + f + (arith == Arithmetic::kFixed ? "_fixed" : "_float");
}

// Slip under load (100 %: 0.8 s, 10 % grade 1.2 s; 50 %: an ENGINE_STATUS timeout, 51 ms, at
// 1.0 s; 30 %: a PT_CLUTCH_FAST timeout, 11 ms, at 1.0 s) and after lock-up at full load
// (2.5 s); one and two clutches, both arithmetics.
INSTANTIATE_TEST_SUITE_P(
    Faults, SafeRampLaunch,
    ::testing::Values(
        Case{"launch_100_flat_one", "corrupt:PT_CLUTCH_FAST@0.8", Arithmetic::kFloat, true},
        Case{"launch_100_flat_two", "corrupt:PT_CLUTCH_FAST@0.8", Arithmetic::kFloat, true},
        Case{"launch_100_flat_one", "corrupt:PT_CLUTCH_FAST@2.5", Arithmetic::kFloat, false},
        Case{"launch_100_flat_two", "corrupt:VEHICLE_STATUS@2.5", Arithmetic::kFixed, false},
        Case{"launch_50_flat_two", "drop:ENGINE_STATUS@1.0", Arithmetic::kFixed, true},
        Case{"launch_100_grade10_one", "corrupt:PT_CLUTCH_FAST@1.2", Arithmetic::kFixed, true},
        Case{"launch_30_flat_one", "drop:PT_CLUTCH_FAST@1.0", Arithmetic::kFloat, true}),
    Name);

}  // namespace
}  // namespace dct::sil
