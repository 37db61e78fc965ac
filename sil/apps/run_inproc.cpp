#include "run_inproc.hpp"

#include <cstdio>
#include <string>
#include <vector>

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

// The adaptation's NV record the firmware left (metrics tcu.board.adaptation.nv_hex), binary.
bool WriteAdaptation(const std::string& path, const nlohmann::json& metrics, std::string& error) {
  const nlohmann::json* hex = &metrics;
  for (const char* key : {"tcu", "board", "adaptation", "nv_hex"}) {
    if (!hex->is_object() || !hex->contains(key)) {
      error = "the run reported no adaptation record";
      return false;
    }
    hex = &(*hex)[key];
  }
  const std::string text = hex->get<std::string>();
  std::vector<unsigned char> bytes;
  for (std::size_t i = 0; i + 1 < text.size(); i += 2) {
    bytes.push_back(static_cast<unsigned char>(std::stoi(text.substr(i, 2), nullptr, 16)));
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    error = "cannot write " + path;
    return false;
  }
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) {
    error = "cannot write " + path;
    return false;
  }
  return true;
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
  launch.adaptation = plan.adaptation;
  launch.keys = plan.keys;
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
  if (!o.adaptation_out.empty() && !WriteAdaptation(o.adaptation_out, r.metrics, error)) {
    return Report("--adaptation-out: ", error, kExitWriteFailed);
  }
  return kExitOk;
}

}  // namespace dct::sil::app
