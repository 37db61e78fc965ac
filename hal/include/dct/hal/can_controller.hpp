#pragma once
// The CAN controller the firmware sends and receives through.
//
// Compile-time binding: a backend is any class with these members (no virtual dispatch on
// the 1 ms path). `IsCanController<T>` checks the shape where the firmware is instantiated.
//
//   Status Send(const CanFrame& frame);   // queue for transmission; kResourceExhausted if full
//   Status Receive(CanFrame& out);        // next accepted frame; kNotFound when none is waiting
//   Status SetAcceptanceFilter(std::uint8_t index, std::uint32_t id, std::uint32_t mask);
//                                         // accept frames with (frame.id & mask) == (id & mask)
//
// Received frames carry timestamp_us from the same clock as MonotonicTick::NowUs().

#include <cstdint>
#include <type_traits>
#include <utility>

#include "dct/hal/can_frame.hpp"
#include "dct/hal/status.hpp"

namespace dct::hal {

inline constexpr std::uint8_t kCanAcceptanceFilterCount = 8;

template <typename T, typename = void>
struct IsCanControllerImpl : std::false_type {};
template <typename T>
struct IsCanControllerImpl<
    T, std::void_t<decltype(std::declval<T&>().Send(std::declval<const CanFrame&>())),
                   decltype(std::declval<T&>().Receive(std::declval<CanFrame&>())),
                   decltype(std::declval<T&>().SetAcceptanceFilter(std::uint8_t{}, std::uint32_t{},
                                                                   std::uint32_t{}))>>
    : std::bool_constant<
          std::is_same_v<decltype(std::declval<T&>().Send(std::declval<const CanFrame&>())),
                         Status> &&
          std::is_same_v<decltype(std::declval<T&>().Receive(std::declval<CanFrame&>())), Status>> {
};
template <typename T>
inline constexpr bool IsCanController = IsCanControllerImpl<T>::value;

}  // namespace dct::hal
