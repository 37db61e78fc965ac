#pragma once
// ISO 14229-1 (UDS) constants the TCU's server uses: service identifiers, negative response
// codes, sessions and the timing it announces. docs/diagnostics.md. Freestanding C++17.

#include <cstdint>

namespace dct::uds {

// Service identifiers (requests; a positive response is SID + 0x40).
enum class Sid : std::uint8_t {
  kDiagnosticSessionControl = 0x10,
  kEcuReset = 0x11,
  kClearDiagnosticInformation = 0x14,
  kReadDtcInformation = 0x19,
  kReadDataByIdentifier = 0x22,
  kSecurityAccess = 0x27,
  kTesterPresent = 0x3E,
};
inline constexpr std::uint8_t kPositiveResponseOffset = 0x40;
inline constexpr std::uint8_t kNegativeResponseSid = 0x7F;
inline constexpr std::uint8_t kSuppressPositiveResponse = 0x80;  // bit 7 of a sub-function
inline constexpr std::uint8_t kSubFunctionMask = 0x7F;

// Negative response codes (ISO 14229-1 Annex A.1).
enum class Nrc : std::uint8_t {
  kServiceNotSupported = 0x11,
  kSubFunctionNotSupported = 0x12,
  kIncorrectMessageLengthOrInvalidFormat = 0x13,
  kResponseTooLong = 0x14,
  kConditionsNotCorrect = 0x22,
  kRequestSequenceError = 0x24,
  kRequestOutOfRange = 0x31,
  kSecurityAccessDenied = 0x33,
  kInvalidKey = 0x35,
  kExceededNumberOfAttempts = 0x36,
  kRequiredTimeDelayNotExpired = 0x37,
  kServiceNotSupportedInActiveSession = 0x7F,
};

enum class Session : std::uint8_t { kDefault = 0x01, kProgramming = 0x02, kExtended = 0x03 };

// Server timing (ISO 14229-2 Table 4 defaults; every request is answered in the 1 ms step in
// which its last frame arrived or the next, so P2 is never close and 0x78 is never needed).
inline constexpr std::uint16_t kP2Server_ms = 50;
inline constexpr std::uint16_t kP2StarServer_ms = 5000;  // sent in units of 10 ms
inline constexpr std::uint16_t kS3Server_ms = 5000;      // non-default session without requests

}  // namespace dct::uds
