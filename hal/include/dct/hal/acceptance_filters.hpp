#pragma once
// The acceptance filters of a CAN controller as the HAL defines them (can_controller.hpp):
// kCanAcceptanceFilterCount slots; a frame passes when any set slot matches
// (id & mask) == (filter id & mask), and every frame passes while no slot is set. One
// implementation for the boards that filter in software (memory test double, SIL board).

#include <cstdint>

#include "dct/hal/can_controller.hpp"
#include "dct/hal/status.hpp"

namespace dct::hal {

class AcceptanceFilters {
 public:
  [[nodiscard]] Status Set(std::uint8_t index, std::uint32_t id, std::uint32_t mask) {
    if (index >= kCanAcceptanceFilterCount) return Status::kInvalidArgument;
    slots_[index] = {true, id, mask};
    return Status::kOk;
  }
  [[nodiscard]] bool Accepts(std::uint32_t id) const {
    bool any = false;
    for (const Slot& s : slots_) {
      if (!s.used) continue;
      any = true;
      if ((id & s.mask) == (s.id & s.mask)) return true;
    }
    return !any;
  }

 private:
  struct Slot {
    bool used = false;
    std::uint32_t id = 0;
    std::uint32_t mask = 0;
  };
  Slot slots_[kCanAcceptanceFilterCount] = {};
};

}  // namespace dct::hal
