#pragma once
// The TCU's ISO 14229-1 (UDS) server: one request in, at most one response out, over bytes.
// Services: 0x10 DiagnosticSessionControl, 0x11 ECUReset, 0x14 ClearDiagnosticInformation,
// 0x19 ReadDTCInformation (0x01, 0x02, 0x0A), 0x22 ReadDataByIdentifier, 0x27 SecurityAccess,
// 0x3E TesterPresent. Checks run in ISO 14229-1's order (Figure 5: SID, session, length,
// sub-function, conditions, sequence); every refusal is a negative response 7F SID NRC, except
// that functionally addressed requests get no NRC 0x11, 0x12, 0x31, 0x7E or 0x7F (7.5) and a
// suppressed positive response is not sent. docs/diagnostics.md lists every service and NRC.
//
// Services that would disturb a launch (ECUReset, the programming session) are refused with
// 0x22 conditionsNotCorrect while LiveData says the vehicle moves or a launch is active.
// Freestanding C++17, allocation-free; the caller owns the response buffer.

#include <cstddef>
#include <cstdint>

#include "dct/uds/dtc_memory.hpp"
#include "dct/uds/live_data.hpp"
#include "dct/uds/protocol.hpp"
#include "dct/uds/security.hpp"

namespace dct::uds {

enum class ResetRequest : std::uint8_t { kNone = 0, kHard = 0x01, kSoft = 0x03 };

class Server {
 public:
  // Handles one request received at now_ms; writes the response into out[0..capacity) and
  // returns its length, 0 when nothing is to be sent.
  [[nodiscard]] std::size_t Handle(std::uint32_t now_ms, const std::uint8_t* request,
                                   std::size_t length, bool functional, const LiveData& live,
                                   DtcMemory& dtcs, std::uint8_t* out, std::size_t capacity);

  // Once per tick. busy: a request is being received or a response sent (S3 does not run then).
  // A non-default session with no request for S3 (5 s) returns to the default session.
  void Poll(std::uint32_t now_ms, bool busy);

  // An accepted ECUReset, to be carried out once its positive response has been sent.
  [[nodiscard]] ResetRequest pending_reset() const { return reset_; }
  // The reset happened: default session, security locked (the delay timer keeps running).
  void OnReset(std::uint32_t now_ms);

  [[nodiscard]] Session session() const { return session_; }
  [[nodiscard]] const SecurityAccess& security() const { return security_; }

  struct Reply;  // a service's outcome (server.cpp)

 private:
  Reply SessionControl(const std::uint8_t* req, std::size_t n, const LiveData& live,
                       std::uint8_t* out);
  Reply EcuReset(const std::uint8_t* req, std::size_t n, const LiveData& live, std::uint8_t* out);
  Reply SecurityAccessService(std::uint32_t now_ms, const std::uint8_t* req, std::size_t n,
                              std::uint8_t* out);
  void ChangeSession(Session s);

  Session session_ = Session::kDefault;
  SecurityAccess security_{};
  std::uint32_t last_activity_ms_ = 0;
  ResetRequest reset_ = ResetRequest::kNone;
};

}  // namespace dct::uds
