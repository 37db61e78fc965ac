#pragma once
// One ISO 15765-2 (ISO-TP) connection on classic CAN with normal addressing: the TCU end of a
// physical request id / response id pair (0x7E1 / 0x7E9). Full duplex: a message can be
// received while another is sent; FC frames of the receive direction go out on the response
// id, FC frames of the send direction come in on the request id.
//
// Driven over bytes and a millisecond counter, nothing else (no HAL, no clock), so a test or a
// fuzzer runs it alone:
//   OnFrame(now_ms, payload, length)   every frame received on the request id
//   Poll(now_ms)                       timers (N_Ar, N_As, N_Bs, N_Cr), once per 1 ms tick
//   PendingFrame(now_ms, frame)        the frame to transmit now, if any (FC first) ...
//   Confirm(now_ms)                    ... and its L_Data.confirm once the CAN driver took it;
//                                      without a confirm the same frame is offered again until
//                                      N_As / N_Ar expire
//   Send(data, length, now_ms)         N_USData.request: starts sending a message
//   has_message() / message() / Release()   the last message received (N_USData.indication)
//
// Bounded: messages up to kRxBytes received and kTxBytes sent, copied into fixed buffers; a
// longer incoming FF_DL is answered with FC(OVFLW). Allocation-free, freestanding C++17.
//
// Time: `now_ms` is a free-running 1 ms tick count (wraps at 2^32; deadlines compare by signed
// difference). STmin is honoured at tick resolution: a CF after a CF waits ceil(STmin / 1 ms)
// ticks (at least one tick between CFs whatever the STmin, so the caller sending one frame a
// tick never bursts the bus). Error handling follows ISO 15765-2:2016 9.8 (unexpected N_PDUs)
// and 9.6 (timeouts, wrong SN, invalid FS); docs/diagnostics.md lists every case.

#include <cstddef>
#include <cstdint>

#include "dct/isotp/pdu.hpp"

namespace dct::isotp {

// N_Result (ISO 15765-2 8.3.7) of the last message in each direction.
enum class Result : std::uint8_t {
  kNone = 0,        // nothing finished yet
  kOk,              // N_OK
  kTimeoutA,        // N_TIMEOUT_A: a frame was not confirmed within N_As / N_Ar
  kTimeoutBs,       // N_TIMEOUT_Bs: no FC within N_Bs
  kTimeoutCr,       // N_TIMEOUT_Cr: no CF within N_Cr
  kWrongSn,         // N_WRONG_SN
  kInvalidFs,       // N_INVALID_FS
  kUnexpectedPdu,   // N_UNEXP_PDU: a new SF/FF replaced a reception in progress
  kBufferOverflow,  // N_BUFFER_OVERFLOW: FF_DL > kRxBytes (we sent OVFLW) or FC(OVFLW) received
};

struct Timing {
  // ISO 15765-2 Table 16 timeout values, ms.
  std::uint16_t n_as_ms = 1000;  // sender: frame transmitted (confirm) after it became due
  std::uint16_t n_ar_ms = 1000;  // receiver: FC transmitted after it became due
  std::uint16_t n_bs_ms = 1000;  // sender: FC received after FF or after a block's last CF
  std::uint16_t n_cr_ms = 1000;  // receiver: next CF received after FC or the previous CF
};

struct Config {
  std::uint8_t block_size = 8;  // BS the TCU sends in its FC (0: no further FC)
  std::uint8_t st_min = 0;      // STmin the TCU sends in its FC (raw, 0 = as fast as possible)
  std::uint8_t padding = kDefaultPadding;
  Timing timing{};
};

// Counts of every outcome (saturating), for tests, DIDs and the docs.
struct Counters {
  std::uint16_t rx_messages = 0;  // messages received completely
  std::uint16_t tx_messages = 0;  // messages sent completely
  std::uint16_t ignored = 0;      // frames ignored (bad PCI, unexpected CF/FC, short CF)
  std::uint16_t wrong_sn = 0;
  std::uint16_t timeout_cr = 0;
  std::uint16_t timeout_bs = 0;
  std::uint16_t timeout_a = 0;
  std::uint16_t unexpected_pdu = 0;
  std::uint16_t rx_overflow = 0;  // FF_DL too long for the receive buffer
  std::uint16_t tx_overflow = 0;  // FC(OVFLW) from the peer
  std::uint16_t invalid_fs = 0;
  std::uint16_t fc_wait = 0;  // FC(WAIT) frames received
};

struct Frame {
  std::uint8_t data[kCanFrameBytes] = {};
  std::uint8_t length = kCanFrameBytes;
};

template <std::size_t kRxBytes, std::size_t kTxBytes>
class Link {
  static_assert(kRxBytes >= kFirstFrameMinLength && kRxBytes <= kFirstFrameMaxLength12,
                "receive buffer: 8..4095 bytes (no escape FF_DL)");
  static_assert(kTxBytes >= kSingleFrameMaxBytes && kTxBytes <= kFirstFrameMaxLength12,
                "send buffer: 7..4095 bytes (no escape FF_DL)");

 public:
  static constexpr std::size_t kMaxReceiveBytes = kRxBytes;
  static constexpr std::size_t kMaxSendBytes = kTxBytes;

  explicit Link(const Config& config = {}) : config_(config) {}

  // Back to idle, both directions; counters kept.
  void Reset() {
    rx_ = RxState::kIdle;
    fc_pending_ = false;
    has_message_ = false;
    rx_length_ = 0;
    tx_ = TxState::kIdle;
  }

  void OnFrame(std::uint32_t now_ms, const std::uint8_t* payload, std::size_t length) {
    Pdu pdu;
    if (Parse(payload, length, pdu) != ParseError::kNone) {
      Bump(counters_.ignored);
      return;
    }
    switch (pdu.type) {
      case PciType::kSingle:
        OnSingle(pdu);
        break;
      case PciType::kFirst:
        OnFirst(now_ms, pdu);
        break;
      case PciType::kConsecutive:
        OnConsecutive(now_ms, pdu);
        break;
      case PciType::kFlowControl:
        OnFlowControl(now_ms, pdu);
        break;
    }
  }

  void Poll(std::uint32_t now_ms) {
    if (fc_pending_ && Reached(now_ms, fc_deadline_)) {
      fc_pending_ = false;  // N_Ar: the reception fails with the FC we could not send
      if (rx_ == RxState::kReceiving) EndReception(Result::kTimeoutA);
      Bump(counters_.timeout_a);
    } else if (rx_ == RxState::kReceiving && !fc_pending_ && Reached(now_ms, cr_deadline_)) {
      EndReception(Result::kTimeoutCr);
      Bump(counters_.timeout_cr);
    }
    switch (tx_) {
      case TxState::kSingle:
      case TxState::kFirst:
        if (Reached(now_ms, as_deadline_)) EndSending(Result::kTimeoutA, counters_.timeout_a);
        break;
      case TxState::kConsecutive:
        if (cf_due_ && Reached(now_ms, as_deadline_)) {
          EndSending(Result::kTimeoutA, counters_.timeout_a);
        }
        break;
      case TxState::kAwaitFc:
        if (Reached(now_ms, bs_deadline_)) EndSending(Result::kTimeoutBs, counters_.timeout_bs);
        break;
      case TxState::kIdle:
        break;
    }
  }

  // The frame due now: a pending FC of the receive direction first, else the next frame of the
  // message being sent. False when nothing is due.
  [[nodiscard]] bool PendingFrame(std::uint32_t now_ms, Frame& out) {
    offered_ = Offered::kNothing;
    if (fc_pending_) {
      WriteFlowControl(fc_status_, config_.block_size, config_.st_min, config_.padding, out.data);
      offered_ = Offered::kFlowControl;
    } else if (tx_ == TxState::kSingle) {
      WriteSingleFrame(tx_buf_, tx_length_, config_.padding, out.data);
      offered_ = Offered::kSingle;
    } else if (tx_ == TxState::kFirst) {
      WriteFirstFrame(tx_buf_, static_cast<std::uint32_t>(tx_length_), out.data);
      offered_ = Offered::kFirst;
    } else if (tx_ == TxState::kConsecutive && Reached(now_ms, next_cf_ms_)) {
      if (!cf_due_) {
        cf_due_ = true;  // N_As runs from the moment the CF may go
        as_deadline_ = now_ms + config_.timing.n_as_ms;
      }
      WriteConsecutiveFrame(tx_sn_, tx_buf_ + tx_sent_, tx_length_ - tx_sent_, config_.padding,
                            out.data);
      offered_ = Offered::kConsecutive;
    }
    out.length = kCanFrameBytes;
    return offered_ != Offered::kNothing;
  }

  // The frame last returned by PendingFrame was handed to the CAN driver.
  void Confirm(std::uint32_t now_ms) {
    switch (offered_) {
      case Offered::kFlowControl:
        fc_pending_ = false;
        cr_deadline_ = now_ms + config_.timing.n_cr_ms;
        break;
      case Offered::kSingle:
        EndSending(Result::kOk, counters_.tx_messages);
        break;
      case Offered::kFirst:
        tx_sent_ = kFirstFrameDataBytes;
        tx_sn_ = 1;
        AwaitFlowControl(now_ms);
        break;
      case Offered::kConsecutive:
        ConfirmConsecutive(now_ms);
        break;
      case Offered::kNothing:
        break;
    }
    offered_ = Offered::kNothing;
  }

  // Starts sending `length` bytes. False (nothing changes) while a message is being sent, for
  // an empty message, or one longer than kTxBytes.
  [[nodiscard]] bool Send(const std::uint8_t* data, std::size_t length, std::uint32_t now_ms) {
    if (tx_ != TxState::kIdle || length == 0 || length > kTxBytes || data == nullptr) return false;
    for (std::size_t i = 0; i < length; ++i) tx_buf_[i] = data[i];
    tx_length_ = length;
    tx_sent_ = 0;
    tx_ = length <= kSingleFrameMaxBytes ? TxState::kSingle : TxState::kFirst;
    as_deadline_ = now_ms + config_.timing.n_as_ms;
    return true;
  }

  // The send buffer itself, for a caller that writes its message in place (no second copy);
  // then SendInPlace(length). Only while !sending().
  [[nodiscard]] std::uint8_t* send_buffer() { return tx_buf_; }
  [[nodiscard]] bool SendInPlace(std::size_t length, std::uint32_t now_ms) {
    if (tx_ != TxState::kIdle || length == 0 || length > kTxBytes) return false;
    tx_length_ = length;
    tx_sent_ = 0;
    tx_ = length <= kSingleFrameMaxBytes ? TxState::kSingle : TxState::kFirst;
    as_deadline_ = now_ms + config_.timing.n_as_ms;
    return true;
  }

  [[nodiscard]] bool has_message() const { return has_message_; }
  [[nodiscard]] const std::uint8_t* message() const { return rx_buf_; }
  [[nodiscard]] std::size_t message_length() const { return has_message_ ? rx_length_ : 0; }
  void Release() { has_message_ = false; }

  [[nodiscard]] bool sending() const { return tx_ != TxState::kIdle; }
  [[nodiscard]] bool receiving() const { return rx_ == RxState::kReceiving; }
  [[nodiscard]] bool idle() const { return !sending() && !receiving() && !fc_pending_; }
  [[nodiscard]] Result last_rx_result() const { return last_rx_; }
  [[nodiscard]] Result last_tx_result() const { return last_tx_; }
  [[nodiscard]] const Counters& counters() const { return counters_; }
  [[nodiscard]] const Config& config() const { return config_; }
  // Peer's flow control parameters of the message being sent (tests).
  [[nodiscard]] std::uint8_t peer_block_size() const { return peer_bs_; }
  [[nodiscard]] std::uint32_t peer_st_min_us() const { return peer_st_min_us_; }

 private:
  enum class RxState : std::uint8_t { kIdle, kReceiving };
  enum class TxState : std::uint8_t { kIdle, kSingle, kFirst, kAwaitFc, kConsecutive };
  enum class Offered : std::uint8_t { kNothing, kFlowControl, kSingle, kFirst, kConsecutive };

  static void Bump(std::uint16_t& c) {
    if (c != 0xFFFFU) ++c;
  }
  [[nodiscard]] static bool Reached(std::uint32_t now_ms, std::uint32_t deadline_ms) {
    return static_cast<std::int32_t>(now_ms - deadline_ms) >= 0;
  }

  void EndReception(Result r) {
    rx_ = RxState::kIdle;
    last_rx_ = r;
  }
  void EndSending(Result r, std::uint16_t& counter) {
    tx_ = TxState::kIdle;
    cf_due_ = false;
    last_tx_ = r;
    Bump(counter);
  }

  // A new SF or FF while a segmented reception runs: that reception ends with N_UNEXP_PDU
  // and the new frame starts the next one (9.8.3, Table 18). A complete message not yet
  // released is replaced too (the newest request counts).
  void AbortReceptionForNewMessage() {
    if (rx_ == RxState::kReceiving) {
      EndReception(Result::kUnexpectedPdu);
      Bump(counters_.unexpected_pdu);
      fc_pending_ = false;
    }
    has_message_ = false;
  }

  void OnSingle(const Pdu& pdu) {
    AbortReceptionForNewMessage();
    for (std::size_t i = 0; i < pdu.data_length; ++i) rx_buf_[i] = pdu.data[i];
    rx_length_ = pdu.data_length;
    has_message_ = true;
    last_rx_ = Result::kOk;
    Bump(counters_.rx_messages);
  }

  void OnFirst(std::uint32_t now_ms, const Pdu& pdu) {
    AbortReceptionForNewMessage();
    fc_deadline_ = now_ms + config_.timing.n_ar_ms;
    if (pdu.message_length > kRxBytes) {
      fc_status_ = FlowStatus::kOverflow;  // 9.6.5.2: FC(OVFLW), no reception
      fc_pending_ = true;
      last_rx_ = Result::kBufferOverflow;
      Bump(counters_.rx_overflow);
      return;
    }
    for (std::size_t i = 0; i < pdu.data_length; ++i) rx_buf_[i] = pdu.data[i];
    rx_length_ = pdu.message_length;
    rx_received_ = pdu.data_length;
    rx_sn_ = 1;
    rx_block_ = 0;
    rx_ = RxState::kReceiving;
    fc_status_ = FlowStatus::kContinueToSend;
    fc_pending_ = true;
  }

  void OnConsecutive(std::uint32_t now_ms, const Pdu& pdu) {
    if (rx_ != RxState::kReceiving) {  // 9.8.3: a CF outside a reception is ignored
      Bump(counters_.ignored);
      return;
    }
    if (pdu.sequence != rx_sn_) {  // 9.6.4.3: abort, N_WRONG_SN
      EndReception(Result::kWrongSn);
      fc_pending_ = false;
      Bump(counters_.wrong_sn);
      return;
    }
    const std::size_t left = rx_length_ - rx_received_;
    const std::size_t take = left < kConsecutiveFrameDataBytes ? left : kConsecutiveFrameDataBytes;
    if (pdu.data_length < take) {  // shorter than the message still needs: ignored
      Bump(counters_.ignored);
      return;
    }
    for (std::size_t i = 0; i < take; ++i) rx_buf_[rx_received_ + i] = pdu.data[i];
    rx_received_ += take;
    rx_sn_ = static_cast<std::uint8_t>((rx_sn_ + 1U) & kSequenceMask);
    if (rx_received_ == rx_length_) {
      rx_ = RxState::kIdle;
      has_message_ = true;
      last_rx_ = Result::kOk;
      Bump(counters_.rx_messages);
      return;
    }
    cr_deadline_ = now_ms + config_.timing.n_cr_ms;
    if (config_.block_size != 0 && ++rx_block_ == config_.block_size) {
      rx_block_ = 0;
      fc_status_ = FlowStatus::kContinueToSend;
      fc_pending_ = true;
      fc_deadline_ = now_ms + config_.timing.n_ar_ms;
    }
  }

  void OnFlowControl(std::uint32_t now_ms, const Pdu& pdu) {
    if (tx_ != TxState::kAwaitFc) {  // 9.8.3: an FC nobody waits for is ignored
      Bump(counters_.ignored);
      return;
    }
    switch (pdu.flow_status) {
      case static_cast<std::uint8_t>(FlowStatus::kContinueToSend):
        peer_bs_ = pdu.block_size;
        peer_st_min_us_ = StMinMicroseconds(pdu.st_min);
        tx_block_ = 0;
        tx_ = TxState::kConsecutive;
        next_cf_ms_ = now_ms;  // the first CF of a block may follow the FC at once
        cf_due_ = false;
        break;
      case static_cast<std::uint8_t>(FlowStatus::kWait):
        Bump(counters_.fc_wait);
        bs_deadline_ = now_ms + config_.timing.n_bs_ms;  // 9.7: N_Bs restarts
        break;
      case static_cast<std::uint8_t>(FlowStatus::kOverflow):
        EndSending(Result::kBufferOverflow, counters_.tx_overflow);
        break;
      default:
        EndSending(Result::kInvalidFs, counters_.invalid_fs);
        break;
    }
  }

  void AwaitFlowControl(std::uint32_t now_ms) {
    tx_ = TxState::kAwaitFc;
    bs_deadline_ = now_ms + config_.timing.n_bs_ms;
    cf_due_ = false;
  }

  void ConfirmConsecutive(std::uint32_t now_ms) {
    const std::size_t left = tx_length_ - tx_sent_;
    tx_sent_ += left < kConsecutiveFrameDataBytes ? left : kConsecutiveFrameDataBytes;
    tx_sn_ = static_cast<std::uint8_t>((tx_sn_ + 1U) & kSequenceMask);
    cf_due_ = false;
    if (tx_sent_ >= tx_length_) {
      EndSending(Result::kOk, counters_.tx_messages);
      return;
    }
    if (peer_bs_ != 0 && ++tx_block_ == peer_bs_) {
      AwaitFlowControl(now_ms);
      return;
    }
    constexpr std::uint32_t kUsPerMs = 1000;
    const std::uint32_t gap_ms = (peer_st_min_us_ + kUsPerMs - 1U) / kUsPerMs;
    next_cf_ms_ = now_ms + (gap_ms == 0 ? 1U : gap_ms);
  }

  Config config_;
  Counters counters_{};
  // receive direction
  std::uint8_t rx_buf_[kRxBytes] = {};
  std::size_t rx_length_ = 0;
  std::size_t rx_received_ = 0;
  std::uint32_t cr_deadline_ = 0;
  std::uint32_t fc_deadline_ = 0;
  RxState rx_ = RxState::kIdle;
  FlowStatus fc_status_ = FlowStatus::kContinueToSend;
  bool fc_pending_ = false;
  bool has_message_ = false;
  std::uint8_t rx_sn_ = 0;
  std::uint8_t rx_block_ = 0;
  Result last_rx_ = Result::kNone;
  // send direction
  std::uint8_t tx_buf_[kTxBytes] = {};
  std::size_t tx_length_ = 0;
  std::size_t tx_sent_ = 0;
  std::uint32_t as_deadline_ = 0;
  std::uint32_t bs_deadline_ = 0;
  std::uint32_t next_cf_ms_ = 0;
  std::uint32_t peer_st_min_us_ = 0;
  TxState tx_ = TxState::kIdle;
  Offered offered_ = Offered::kNothing;
  bool cf_due_ = false;
  std::uint8_t tx_sn_ = 0;
  std::uint8_t tx_block_ = 0;
  std::uint8_t peer_bs_ = 0;
  Result last_tx_ = Result::kNone;
};

}  // namespace dct::isotp
