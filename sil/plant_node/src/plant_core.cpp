#include "dct/sil/plant_node/plant_core.hpp"

#include <algorithm>
#include <string>

#include "dct/can/messages.hpp"
#include "dct/sil/launch_metrics.hpp"

namespace dct::sil {
namespace {

static_assert(kTickPeriod_s == plant::kExchangePeriod_s,
              "the SIL's tick is the plant's exchange period");

nlohmann::json BridgeJson(const BridgeCounters& c) {
  return {{"applied", c.applied},
          {"unknown_id", c.unknown_id},
          {"wrong_length", c.wrong_length},
          {"e2e_rejected", c.e2e_rejected},
          {"out_of_range", c.out_of_range},
          {"secoc_not_authentic", c.not_authentic},
          {"secoc_replayed", c.replayed},
          {"secoc_engine_status_sent", c.engine_status_sent},
          {"secoc_vehicle_status_sent", c.vehicle_status_sent},
          {"secoc_pt_clutch_fast_sent", c.pt_clutch_fast_sent},
          {"secoc_pt_clutch_thermal_sent", c.pt_clutch_thermal_sent},
          {"secoc_solenoid_accepted", c.solenoid_accepted},
          {"secoc_solenoid_not_authentic", c.solenoid_not_authentic},
          {"secoc_solenoid_replayed", c.solenoid_replayed},
          {"solenoid_timeouts", c.solenoid_timeouts},
          {"engine_request_timeouts", c.engine_request_timeouts}};
}

nlohmann::json FaultsJson(const nlohmann::json& specs, const FaultCounters& c) {
  return {{"specs", specs},
          {"dropped_frames", c.dropped},
          {"corrupted_frames", c.corrupted},
          {"delayed_frames", c.delayed},
          {"frozen_frames", c.frozen},
          {"out_of_range_frames", c.out_of_range},
          {"offset_frames", c.offset},
          {"forged_frames", c.forged},
          {"replayed_frames", c.replayed},
          {"flooded_frames", c.flooded}};
}

}  // namespace

std::unique_ptr<PlantCore> PlantCore::Create(Scenario scenario, const plant::PlantParams& params,
                                             std::vector<FaultSpec> faults,
                                             const secoc::KeyFile& keys, std::string& error) {
  if (!PlantBridge::HasKeys(keys)) {
    error = "the key file needs the keys of TCU, ECM, ESP and DCT_IO";
    return nullptr;
  }
  auto plant = plant::Plant::Create(params);
  if (!plant.ok()) {
    error = "plant parameters: " + plant.error();
    return nullptr;
  }
  return std::unique_ptr<PlantCore>(new PlantCore(
      std::move(scenario), params, std::move(plant).value(), std::move(faults), keys));
}

PlantCore::PlantCore(Scenario scenario, const plant::PlantParams& params, plant::Plant plant,
                     std::vector<FaultSpec> faults, const secoc::KeyFile& keys)
    : scenario_(std::move(scenario)),
      vehicle_{params.vehicle.mass_kg, params.engine.idle_speed_rad_s},
      plant_(std::move(plant)),
      bridge_(keys),
      faults_(std::move(faults)) {
  switches_.launch_mode_request = static_cast<std::uint8_t>(scenario_.launch_mode);
  inputs_.road_grade = scenario_.road_grade;
}

void PlantCore::BeginTick(std::uint64_t tick, std::vector<hal::CanFrame>& out,
                          std::vector<std::uint32_t>& lose_once) {
  const double t = static_cast<double>(tick) * kTickPeriod_s;
  inputs_.pedal_position = scenario_.pedal.At(t);
  inputs_.brake_torque_Nm = scenario_.brake_torque_Nm.At(t);
  inputs_.road_grade = scenario_.road_grade;
  hal::CanFrame frames[kMaxSensorFramesPerTick];
  const std::size_t n =
      bridge_.PackSensorFrames(tick, plant_.outputs(), inputs_, switches_, frames);
  out.assign(frames, frames + n);
  for (hal::CanFrame& f : out) f.timestamp_us = tick * kTickPeriod_us;
  lose_once = faults_.Apply(tick, out);
  for (hal::CanFrame& f : out) {
    if (!bridge_.Secure(f)) ++unsendable_;
  }
  if (unsendable_ > 0) {  // a spent freshness counter: the frame cannot be sent
    out.erase(std::remove_if(out.begin(), out.end(),
                             [](const hal::CanFrame& f) {
                               const can::MessageSpec* m = can::FindMessage(f.id);
                               return m != nullptr && m->secured && !f.fd;
                             }),
              out.end());
  }
  faults_.ApplyOnBus(tick, out);  // a foreign node's frames: forged, replayed
}

void PlantCore::OnTcuFrame(const hal::CanFrame& frame, std::uint64_t tick) {
  bridge_.ApplyTcuFrame(frame, tick * kTickPeriod_us);  // rejected frames are counted there
  tcu_frames_.push_back(frame);
}

TraceRow PlantCore::EndTick(std::uint64_t tick) {
  // A foreign node's frames of the TCU's ids (forge, replay), after the TCU's own of the tick.
  const std::size_t genuine = tcu_frames_.size();
  faults_.ApplyOnReceive(tick, tcu_frames_);
  for (std::size_t i = genuine; i < tcu_frames_.size(); ++i) {
    bridge_.ApplyTcuFrame(tcu_frames_[i], tick * kTickPeriod_us);
  }
  tcu_frames_.clear();
  bridge_.UpdateActuators(tick * kTickPeriod_us, inputs_);
  const TraceRow row = MakeRow();
  plant_.Advance(inputs_);
  return row;
}

TraceRow PlantCore::MakeRow() const {
  const plant::PlantOutputs& o = plant_.outputs();
  const TcuStatusView& s = bridge_.tcu_status();
  TraceRow r;
  r.time_s = o.time_s;
  r.engine_speed_rad_s = o.engine_speed_rad_s;
  r.drum_speed_rad_s = o.drum_speed_rad_s;
  r.hub1_speed_rad_s = o.input_shaft1_speed_rad_s;
  r.hub2_speed_rad_s = o.input_shaft2_speed_rad_s;
  r.output_shaft_speed_rad_s = o.output_shaft_speed_rad_s;
  r.vehicle_speed_m_s = o.vehicle_speed_m_s;
  r.vehicle_accel_m_s2 = o.vehicle_accel_m_s2;
  r.jerk_m_s3 = o.jerk_m_s3;
  r.clutch1_pressure_Pa = o.clutch1_pressure_Pa;
  r.clutch2_pressure_Pa = o.clutch2_pressure_Pa;
  r.clutch1_torque_Nm = o.clutch1_torque_Nm;
  r.clutch2_torque_Nm = o.clutch2_torque_Nm;
  r.clutch1_slip_rad_s = o.clutch1_slip_rad_s;
  r.clutch2_slip_rad_s = o.clutch2_slip_rad_s;
  r.clutch1_state = static_cast<int>(o.clutch1_state);
  r.clutch2_state = static_cast<int>(o.clutch2_state);
  r.engine_torque_Nm = o.engine_torque_Nm;
  r.throttle = o.throttle_position;
  r.throttle_request = inputs_.throttle_request;
  r.throttle_request_active = inputs_.throttle_request_active ? 1 : 0;
  r.pedal = inputs_.pedal_position;
  r.brake_torque_Nm = inputs_.brake_torque_Nm;
  r.solenoid1_current_A = inputs_.solenoid1_current_A;
  r.solenoid2_current_A = inputs_.solenoid2_current_A;
  r.tcu_phase = s.phase;
  r.tcu_fault = s.fault_latched ? 1 : 0;
  r.tcu_diagnostic = s.diagnostic_code;
  r.clutch1_temperature_C = o.clutch1_temperature_C;
  r.clutch2_temperature_C = o.clutch2_temperature_C;
  r.hill_hold_torque_Nm = o.hill_hold_torque_Nm;
  return r;
}

nlohmann::json PlantCore::Summary() const {
  const plant::EnergyAccounts e = plant_.energy();
  nlohmann::json faults = nlohmann::json::array();
  for (const FaultSpec& f : faults_.faults()) faults.push_back(f.text);
  nlohmann::json summary = {
      {"scenario",
       {{"name", scenario_.name},
        {"source", scenario_.source},
        {"launch_mode", ToString(scenario_.launch_mode)},
        {"grade_percent", scenario_.road_grade * 100.0},  // the scenario's road.grade_percent
        {"duration_s", scenario_.duration_s},
        {"calibration", scenario_.calibration}}},
      {"bridge", BridgeJson(bridge_.counters())},
      {"faults", FaultsJson(faults, faults_.counters())},
      {"plant",
       {{"engine_work_J", e.engine_work_J},
        {"clutch1_friction_J", e.clutch1_friction_J},
        {"clutch2_friction_J", e.clutch2_friction_J},
        {"clutch1_cooling_J", e.clutch1_cooling_J},
        {"clutch2_cooling_J", e.clutch2_cooling_J},
        {"energy_residual_J", e.Residual_J()}}}};
  const TcuAdaptationView& a = bridge_.tcu_adaptation();
  if (a.received) {  // the last TCU_ADAPTATION the plant received, as the bus carries it
    for (int k = 0; k < 2; ++k) {
      summary["tcu_adaptation"]["clutch" + std::to_string(k + 1)] = {
          {"kiss_pressure_Pa", a.kiss_pressure_Pa[k]},
          {"friction_factor", a.friction_factor[k]},
          {"launches", a.adapted_launches[k]}};
    }
  }
  const TcuMuSlopeView& ms = bridge_.tcu_mu_slope();
  if (ms.received) {  // the last TCU_MU_SLOPE the plant received, as the bus carries it
    for (int k = 0; k < 2; ++k) {
      summary["tcu_mu_slope"]["clutch" + std::to_string(k + 1)] = {
          {"mu_slope_per_rad_s", ms.mu_slope_per_rad_s[k]},
          {"judder_prone", ms.judder_prone[k]},
          {"slope_launches", ms.slope_launches[k]}};
    }
  }
  const TcuThermalView& th = bridge_.tcu_thermal();
  if (th.received) {  // the last TCU_CLUTCH_THERMAL the plant received
    summary["tcu_thermal"] = {{"clutch1_temperature_C", th.temperature_C[0]},
                              {"clutch2_temperature_C", th.temperature_C[1]},
                              {"clutch1_derated", th.derated[0]},
                              {"clutch2_derated", th.derated[1]},
                              {"launch_derating", th.launch_derating},
                              {"temperature_valid", th.temperature_valid}};
  }
  return summary;
}

nlohmann::json TcuLastStateJson(const std::vector<TraceRow>& rows) {
  if (rows.empty()) return nullptr;
  const TraceRow& r = rows.back();
  return {{"source", "plant"},  // what the plant last received from the TCU and applied
          {"time_s", r.time_s},
          {"phase", r.tcu_phase},
          {"fault_latched", r.tcu_fault != 0},
          {"diagnostic", r.tcu_diagnostic},
          {"solenoid1_current_A", r.solenoid1_current_A},
          {"solenoid2_current_A", r.solenoid2_current_A}};
}

nlohmann::json RunMetricsJson(const PlantCore& core, const std::vector<TraceRow>& rows,
                              std::uint64_t frames_logged, const nlohmann::json& run) {
  nlohmann::json m = core.Summary();
  const LaunchMetrics launch = ComputeLaunchMetrics(rows);
  m["launch"] = ToJson(launch);
  m["comfort"] = ToJson(ComputeComfortMetrics(rows, launch, core.vehicle()));
  double peak1_C = rows.empty() ? 0.0 : rows.front().clutch1_temperature_C;
  double peak2_C = rows.empty() ? 0.0 : rows.front().clutch2_temperature_C;
  for (const TraceRow& r : rows) {
    peak1_C = std::max(peak1_C, r.clutch1_temperature_C);
    peak2_C = std::max(peak2_C, r.clutch2_temperature_C);
  }
  m["plant"]["clutch1_peak_temperature_C"] = peak1_C;
  m["plant"]["clutch2_peak_temperature_C"] = peak2_C;
  m["bus_log_lines"] = frames_logged;
  m["trace_rows"] = rows.size();
  m["run"] = run;
  if (run.is_object() && run.contains("outcome")) {
    m["outcome"] = run["outcome"];
    m["run"].erase("outcome");
  }
  m["tcu_last_state"] = TcuLastStateJson(rows);
  return m;
}

std::optional<plant::PlantParams> PlantParamsFor(const Scenario& scenario, std::string& error) {
  auto params = plant::ParamsFromToml(scenario.plant_overrides, plant::DefaultParams());
  if (!params.ok()) {
    error = scenario.source + ": plant: " + params.error();
    return std::nullopt;
  }
  return params.value();
}

}  // namespace dct::sil
