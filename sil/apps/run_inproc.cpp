#include "run_inproc.hpp"

#include <cstdio>

#include "app_common.hpp"
#include "dct/sil/bench/bench.hpp"
#include "exit_codes.hpp"

namespace dct::sil::app {
namespace {

constexpr const char* kProgram = "dct-sil";

int Report(const char* what, const std::string& message, int code) {
  std::fprintf(stderr, "%s: %s%s\n", kProgram, what, message.c_str());
  return code;
}

}  // namespace

// The bench runs the launch (sil/bench): lockstep over the in-process bus with the TCU
// serviced in the plant's thread, or real time with the TCU in a second thread.
int RunInProcess(const SilPlan& plan, const StopWatch& stop) {
  const SilOptions& o = plan.options;
  Launch launch;
  launch.scenario = plan.scenario;
  launch.params = plan.params;
  launch.calibration = plan.calibration;
  launch.arithmetic = replay::ArithmeticFromName(o.arithmetic);
  launch.faults = plan.faults;
  launch.corrupt_calibration = o.corrupt_calibration;
  launch.record_path = o.record_path;
  launch.link = o.realtime ? Link::kInprocRealtime : Link::kInprocLockstep;
  launch.lockstep = o.lockstep.ToLockstepOptions();
  launch.metrics_extra = {{"sil", DescribeRun(plan)}};
  launch.stop = &stop.flag();
  ResultFiles files;
  std::string error;
  if (!files.Open(o.out_dir, "can0", error)) return Report("", error, kExitCannotOpen);
  ProgressBar bar(plan.scenario.name, plan.show_progress);
  Observers observers = files.observers();
  observers.insert(observers.begin(), &bar);
  const LaunchResult r = RunLaunch(launch, observers);
  if (!r.started) return Report("", r.error, kExitCannotOpen);
  if (!r.write_error.empty()) return Report("", r.write_error, kExitWriteFailed);
  if (stop.stopped()) {
    nlohmann::json sil = launch.metrics_extra["sil"];
    sil["stopped"] = stop.reason();
    if (!MergeJsonFile(o.out_dir + "/metrics.json", {{"sil", sil}}, error))
      return Report("", error, kExitWriteFailed);
  }
  if (r.stopped) return Report("", stop.Describe() + "; " + r.error, kExitStopped);
  if (!r.ok) return Report("", r.error, kExitRunFailed);
  if (!r.record_error.empty()) return Report("--record-io: ", r.record_error, kExitWriteFailed);
  return kExitOk;
}

}  // namespace dct::sil::app
