// Development tool (not a test): runs one closed-loop launch and prints a trace every 20 ms.
//   launch_probe PEDAL GRADE MODE(1|2) ARITH(float|fixed)
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "closed_loop.hpp"

int main(int argc, char** argv) {
  using namespace dct::tcu;
  using namespace dct::tcu::test;
  if (argc < 5) {
    std::fprintf(stderr, "usage: launch_probe PEDAL GRADE MODE(1|2) float|fixed [every_ms]\n");
    return 2;
  }
  LaunchScenario s;
  s.pedal = std::atof(argv[1]);
  s.grade = std::atof(argv[2]);
  s.mode = std::atoi(argv[3]) == 2 ? LaunchMode::kTwoClutch : LaunchMode::kOneClutch;
  const int every = argc > 5 ? std::atoi(argv[5]) : 20;
  for (int a = 6; a < argc; ++a) {  // NAME=VALUE calibration overrides
    const char* eq = std::strchr(argv[a], '=');
    bool found = false;
    for (std::size_t i = 0; eq != nullptr && i < kParamCount; ++i) {
      if (std::strncmp(kParamSpecs[i].name, argv[a], static_cast<std::size_t>(eq - argv[a])) == 0 &&
          std::strlen(kParamSpecs[i].name) == static_cast<std::size_t>(eq - argv[a])) {
        s.calibration.values[i] = static_cast<float>(std::atof(eq + 1));
        found = true;
      }
    }
    if (!found) {
      std::fprintf(stderr, "unknown parameter %s\n", argv[a]);
      return 2;
    }
  }
  if (ValidateCalibration(s.calibration) != Diagnostic::kNone) {
    std::fprintf(stderr, "calibration rejected\n");
    return 2;
  }
  std::vector<TracePoint> tr;
  const LaunchResult r = std::strcmp(argv[4], "fixed") == 0 ? RunLaunch<FixedArith>(s, &tr)
                                                            : RunLaunch<FloatArith>(s, &tr);
  std::printf(
      "t     ph eng   drum  hub1  hub2  v     acc   jerkf  p1     p2     T1    T2    T1*   T2*   "
      "thr  thp  i1    i2    Te^   Te\n");
  for (std::size_t i = 0; i < tr.size(); i += static_cast<std::size_t>(every)) {
    const TracePoint& p = tr[i];
    std::printf(
        "%.3f %d %5.1f %5.1f %5.1f %5.1f %5.2f %5.2f %6.1f %6.0f %6.0f %5.1f %5.1f %5.1f %5.1f "
        "%4.2f%c %4.2f %5.3f %5.3f %5.1f %5.1f\n",
        p.time_s, p.phase, p.engine_rad_s, p.drum_rad_s, p.hub1_rad_s, p.hub2_rad_s, p.vehicle_m_s,
        p.accel_m_s2, p.jerk_filtered_m_s3, p.p1_Pa, p.p2_Pa, p.t1_Nm, p.t2_Nm, p.t1_target_Nm,
        p.t2_target_Nm, p.throttle_req, p.throttle_active ? '*' : ' ', p.throttle_pos, p.i1_A,
        p.i2_A, p.engine_torque_estimate_Nm, p.engine_torque_Nm);
  }
  std::printf(
      "locked=%d lock_time=%.3f min_engine=%.1f peak_jerk=%.2f raw_jerk=%.1f W1=%.0f W2=%.0f "
      "min_T2=%.2f thr_step=%.4f v_end=%.2f fault=%d diag=0x%02x phase=%d\n",
      r.locked, r.lock_time_s, r.min_engine_rad_s, r.peak_jerk_m_s3, r.peak_raw_jerk_m_s3,
      r.clutch1_work_J, r.clutch2_work_J, r.min_clutch2_torque_Nm, r.max_throttle_step,
      r.final_speed_m_s, r.fault, r.diagnostic, r.final_phase);
  return 0;
}
