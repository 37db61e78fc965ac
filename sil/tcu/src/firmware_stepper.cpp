#include "sil/firmware_stepper.hpp"

#include "sil/sil_board.hpp"
#include "tcu/application.hpp"

namespace dct::sil {
namespace {

template <class Arith>
class FirmwareStepper final : public TcuStepper {
 public:
  bool Init(const tcu::CalibrationBlock& calibration, bool corrupt_nv) {
    std::uint8_t bytes[tcu::kCalibrationBlockBytes] = {};
    tcu::SerialiseCalibration(calibration, bytes);
    if (corrupt_nv) bytes[tcu::kCalibrationHeaderBytes] ^= 0x01U;
    hal::IgnoreError(board_.nv.Write(0, bytes, sizeof bytes));
    return hal::IsOk(app_.Init());
  }

  void Step(std::uint64_t now_us, std::span<const hal::CanFrame> rx,
            std::vector<hal::CanFrame>& tx) override {
    for (hal::CanFrame f : rx) {
      f.timestamp_us = now_us;  // the board's clock, not the transport's receive time
      board_.can.Push(f);
    }
    board_.tick.Set(now_us);
    app_.Poll();
    hal::CanFrame solenoid;
    if (board_.solenoids.PackFrame(solenoid)) {
      solenoid.timestamp_us = now_us;
      tx.push_back(solenoid);  // the 1 ms frame first, as the solenoid driver is written first
    }
    for (hal::CanFrame& f : board_.can.outbox()) {
      f.timestamp_us = now_us;
      tx.push_back(f);
    }
    board_.can.outbox().clear();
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
            {"diagnostic_code", app_.diagnostic()}};
  }

 private:
  SilBoard board_;
  tcu::Application<SilBoard, Arith> app_{board_};
};

template <class Arith>
FirmwareInit Make(const tcu::CalibrationBlock& calibration, bool corrupt_nv) {
  auto stepper = std::make_unique<FirmwareStepper<Arith>>();
  const bool ok = stepper->Init(calibration, corrupt_nv);
  return {std::move(stepper), ok};
}

}  // namespace

FirmwareInit MakeFirmware(Arithmetic arithmetic, const tcu::CalibrationBlock& calibration,
                          bool corrupt_nv) {
  return arithmetic == Arithmetic::kFixed ? Make<tcu::FixedArith>(calibration, corrupt_nv)
                                          : Make<tcu::FloatArith>(calibration, corrupt_nv);
}

}  // namespace dct::sil
