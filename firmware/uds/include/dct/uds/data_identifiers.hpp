#pragma once
// ReadDataByIdentifier (0x22) records: the DIDs the TCU serves and their byte formats
// (big-endian, as UDS carries every multi-byte value; docs/diagnostics.md has the table).
// A pure function over LiveData and the fault memory, so tests and the fuzz set call it alone.
// Freestanding C++17.

#include <cstddef>
#include <cstdint>

#include "dct/uds/dtc_memory.hpp"
#include "dct/uds/live_data.hpp"

namespace dct::uds {

enum class DidResult : std::uint8_t { kOk, kUnknown, kTooLong };

// Writes the record of `did` (the data only, not the DID) at out[0..capacity); `written` gets
// its length. kUnknown: not a DID of this server; kTooLong: it does not fit `capacity`.
[[nodiscard]] DidResult WriteDataRecord(std::uint16_t did, const LiveData& live,
                                        const DtcMemory& dtcs, std::uint8_t* out,
                                        std::size_t capacity, std::size_t& written);

}  // namespace dct::uds
