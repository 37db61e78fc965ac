#pragma once
// Fault memory: one DTC (ISO 14229-1 3-byte DTC, SAE J2012 code + failure type byte) for every
// diagnostic the firmware detects (the catalogue's Diagnostic codes, dct/can/values.hpp), with
// the ISO 14229-1 Annex D status bits. The table and the bit rules are in docs/diagnostics.md.
//
// Test results come from the firmware's monitors (Record); an operation cycle starts at
// power-on and at every ECUReset (StartOperationCycle). Confirmation threshold 1: every fault
// the firmware detects latches its safe state or a degraded mode (the pressure sensor reading
// low), so the first failure confirms the DTC.
// Held in RAM and kept across ECUReset (not across a power cycle: no NV copy yet), no aging:
// a confirmed DTC stays until 0x14 clears it. Freestanding C++17, allocation-free.

#include <cstddef>
#include <cstdint>

namespace dct::uds {

// Status bits (ISO 14229-1 D.2).
inline constexpr std::uint8_t kTestFailed = 0x01;
inline constexpr std::uint8_t kTestFailedThisOperationCycle = 0x02;
inline constexpr std::uint8_t kPendingDtc = 0x04;
inline constexpr std::uint8_t kConfirmedDtc = 0x08;
inline constexpr std::uint8_t kTestNotCompletedSinceLastClear = 0x10;
inline constexpr std::uint8_t kTestFailedSinceLastClear = 0x20;
inline constexpr std::uint8_t kTestNotCompletedThisOperationCycle = 0x40;
// warningIndicatorRequested (0x80) is not supported.
inline constexpr std::uint8_t kStatusAvailabilityMask = 0x7F;
inline constexpr std::uint8_t kStatusAfterClear =
    kTestNotCompletedSinceLastClear | kTestNotCompletedThisOperationCycle;
inline constexpr std::uint32_t kAllDtcGroups = 0xFFFFFF;

struct DtcEntry {
  std::uint8_t diagnostic;  // can::Diagnostic code the firmware latches
  std::uint32_t dtc;        // 3 bytes: SAE J2012 DTC (2 bytes) and failure type byte
};

// The DTC table, in the order reports list it (docs/diagnostics.md has names and sources).
inline constexpr DtcEntry kDtcTable[] = {
    {0x01, 0x062F44},  // P062F-44 calibration read failed: EEPROM, data memory failure
    {0x02, 0x060254},  // P0602-54 calibration header: programming error, missing calibration
    {0x03, 0x060256},  // P0602-56 calibration layout version: invalid / incompatible config.
    {0x04, 0x060146},  // P0601-46 calibration CRC: memory checksum, calibration memory failure
    {0x05, 0x060264},  // P0602-64 calibration value out of range: signal plausibility failure
    {0x06, 0x060262},  // P0602-62 calibration table inconsistent: signal compare failure
    {0x07, 0x060652},  // P0606-52 not initialised: processor, not activated
    {0x08, 0x060255},  // P0602-55 unknown launch strategy: not configured
    {0x11, 0xD10087},  // U1100-87 PT_CLUTCH_FAST (DCT_IO) missing message
    {0x12, 0xD50083},  // U1500-83 PT_CLUTCH_FAST protection (E2E CRC) incorrect
    {0x13, 0xD50082},  // U1500-82 PT_CLUTCH_FAST alive counter incorrect
    {0x14, 0xD50081},  // U1500-81 PT_CLUTCH_FAST invalid serial data (length)
    {0x15, 0xD50086},  // U1500-86 PT_CLUTCH_FAST signal invalid (range)
    {0x21, 0xC10087},  // U0100-87 lost communication with ECM: missing message
    {0x22, 0xC40183},  // U0401-83 invalid data from ECM: protection incorrect
    {0x23, 0xC40182},  // U0401-82 invalid data from ECM: alive counter incorrect
    {0x24, 0xC40181},  // U0401-81 invalid data from ECM: invalid serial data
    {0x25, 0xC40186},  // U0401-86 invalid data from ECM: signal invalid
    {0x31, 0xC12187},  // U0121-87 lost communication with ABS/ESP: missing message
    {0x32, 0xC41583},  // U0415-83 invalid data from ABS/ESP: protection incorrect
    {0x33, 0xC41582},  // U0415-82 invalid data from ABS/ESP: alive counter incorrect
    {0x34, 0xC41581},  // U0415-81 invalid data from ABS/ESP: invalid serial data
    {0x35, 0xC41586},  // U0415-86 invalid data from ABS/ESP: signal invalid
    {0x40, 0x060648},  // P0606-48 internal error (assert hook): supervision software failure
    {0x41, 0x060647},  // P0606-47 started after a watchdog reset: watchdog / safety uC failure
    {0x42, 0x060692},  // P0606-92 a task missed its check-in: performance / incorrect operation
    {0x51, 0x229964},  // P2299-64 brake pedal / accelerator incompatible: plausibility failure
    {0x52, 0x072664},  // P0726-64 engine speed input range/performance: plausibility failure
    {0x53, 0x071664},  // P0716-64 input/turbine speed sensor A range/perf.: plausibility
    {0x54, 0x276664},  // P2766-64 input/turbine speed sensor B range/perf.: plausibility
    {0x55, 0x084122},  // P0841-22 pressure sensor A range/perf.: signal amplitude > maximum
    {0x56, 0x084622},  // P0846-22 pressure sensor B range/perf.: signal amplitude > maximum
    {0x57, 0x084121},  // P0841-21 pressure sensor A range/perf.: signal amplitude < minimum
    {0x58, 0x084621},  // P0846-21 pressure sensor B range/perf.: signal amplitude < minimum
    {0x59, 0xD5002A},  // U1500-2A PT_CLUTCH_FAST (DCT_IO) signal stuck in range (frozen)
    {0x5A, 0xC4012A},  // U0401-2A invalid data from ECM: signal stuck in range (frozen)
    {0x5B, 0xC4152A},  // U0415-2A invalid data from ABS/ESP: signal stuck in range (frozen)
    // SecOC (docs/secoc.md), behind the fixed layouts above (diagnostic_port.hpp indexes it):
    {0x09, 0x062F46},  // P062F-46 SecOC key store: EEPROM, calibration / parameter memory
    {0x26, 0xD40183},  // U1401-83 ECM frames fail their SecOC MAC (manufacturer code)
    {0x36, 0xD41583},  // U1415-83 ABS/ESP frames fail their SecOC MAC (manufacturer code)
};
inline constexpr std::size_t kDtcCount = sizeof(kDtcTable) / sizeof(kDtcTable[0]);
inline constexpr std::size_t kNoDtc = kDtcCount;
// The longest ReadDTCInformation answer, reportSupportedDTC (0x19 0x0A): 0x59 0x0A, the status
// availability mask, then DTC (3 bytes) and status per entry of the table.
inline constexpr std::size_t kDtcReportBytes = 3 + 4 * kDtcCount;

// Index of the DTC of a diagnostic code; kNoDtc when the code has none.
[[nodiscard]] constexpr std::size_t DtcIndexOf(std::uint8_t diagnostic) {
  for (std::size_t i = 0; i < kDtcCount; ++i) {
    if (kDtcTable[i].diagnostic == diagnostic) return i;
  }
  return kNoDtc;
}
// Index of a DTC number; kNoDtc when the table has none.
[[nodiscard]] constexpr std::size_t DtcIndexOfNumber(std::uint32_t dtc) {
  for (std::size_t i = 0; i < kDtcCount; ++i) {
    if (kDtcTable[i].dtc == dtc) return i;
  }
  return kNoDtc;
}

class DtcMemory {
 public:
  DtcMemory() { ClearAll(); }

  // A monitor's result for DTC `index` (out-of-range indices are ignored).
  void Record(std::size_t index, bool failed);
  // Power-on or ECUReset: testFailedThisOperationCycle and testNotCompletedThisOperationCycle
  // start over; pendingDTC is cleared for a DTC whose test ran without failing last cycle.
  void StartOperationCycle();
  // 0x14: kAllDtcGroups or one DTC number; false when the group names no DTC here.
  [[nodiscard]] bool Clear(std::uint32_t group);

  [[nodiscard]] std::uint8_t status(std::size_t index) const {
    return index < kDtcCount ? status_[index] : 0;
  }
  // DTCs whose status has a bit of `mask` set (ISO 14229-1: status & mask != 0).
  [[nodiscard]] std::size_t CountMatching(std::uint8_t mask) const;
  // How many times a DTC went from not failed to failed since the last clear (saturating).
  [[nodiscard]] std::uint8_t occurrences(std::size_t index) const {
    return index < kDtcCount ? occurrences_[index] : 0;
  }

 private:
  void ClearAll();

  std::uint8_t status_[kDtcCount] = {};
  std::uint8_t occurrences_[kDtcCount] = {};
};

}  // namespace dct::uds
