// bench_realtime: how well the real-time SIL keeps its 1 kHz period, against a bare 1 kHz
// clock_nanosleep loop on a thread of its own measured over the same seconds (so both see the
// same host). The SIL is dct-sil --inproc --realtime's run (plant and TCU on two threads) of the
// standard launch; all three loops run SCHED_FIFO where permitted (dct/sil/realtime_scheduling).
// A benchmark, not a test: the figures are its counters (wake-up lateness median / p99 / max in
// us of the bare loop, the plant and the TCU; stalls = wake-ups a whole period late or more;
// sil_p99_over_bare = the worse SIL loop's p99 over the bare loop's; tcu_faults = 1 when the
// TCU latched a fault during the run (read from the trace, TCU_STATUS as the plant saw it)).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "dct/sil/bench/bench.hpp"
#include "dct/sil/pacer.hpp"
#include "dct/sil/realtime_scheduling.hpp"
#include "dct/sil/tick.hpp"
#include "sil_test_util.hpp"

namespace {

// The bare loop: the pacer with no work, until `stop`.
nlohmann::json BareLoop(const std::atomic<bool>& stop) {
  (void)dct::sil::EnterRealtimeScheduling("bench_realtime");
  dct::sil::Pacer pacer(dct::sil::kTickPeriod_ns);
  pacer.Start();
  while (!stop.load()) pacer.WaitNext();
  return pacer.Report();
}

// True when a row of trace.csv shows the TCU's fault flag set.
bool TraceShowsAFault(const std::string& path) {
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  std::stringstream cols(header);
  std::string name;
  int column = -1;
  for (int i = 0; std::getline(cols, name, ','); ++i) {
    if (name == "tcu_fault_bool") column = i;
  }
  if (column < 0) return true;  // unreadable: counted against the run
  std::string row;
  while (std::getline(in, row)) {
    std::stringstream cells(row);
    std::string cell;
    for (int i = 0; std::getline(cells, cell, ','); ++i) {
      if (i == column && cell != "0") return true;
    }
  }
  return false;
}

void BM_RealtimePacingAgainstABareLoop(benchmark::State& state) {
  std::string error;
  const auto launch = dct::sil::LoadLaunch(dct::sil::test::Scenario("launch_50_flat_two"), error);
  if (!launch) {
    state.SkipWithError(error.c_str());
    return;
  }
  dct::sil::Launch run = *launch;
  run.link = dct::sil::Link::kInprocRealtime;
  const std::string out = std::string(DCT_SIL_BIN_DIR) + "/bench-out/realtime";
  nlohmann::json bare;
  nlohmann::json metrics;
  bool faulted = false;
  for (auto _ : state) {
    dct::sil::ResultFiles files;
    if (!files.Open(out, "can0", error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    std::atomic<bool> stop{false};
    std::thread reference([&] { bare = BareLoop(stop); });
    const dct::sil::LaunchResult r = dct::sil::RunLaunch(run, files.observers());
    stop = true;
    reference.join();
    if (!r.ok) {
      state.SkipWithError(("the real-time SIL run failed: " + r.error).c_str());
      return;
    }
    if (!r.write_error.empty()) {
      state.SkipWithError(r.write_error.c_str());
      return;
    }
    metrics = r.metrics;
    faulted = TraceShowsAFault(out + "/trace.csv");
  }
  const auto late = [](const nlohmann::json& pacing, const char* q) {
    return pacing["wakeup_late_us"][q].get<double>();
  };
  const nlohmann::json& plant = metrics["run"]["pacing"];
  const nlohmann::json& tcu = metrics["tcu"]["pacing"];
  state.counters["bare_median_us"] = late(bare, "median");
  state.counters["bare_p99_us"] = late(bare, "p99");
  state.counters["bare_max_us"] = late(bare, "max");
  state.counters["bare_stalls"] = bare["stalls"]["count"].get<double>();
  state.counters["plant_median_us"] = late(plant, "median");
  state.counters["plant_p99_us"] = late(plant, "p99");
  state.counters["plant_max_us"] = late(plant, "max");
  state.counters["plant_stalls"] = plant["stalls"]["count"].get<double>();
  state.counters["tcu_median_us"] = late(tcu, "median");
  state.counters["tcu_p99_us"] = late(tcu, "p99");
  state.counters["tcu_max_us"] = late(tcu, "max");
  state.counters["tcu_stalls"] = tcu["stalls"]["count"].get<double>();
  const double sil_p99 = std::max(late(plant, "p99"), late(tcu, "p99"));
  state.counters["sil_p99_over_bare"] = sil_p99 / std::max(1.0, late(bare, "p99"));
  state.counters["tcu_faults"] = faulted ? 1.0 : 0.0;
}
BENCHMARK(BM_RealtimePacingAgainstABareLoop)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
