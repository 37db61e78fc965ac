#pragma once
// Non-volatile storage holding the calibration block (flash sector or EEPROM on a target,
// a file or a byte array on the host).
//
//   std::size_t size() const;
//   Status Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const;
//   Status Write(std::size_t offset, const std::uint8_t* src, std::size_t length);
//       kOutOfRange when offset + length > size().

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "dct/hal/status.hpp"

namespace dct::hal {

template <typename T, typename = void>
struct IsNvStorageImpl : std::false_type {};
template <typename T>
struct IsNvStorageImpl<T, std::void_t<decltype(std::declval<const T&>().Read(
                              std::size_t{}, std::declval<std::uint8_t*>(), std::size_t{}))>>
    : std::true_type {};
template <typename T>
inline constexpr bool IsNvStorage = IsNvStorageImpl<T>::value;

}  // namespace dct::hal
