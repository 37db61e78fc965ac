#pragma once
// The windowed watchdog the 1 ms task services. A target resets when a kick comes later than
// the board's timeout after the previous one, or before its window opens (a loop that runs away
// and kicks too fast is as broken as one that stops). The firmware kicks at the end of each
// 1 ms run, and only when every task has checked in (dct/tcu/task_supervisor.hpp); so a loop
// that stops is caught by the timeout and a task that stops running by the withheld kick.
// After a reset the board says why, so the firmware can record an unexpected one.
//
//   void Kick();
//   ResetCause LastResetCause() const;  // why the core last came out of reset
//
// The window and timeout are board configuration (docs/porting.md); the values below are the
// ones the firmware's 1 ms period is designed for, and the memory test double enforces them.

#include <cstdint>
#include <type_traits>
#include <utility>

namespace dct::hal {

enum class ResetCause : std::uint8_t {
  kPowerOn = 0,   // supply came up (or a host process started)
  kWatchdog = 1,  // the watchdog bit: a kick was late, early or withheld
  kSoftware = 2,  // a requested reset (e.g. a board's reset after an ECUReset)
  kOther = 3,     // a pin reset, brown-out, lockup: whatever the board cannot tell apart
};

// A kick earlier than this after the previous one is a fault (window open at half the period).
inline constexpr std::uint32_t kWatchdogWindowOpen_us = 500;
// A kick later than this is a fault: five 1 ms periods, so one or two overruns of a loaded
// target do not reset it, and a stopped loop leaves the outputs unserviced at most 5 ms.
inline constexpr std::uint32_t kWatchdogTimeout_us = 5000;

template <typename T, typename = void>
struct IsWatchdogImpl : std::false_type {};
template <typename T>
struct IsWatchdogImpl<T, std::void_t<decltype(std::declval<T&>().Kick()),
                                     decltype(std::declval<const T&>().LastResetCause())>>
    : std::bool_constant<
          std::is_same_v<decltype(std::declval<const T&>().LastResetCause()), ResetCause>> {};
template <typename T>
inline constexpr bool IsWatchdog = IsWatchdogImpl<T>::value;

}  // namespace dct::hal
