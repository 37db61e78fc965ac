#include "dct/hal_host/udp_wire.hpp"

#include <msgpack.hpp>

#include <cmath>
#include <cstring>
#include <string_view>

namespace dct::hal_host {

namespace {

constexpr std::uint32_t kMapSize = 11;

// A datagram claiming a 4-billion-element array would make msgpack allocate it before
// finding the bytes missing; python-can's map needs none of these beyond these sizes.
msgpack::unpack_limit WireLimits() {
  constexpr std::size_t kMaxArray = 16;
  constexpr std::size_t kMaxMap = 32;
  constexpr std::size_t kMaxStr = 256;
  constexpr std::size_t kMaxBin = 256;
  constexpr std::size_t kMaxExt = 0;
  constexpr std::size_t kMaxDepth = 4;
  return msgpack::unpack_limit(kMaxArray, kMaxMap, kMaxStr, kMaxBin, kMaxExt, kMaxDepth);
}
constexpr std::uint64_t kExtendedIdLimit = 1ULL << 29;

// A msgpack-cxx output stream over a fixed array (no heap per frame).
class FixedStream {
 public:
  explicit FixedStream(EncodedDatagram& out) : out_(out) { out_.size = 0; }
  void write(const char* bytes, std::size_t n) {
    // Capacity is sized for the fixed map; a frame never exceeds it (checked in tests).
    const std::size_t room = kMaxEncodedDatagram - out_.size;
    const std::size_t take = n < room ? n : room;
    std::memcpy(out_.bytes + out_.size, bytes, take);
    out_.size += take;
  }

 private:
  EncodedDatagram& out_;
};

// python's msgpack writes every float as float64 (0xCB + 8 big-endian bytes). msgpack-cxx's
// pack_double would write an integral value (0.0, 3.0) as an integer, and for values near 2^64
// converts out of uint64_t's range (undefined behaviour, found by fuzz_udp_wire), so the
// float64 is written here.
void PackFloat64(FixedStream& stream, double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  char buf[9];
  buf[0] = static_cast<char>(0xCBU);
  for (int i = 0; i < 8; ++i) {
    buf[1 + i] =
        static_cast<char>(static_cast<std::uint8_t>(bits >> (56U - 8U * static_cast<unsigned>(i))));
  }
  stream.write(buf, sizeof buf);
}

void PackKey(msgpack::packer<FixedStream>& pk, std::string_view key) {
  pk.pack_str(static_cast<std::uint32_t>(key.size()));
  pk.pack_str_body(key.data(), static_cast<std::uint32_t>(key.size()));
}

enum Key : unsigned {
  kTimestamp,
  kArbitrationId,
  kIsExtendedId,
  kIsRemoteFrame,
  kIsErrorFrame,
  kChannel,
  kDlc,
  kData,
  kIsFd,
  kBitrateSwitch,
  kErrorStateIndicator,
  kKeyCount
};
constexpr std::string_view kKeys[kKeyCount] = {"timestamp",
                                               "arbitration_id",
                                               "is_extended_id",
                                               "is_remote_frame",
                                               "is_error_frame",
                                               "channel",
                                               "dlc",
                                               "data",
                                               "is_fd",
                                               "bitrate_switch",
                                               "error_state_indicator"};

// The fields python-can's Message would be built from, with its defaults for missing keys.
struct Fields {
  double timestamp = 0.0;
  std::uint64_t id = 0;
  bool extended = true;  // python-can: a missing is_extended_id means True
  bool remote = false;
  bool error = false;
  bool fd = false;
  bool has_dlc = false;
  std::uint64_t dlc = 0;
  const char* data = nullptr;
  std::uint32_t data_size = 0;
};

bool AsBool(const msgpack::object& o, bool& out) {
  if (o.type != msgpack::type::BOOLEAN) return false;
  out = o.via.boolean;
  return true;
}

bool AsUnsigned(const msgpack::object& o, std::uint64_t& out) {
  if (o.type != msgpack::type::POSITIVE_INTEGER) return false;
  out = o.via.u64;
  return true;
}

bool AsNumber(const msgpack::object& o, double& out) {
  switch (o.type) {
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64:
      out = o.via.f64;
      return std::isfinite(out);
    case msgpack::type::POSITIVE_INTEGER:
      out = static_cast<double>(o.via.u64);
      return true;
    case msgpack::type::NEGATIVE_INTEGER:
      out = static_cast<double>(o.via.i64);
      return true;
    default:
      return false;
  }
}

WireError ReadField(unsigned key, const msgpack::object& v, Fields& f) {
  bool ok = true;
  bool ignored = false;
  switch (key) {
    case kTimestamp:
      ok = AsNumber(v, f.timestamp);
      break;
    case kArbitrationId:
      ok = AsUnsigned(v, f.id);
      break;
    case kIsExtendedId:
      ok = AsBool(v, f.extended);
      break;
    case kIsRemoteFrame:
      ok = AsBool(v, f.remote);
      break;
    case kIsErrorFrame:
      ok = AsBool(v, f.error);
      break;
    case kChannel:
      ok = v.type == msgpack::type::NIL || v.type == msgpack::type::STR ||
           v.type == msgpack::type::POSITIVE_INTEGER;
      break;
    case kDlc:
      if (v.type == msgpack::type::NIL) break;
      ok = AsUnsigned(v, f.dlc);
      f.has_dlc = ok;
      break;
    case kData:
      if (v.type == msgpack::type::NIL) break;
      ok = v.type == msgpack::type::BIN;
      if (ok) {
        f.data = v.via.bin.ptr;
        f.data_size = v.via.bin.size;
      }
      break;
    case kIsFd:
      ok = AsBool(v, f.fd);
      break;
    case kBitrateSwitch:
    case kErrorStateIndicator:
      ok = AsBool(v, ignored);
      break;
    default:
      return WireError::kUnknownKey;
  }
  return ok ? WireError::kNone : WireError::kWrongType;
}

WireError ReadMap(const msgpack::object& root, Fields& f) {
  if (root.type != msgpack::type::MAP) return WireError::kNotMap;
  bool seen[kKeyCount] = {};
  for (std::uint32_t i = 0; i < root.via.map.size; ++i) {
    const msgpack::object_kv& kv = root.via.map.ptr[i];
    if (kv.key.type != msgpack::type::STR) return WireError::kUnknownKey;
    const std::string_view name(kv.key.via.str.ptr, kv.key.via.str.size);
    unsigned key = kKeyCount;
    for (unsigned k = 0; k < kKeyCount; ++k) {
      if (kKeys[k] == name) key = k;
    }
    if (key == kKeyCount) return WireError::kUnknownKey;
    if (seen[key]) return WireError::kDuplicateKey;
    seen[key] = true;
    const WireError e = ReadField(key, kv.val, f);
    if (e != WireError::kNone) return e;
  }
  return WireError::kNone;
}

// python-can's Message._check, then this bus's restriction to classic 11-bit data frames.
WireError Classify(const Fields& f) {
  if (f.remote && f.error) return WireError::kErrorFrame;
  if (f.extended ? f.id >= kExtendedIdLimit : f.id > hal::kCanStandardIdMax) {
    return WireError::kIdOutOfRange;
  }
  const std::uint64_t dlc = f.has_dlc ? f.dlc : f.data_size;
  if (!f.remote && dlc != f.data_size) return WireError::kDlcMismatch;
  if (f.error) return WireError::kErrorFrame;
  if (f.remote) return WireError::kRemote;
  if (f.extended) return WireError::kExtended;
  if (f.fd) {
    return hal::IsCanFdLength(static_cast<std::uint32_t>(f.data_size)) ? WireError::kNone
                                                                       : WireError::kFd;
  }
  if (f.data_size > hal::kCanMaxDlc) return WireError::kTooLong;
  return WireError::kNone;
}

}  // namespace

const char* ToString(WireError error) {
  switch (error) {
    case WireError::kNone:
      return "none";
    case WireError::kMalformed:
      return "malformed or truncated msgpack";
    case WireError::kTrailingBytes:
      return "bytes after the msgpack map";
    case WireError::kNotMap:
      return "not a msgpack map";
    case WireError::kUnknownKey:
      return "unknown key";
    case WireError::kDuplicateKey:
      return "duplicate key";
    case WireError::kWrongType:
      return "value of the wrong type";
    case WireError::kDlcMismatch:
      return "dlc differs from len(data)";
    case WireError::kIdOutOfRange:
      return "arbitration id out of range";
    case WireError::kExtended:
      return "extended (29-bit) frame";
    case WireError::kRemote:
      return "remote frame";
    case WireError::kErrorFrame:
      return "error frame";
    case WireError::kFd:
      return "CAN FD frame longer than 16 bytes or of a length FD cannot have";
    case WireError::kTooLong:
      return "more than 8 data bytes";
  }
  return "unknown wire error";
}

EncodedDatagram EncodeDatagram(const hal::CanFrame& frame, double timestamp_s) {
  EncodedDatagram out{};
  FixedStream stream(out);
  msgpack::packer<FixedStream> pk(stream);
  const std::uint8_t limit = frame.fd ? hal::kCanFdMaxLength : hal::kCanMaxDlc;
  const std::uint8_t dlc = frame.dlc <= limit ? frame.dlc : limit;
  pk.pack_map(kMapSize);
  PackKey(pk, kKeys[kTimestamp]);
  PackFloat64(stream, timestamp_s);
  PackKey(pk, kKeys[kArbitrationId]);
  pk.pack_uint32(frame.id);
  PackKey(pk, kKeys[kIsExtendedId]);
  pk.pack_false();
  PackKey(pk, kKeys[kIsRemoteFrame]);
  pk.pack_false();
  PackKey(pk, kKeys[kIsErrorFrame]);
  pk.pack_false();
  PackKey(pk, kKeys[kChannel]);
  pk.pack_nil();
  PackKey(pk, kKeys[kDlc]);
  pk.pack_uint8(dlc);
  PackKey(pk, kKeys[kData]);
  pk.pack_bin(dlc);
  pk.pack_bin_body(reinterpret_cast<const char*>(frame.data), dlc);
  PackKey(pk, kKeys[kIsFd]);
  frame.fd ? pk.pack_true() : pk.pack_false();
  PackKey(pk, kKeys[kBitrateSwitch]);  // FD frames are sent with bit-rate switching
  frame.fd ? pk.pack_true() : pk.pack_false();
  PackKey(pk, kKeys[kErrorStateIndicator]);
  pk.pack_false();
  return out;
}

DecodedDatagram DecodeDatagram(std::span<const std::uint8_t> datagram) {
  DecodedDatagram result;
  Fields f;
  try {
    std::size_t offset = 0;
    const msgpack::object_handle handle =
        msgpack::unpack(reinterpret_cast<const char*>(datagram.data()), datagram.size(), offset,
                        nullptr, nullptr, WireLimits());
    if (offset != datagram.size()) {
      result.error = WireError::kTrailingBytes;
      return result;
    }
    result.error = ReadMap(handle.get(), f);
    if (result.error == WireError::kNone) result.error = Classify(f);
    if (result.error != WireError::kNone) return result;
    result.frame.id = static_cast<std::uint32_t>(f.id);
    result.frame.dlc = static_cast<std::uint8_t>(f.data_size);
    result.frame.fd = f.fd;
    if (f.data_size > 0) std::memcpy(result.frame.data, f.data, f.data_size);
    result.timestamp_s = f.timestamp;
  } catch (const std::exception&) {  // msgpack::unpack_error, insufficient_bytes, ...
    result.error = WireError::kMalformed;
  }
  return result;
}

}  // namespace dct::hal_host
