#include "dct/sil/tcu/firmware_stepper.hpp"

#include <cstdio>
#include <string>
#include <type_traits>
#include <utility>

#include "dct/replay_host/recorder.hpp"
#include "dct/sil/board/sil_board.hpp"
#include "dct/sil/board/stand_in_secoc.hpp"
#include "dct/tcu/application.hpp"

namespace dct::sil {
namespace {

// kRecord: the firmware sees the board through hal/replay's RecordingBoard, which reports
// every HAL call to a Recorder (dct-tcu --record-io; replayed on the MCU target).
template <class Arith, bool kRecord>
class FirmwareStepper final : public TcuStepper {
  struct NoWrapper {
    NoWrapper(SilBoard&, replay::Recorder&) {}
  };
  using Wrapper = std::conditional_t<kRecord, replay::RecordingBoard<SilBoard>, NoWrapper>;
  using AppBoard = std::conditional_t<kRecord, replay::RecordingBoard<SilBoard>, SilBoard>;

 public:
  explicit FirmwareStepper(std::string record_path) : record_path_(std::move(record_path)) {}

  bool Init(const tcu::CalibrationBlock& calibration, const secoc::KeyFile* keys, bool corrupt_nv,
            const std::vector<std::uint8_t>& adaptation) {
    // The NV image (tcu/key_store_nv.hpp): calibration, the adaptation's record if one was
    // learnt before, the SecOC keys; a corrupt image has one calibration value bit flipped.
    static_assert(tcu::kNvImageBytes <= SilNv::kSize, "the SIL's NV holds the TCU's layout");
    std::uint8_t key_store[secoc::kKeyStoreRecordBytes] = {};
    const bool have_keys = keys != nullptr && secoc::SerialiseKeyStore(*keys, key_store);
    std::uint8_t bytes[tcu::kNvImageBytes] = {};
    tcu::ComposeNvImage(
        calibration, adaptation.size() == tcu::kAdaptationBlockBytes ? adaptation.data() : nullptr,
        have_keys ? key_store : nullptr, bytes);
    if (corrupt_nv) bytes[tcu::kCalibrationHeaderBytes] ^= 0x01U;
    hal::IgnoreError(board_.nv.Write(0, bytes, sizeof bytes));
    if (keys != nullptr) (void)stand_ins_.SetKeys(*keys);  // unkeyed: no stand-in passes
    if constexpr (kRecord) {
      rec_.Open(std::is_same_v<Arith, tcu::FixedArith> ? replay::Arithmetic::kFixed
                                                       : replay::Arithmetic::kFloat,
                bytes, sizeof bytes);
      rec_.BeginStep(board_.tick.NowUs());
    }
    const bool ok = hal::IsOk(app_.Init());
    if constexpr (kRecord) rec_.EndStep();
    return ok;
  }

  [[nodiscard]] std::uint8_t diagnostic() const { return app_.diagnostic(); }

  bool Finish(std::string& error) override {
    if constexpr (kRecord) {
      if (!rec_.Close(record_path_)) {
        error = "--record-io " + record_path_ + ": " + rec_.error();
        return false;
      }
    }
    (void)error;
    return true;
  }

  void Step(std::uint64_t now_us, std::span<const hal::CanFrame> rx,
            std::vector<hal::CanFrame>& tx) override {
    for (hal::CanFrame f : rx) {
      f.timestamp_us = now_us;  // the board's clock, not the transport's receive time
      // The wiring stand-ins' SecOC is the SIL's boundary, not the firmware's: a sensor
      // frame without a valid, fresh MAC never reaches the board (counted, metrics "secoc").
      if (stand_ins_.Open(f)) board_.can.Push(f);
    }
    board_.tick.Set(now_us);
    if constexpr (kRecord) rec_.BeginStep(now_us);
    app_.Poll();
    if constexpr (kRecord) rec_.EndStep();
    if (app_.fault_latched() && latched_at_us_ < 0) latched_at_us_ = static_cast<double>(now_us);
    hal::CanFrame solenoid;
    if (board_.solenoids.PackFrame(solenoid) && stand_ins_.Secure(solenoid)) {
      solenoid.timestamp_us = now_us;
      tx.push_back(solenoid);  // the 1 ms frame first, as the solenoid driver is written first
    }
    for (hal::CanFrame& f : board_.can.outbox()) {
      f.timestamp_us = now_us;
      tx.push_back(f);
    }
    board_.can.outbox().clear();
  }

  [[nodiscard]] TcuProbe Probe() const override {
    TcuProbe p;
    p.phase = static_cast<int>(app_.phase());
    p.fault_latched = app_.fault_latched();
    p.diagnostic = app_.diagnostic();
    p.overruns = app_.overrun_count();
    p.throttle_request_active = app_.throttle_request_active();
    p.throttle_request = tcu::ToDouble(app_.throttle_request());
    p.clutch_torque_target_Nm[0] = tcu::ToDouble(app_.clutch_torque_target(0));
    p.clutch_torque_target_Nm[1] = tcu::ToDouble(app_.clutch_torque_target(1));
    p.pressure_target_Pa[0] = tcu::ToDouble(app_.controller().pressure_target[0]);
    p.pressure_target_Pa[1] = tcu::ToDouble(app_.controller().pressure_target[1]);
    return p;
  }

  [[nodiscard]] nlohmann::json Stats() const override {
    return {{"arithmetic", Arith::kName},
            {"clutch_task_runs", app_.clutch_task_runs()},
            {"overruns", app_.overrun_count()},
            {"send_failures", app_.send_failures()},
            {"watchdog_kicks", board_.watchdog.kicks()},
            {"rx_overflow", board_.can.rx_overflow()},
            {"tx_overflow", board_.can.tx_overflow()},
            {"final_phase", static_cast<int>(app_.phase())},
            {"fault_latched", app_.fault_latched()},
            {"diagnostic_code", app_.diagnostic()},
            // The board's time of the first Poll() that ended with the fault latched (the
            // fault campaign's detection time; null without a fault).
            {"fault_latched_at_s",
             latched_at_us_ < 0 ? nlohmann::json(nullptr) : nlohmann::json(latched_at_us_ * 1e-6)},
            {"recorded_steps", kRecord ? rec_.step_count() : 0U},
            {"secoc", SecOc()},
            {"adaptation", Adaptation()}};
  }

  // The SecOC checks of the secured frames the firmware received (docs/secoc.md).
  [[nodiscard]] nlohmann::json SecOc() const {
    nlohmann::json j = {{"keys_ok", app_.keys_ok()}};
    const std::pair<const char*, tcu::SecuredRx> messages[] = {
        {"ENGINE_STATUS", tcu::SecuredRx::kEngineStatus},
        {"VEHICLE_STATUS", tcu::SecuredRx::kVehicleStatus}};
    for (const auto& [name, m] : messages) {
      const tcu::SecOcRxCounts c = app_.secoc_counts(m);
      j[name] = {{"accepted", c.accepted},
                 {"wrong_mac", c.wrong_mac},
                 {"stale", c.stale},
                 {"wrong_length", c.wrong_length},
                 {"superseded", c.superseded}};
    }
    // The wiring stand-ins, checked and secured by the SIL's I/O adapter, not the firmware.
    const std::pair<const char*, const StandInRxCounts*> stand_ins[] = {
        {"PT_CLUTCH_FAST", &stand_ins_.pt_clutch_fast()},
        {"PT_CLUTCH_THERMAL", &stand_ins_.pt_clutch_thermal()}};
    for (const auto& [name, c] : stand_ins) {
      j[name] = {{"checked_by", "sil_adapter"},     {"accepted", c->accepted},
                 {"wrong_mac", c->wrong_mac},       {"stale", c->stale},
                 {"wrong_length", c->wrong_length}, {"unkeyed", c->unkeyed}};
    }
    j["TCU_SOLENOID_CMD"] = {{"secured_by", "sil_adapter"},
                             {"sent", stand_ins_.solenoid_cmd_sent()},
                             {"unsent", stand_ins_.solenoid_cmd_unsent()}};
    j["stand_ins_keyed"] = stand_ins_.keyed();
    return j;
  }

  // What the adaptation holds at the end of the run, and its NV record as hex (the input of
  // the next run of the same vehicle: dct-sil --adaptation-in).
  [[nodiscard]] nlohmann::json Adaptation() const {
    const tcu::Adaptation<Arith>& a = app_.adaptation();
    nlohmann::json j = {{"source", static_cast<int>(app_.adaptation_source())}};
    for (int k = 0; k < 2; ++k) {
      j["clutch" + std::to_string(k + 1)] = {
          {"kiss_pressure_Pa", tcu::ToDouble(a.kiss_pressure(k))},
          {"friction_factor", tcu::ToDouble(a.friction(k))},
          {"launches", a.launches(k)},
          {"mu_slope_per_rad_s", 1e-6 * a.mu_slope_e6(k)},
          {"slope_launches", a.slope_launches(k)},
          {"judder_prone", a.judder_prone(k)}};
    }
    std::uint8_t nv[tcu::kAdaptationBlockBytes] = {};
    std::string hex;
    if (hal::IsOk(board_.nv.Read(tcu::kAdaptationNvOffset, nv, sizeof nv))) {
      char two[3];
      for (std::uint8_t b : nv) {
        std::snprintf(two, sizeof two, "%02x", b);
        hex += two;
      }
    }
    j["nv_hex"] = hex;
    return j;
  }

 private:
  AppBoard& app_board() {
    if constexpr (kRecord) {
      return wrapper_;
    } else {
      return board_;
    }
  }

  std::string record_path_;
  double latched_at_us_ = -1.0;  // board time of the first step ending with a latched fault
  SilBoard board_;
  StandInSecOc stand_ins_;  // between the bus and the board (see Step)
  replay::Recorder rec_;
  Wrapper wrapper_{board_, rec_};
  tcu::Application<AppBoard, Arith> app_{app_board()};
};

template <class Arith, bool kRecord>
FirmwareInit Make(const tcu::CalibrationBlock& calibration, const secoc::KeyFile* keys,
                  bool corrupt_nv, const std::string& record_path,
                  const std::vector<std::uint8_t>& adaptation) {
  auto stepper = std::make_unique<FirmwareStepper<Arith, kRecord>>(record_path);
  const bool ok = stepper->Init(calibration, keys, corrupt_nv, adaptation);
  const std::uint8_t diagnostic = stepper->diagnostic();
  return {std::move(stepper), ok, diagnostic};
}

template <class Arith>
FirmwareInit MakeFor(const tcu::CalibrationBlock& calibration, const secoc::KeyFile* keys,
                     bool corrupt_nv, const std::string& record_path,
                     const std::vector<std::uint8_t>& adaptation) {
  return record_path.empty()
             ? Make<Arith, false>(calibration, keys, corrupt_nv, record_path, adaptation)
             : Make<Arith, true>(calibration, keys, corrupt_nv, record_path, adaptation);
}

}  // namespace

FirmwareInit MakeFirmware(Arithmetic arithmetic, const tcu::CalibrationBlock& calibration,
                          const secoc::KeyFile* keys, bool corrupt_nv,
                          const std::string& record_path,
                          const std::vector<std::uint8_t>& adaptation) {
  return arithmetic == Arithmetic::kFixed
             ? MakeFor<tcu::FixedArith>(calibration, keys, corrupt_nv, record_path, adaptation)
             : MakeFor<tcu::FloatArith>(calibration, keys, corrupt_nv, record_path, adaptation);
}

}  // namespace dct::sil
