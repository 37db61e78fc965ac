#pragma once
// A debounce counter: a check's condition must hold for `limit` consecutive samples before
// the check fails; one sample without it starts the count again. The count saturates at the
// limit, so a failed check stays failed for as long as its condition holds.

#include <cstdint>

namespace dct::tcu {

class Debounce {
 public:
  // One sample; true once the condition has held for `limit` samples in a row.
  bool Step(bool condition, std::uint16_t limit) {
    if (!condition) {
      count_ = 0;
    } else if (count_ < limit) {
      ++count_;
    }
    return condition && count_ >= limit;
  }
  void Reset() { count_ = 0; }
  [[nodiscard]] std::uint16_t count() const { return count_; }

 private:
  std::uint16_t count_ = 0;
};

}  // namespace dct::tcu
