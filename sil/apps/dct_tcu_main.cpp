// dct-tcu: the TCU firmware on the host HAL, on a CAN bus. Lockstep by default (steps once
// per SIL_SYNC tick from dct-plant); --realtime runs it every 1 ms of CLOCK_MONOTONIC.
// Runs until SIGINT/SIGTERM (dct-sil sends it when the plant is done) or --idle-exit.
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "app_common.hpp"
#include "dct/calibration/image.hpp"
#include "dct/can/messages.hpp"
#include "dct/hal_host/address.hpp"
#include "dct/sil/crash_safe_file.hpp"
#include "dct/sil/faults.hpp"
#include "dct/sil/keys.hpp"
#include "dct/sil/tcu/calibration_choice.hpp"
#include "dct/sil/tcu/firmware_stepper.hpp"
#include "dct/sil/tcu_runner.hpp"
#include "exit_codes.hpp"
#include "node_options.hpp"

namespace dct::sil {
namespace {

constexpr const char* kProgram = "dct-tcu";

// The calibration image of --calibration (the firmware's default without it), or empty
// after printing why.
std::optional<tcu::CalibrationBlock> LoadOrReport(const app::TcuOptions& o) {
  if (o.calibration_image.empty()) return tcu::DefaultCalibration();
  const calibration::Loaded cal = calibration::ReadImageFile(o.calibration_image);
  if (!cal.ok) {
    std::fprintf(stderr, "%s: --calibration %s\n", kProgram, cal.error.c_str());
    return std::nullopt;
  }
  return cal.block;
}

// --fault: kill:dct-tcu@T or stop:dct-tcu@T (one), or empty after printing why not.
std::optional<TcuSelfFault> SelfFaultOrReport(const std::vector<std::string>& specs) {
  const auto faults = app::ParseFaultsOrReport(kProgram, specs);
  if (!faults) return std::nullopt;
  TcuSelfFault self;
  for (const FaultSpec& f : *faults) {
    if (!IsTcuProcessFault(f) || self.signal != 0) {
      std::fprintf(stderr,
                   "%s: --fault %s: dct-tcu takes one kill:dct-tcu@T or stop:dct-tcu@T; the "
                   "plant's faults are dct-plant's\n",
                   kProgram, f.text.c_str());
      return std::nullopt;
    }
    self = {f.tick, ProcessFaultSignal(f)};
  }
  return self;
}

int Run(int argc, char** argv) {
  CLI::App cli{
      "dct-tcu: the DCT launch-control firmware on the host HAL, talking CAN.\n"
      "Lockstep (default): steps once per SIL_SYNC tick sent by dct-plant.\n"
      "Example: dct-calibration --toml cal.toml --output cal.bin && dct-tcu --bus udp "
      "--calibration cal.bin\n"
      "Exit codes: 0 ok, 1 run failed, 2 bad option or input file, 3 cannot open bus, "
      "4 cannot write --metrics or --record-io.",
      kProgram};
  app::TcuOptions o;
  app::AddTcuOptions(cli, o);
  if (const auto code = app::ParseCommandLine(cli, kProgram, argc, argv)) return *code;
  const auto self_fault = SelfFaultOrReport(o.faults);
  if (!self_fault) return app::kExitUsage;

  const auto cal = LoadOrReport(o);
  if (!cal) return app::kExitUsage;
  std::optional<secoc::KeyFile> keys;
  if (!o.key_file.empty()) {
    keys = app::LoadKeysOrReport(kProgram, o.key_file);
    if (!keys) return app::kExitUsage;
  }
  if ((!o.record_path.empty() && !app::CheckOutputFile(kProgram, "--record-io", o.record_path)) ||
      (!o.metrics_path.empty() && !app::CheckOutputFile(kProgram, "--metrics", o.metrics_path))) {
    return app::kExitCannotOpen;
  }
  const auto address = app::ResolveBusOrReport(kProgram, o.bus);
  if (!address) return app::kExitUsage;
  hal_host::OpenedTransport t = hal_host::OpenTransport(*address, "tcu");
  if (!t.transport) {
    std::fprintf(stderr, "%s: --bus %s: %s\n", kProgram, address->c_str(), t.error.c_str());
    return app::kExitCannotOpen;
  }
  FirmwareInit fw = MakeFirmware(replay::ArithmeticFromName(o.arithmetic), *cal,
                                 keys ? &*keys : nullptr, o.corrupt_calibration, o.record_path);
  if (!fw.calibration_ok) {
    const char* name = can::ValueNameOf(can::tcu_status::kDiagnosticCode, fw.diagnostic);
    std::fprintf(stderr,
                 "%s: %s rejected by the firmware: running in its safe state (diagnostic "
                 "0x%02X %s latched)\n",
                 kProgram, keys ? "calibration block" : "no --key-file: the empty key store",
                 fw.diagnostic, name != nullptr ? name : "?");
  }
  app::InstallStopHandlers();
  const auto idle = std::chrono::milliseconds(static_cast<long>(o.idle_exit_s * 1000.0));
  const TcuRunResult r =
      o.realtime ? RunTcuRealtime(*t.transport, *fw.stepper, app::g_stop, idle, *self_fault)
                 : RunTcuLockstep(*t.transport, *fw.stepper, app::g_stop, idle, *self_fault);
  std::string record_error;
  const bool recorded = fw.stepper->Finish(record_error);
  const nlohmann::json m = TcuMetrics(r.metrics, t.transport->name(), fw.calibration_ok,
                                      StrategyName(*cal), r.ok, r.error);
  if (!o.metrics_path.empty()) {
    std::string write_error;
    if (!WriteFileAtomically(o.metrics_path, m.dump(2) + '\n', write_error)) {
      std::fprintf(stderr, "%s: --metrics %s: cannot write\n", kProgram, o.metrics_path.c_str());
      return app::kExitWriteFailed;
    }
  }
  if (const std::string notice = DescribeIntrusions(r.metrics, "the plant's"); !notice.empty()) {
    std::fprintf(stderr,
                 "%s: %s (dropped, never given to the firmware; counted in metrics.json "
                 "tcu.lockstep)\n",
                 kProgram, notice.c_str());
  }
  if (!r.ok) {
    std::fprintf(stderr, "%s: %s\n", kProgram, r.error.c_str());
    return app::kExitRunFailed;
  }
  if (const auto lost = r.metrics.find("peer_lost"); lost != r.metrics.end()) {
    std::fprintf(stderr,
                 "%s: no plant traffic for %g s (--idle-exit): the plant is gone; the firmware "
                 "then commanded: %s\n",
                 kProgram, o.idle_exit_s, app::DescribeSafeState(*lost).c_str());
  }
  if (!recorded) {
    std::fprintf(stderr, "%s: --record-io: %s\n", kProgram, record_error.c_str());
    return app::kExitWriteFailed;
  }
  return app::kExitOk;
}

}  // namespace
}  // namespace dct::sil

int main(int argc, char** argv) {
  return dct::sil::Run(argc, argv);
}
