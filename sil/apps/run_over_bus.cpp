#include "run_over_bus.hpp"

#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "app_common.hpp"
#include "child_process.hpp"
#include "dct/calibration/image.hpp"
#include "dct/sil/crash_safe_file.hpp"
#include "dct/sil/plant_node/plant_core.hpp"
#include "dct/sil/plant_node/plant_runner.hpp"
#include "dct/sil/tick.hpp"
#include "exit_codes.hpp"

namespace dct::sil::app {
namespace {

constexpr const char* kProgram = "dct-sil";
constexpr auto kPoll = std::chrono::milliseconds(5);
constexpr auto kStopGrace = std::chrono::seconds(5);  // for a child to write its records
constexpr int kSignalled = 128;                       // status codes above: killed by a signal

// The plant's status code in dct-sil's terms.
int PlantExitToCode(int plant_code) {
  switch (plant_code) {
    case kExitOk:
    case kExitCannotOpen:
    case kExitWriteFailed:
    case kExitStopped:
      return plant_code;
    default:
      return kExitRunFailed;
  }
}

// How long the TCU waits without a tick before it takes the plant for lost (--idle-exit):
// longer than the plant's own resend budget for one tick plus one paced tick, so a plant that
// is still recovering a tick is never taken for dead.
double TcuSilenceLimit_s(const SilOptions& o) {
  const double resends_s = o.lockstep.ack_timeout_ms * 1e-3 * (o.lockstep.max_resends + 1);
  const double paced_tick_s = o.lockstep.speed > 0.0 ? kTickPeriod_s / o.lockstep.speed : 0.0;
  constexpr double kMargin_s = 1.0;
  constexpr double kMax_s = 3600.0;  // dct-tcu's --idle-exit range
  return std::min(kMax_s, resends_s + paced_tick_s + kMargin_s);
}

// How long a lockstep plant takes to find a dead TCU silent: its resends of the tick the TCU
// did not answer, then its run on alone (a few ms of computing).
std::chrono::milliseconds PlantFindsTcuLost(const SilOptions& o) {
  const double resends_ms = o.lockstep.ack_timeout_ms * (o.lockstep.max_resends + 1);
  return std::chrono::milliseconds(static_cast<long>(resends_ms)) + kStopGrace;
}

// What the run's metrics.json says when the plant left none (it was killed): what can be
// read back from its files, which end on whole lines.
nlohmann::json MetricsWithoutThePlant(const std::string& dir, const Scenario& scenario) {
  std::string error;
  const std::vector<TraceRow> rows = ReadTraceFile(dir + "/trace.csv", error);
  std::uint64_t lines = 0;
  if (std::FILE* f = std::fopen((dir + "/bus.log").c_str(), "r")) {
    for (int c = 0; (c = std::fgetc(f)) != EOF;) lines += c == '\n' ? 1U : 0U;
    std::fclose(f);
  }
  return {{"scenario", {{"name", scenario.name}, {"source", scenario.source}}},
          {"trace_rows", rows.size()},
          {"bus_log_lines", lines},
          {"tcu_last_state", TcuLastStateJson(rows)},
          {"note", "dct-plant left no metrics; figures read back from trace.csv and bus.log"}};
}

}  // namespace

int RunOverBus(const SilPlan& plan, const StopWatch& stop) {
  const std::string dir = ExecutableDir();
  const std::string& out = plan.options.out_dir;
  const std::string tcu_metrics = out + "/tcu.json";
  // The TCU gets its calibration as a target does: an NV image (out/calibration.bin).
  const std::string calibration_image = out + "/calibration.bin";
  std::string error = calibration::WriteImageFile(calibration_image, plan.calibration);
  if (!error.empty()) {
    std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
    return kExitCannotOpen;
  }
  TcuOptions tcu_options = TcuOptionsFor(plan, tcu_metrics, calibration_image);
  tcu_options.idle_exit_s = TcuSilenceLimit_s(plan.options);
  const auto silence = std::chrono::milliseconds(static_cast<long>(tcu_options.idle_exit_s * 1e3));
  const pid_t tcu = Spawn(dir + "/dct-tcu", ToArgs(tcu_options), error);
  if (tcu < 0) {
    std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
    return kExitCannotOpen;
  }
  const pid_t plant = Spawn(dir + "/dct-plant", ToArgs(PlantOptionsFor(plan)), error);
  if (plant < 0) {
    Stop(tcu, SIGTERM, kStopGrace);
    std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
    return kExitCannotOpen;
  }
  int plant_code = -1;
  int tcu_code = -1;
  bool plant_was_stopped = false;  // SIGSTOP'd when the TCU gave up on it
  while (plant_code < 0) {
    plant_code = PollExit(plant);
    if (plant_code >= 0) break;
    tcu_code = PollExit(tcu);
    if (tcu_code >= 0) {
      plant_was_stopped = IsStopped(plant);
      // A TCU killed in lockstep: the plant finds it silent itself, runs on alone as the car
      // does (valve drive off) and records it. Otherwise the plant must not run on without it.
      if (!plan.options.realtime && tcu_code >= kSignalled && !plant_was_stopped) {
        plant_code = WaitExit(plant, PlantFindsTcuLost(plan.options));
      }
      if (plant_code < 0) plant_code = Stop(plant, SIGTERM, kStopGrace);
      break;
    }
    if (stop.stopped()) {
      // The plant ends after its current tick with complete records (exit 5).
      plant_code = Stop(plant, SIGTERM, kStopGrace);
      break;
    }
    std::this_thread::sleep_for(kPoll);
  }
  const bool tcu_early = tcu_code >= 0;
  const bool plant_killed = !tcu_early && plant_code >= kSignalled;
  const bool tcu_was_stopped = !tcu_early && IsStopped(tcu);  // why the plant gave up
  if (plant_killed) {
    // The survivor: the TCU finds the plant silent, commands its safe state and records it.
    tcu_code = WaitExit(tcu, silence + kStopGrace);
  }
  if (tcu_code < 0) tcu_code = Stop(tcu, SIGTERM, kStopGrace);
  nlohmann::json tcu_json = ReadJsonFile(tcu_metrics);
  std::filesystem::remove(tcu_metrics);

  // Whole lines whatever ended the plant (a kill inside write(2) can leave a short write).
  const std::uintmax_t trimmed =
      TrimToWholeLines(out + "/trace.csv") + TrimToWholeLines(out + "/bus.log");
  nlohmann::json metrics = ReadJsonFile(out + "/metrics.json");
  if (!metrics.is_object()) metrics = MetricsWithoutThePlant(out, plan.scenario);
  nlohmann::json sil = DescribeRun(plan);
  sil["plant_exit"] = plant_code;
  sil["tcu_exit"] = tcu_code;
  if (stop.stopped()) sil["stopped"] = stop.reason();
  if (trimmed > 0) sil["trimmed_partial_line_bytes"] = trimmed;
  metrics["tcu"] = tcu_json;
  metrics["sil"] = sil;

  // The outcome as the whole run saw it, and which process went missing.
  std::string lost_message;
  if (stop.stopped()) {
    metrics["outcome"] = kOutcomeInterrupted;
  } else if (tcu_early || plant_killed) {
    metrics["outcome"] = kOutcomePeerLost;
    const char* who = tcu_early ? "dct-tcu" : "dct-plant";
    const int code = tcu_early ? tcu_code : plant_code;
    std::string status = DescribeStatus(code);
    if (tcu_early && tcu_json.is_object() && tcu_json.contains("peer_lost")) {
      // The TCU did not die: it took the plant for lost.
      who = "dct-plant";
      char limit[32];
      std::snprintf(limit, sizeof limit, "%g", tcu_options.idle_exit_s);
      status = std::string("silent for ") + limit + " s" +
               (plant_was_stopped ? " (the process was stopped, e.g. SIGSTOP)" : "");
    }
    metrics["lost"] = {{"process", who}, {"status", status}};
    lost_message = std::string(who) + " lost: " + status;
  } else if (!metrics.contains("outcome")) {
    metrics["outcome"] = kOutcomeFault;
  } else if (metrics["outcome"] == kOutcomePeerLost) {  // the plant found the TCU silent
    metrics["lost"] = {
        {"process", "dct-tcu"},
        {"status", tcu_was_stopped ? "silent (the process was stopped, e.g. SIGSTOP)" : "silent"}};
  }
  if (tcu_json.is_object() && tcu_json.contains("peer_lost")) {
    // The survivor's record: the state the TCU commanded once alone.
    nlohmann::json state = tcu_json["peer_lost"];
    state["source"] = "tcu";
    metrics["tcu_last_state"] = state;
  }
  if (!WriteFileAtomically(out + "/metrics.json", metrics.dump(2) + '\n', error)) {
    std::fprintf(stderr, "%s: %s\n", kProgram, error.c_str());
    return kExitWriteFailed;
  }
  if (stop.stopped()) {
    std::fprintf(stderr, "%s: %s; both processes stopped\n", kProgram, stop.Describe().c_str());
    return kExitStopped;
  }
  if (!lost_message.empty()) {
    std::fprintf(stderr, "%s: %s; the other process stopped, records complete up to there (%s)\n",
                 kProgram, lost_message.c_str(),
                 DescribeSafeState(metrics["tcu_last_state"]).c_str());
    if (tcu_early) {
      std::fprintf(stderr, "%s: dct-tcu exited early (%s); dct-plant stopped\n", kProgram,
                   DescribeStatus(tcu_code).c_str());
    }
    return kExitRunFailed;
  }
  if (plant_code != 0) {
    std::fprintf(stderr, "%s: dct-plant failed (%s)\n", kProgram,
                 DescribeStatus(plant_code).c_str());
    return PlantExitToCode(plant_code);
  }
  if (tcu_code != 0) {
    std::fprintf(stderr, "%s: dct-tcu failed (%s)\n", kProgram, DescribeStatus(tcu_code).c_str());
    return kExitRunFailed;
  }
  return kExitOk;
}

}  // namespace dct::sil::app
