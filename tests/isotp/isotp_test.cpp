// ISO 15765-2 in firmware (firmware/isotp): every frame type, block size and STmin both
// ways, padding, the N_Ar / N_As / N_Bs / N_Cr timeouts and the unexpected-frame rules.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <random>
#include <vector>

#include "dct/isotp/functional.hpp"
#include "dct/isotp/link.hpp"
#include "dct/isotp/pdu.hpp"

namespace dct::isotp {
namespace {

using Bytes = std::vector<std::uint8_t>;
using TcuLink = Link<64, 128>;

Bytes Seq(std::size_t n, std::uint8_t first = 0) {
  Bytes b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>(first + i);
  return b;
}

template <class L>
void Feed(L& link, std::uint32_t now, std::initializer_list<std::uint8_t> bytes) {
  const Bytes b(bytes);
  link.OnFrame(now, b.data(), b.size());
}

// The frame due now, confirmed as sent (empty when nothing is due).
template <class L>
Bytes Take(L& link, std::uint32_t now) {
  Frame f;
  if (!link.PendingFrame(now, f)) return {};
  link.Confirm(now);
  return Bytes(f.data, f.data + f.length);
}

// ---------------------------------------------------------------------------------------
// N_PDU codec

TEST(IsoTpPdu, ParsesEveryFrameType) {
  Pdu p;
  const std::uint8_t sf[] = {0x03, 0x22, 0xF1, 0x90, 0xCC, 0xCC, 0xCC, 0xCC};
  ASSERT_EQ(Parse(sf, 8, p), ParseError::kNone);
  EXPECT_EQ(p.type, PciType::kSingle);
  EXPECT_EQ(p.message_length, 3U);
  EXPECT_EQ(p.data_length, 3U);
  EXPECT_EQ(p.data[0], 0x22);
  ASSERT_EQ(Parse(sf, 4, p), ParseError::kNone) << "optimised DLC: 4 bytes carry SF_DL 3";

  const std::uint8_t ff[] = {0x10, 0x14, 1, 2, 3, 4, 5, 6};
  ASSERT_EQ(Parse(ff, 8, p), ParseError::kNone);
  EXPECT_EQ(p.type, PciType::kFirst);
  EXPECT_EQ(p.message_length, 20U);
  EXPECT_EQ(p.data_length, 6U);
  EXPECT_EQ(p.data[5], 6);

  const std::uint8_t ff_escape[] = {0x10, 0x00, 0x00, 0x00, 0x10, 0x00, 0xAB, 0xCD};
  ASSERT_EQ(Parse(ff_escape, 8, p), ParseError::kNone);
  EXPECT_EQ(p.message_length, 4096U);
  EXPECT_EQ(p.data_length, 2U);
  EXPECT_EQ(p.data[0], 0xAB);

  const std::uint8_t cf[] = {0x2F, 9, 8, 7};
  ASSERT_EQ(Parse(cf, 4, p), ParseError::kNone);
  EXPECT_EQ(p.type, PciType::kConsecutive);
  EXPECT_EQ(p.sequence, 15);
  EXPECT_EQ(p.data_length, 3U);

  const std::uint8_t fc[] = {0x30, 0x08, 0xF3};
  ASSERT_EQ(Parse(fc, 3, p), ParseError::kNone);
  EXPECT_EQ(p.type, PciType::kFlowControl);
  EXPECT_EQ(p.flow_status, 0);
  EXPECT_EQ(p.block_size, 8);
  EXPECT_EQ(p.st_min, 0xF3);
}

TEST(IsoTpPdu, RejectsMalformedFrames) {
  Pdu p;
  EXPECT_EQ(Parse(nullptr, 0, p), ParseError::kEmpty);
  const std::uint8_t none[] = {0x00};
  EXPECT_EQ(Parse(none, 0, p), ParseError::kEmpty);
  const std::uint8_t sf0[] = {0x00, 1, 2, 3, 4, 5, 6, 7};  // SF_DL 0: CAN FD escape only
  EXPECT_EQ(Parse(sf0, 8, p), ParseError::kSingleFrameLength);
  const std::uint8_t sf8[] = {0x08, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_EQ(Parse(sf8, 8, p), ParseError::kSingleFrameLength);
  const std::uint8_t sf_short[] = {0x05, 1, 2, 3};  // SF_DL 5 in a 4-byte frame
  EXPECT_EQ(Parse(sf_short, 4, p), ParseError::kSingleFrameLength);
  const std::uint8_t ff7[] = {0x10, 0x14, 1, 2, 3, 4, 5};  // an FF always has CAN_DL 8
  EXPECT_EQ(Parse(ff7, 7, p), ParseError::kFirstFrameLength);
  const std::uint8_t ff_small[] = {0x10, 0x07, 1, 2, 3, 4, 5, 6};  // 7 bytes fit an SF
  EXPECT_EQ(Parse(ff_small, 8, p), ParseError::kFirstFrameLength);
  const std::uint8_t ff_escape_small[] = {0x10, 0x00, 0x00, 0x00, 0x0F, 0xFF, 1, 2};
  EXPECT_EQ(Parse(ff_escape_small, 8, p), ParseError::kFirstFrameLength);
  const std::uint8_t cf_empty[] = {0x21};
  EXPECT_EQ(Parse(cf_empty, 1, p), ParseError::kNoData);
  const std::uint8_t fc_short[] = {0x30, 0x00};
  EXPECT_EQ(Parse(fc_short, 2, p), ParseError::kShortFlowControl);
  for (std::uint8_t type = 4; type < 16; ++type) {
    const std::uint8_t reserved[] = {static_cast<std::uint8_t>(type << 4), 0, 0, 0, 0, 0, 0, 0};
    EXPECT_EQ(Parse(reserved, 8, p), ParseError::kReservedType) << int{type};
  }
}

TEST(IsoTpPdu, StMinEncodings) {
  EXPECT_EQ(StMinMicroseconds(0x00), 0U);
  EXPECT_EQ(StMinMicroseconds(0x01), 1000U);
  EXPECT_EQ(StMinMicroseconds(0x7F), 127000U);
  EXPECT_EQ(StMinMicroseconds(0xF1), 100U);
  EXPECT_EQ(StMinMicroseconds(0xF9), 900U);
  // Reserved: 0x80..0xF0, 0xFA..0xFF -> the longest STmin, 127 ms.
  for (int raw : {0x80, 0xA5, 0xF0, 0xFA, 0xFF}) {
    EXPECT_EQ(StMinMicroseconds(static_cast<std::uint8_t>(raw)), 127000U) << raw;
  }
}

TEST(IsoTpPdu, WritersPadToEightBytes) {
  std::uint8_t out[kCanFrameBytes];
  const Bytes d = {0x62, 0xF1, 0x90};
  WriteSingleFrame(d.data(), d.size(), 0xAA, out);
  EXPECT_EQ(Bytes(out, out + 8), (Bytes{0x03, 0x62, 0xF1, 0x90, 0xAA, 0xAA, 0xAA, 0xAA}));
  WriteFlowControl(FlowStatus::kWait, 4, 0x0A, kDefaultPadding, out);
  EXPECT_EQ(Bytes(out, out + 8), (Bytes{0x31, 0x04, 0x0A, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC}));
  const Bytes m = Seq(300);
  WriteFirstFrame(m.data(), 300, out);
  EXPECT_EQ(Bytes(out, out + 8), (Bytes{0x11, 0x2C, 0, 1, 2, 3, 4, 5}));
  WriteConsecutiveFrame(0x12, m.data(), 2, kDefaultPadding, out);  // SN keeps 4 bits
  EXPECT_EQ(Bytes(out, out + 8), (Bytes{0x22, 0, 1, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC}));
}

// ---------------------------------------------------------------------------------------
// Receiving

TEST(IsoTpReceive, SingleFrame) {
  TcuLink link;
  Feed(link, 0, {0x02, 0x10, 0x03, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC});
  ASSERT_TRUE(link.has_message());
  EXPECT_EQ(Bytes(link.message(), link.message() + link.message_length()), (Bytes{0x10, 0x03}));
  EXPECT_EQ(link.last_rx_result(), Result::kOk);
  EXPECT_TRUE(Take(link, 0).empty()) << "a single frame needs no flow control";
  link.Release();
  EXPECT_FALSE(link.has_message());
}

TEST(IsoTpReceive, SegmentedWithBlockSizeAndStMinInOurFlowControl) {
  Config c;
  c.block_size = 2;
  c.st_min = 0x05;
  Link<64, 128> link(c);
  const Bytes m = Seq(30, 0x40);  // FF 6 + 4 CFs (7, 7, 7, 3)
  Feed(link, 10, {0x10, 30, m[0], m[1], m[2], m[3], m[4], m[5]});
  EXPECT_TRUE(link.receiving());
  EXPECT_EQ(Take(link, 10), (Bytes{0x30, 0x02, 0x05, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC}));
  std::uint8_t sn = 1;
  std::size_t at = 6;
  std::uint32_t t = 11;
  int flow_controls = 0;
  while (at < m.size()) {
    Bytes cf = {static_cast<std::uint8_t>(0x20 | sn)};
    for (std::size_t i = 0; i < 7 && at < m.size(); ++i) cf.push_back(m[at++]);
    link.OnFrame(t, cf.data(), cf.size());  // short last CF: optimised DLC is accepted
    const Bytes fc = Take(link, t);
    if (!fc.empty()) {
      ++flow_controls;
      EXPECT_EQ(fc[0], 0x30);
    }
    sn = static_cast<std::uint8_t>((sn + 1) & 0x0F);
    t += 5;
  }
  EXPECT_EQ(flow_controls, 1) << "one FC after the 2nd CF; the 4th ends the message";
  ASSERT_TRUE(link.has_message());
  EXPECT_EQ(Bytes(link.message(), link.message() + link.message_length()), m);
  EXPECT_EQ(link.counters().rx_messages, 1);
}

TEST(IsoTpReceive, SequenceNumberWrapsAfter15) {
  Config c;
  c.block_size = 0;
  Link<128, 128> link(c);
  const Bytes m = Seq(125);  // FF 6 + 17 CFs: SN 1..15, 0, 1
  Feed(link, 0, {0x10, 125, m[0], m[1], m[2], m[3], m[4], m[5]});
  ASSERT_FALSE(Take(link, 0).empty());
  std::size_t at = 6;
  std::uint8_t sn = 1;
  while (at < m.size()) {
    Bytes cf = {static_cast<std::uint8_t>(0x20 | sn)};
    for (std::size_t i = 0; i < 7; ++i) cf.push_back(at < m.size() ? m[at++] : 0xCC);
    link.OnFrame(1, cf.data(), cf.size());
    EXPECT_TRUE(Take(link, 1).empty()) << "BS 0: no further flow control";
    sn = static_cast<std::uint8_t>((sn + 1) & 0x0F);
  }
  ASSERT_TRUE(link.has_message());
  EXPECT_EQ(Bytes(link.message(), link.message() + link.message_length()), m);
}

TEST(IsoTpReceive, WrongSequenceNumberAbortsTheReception) {
  TcuLink link;
  Feed(link, 0, {0x10, 20, 1, 2, 3, 4, 5, 6});
  ASSERT_FALSE(Take(link, 0).empty());
  Feed(link, 1, {0x22, 7, 8, 9, 10, 11, 12, 13});  // SN 2, expected 1
  EXPECT_FALSE(link.receiving());
  EXPECT_FALSE(link.has_message());
  EXPECT_EQ(link.last_rx_result(), Result::kWrongSn);
  EXPECT_EQ(link.counters().wrong_sn, 1);
  Feed(link, 2, {0x21, 7, 8, 9, 10, 11, 12, 13});  // too late: no reception runs now
  EXPECT_FALSE(link.has_message());
  EXPECT_EQ(link.counters().ignored, 1);
  EXPECT_TRUE(Take(link, 2).empty()) << "no FC is sent after an abort";
}

TEST(IsoTpReceive, ConsecutiveFrameTimeoutNCr) {
  TcuLink link;
  Feed(link, 100, {0x10, 20, 1, 2, 3, 4, 5, 6});
  ASSERT_FALSE(Take(link, 100).empty());  // FC confirmed at 100: N_Cr runs to 1100
  Feed(link, 600, {0x21, 7, 8, 9, 10, 11, 12, 13});
  link.Poll(1599);
  EXPECT_TRUE(link.receiving()) << "N_Cr restarts at each CF";
  link.Poll(1600);
  EXPECT_FALSE(link.receiving());
  EXPECT_EQ(link.last_rx_result(), Result::kTimeoutCr);
  EXPECT_EQ(link.counters().timeout_cr, 1);
}

TEST(IsoTpReceive, FlowControlNotSentWithinNAr) {
  TcuLink link;
  Feed(link, 0, {0x10, 20, 1, 2, 3, 4, 5, 6});
  Frame f;
  ASSERT_TRUE(link.PendingFrame(0, f));  // offered, never confirmed (CAN driver full)
  link.Poll(999);
  EXPECT_TRUE(link.receiving());
  link.Poll(1000);
  EXPECT_FALSE(link.receiving());
  EXPECT_EQ(link.last_rx_result(), Result::kTimeoutA);
  EXPECT_EQ(link.counters().timeout_a, 1);
  EXPECT_FALSE(link.PendingFrame(1000, f));
}

TEST(IsoTpReceive, FirstFrameLongerThanTheBufferGetsOverflow) {
  TcuLink link;  // 64-byte receive buffer
  Feed(link, 0, {0x10, 65, 1, 2, 3, 4, 5, 6});
  EXPECT_FALSE(link.receiving());
  EXPECT_EQ(Take(link, 0), (Bytes{0x32, 0x08, 0x00, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC}));
  EXPECT_EQ(link.last_rx_result(), Result::kBufferOverflow);
  EXPECT_EQ(link.counters().rx_overflow, 1);
  Feed(link, 0, {0x10, 0x00, 0x00, 0x01, 0x00, 0x00, 1, 2});  // escape FF_DL 65536
  EXPECT_EQ(Take(link, 0)[0], 0x32);
  Feed(link, 1, {0x10, 64, 1, 2, 3, 4, 5, 6});  // exactly the buffer: accepted
  EXPECT_TRUE(link.receiving());
  EXPECT_EQ(Take(link, 1)[0], 0x30);
}

TEST(IsoTpReceive, SingleFrameDuringReceptionIsUnexpectedAndStartsOver) {
  TcuLink link;
  Feed(link, 0, {0x10, 20, 1, 2, 3, 4, 5, 6});
  ASSERT_FALSE(Take(link, 0).empty());
  Feed(link, 1, {0x02, 0x3E, 0x00});
  EXPECT_FALSE(link.receiving());
  ASSERT_TRUE(link.has_message());
  EXPECT_EQ(Bytes(link.message(), link.message() + link.message_length()), (Bytes{0x3E, 0x00}));
  EXPECT_EQ(link.counters().unexpected_pdu, 1);
}

TEST(IsoTpReceive, FirstFrameDuringReceptionRestartsIt) {
  TcuLink link;
  Feed(link, 0, {0x10, 20, 1, 2, 3, 4, 5, 6});
  ASSERT_FALSE(Take(link, 0).empty());
  Feed(link, 1, {0x21, 7, 8, 9, 10, 11, 12, 13});
  Feed(link, 2, {0x10, 9, 0xA0, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5});  // new message, 9 bytes
  EXPECT_EQ(link.counters().unexpected_pdu, 1);
  EXPECT_EQ(Take(link, 2)[0], 0x30) << "the new FF gets its own FC";
  Feed(link, 3, {0x21, 0xA6, 0xA7, 0xA8});
  ASSERT_TRUE(link.has_message());
  EXPECT_EQ(Bytes(link.message(), link.message() + link.message_length()),
            (Bytes{0xA0, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5, 0xA6, 0xA7, 0xA8}));
}

TEST(IsoTpReceive, IgnoresStrayAndShortFrames) {
  TcuLink link;
  Feed(link, 0, {0x21, 1, 2, 3, 4, 5, 6, 7});  // CF while idle
  Feed(link, 0, {0x30, 0, 0});                 // FC while not sending
  Feed(link, 0, {0x45, 0, 0, 0, 0, 0, 0, 0});  // reserved PCI type
  Feed(link, 0, {0x09, 1, 2, 3, 4, 5, 6, 7});  // SF_DL 9
  EXPECT_EQ(link.counters().ignored, 4);
  EXPECT_FALSE(link.has_message());
  Feed(link, 0, {0x10, 12, 1, 2, 3, 4, 5, 6});
  ASSERT_FALSE(Take(link, 0).empty());
  Feed(link, 1, {0x21, 7, 8});  // needs 6 bytes: ignored, the reception goes on
  EXPECT_TRUE(link.receiving());
  EXPECT_EQ(link.counters().ignored, 5);
  Feed(link, 2, {0x21, 7, 8, 9, 10, 11, 12});
  EXPECT_TRUE(link.has_message());
}

// ---------------------------------------------------------------------------------------
// Sending

TEST(IsoTpSend, SingleFramePaddedWith0xCC) {
  TcuLink link;
  const Bytes m = {0x50, 0x03, 0x00, 0x32, 0x01, 0xF4};
  ASSERT_TRUE(link.Send(m.data(), m.size(), 0));
  EXPECT_TRUE(link.sending());
  EXPECT_EQ(Take(link, 0), (Bytes{0x06, 0x50, 0x03, 0x00, 0x32, 0x01, 0xF4, 0xCC}));
  EXPECT_FALSE(link.sending());
  EXPECT_EQ(link.last_tx_result(), Result::kOk);
}

TEST(IsoTpSend, OtherPaddingByte) {
  Config c;
  c.padding = 0xAA;
  Link<16, 16> link(c);
  const Bytes m = {0x7E, 0x00};
  ASSERT_TRUE(link.Send(m.data(), m.size(), 0));
  EXPECT_EQ(Take(link, 0), (Bytes{0x02, 0x7E, 0x00, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA}));
}

TEST(IsoTpSend, RefusesWhileBusyEmptyOrTooLong) {
  TcuLink link;
  const Bytes big = Seq(129);
  EXPECT_FALSE(link.Send(big.data(), big.size(), 0));
  EXPECT_FALSE(link.Send(big.data(), 0, 0));
  ASSERT_TRUE(link.Send(big.data(), 128, 0));
  EXPECT_FALSE(link.Send(big.data(), 3, 0)) << "one message at a time";
}

// Sends m, answering FFs / blocks with FC(CTS, bs, st_min); returns the tick of every CF.
std::vector<std::uint32_t> SendAll(TcuLink& link, const Bytes& m, std::uint8_t bs,
                                   std::uint8_t st_min, Bytes& received) {
  std::vector<std::uint32_t> cf_ticks;
  EXPECT_TRUE(link.Send(m.data(), m.size(), 0));
  received.clear();
  std::uint8_t expect_sn = 1;
  for (std::uint32_t t = 0; t < 20000 && link.sending(); ++t) {
    link.Poll(t);
    const Bytes f = Take(link, t);  // one frame per 1 ms tick, as the firmware sends them
    if (f.empty()) continue;
    EXPECT_EQ(f.size(), 8U);
    if ((f[0] >> 4) == 1) {
      received.assign(f.begin() + 2, f.end());
      const std::uint8_t fc[] = {0x30, bs, st_min};
      link.OnFrame(t, fc, 3);
    } else if ((f[0] >> 4) == 2) {
      EXPECT_EQ(f[0] & 0x0F, expect_sn);
      expect_sn = static_cast<std::uint8_t>((expect_sn + 1) & 0x0F);
      cf_ticks.push_back(t);
      for (std::size_t i = 1; i < 8 && received.size() < m.size(); ++i) received.push_back(f[i]);
      if (bs != 0 && cf_ticks.size() % bs == 0 && received.size() < m.size()) {
        const std::uint8_t fc[] = {0x30, bs, st_min};
        link.OnFrame(t, fc, 3);
      }
    }
  }
  return cf_ticks;
}

TEST(IsoTpSend, SegmentedWithoutBlockLimitOneFramePerTick) {
  TcuLink link;
  const Bytes m = Seq(99);  // FF 6 + 14 CFs
  Bytes got;
  const auto ticks = SendAll(link, m, 0, 0, got);
  EXPECT_EQ(got, m);
  ASSERT_EQ(ticks.size(), 14U);
  for (std::size_t i = 1; i < ticks.size(); ++i) EXPECT_EQ(ticks[i] - ticks[i - 1], 1U);
  EXPECT_EQ(link.last_tx_result(), Result::kOk);
  EXPECT_EQ(link.counters().tx_messages, 1);
}

TEST(IsoTpSend, HonoursThePeersStMin) {
  for (const auto& [raw, gap] : {std::pair<int, std::uint32_t>{5, 5},
                                 {0x7F, 127},
                                 {0xF5, 1},
                                 {0xFB, 127},
                                 {0x90, 127},
                                 {1, 1}}) {
    TcuLink link;
    const Bytes m = Seq(30);
    Bytes got;
    const auto ticks = SendAll(link, m, 0, static_cast<std::uint8_t>(raw), got);
    EXPECT_EQ(got, m) << raw;
    ASSERT_EQ(ticks.size(), 4U) << raw;
    for (std::size_t i = 1; i < ticks.size(); ++i) {
      EXPECT_EQ(ticks[i] - ticks[i - 1], gap) << "STmin raw " << raw;
    }
    EXPECT_EQ(link.peer_st_min_us(), StMinMicroseconds(static_cast<std::uint8_t>(raw)));
  }
}

TEST(IsoTpSend, WaitsForFlowControlAfterEachBlock) {
  TcuLink link;
  const Bytes m = Seq(60);  // FF 6 + 8 CFs
  ASSERT_TRUE(link.Send(m.data(), m.size(), 0));
  ASSERT_EQ(Take(link, 0)[0], 0x10);
  EXPECT_TRUE(Take(link, 1).empty()) << "no CF before the first FC";
  const std::uint8_t fc[] = {0x30, 0x03, 0x00};
  link.OnFrame(1, fc, 3);
  EXPECT_EQ(link.peer_block_size(), 3);
  EXPECT_EQ(Take(link, 1)[0], 0x21);
  EXPECT_EQ(Take(link, 2)[0], 0x22);
  EXPECT_EQ(Take(link, 3)[0], 0x23);
  EXPECT_TRUE(Take(link, 4).empty()) << "block of 3 done: waiting for FC";
  EXPECT_TRUE(Take(link, 50).empty());
  link.OnFrame(50, fc, 3);
  EXPECT_EQ(Take(link, 50)[0], 0x24);
}

TEST(IsoTpSend, FlowControlWaitRestartsNBs) {
  TcuLink link;
  const Bytes m = Seq(20);
  ASSERT_TRUE(link.Send(m.data(), m.size(), 0));
  ASSERT_FALSE(Take(link, 0).empty());
  const std::uint8_t wait[] = {0x31, 0x00, 0x00};
  link.OnFrame(900, wait, 3);
  link.Poll(1800);
  EXPECT_TRUE(link.sending()) << "N_Bs restarted at the WAIT (900 + 1000)";
  EXPECT_EQ(link.counters().fc_wait, 1);
  link.Poll(1900);
  EXPECT_FALSE(link.sending());
  EXPECT_EQ(link.last_tx_result(), Result::kTimeoutBs);
  EXPECT_EQ(link.counters().timeout_bs, 1);
}

TEST(IsoTpSend, FlowControlTimeoutNBs) {
  TcuLink link;
  const Bytes m = Seq(20);
  ASSERT_TRUE(link.Send(m.data(), m.size(), 5));
  ASSERT_FALSE(Take(link, 5).empty());
  link.Poll(1004);
  EXPECT_TRUE(link.sending());
  link.Poll(1005);
  EXPECT_FALSE(link.sending());
  EXPECT_EQ(link.last_tx_result(), Result::kTimeoutBs);
}

TEST(IsoTpSend, OverflowAndInvalidFlowStatusAbort) {
  const Bytes m = Seq(20);
  {
    TcuLink link;
    ASSERT_TRUE(link.Send(m.data(), m.size(), 0));
    ASSERT_FALSE(Take(link, 0).empty());
    const std::uint8_t ovflw[] = {0x32, 0x00, 0x00};
    link.OnFrame(1, ovflw, 3);
    EXPECT_FALSE(link.sending());
    EXPECT_EQ(link.last_tx_result(), Result::kBufferOverflow);
    EXPECT_TRUE(Take(link, 2).empty());
  }
  for (std::uint8_t fs = 3; fs < 16; ++fs) {
    TcuLink link;
    ASSERT_TRUE(link.Send(m.data(), m.size(), 0));
    ASSERT_FALSE(Take(link, 0).empty());
    const std::uint8_t bad[] = {static_cast<std::uint8_t>(0x30 | fs), 0x00, 0x00};
    link.OnFrame(1, bad, 3);
    EXPECT_FALSE(link.sending()) << int{fs};
    EXPECT_EQ(link.last_tx_result(), Result::kInvalidFs) << int{fs};
  }
}

TEST(IsoTpSend, UnconfirmedFrameTimesOutNAs) {
  TcuLink link;
  const Bytes m = Seq(20);
  ASSERT_TRUE(link.Send(m.data(), m.size(), 0));
  Frame f;
  for (std::uint32_t t = 0; t < 1000; ++t) {
    link.Poll(t);
    ASSERT_TRUE(link.PendingFrame(t, f)) << "the FF is offered again until N_As";
  }
  link.Poll(1000);
  EXPECT_FALSE(link.sending());
  EXPECT_EQ(link.last_tx_result(), Result::kTimeoutA);
  // A CF the driver never takes: N_As from the tick it became due.
  ASSERT_TRUE(link.Send(m.data(), m.size(), 2000));
  ASSERT_FALSE(Take(link, 2000).empty());
  const std::uint8_t cts[] = {0x30, 0x00, 0x00};
  link.OnFrame(2001, cts, 3);
  ASSERT_TRUE(link.PendingFrame(2001, f));
  link.Poll(3000);
  EXPECT_TRUE(link.sending());
  link.Poll(3001);
  EXPECT_EQ(link.last_tx_result(), Result::kTimeoutA);
}

TEST(IsoTpSend, FlowControlBeforeTheFirstFrameWentIsIgnored) {
  TcuLink link;
  const Bytes m = Seq(20);
  ASSERT_TRUE(link.Send(m.data(), m.size(), 0));
  const std::uint8_t cts[] = {0x30, 0x00, 0x00};
  link.OnFrame(0, cts, 3);
  EXPECT_EQ(link.counters().ignored, 1);
  EXPECT_EQ(Take(link, 0)[0], 0x10);
}

TEST(IsoTpLink, FullDuplexReceiveWhileSending) {
  TcuLink link;
  const Bytes m = Seq(20);
  ASSERT_TRUE(link.Send(m.data(), m.size(), 0));
  ASSERT_EQ(Take(link, 0)[0], 0x10);
  Feed(link, 1, {0x10, 10, 1, 2, 3, 4, 5, 6});  // the peer starts a message of its own
  EXPECT_EQ(Take(link, 1)[0], 0x30) << "our FC for the incoming message";
  const std::uint8_t cts[] = {0x30, 0x00, 0x00};
  link.OnFrame(2, cts, 3);
  Feed(link, 2, {0x21, 7, 8, 9, 10});
  EXPECT_TRUE(link.has_message());
  EXPECT_EQ(Take(link, 2)[0], 0x21);
  EXPECT_TRUE(link.sending());
}

TEST(IsoTpLink, DeadlinesSurviveTheTickCounterWrapping) {
  TcuLink link;
  const std::uint32_t t0 = 0xFFFFFF00U;
  Feed(link, t0, {0x10, 20, 1, 2, 3, 4, 5, 6});
  ASSERT_FALSE(Take(link, t0).empty());
  link.Poll(t0 + 999);
  EXPECT_TRUE(link.receiving());
  link.Poll(t0 + 1000);  // wrapped past 2^32
  EXPECT_EQ(link.last_rx_result(), Result::kTimeoutCr);
}

// Two links back to back: random lengths, block sizes and STmin; every byte arrives.
TEST(IsoTpLink, RandomMessagesArriveIntactBetweenTwoLinks) {
  std::mt19937 rng(14);
  for (int run = 0; run < 200; ++run) {
    Config ca;
    ca.block_size = static_cast<std::uint8_t>(rng() % 5);
    ca.st_min = static_cast<std::uint8_t>(rng() % 4);
    Config cb;
    cb.block_size = static_cast<std::uint8_t>(rng() % 5);
    cb.st_min = static_cast<std::uint8_t>(0xF1 + rng() % 9);
    Link<128, 128> a(ca);
    Link<128, 128> b(cb);
    Bytes m(1 + rng() % 128);
    for (auto& x : m) x = static_cast<std::uint8_t>(rng());
    ASSERT_TRUE(a.Send(m.data(), m.size(), 0));
    for (std::uint32_t t = 0; t < 5000 && !b.has_message(); ++t) {
      a.Poll(t);
      b.Poll(t);
      Frame f;
      if (a.PendingFrame(t, f)) {
        a.Confirm(t);
        b.OnFrame(t, f.data, f.length);
      }
      if (b.PendingFrame(t, f)) {
        b.Confirm(t);
        a.OnFrame(t, f.data, f.length);
      }
    }
    ASSERT_TRUE(b.has_message()) << "run " << run << " length " << m.size();
    EXPECT_EQ(Bytes(b.message(), b.message() + b.message_length()), m) << run;
  }
}

// ---------------------------------------------------------------------------------------
// Functional addressing

TEST(IsoTpFunctional, OnlySingleFrames) {
  FunctionalReceiver rx;
  const std::uint8_t ff[] = {0x10, 20, 1, 2, 3, 4, 5, 6};
  rx.OnFrame(ff, 8);
  const std::uint8_t cf[] = {0x21, 1, 2, 3, 4, 5, 6, 7};
  rx.OnFrame(cf, 8);
  EXPECT_FALSE(rx.has_message());
  EXPECT_EQ(rx.ignored(), 2);
  const std::uint8_t sf[] = {0x02, 0x3E, 0x80, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC};
  rx.OnFrame(sf, 8);
  ASSERT_TRUE(rx.has_message());
  EXPECT_EQ(Bytes(rx.message(), rx.message() + rx.message_length()), (Bytes{0x3E, 0x80}));
  rx.Release();
  EXPECT_FALSE(rx.has_message());
}

}  // namespace
}  // namespace dct::isotp
