// The DIDs' byte formats; see dct/uds/data_identifiers.hpp and docs/diagnostics.md.

#include "dct/uds/data_identifiers.hpp"

#include "dct/uds/identification.hpp"

namespace dct::uds {
namespace {

// A bounded big-endian writer: every Put is checked against the capacity once, at the end.
class Record {
 public:
  Record(std::uint8_t* out, std::size_t capacity) : out_(out), capacity_(capacity) {}
  void U8(std::uint32_t v) {
    if (n_ < capacity_) out_[n_] = static_cast<std::uint8_t>(v & 0xFFU);
    ++n_;
  }
  void U16(std::uint32_t v) {
    U8(v >> 8);
    U8(v);
  }
  void S16(std::int16_t v) { U16(static_cast<std::uint16_t>(v)); }
  void U32(std::uint32_t v) {
    U16(v >> 16);
    U16(v);
  }
  template <std::size_t N>
  void Text(const char (&s)[N]) {
    for (std::size_t i = 0; i + 1 < N; ++i) U8(static_cast<std::uint8_t>(s[i]));
  }
  [[nodiscard]] bool fits() const { return n_ <= capacity_; }
  [[nodiscard]] std::size_t size() const { return n_; }

 private:
  std::uint8_t* out_;
  std::size_t capacity_;
  std::size_t n_ = 0;
};

bool Fill(std::uint16_t did, const LiveData& v, const DtcMemory& dtcs, Record& r) {
  switch (did) {
    case 0xF187:
      r.Text(kSparePartNumber);
      return true;
    case 0xF189:
      r.Text(kSoftwareVersion);
      return true;
    case 0xF18C:
      r.Text(kSerialNumber);
      return true;
    case 0xF190:
      r.Text(kVin);
      return true;
    case 0xF197:
      r.Text(kSystemName);
      return true;
    case 0xF1A0:  // software version number and the build's arithmetic
      for (std::uint8_t b : kSoftwareVersionNumber) r.U8(b);
      r.U8(v.arithmetic);
      return true;
    case 0xF1A1:  // calibration: layout version, CRC-32 as stored, strategy, accepted
      r.U16(v.calibration_version);
      r.U32(v.calibration_crc);
      r.U8(v.strategy);
      r.U8(v.calibration_ok ? 1U : 0U);
      return true;
    case 0x0100:  // launch state
      r.U8(v.phase);
      r.U8(v.mode);
      r.U8(v.fault_latched ? 1U : 0U);
      r.U8(v.diagnostic);
      return true;
    case 0x0101:
      r.U16(v.clutch_pressure_kPa[0]);
      r.U16(v.clutch_pressure_kPa[1]);
      return true;
    case 0x0102:
      r.U16(v.pressure_target_kPa[0]);
      r.U16(v.pressure_target_kPa[1]);
      return true;
    case 0x0103:
      r.U16(v.solenoid_current_100uA[0]);
      r.U16(v.solenoid_current_100uA[1]);
      return true;
    case 0x0104:
      r.S16(v.slip_speed_10mrad_s[0]);
      r.S16(v.slip_speed_10mrad_s[1]);
      return true;
    case 0x0105:
      r.U16(v.engine_speed_100mrad_s);
      r.S16(v.output_speed_10mrad_s);
      r.S16(v.wheel_speed_10mrad_s);
      return true;
    case 0x0106:
      r.U16(v.torque_target_100mNm[0]);
      r.U16(v.torque_target_100mNm[1]);
      return true;
    case 0x0107:
      r.U8(v.pedal_half_percent);
      r.U8(v.brake_pressed ? 1U : 0U);
      return true;
    case 0x0110:  // counters
      r.U32(v.clutch_task_runs);
      r.U32(v.overruns);
      r.U32(v.send_failures);
      r.U16(v.launches);
      r.U8(static_cast<std::uint32_t>(dtcs.CountMatching(kConfirmedDtc)));
      return true;
    default:
      return false;
  }
}

}  // namespace

DidResult WriteDataRecord(std::uint16_t did, const LiveData& live, const DtcMemory& dtcs,
                          std::uint8_t* out, std::size_t capacity, std::size_t& written) {
  Record r(out, capacity);
  written = 0;
  if (!Fill(did, live, dtcs, r)) return DidResult::kUnknown;
  if (!r.fits()) return DidResult::kTooLong;
  written = r.size();
  return DidResult::kOk;
}

}  // namespace dct::uds
