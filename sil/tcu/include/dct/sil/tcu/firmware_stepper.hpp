#pragma once
// The firmware (tcu::Application) on the SIL board, as a TcuStepper: one build per
// arithmetic, both compiled into dct-tcu and chosen with --arithmetic.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dct/replay_host/record_file.hpp"
#include "dct/secoc/key_file.hpp"
#include "dct/sil/tcu_runner.hpp"
#include "dct/tcu/calibration.hpp"

namespace dct::sil {

// The firmware build: the replay format's enum, which records it (named by
// replay::ArithmeticName / ArithmeticFromName). kUnknown is not a build: MakeFirmware takes
// kFloat or kFixed.
using Arithmetic = replay::Arithmetic;

struct FirmwareInit {
  std::unique_ptr<TcuStepper> stepper;
  bool calibration_ok = false;  // false: Init() reported a bad block (firmware in safe state)
  std::uint8_t diagnostic = 0;  // what Init() latched (a calibration code or KEY_STORE)
};

// Writes `calibration` into NV (serialised with its CRC) and runs Init().
// corrupt_nv flips one byte of the stored block first (tests the firmware's CRC check).
// adaptation: the adaptation's NV record (tcu::kAdaptationBlockBytes, as a previous run's
// Stats()["adaptation"]["nv_hex"] left it) written at tcu::kAdaptationNvOffset; empty: blank.
// record_path non-empty: every HAL call of Init() and each Poll() is recorded (hal/replay
// format, docs/porting.md) and written by TcuStepper::Finish().
// keys: the SecOC keys written as the NV key store (tcu::kKeyStoreNvOffset); null: none (the
// firmware latches KEY_STORE and stays in its safe state).
[[nodiscard]] FirmwareInit MakeFirmware(Arithmetic arithmetic,
                                        const tcu::CalibrationBlock& calibration,
                                        const secoc::KeyFile* keys, bool corrupt_nv = false,
                                        const std::string& record_path = "",
                                        const std::vector<std::uint8_t>& adaptation = {});

}  // namespace dct::sil
