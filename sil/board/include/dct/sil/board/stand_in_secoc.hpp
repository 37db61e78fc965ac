#pragma once
// The TCU process's I/O adapter for the wiring stand-ins (docs/secoc.md, "The wiring
// stand-ins"): PT_CLUTCH_FAST, PT_CLUTCH_THERMAL and TCU_SOLENOID_CMD are wires on a board, so
// the firmware never authenticates them (its 1 ms step has no room for two more MACs, and a
// wire needs none). On the SIL's shared host bus any process could send them, so the SIL's
// boundary does: the plant secures the sensor frames with DCT_IO's key and checks the solenoid
// frame with the TCU's; this adapter, between the bus and the SIL board, checks the sensor
// frames before the board's receive queue and secures the solenoid frame the board's driver
// packs. The firmware gets and gives the classic frames a board's I/O would, so its inputs,
// its replay record and its instruction counts are those of a board.

#include <cstdint>

#include "dct/can/messages.hpp"
#include "dct/crypto/cmac.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/secoc/key_file.hpp"
#include "dct/secoc/secured_pdu.hpp"

namespace dct::sil {

struct StandInRxCounts {
  std::uint64_t accepted = 0;
  std::uint64_t wrong_length = 0;  // not a 12-byte CAN FD frame (e.g. a classic forgery)
  std::uint64_t wrong_mac = 0;     // no valid MAC for a fresh freshness value: forged
  std::uint64_t stale = 0;         // a valid MAC for an old freshness value: a replay
  std::uint64_t unkeyed = 0;       // dropped because the adapter has no keys
};

class StandInSecOc {
 public:
  StandInSecOc() = default;
  StandInSecOc(const StandInSecOc&) = delete;  // the SecOC state refers to the keys
  StandInSecOc& operator=(const StandInSecOc&) = delete;

  // Takes the TCU's and DCT_IO's keys; false (and nothing verifies or is sent) without both.
  bool SetKeys(const secoc::KeyFile& keys);
  [[nodiscard]] bool keyed() const { return keyed_; }

  // A frame from the bus. A stand-in sensor frame passes only with a valid MAC for a fresh
  // freshness value and becomes the classic frame the firmware expects; any other stand-in
  // frame is dropped and counted (false). Frames of other ids pass unchanged (true).
  bool Open(hal::CanFrame& frame);
  // TCU_SOLENOID_CMD as the board's driver packed it: its secured CAN FD frame. False (not to
  // be sent) without keys or with the freshness counter spent.
  bool Secure(hal::CanFrame& frame);

  [[nodiscard]] const StandInRxCounts& pt_clutch_fast() const { return fast_counts_; }
  [[nodiscard]] const StandInRxCounts& pt_clutch_thermal() const { return thermal_counts_; }
  [[nodiscard]] std::uint64_t solenoid_cmd_sent() const { return solenoid_sent_; }
  [[nodiscard]] std::uint64_t solenoid_cmd_unsent() const { return solenoid_unsent_; }

 private:
  bool keyed_ = false;
  crypto::Cmac tcu_key_;
  crypto::Cmac io_key_;
  secoc::Transmitter solenoid_tx_{tcu_key_, can::kTcuSolenoidCmd.e2e_data_id};
  secoc::Receiver fast_rx_{io_key_, can::kPtClutchFast.e2e_data_id};
  secoc::Receiver thermal_rx_{io_key_, can::kPtClutchThermal.e2e_data_id};
  StandInRxCounts fast_counts_;
  StandInRxCounts thermal_counts_;
  std::uint64_t solenoid_sent_ = 0;
  std::uint64_t solenoid_unsent_ = 0;
};

}  // namespace dct::sil
