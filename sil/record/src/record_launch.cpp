#include "dct/sil/record/record_launch.hpp"

#include "dct/sil/bench/bench.hpp"

namespace dct::sil {
RecordResult RecordLaunch(const RecordOptions& options) {
  RecordResult result;
  if (options.arithmetic == replay::Arithmetic::kUnknown) {
    result.error = "arithmetic must be float or fixed";
    return result;
  }
  auto launch = LoadLaunch(options.scenario_path, result.error);
  if (!launch) return result;
  if (options.duration_s > 0) launch->scenario.duration_s = options.duration_s;
  launch->arithmetic = options.arithmetic;
  launch->record_path = options.out_path;
  launch->tester = options.tester;
  const LaunchResult r = RunLaunch(*launch);
  if (!r.ok || !r.write_error.empty()) {
    result.error = r.ok ? r.write_error : r.error;
    result.write_failed = r.ok;
    return result;
  }
  const std::uint32_t recorded = r.metrics["tcu"]["board"]["recorded_steps"].get<std::uint32_t>();
  result.steps = recorded > 0 ? recorded - 1 : 0;
  if (!r.tcu.empty()) {
    result.final_phase = static_cast<std::uint8_t>(r.tcu.back().phase);
    result.fault_latched = r.tcu.back().fault_latched;
  }
  for (const TraceRow& row : r.rows) {
    if (row.clutch1_state == static_cast<int>(plant::ClutchState::kLocked)) {
      result.clutch1_lock_time_s = row.time_s;
      break;
    }
  }
  result.frames_logged = r.metrics["bus_log_lines"].get<std::uint64_t>();
  result.ok = true;
  return result;
}

}  // namespace dct::sil
