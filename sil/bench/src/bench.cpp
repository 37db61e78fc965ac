#include "dct/sil/bench/bench.hpp"

#include <atomic>
#include <chrono>
#include <thread>

#include "dct/hal_host/inproc_bus.hpp"
#include "dct/sil/plant_node/plant_core.hpp"
#include "dct/sil/tcu/calibration_choice.hpp"

namespace dct::sil {
namespace {

// The stepper with its probe taken after every step, and the scripted tester's frames added
// to the tick they are due in.
class ProbedStepper final : public TcuStepper {
 public:
  ProbedStepper(TcuStepper& inner, std::vector<TcuProbe>& probes,
                const std::vector<TesterFrame>& tester)
      : inner_(inner), probes_(probes), tester_(tester) {}
  void Step(std::uint64_t now_us, std::span<const hal::CanFrame> rx,
            std::vector<hal::CanFrame>& tx) override {
    constexpr std::uint64_t kTickPeriod_us = 1000;
    if (next_ < tester_.size() && tester_[next_].tick * kTickPeriod_us <= now_us) {
      rx_.assign(rx.begin(), rx.end());
      while (next_ < tester_.size() && tester_[next_].tick * kTickPeriod_us <= now_us) {
        rx_.push_back(tester_[next_++].frame);
      }
      inner_.Step(now_us, rx_, tx);
    } else {
      inner_.Step(now_us, rx, tx);
    }
    probes_.push_back(inner_.Probe());
  }
  [[nodiscard]] nlohmann::json Stats() const override { return inner_.Stats(); }
  [[nodiscard]] TcuProbe Probe() const override { return inner_.Probe(); }
  bool Finish(std::string& error) override { return inner_.Finish(error); }

 private:
  TcuStepper& inner_;
  std::vector<TcuProbe>& probes_;
  const std::vector<TesterFrame>& tester_;
  std::size_t next_ = 0;
  std::vector<hal::CanFrame> rx_;
};

struct Ran {
  PlantRunResult plant;
  TcuRunResult tcu;
  std::string transport = "direct";
};

Ran RunDirect(const Launch& launch, PlantCore& core, TcuStepper& tcu, const Observers& observers) {
  Ran ran;
  ran.plant = RunPlantDirect(core, tcu, observers, launch.stop);
  ran.tcu.metrics = {{"mode", "lockstep"},
                     {"lockstep", {{"ticks", ran.plant.run["lockstep"]["ticks"]}}},
                     {"board", tcu.Stats()}};
  return ran;
}

Ran RunOverInprocBus(const Launch& launch, PlantCore& core, TcuStepper& tcu,
                     const Observers& observers) {
  auto bus = hal_host::InprocBus::Create();
  auto plant_end = bus->Connect("inproc:sil/plant");
  auto tcu_end = bus->Connect("inproc:sil/tcu");
  Ran ran;
  ran.transport = tcu_end->name();
  if (launch.link == Link::kInprocRealtime) {  // the TCU paced by its own 1 kHz clock
    std::atomic<bool> tcu_stop{false};
    std::thread tcu_thread(
        [&] { ran.tcu = RunTcuRealtime(*tcu_end, tcu, tcu_stop, std::chrono::milliseconds{0}); });
    ran.plant = RunPlantRealtime(core, *plant_end, observers, launch.stop);
    tcu_stop = true;
    tcu_thread.join();
    return ran;
  }
  // The TCU serviced by the plant's link in the same thread whenever it waits.
  LockstepTcuLink tcu_link(*tcu_end);
  const LockstepPlantLink::Pump pump = [&] {
    if (ran.tcu.ok && !ServiceTcuOnce(tcu_link, tcu)) {
      ran.tcu.ok = false;
      ran.tcu.error = tcu_link.error();
    }
  };
  ran.plant = RunPlantLockstep(core, *plant_end, launch.lockstep, pump, observers, launch.stop);
  ran.tcu.metrics = LockstepTcuMetrics(tcu_link, tcu);
  return ran;
}

}  // namespace

std::optional<Launch> LoadLaunch(const std::string& scenario_path, std::string& error) {
  const ScenarioResult loaded = LoadScenarioFile(scenario_path);
  if (!loaded.scenario) {
    error = loaded.error;
    return std::nullopt;
  }
  Launch launch;
  launch.scenario = *loaded.scenario;
  const auto params = PlantParamsFor(launch.scenario, error);
  if (!params) return std::nullopt;
  launch.params = *params;
  const CalibrationChoice cal =
      ChooseCalibration(launch.scenario.calibration, launch.scenario.calibration_overrides);
  if (!cal.ok) {
    error = scenario_path + ": " + cal.error;
    return std::nullopt;
  }
  launch.calibration = cal.block;
  return launch;
}

LaunchResult RunLaunch(const Launch& launch, const Observers& observers) {
  LaunchResult result;
  for (const FaultSpec& f : launch.faults) {
    if (IsProcessFault(f)) {  // it would signal this process, not a dct-plant
      result.error = "fault '" + f.text + "': kill and stop need the dct-plant process";
      return result;
    }
  }
  auto core =
      PlantCore::Create(launch.scenario, launch.params, launch.faults, launch.keys, result.error);
  if (!core) return result;
  FirmwareInit fw = MakeFirmware(launch.arithmetic, launch.calibration, &launch.keys,
                                 launch.corrupt_calibration, launch.record_path, launch.adaptation);
  result.calibration_ok = fw.calibration_ok;
  result.tcu.reserve(static_cast<std::size_t>(core->duration_ticks()));
  ProbedStepper tcu(*fw.stepper, result.tcu, launch.tester);
  RowCollector rows;
  Observers all = observers;
  all.push_back(&rows);
  const Ran ran = launch.link == Link::kDirect ? RunDirect(launch, *core, tcu, all)
                                               : RunOverInprocBus(launch, *core, tcu, all);
  result.started = true;
  result.ok = ran.plant.ok && ran.tcu.ok;
  result.stopped = ran.plant.stopped;
  result.error = ran.plant.ok ? ran.tcu.error : ran.plant.error;
  result.rows = rows.Take();
  result.metrics = RunMetricsJson(*core, result.rows, ran.plant.frames_logged, ran.plant.run);
  result.metrics["tcu"] = TcuMetrics(ran.tcu.metrics, ran.transport, fw.calibration_ok,
                                     StrategyName(launch.calibration), ran.tcu.ok, ran.tcu.error);
  if (!ran.tcu.ok && result.metrics.value("outcome", "") == kOutcomeCompleted) {
    result.metrics["outcome"] = kOutcomeFault;  // the TCU's link failed under a running plant
  }
  if (launch.metrics_extra.is_object()) result.metrics.update(launch.metrics_extra);
  if (!tcu.Finish(result.record_error) && result.record_error.empty())
    result.record_error = "cannot write " + launch.record_path;
  std::string error;
  if (!FinishObservers(observers, result.metrics, error)) result.write_error = error;
  return result;
}

}  // namespace dct::sil
