#pragma once
// The TCU's diagnostic port: the ISO-TP connection on 0x7E1 / 0x7E9, the functional channel
// 0x7DF, the UDS server and the fault memory, glued to the application (docs/diagnostics.md).
//
// Per 1 ms run of the application:
//   DrainReceived: frames on 0x7E1 / 0x7DF go to OnFrame (never to the receive supervision)
//   Step (after the control work, before the watchdog kick): ISO-TP timers, at most one
//     request served on a run without the strategy task (its response written in place into
//     the send buffer), S3, and at most one diagnostic frame sent (FC first), so a transfer
//     adds at most 13.5 % to the 1 Mbit/s bus
//   RecordMonitors, RecordPlausibility (every 10 ms, on the run between two strategy runs):
//     the receive monitors, the plausibility checks and the latched diagnostic into the fault
//     memory
// Nothing runs beyond a few comparisons while no tester talks, and no frame is sent.
// Freestanding C++17, allocation-free: RAM is the 64-byte request buffer, the response buffer
// (kDiagResponseBytes: the report of all DTCs, 163 bytes with 40) and about 130 bytes of state.

#include <cstddef>
#include <cstdint>

#include "dct/can/diagnostic_messages.hpp"
#include "dct/hal/can_frame.hpp"
#include "dct/hal/status.hpp"
#include "dct/isotp/functional.hpp"
#include "dct/isotp/link.hpp"
#include "dct/tcu/diagnostic.hpp"
#include "dct/tcu/rx_monitor.hpp"
#include "dct/uds/dtc_memory.hpp"
#include "dct/uds/live_data.hpp"
#include "dct/uds/server.hpp"

namespace dct::tcu {

inline constexpr std::size_t kDiagRequestBytes = 64;  // largest request (ISO-TP FF_DL)
// The send buffer holds the largest response, the report of every DTC of the table (0x19 0x0A,
// 3 + 4 per DTC): it grows with the table. Every other response is shorter or, for a 0x22 asking
// more DIDs than fit, answered responseTooLong.
inline constexpr std::size_t kDiagResponseBytes = uds::kDtcReportBytes;

// The fault memory's layout for the receive monitors: index = first + 5 * message + fault - 1.
inline constexpr std::size_t kFirstRxDtc = 8;
inline constexpr std::uint8_t kRxFaultKinds = 5;
[[nodiscard]] constexpr std::size_t RxDtcIndex(std::uint8_t message, std::uint8_t fault) {
  return kFirstRxDtc + kRxFaultKinds * message + fault - 1U;
}
// ... and for the plausibility codes 0x51 .. 0x5B: index = first + code - 0x51.
inline constexpr std::uint8_t kFirstPlausibilityCode = 0x51;
inline constexpr std::uint8_t kPlausibilityCodes = 8;  // 0x51 .. 0x58; 0x59 .. 0x5B: frozen
inline constexpr std::size_t kFirstPlausibilityDtc = uds::DtcIndexOf(kFirstPlausibilityCode);
namespace diag_detail {
constexpr bool PlausibilityTableMatches() {
  for (std::uint8_t c = kFirstPlausibilityCode; c <= 0x5B; ++c) {
    if (uds::DtcIndexOf(c) != kFirstPlausibilityDtc + (c - kFirstPlausibilityCode)) return false;
  }
  return true;
}
static_assert(PlausibilityTableMatches(), "the plausibility DTCs are one run in code order");
constexpr bool RxTableMatches() {
  constexpr std::uint8_t kBases[kRxMessageCount] = {
      kDiagnosticPtClutchFastBase, kDiagnosticEngineStatusBase, kDiagnosticVehicleStatusBase};
  for (std::uint8_t m = 0; m < kRxMessageCount; ++m) {
    for (std::uint8_t f = 1; f <= kRxFaultKinds; ++f) {
      const auto code = FrameDiagnostic(kBases[m], static_cast<FrameFault>(f));
      if (uds::DtcIndexOf(code) != RxDtcIndex(m, f)) return false;
    }
  }
  return true;
}
}  // namespace diag_detail
static_assert(diag_detail::RxTableMatches(),
              "uds::kDtcTable must list the receive DTCs from index 8, message by message");

class DiagnosticPort {
 public:
  using Link = isotp::Link<kDiagRequestBytes, kDiagResponseBytes>;
  static_assert(Link::kMaxSendBytes >= uds::kDtcReportBytes,
                "the send buffer must hold the report of every DTC (0x19 0x0A)");

  [[nodiscard]] static constexpr bool Handles(std::uint32_t id) { return can::diag::IsRequest(id); }

  // A frame on 0x7E1 or 0x7DF (classic CAN only: an FD frame is ignored). Kept in a small inbox
  // and handed to the transport by the next Step that may take frames in, so a frame that
  // arrives on a heavy run costs a copy there (ISO-TP's timers are 1000 ms; 1 ms is nothing).
  void OnFrame(const hal::CanFrame& frame, std::uint32_t /*now_ms*/) {
    if (frame.fd || inbox_count_ == kInboxFrames) {
      ++ignored_frames_;
      return;
    }
    inbox_[inbox_count_++] = frame;
  }

  // may_serve: this run may serve a request; may_send: it may take in received frames and send
  // one (the application keeps its heaviest runs free of all three: a consecutive frame 1 ms
  // later than STmin is still within ISO 15765-2, which bounds the gap from below).
  // fill(uds::LiveData&) is called only when a request is served.
  template <class Can, class FillLive>
  void Step(Can& can, std::uint32_t now_ms, bool may_serve, bool may_send, FillLive&& fill) {
    if (may_send) {
      for (std::size_t i = 0; i < inbox_count_; ++i) {
        const hal::CanFrame& frame = inbox_[i];
        if (frame.id == can::diag::kTcuRequest.id) {
          link_.OnFrame(now_ms, frame.data, frame.dlc);
        } else {
          functional_.OnFrame(frame.data, frame.dlc);
        }
      }
      inbox_count_ = 0;
    }
    link_.Poll(now_ms);
    if (may_serve && !link_.sending() && server_.pending_reset() == uds::ResetRequest::kNone) {
      Serve(now_ms, fill);
    }
    server_.Poll(now_ms, link_.receiving() || link_.sending());
    isotp::Frame f;
    if (!may_send || !link_.PendingFrame(now_ms, f)) return;
    hal::CanFrame out;
    out.id = can::diag::kTcuResponse.id;
    out.dlc = f.length;
    for (std::size_t i = 0; i < isotp::kCanFrameBytes; ++i) out.data[i] = f.data[i];
    if (hal::IsOk(can.Send(out))) {
      link_.Confirm(now_ms);
    } else {
      ++send_failures_;  // offered again next run until N_As / N_Ar expire
    }
  }

  // After Init(): the calibration's result (kNone: every calibration test passed).
  void RecordInit(std::uint8_t diagnostic) {
    if (diagnostic == static_cast<std::uint8_t>(Diagnostic::kNone)) {
      for (std::size_t i = 0; i < kFirstRxDtc; ++i) dtcs_.Record(i, false);
      return;
    }
    dtcs_.Record(uds::DtcIndexOf(diagnostic), true);
  }

  // After the first Init(): whether this start followed a watchdog reset (a power-on test,
  // once per power cycle; an ECUReset does not run it again).
  void RecordResetCause(bool watchdog_reset) {
    dtcs_.Record(uds::DtcIndexOf(static_cast<std::uint8_t>(Diagnostic::kWatchdogReset)),
                 watchdog_reset);
  }

  // The receive monitors and the latched diagnostic: a message's five tests have run once a
  // frame of it was good or a fault was found; the fault found failed, the others passed.
  template <class A>
  void RecordMonitors(const RxMonitor<A>& rx, std::uint8_t latched) {
    for (std::uint8_t m = 0; m < kRxMessageCount; ++m) {
      const RxHealth& h = rx.health(static_cast<RxMessage>(m));
      const auto fault = static_cast<std::uint8_t>(h.fault);
      for (std::uint8_t f = 1; f <= kRxFaultKinds; ++f) {
        if (f == fault) {
          dtcs_.Record(RxDtcIndex(m, f), true);
        } else if (h.ever_good) {
          dtcs_.Record(RxDtcIndex(m, f), false);
        }
      }
    }
    // The run-time internal faults, their table indices found at compile time (a search of
    // the table per run was a third of this function's cost).
    constexpr auto kInternal = static_cast<std::uint8_t>(Diagnostic::kInternal);
    constexpr auto kTaskSupervision = static_cast<std::uint8_t>(Diagnostic::kTaskSupervision);
    constexpr std::size_t kInternalDtc = uds::DtcIndexOf(kInternal);
    constexpr std::size_t kTaskSupervisionDtc = uds::DtcIndexOf(kTaskSupervision);
    dtcs_.Record(kInternalDtc, latched == kInternal);
    dtcs_.Record(kTaskSupervisionDtc, latched == kTaskSupervision);
    if (latched != 0 && (latched & 0xF0U) == 0) dtcs_.Record(uds::DtcIndexOf(latched), true);
    // SecOC: not a receive monitor's fault (RxMonitor never sees the frames that fail it).
    if (latched == FrameDiagnostic(kDiagnosticEngineStatusBase, FrameFault::kWrongMac) ||
        latched == FrameDiagnostic(kDiagnosticVehicleStatusBase, FrameFault::kWrongMac)) {
      dtcs_.Record(uds::DtcIndexOf(latched), true);
    }
  }

  // The plausibility checks (0x51 .. 0x58: passed once evaluated, failed once debounced) and
  // the frozen-signal check (0x59 .. 0x5B: its failure only). P is Plausibility<A>.
  template <class P>
  void RecordPlausibility(const P& plausibility, std::uint8_t frozen) {
    for (std::uint8_t i = 0; i < kPlausibilityCodes; ++i) {
      const auto d = static_cast<Diagnostic>(kFirstPlausibilityCode + i);
      if (plausibility.tested(d)) dtcs_.Record(kFirstPlausibilityDtc + i, plausibility.failed(d));
    }
    if (frozen != 0) dtcs_.Record(kFirstPlausibilityDtc + (frozen - kFirstPlausibilityCode), true);
  }

  // An accepted ECUReset whose response has gone out: the application resets now.
  [[nodiscard]] bool reset_due() const {
    return server_.pending_reset() != uds::ResetRequest::kNone && !link_.sending();
  }
  // The reset: connection idle, default session, a new operation cycle (the fault memory is
  // kept, as retained RAM would keep it).
  void OnReset(std::uint32_t now_ms) {
    inbox_count_ = 0;
    link_.Reset();
    functional_.Reset();
    server_.OnReset(now_ms);
    dtcs_.StartOperationCycle();
  }

  [[nodiscard]] const Link& link() const { return link_; }
  [[nodiscard]] const uds::Server& server() const { return server_; }
  [[nodiscard]] const uds::DtcMemory& dtcs() const { return dtcs_; }
  [[nodiscard]] std::uint32_t requests_served() const { return served_; }
  [[nodiscard]] std::uint32_t send_failures() const { return send_failures_; }

 private:
  template <class FillLive>
  void Serve(std::uint32_t now_ms, FillLive& fill) {
    const bool physical = link_.has_message();
    if (!physical && !functional_.has_message()) return;
    uds::LiveData live;
    fill(live);
    const std::uint8_t* request = physical ? link_.message() : functional_.message();
    const std::size_t length = physical ? link_.message_length() : functional_.message_length();
    const std::size_t n = server_.Handle(now_ms, request, length, !physical, live, dtcs_,
                                         link_.send_buffer(), kDiagResponseBytes);
    if (physical) {
      link_.Release();
    } else {
      functional_.Release();
    }
    ++served_;
    if (n > 0) (void)link_.SendInPlace(n, now_ms);
  }

  static constexpr std::size_t kInboxFrames = 4;  // a tester sends at most one frame a ms
  hal::CanFrame inbox_[kInboxFrames] = {};
  std::size_t inbox_count_ = 0;
  Link link_{};
  isotp::FunctionalReceiver functional_{};
  uds::Server server_{};
  uds::DtcMemory dtcs_{};
  std::uint32_t served_ = 0;
  std::uint32_t send_failures_ = 0;
  std::uint32_t ignored_frames_ = 0;
};

}  // namespace dct::tcu
