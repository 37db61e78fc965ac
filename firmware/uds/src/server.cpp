// The UDS server's services; see dct/uds/server.hpp and docs/diagnostics.md.

#include "dct/uds/server.hpp"

#include "dct/uds/data_identifiers.hpp"

namespace dct::uds {

struct Server::Reply {
  std::size_t length = 0;  // positive response bytes written
  Nrc nrc = Nrc::kServiceNotSupported;
  bool negative = false;
  bool suppress = false;  // suppressPosRspMsgIndicationBit was set
};

namespace {

using Reply = Server::Reply;

constexpr std::uint8_t kDtcFormatIso14229 = 0x01;  // DTCFormatIdentifier
constexpr std::uint8_t kReportNumberByMask = 0x01;
constexpr std::uint8_t kReportByMask = 0x02;
constexpr std::uint8_t kReportSupported = 0x0A;
constexpr std::uint8_t kRequestSeed = 0x01;
constexpr std::uint8_t kSendKey = 0x02;
constexpr std::size_t kNegativeResponseBytes = 3;

Reply Negative(Nrc nrc) {
  Reply r;
  r.negative = true;
  r.nrc = nrc;
  return r;
}
Reply Positive(std::size_t length, bool suppress = false) {
  Reply r;
  r.length = length;
  r.suppress = suppress;
  return r;
}

std::uint8_t Response(Sid sid) {
  return static_cast<std::uint8_t>(static_cast<std::uint8_t>(sid) + kPositiveResponseOffset);
}

void PutU16(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>((v >> 8) & 0xFFU);
  p[1] = static_cast<std::uint8_t>(v & 0xFFU);
}
void PutU32(std::uint8_t* p, std::uint32_t v) {
  PutU16(p, v >> 16);
  PutU16(p + 2, v);
}

bool DisturbsLaunch(const LiveData& live) {
  return live.vehicle_moving || live.launch_active;
}

// NRCs a functionally addressed request never gets (ISO 14229-1 7.5).
bool SuppressedForFunctional(Nrc nrc) {
  return nrc == Nrc::kServiceNotSupported || nrc == Nrc::kSubFunctionNotSupported ||
         nrc == Nrc::kRequestOutOfRange || nrc == Nrc::kServiceNotSupportedInActiveSession ||
         static_cast<std::uint8_t>(nrc) == 0x7E;  // subFunctionNotSupportedInActiveSession
}

Reply TesterPresent(const std::uint8_t* req, std::size_t n, std::uint8_t* out) {
  if (n < 2) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  if ((req[1] & kSubFunctionMask) != 0) return Negative(Nrc::kSubFunctionNotSupported);
  if (n != 2) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  out[0] = Response(Sid::kTesterPresent);
  out[1] = 0x00;
  return Positive(2, (req[1] & kSuppressPositiveResponse) != 0);
}

Reply ClearDiagnosticInformation(const std::uint8_t* req, std::size_t n, DtcMemory& dtcs,
                                 std::uint8_t* out) {
  if (n != 4) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  const std::uint32_t group = (static_cast<std::uint32_t>(req[1]) << 16) |
                              (static_cast<std::uint32_t>(req[2]) << 8) | req[3];
  if (!dtcs.Clear(group)) return Negative(Nrc::kRequestOutOfRange);
  out[0] = Response(Sid::kClearDiagnosticInformation);
  return Positive(1);
}

Reply ReadDtcInformation(const std::uint8_t* req, std::size_t n, const DtcMemory& dtcs,
                         std::uint8_t* out, std::size_t capacity) {
  if (n < 2) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  const std::uint8_t report = req[1];
  if (report != kReportNumberByMask && report != kReportByMask && report != kReportSupported) {
    return Negative(Nrc::kSubFunctionNotSupported);
  }
  if (n != (report == kReportSupported ? 2U : 3U)) {
    return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  }
  out[0] = Response(Sid::kReadDtcInformation);
  out[1] = report;
  out[2] = kStatusAvailabilityMask;
  if (report == kReportNumberByMask) {
    out[3] = kDtcFormatIso14229;
    PutU16(out + 4, static_cast<std::uint32_t>(dtcs.CountMatching(req[2])));
    return Positive(6);
  }
  const std::uint8_t mask = report == kReportSupported ? 0xFFU : req[2];
  std::size_t len = 3;
  for (std::size_t i = 0; i < kDtcCount; ++i) {
    const std::uint8_t s = dtcs.status(i);
    if (report == kReportByMask && (s & mask & kStatusAvailabilityMask) == 0) continue;
    if (len + 4 > capacity) return Negative(Nrc::kResponseTooLong);
    out[len] = static_cast<std::uint8_t>((kDtcTable[i].dtc >> 16) & 0xFFU);
    out[len + 1] = static_cast<std::uint8_t>((kDtcTable[i].dtc >> 8) & 0xFFU);
    out[len + 2] = static_cast<std::uint8_t>(kDtcTable[i].dtc & 0xFFU);
    out[len + 3] = s;
    len += 4;
  }
  return Positive(len);
}

Reply ReadDataByIdentifier(const std::uint8_t* req, std::size_t n, const LiveData& live,
                           const DtcMemory& dtcs, std::uint8_t* out, std::size_t capacity) {
  if (n < 3 || (n - 1) % 2 != 0) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  out[0] = Response(Sid::kReadDataByIdentifier);
  std::size_t len = 1;
  bool any = false;
  for (std::size_t i = 1; i + 1 < n; i += 2) {
    const auto did = static_cast<std::uint16_t>((req[i] << 8) | req[i + 1]);
    if (len + 2 > capacity) return Negative(Nrc::kResponseTooLong);
    std::size_t written = 0;
    const DidResult r =
        WriteDataRecord(did, live, dtcs, out + len + 2, capacity - len - 2, written);
    if (r == DidResult::kUnknown) continue;  // 10.2.2: unsupported DIDs are left out
    if (r == DidResult::kTooLong) return Negative(Nrc::kResponseTooLong);
    PutU16(out + len, did);
    len += 2 + written;
    any = true;
  }
  if (!any) return Negative(Nrc::kRequestOutOfRange);
  return Positive(len);
}

}  // namespace

void Server::ChangeSession(Session s) {
  session_ = s;
  security_.Lock();  // every session transition relocks (ISO 14229-1 9.2.1)
}

Reply Server::SessionControl(const std::uint8_t* req, std::size_t n, const LiveData& live,
                             std::uint8_t* out) {
  if (n < 2) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  const std::uint8_t sub = req[1] & kSubFunctionMask;
  if (sub != static_cast<std::uint8_t>(Session::kDefault) &&
      sub != static_cast<std::uint8_t>(Session::kProgramming) &&
      sub != static_cast<std::uint8_t>(Session::kExtended)) {
    return Negative(Nrc::kSubFunctionNotSupported);
  }
  if (n != 2) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  if (sub == static_cast<std::uint8_t>(Session::kProgramming)) {
    if (DisturbsLaunch(live)) return Negative(Nrc::kConditionsNotCorrect);
    if (!security_.unlocked()) return Negative(Nrc::kSecurityAccessDenied);
  }
  ChangeSession(static_cast<Session>(sub));
  out[0] = Response(Sid::kDiagnosticSessionControl);
  out[1] = sub;
  PutU16(out + 2, kP2Server_ms);
  PutU16(out + 4, kP2StarServer_ms / 10U);  // P2* in units of 10 ms
  return Positive(6, (req[1] & kSuppressPositiveResponse) != 0);
}

Reply Server::EcuReset(const std::uint8_t* req, std::size_t n, const LiveData& live,
                       std::uint8_t* out) {
  if (n < 2) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  const std::uint8_t sub = req[1] & kSubFunctionMask;
  if (sub != static_cast<std::uint8_t>(ResetRequest::kHard) &&
      sub != static_cast<std::uint8_t>(ResetRequest::kSoft)) {
    return Negative(Nrc::kSubFunctionNotSupported);
  }
  if (n != 2) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  if (DisturbsLaunch(live)) return Negative(Nrc::kConditionsNotCorrect);
  reset_ = static_cast<ResetRequest>(sub);
  out[0] = Response(Sid::kEcuReset);
  out[1] = sub;
  return Positive(2, (req[1] & kSuppressPositiveResponse) != 0);
}

Reply Server::SecurityAccessService(std::uint32_t now_ms, const std::uint8_t* req, std::size_t n,
                                    std::uint8_t* out) {
  if (session_ == Session::kDefault) return Negative(Nrc::kServiceNotSupportedInActiveSession);
  if (n < 2) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
  const std::uint8_t sub = req[1] & kSubFunctionMask;
  const bool suppress = (req[1] & kSuppressPositiveResponse) != 0;
  Nrc nrc = Nrc::kConditionsNotCorrect;
  if (sub == kRequestSeed) {
    if (n != 2) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
    std::uint32_t seed = 0;
    if (security_.RequestSeed(now_ms, seed, nrc) != SecurityAccess::Outcome::kOk) {
      return Negative(nrc);
    }
    out[0] = Response(Sid::kSecurityAccess);
    out[1] = sub;
    PutU32(out + 2, seed);
    return Positive(6, suppress);
  }
  if (sub == kSendKey) {
    if (n != 6) return Negative(Nrc::kIncorrectMessageLengthOrInvalidFormat);
    const std::uint32_t key = (static_cast<std::uint32_t>(req[2]) << 24) |
                              (static_cast<std::uint32_t>(req[3]) << 16) |
                              (static_cast<std::uint32_t>(req[4]) << 8) | req[5];
    if (security_.SendKey(now_ms, key, nrc) != SecurityAccess::Outcome::kOk) return Negative(nrc);
    out[0] = Response(Sid::kSecurityAccess);
    out[1] = sub;
    return Positive(2, suppress);
  }
  return Negative(Nrc::kSubFunctionNotSupported);
}

std::size_t Server::Handle(std::uint32_t now_ms, const std::uint8_t* request, std::size_t length,
                           bool functional, const LiveData& live, DtcMemory& dtcs,
                           std::uint8_t* out, std::size_t capacity) {
  constexpr std::size_t kMinCapacity = 8;  // every fixed-size response fits
  if (request == nullptr || length == 0 || out == nullptr || capacity < kMinCapacity) return 0;
  last_activity_ms_ = now_ms;
  const std::uint8_t sid = request[0];
  Reply r;
  switch (sid) {
    case static_cast<std::uint8_t>(Sid::kDiagnosticSessionControl):
      r = SessionControl(request, length, live, out);
      break;
    case static_cast<std::uint8_t>(Sid::kEcuReset):
      r = EcuReset(request, length, live, out);
      break;
    case static_cast<std::uint8_t>(Sid::kClearDiagnosticInformation):
      r = ClearDiagnosticInformation(request, length, dtcs, out);
      break;
    case static_cast<std::uint8_t>(Sid::kReadDtcInformation):
      r = ReadDtcInformation(request, length, dtcs, out, capacity);
      break;
    case static_cast<std::uint8_t>(Sid::kReadDataByIdentifier):
      r = ReadDataByIdentifier(request, length, live, dtcs, out, capacity);
      break;
    case static_cast<std::uint8_t>(Sid::kSecurityAccess):
      r = SecurityAccessService(now_ms, request, length, out);
      break;
    case static_cast<std::uint8_t>(Sid::kTesterPresent):
      r = TesterPresent(request, length, out);
      break;
    default:
      r = Negative(Nrc::kServiceNotSupported);
      break;
  }
  if (r.negative) {
    if (functional && SuppressedForFunctional(r.nrc)) return 0;
    out[0] = kNegativeResponseSid;
    out[1] = sid;
    out[2] = static_cast<std::uint8_t>(r.nrc);
    return kNegativeResponseBytes;
  }
  return r.suppress ? 0 : r.length;
}

void Server::Poll(std::uint32_t now_ms, bool busy) {
  if (busy) {
    last_activity_ms_ = now_ms;
    return;
  }
  if (session_ != Session::kDefault && static_cast<std::int32_t>(now_ms - last_activity_ms_) >=
                                           static_cast<std::int32_t>(kS3Server_ms)) {
    ChangeSession(Session::kDefault);
  }
}

void Server::OnReset(std::uint32_t now_ms) {
  reset_ = ResetRequest::kNone;
  ChangeSession(Session::kDefault);
  last_activity_ms_ = now_ms;
}

}  // namespace dct::uds
