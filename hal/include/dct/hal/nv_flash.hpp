#pragma once
// The flash (or EEPROM) device under NV storage: erasable sectors, programmed in units, read
// back. A board implements it for its part; RedundantNv (dct/hal/redundant_nv.hpp) keeps two
// copies of the NV image on it so a power loss never loses both (docs/porting.md, "NV").
//
//   std::size_t sector_size() const;   bytes per erase sector (a multiple of program_size())
//   std::size_t sector_count() const;
//   std::size_t program_size() const;  bytes per program unit: Program offsets and lengths
//                                      are multiples of it (1, 2, 4 or 8)
//   Status Erase(std::size_t sector);  every byte of the sector reads kNvErased afterwards
//   Status Program(std::size_t offset, const std::uint8_t* src, std::size_t length);
//       only erased bytes; kOutOfRange past the device, kInvalidArgument when misaligned
//   Status Read(std::size_t offset, std::uint8_t* dst, std::size_t length) const;
// An interrupted Erase or Program (power loss) may leave any of its bytes in any state; the
// operations before it are complete.

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "dct/hal/status.hpp"

namespace dct::hal {

inline constexpr std::uint8_t kNvErased = 0xFF;

template <typename T, typename = void>
struct IsNvFlashImpl : std::false_type {};
template <typename T>
struct IsNvFlashImpl<
    T, std::void_t<decltype(std::declval<const T&>().sector_size()),
                   decltype(std::declval<const T&>().sector_count()),
                   decltype(std::declval<const T&>().program_size()),
                   decltype(std::declval<T&>().Erase(std::size_t{})),
                   decltype(std::declval<T&>().Program(
                       std::size_t{}, std::declval<const std::uint8_t*>(), std::size_t{})),
                   decltype(std::declval<const T&>().Read(
                       std::size_t{}, std::declval<std::uint8_t*>(), std::size_t{}))>>
    : std::true_type {};
template <typename T>
inline constexpr bool IsNvFlash = IsNvFlashImpl<T>::value;

}  // namespace dct::hal
