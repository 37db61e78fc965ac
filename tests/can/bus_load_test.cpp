// Worst-case bus load of the catalogue at its nominal bitrate: at most 50 %, the SIL bench's
// SIL_SYNC and SIL_ACK (bench catalogue) included. The same numbers are tabulated in
// docs/can-bus.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <iterator>
#include <vector>

#include "dct/can/bench_messages.hpp"
#include "dct/can/bus.hpp"
#include "dct/can/messages.hpp"

namespace dct::can {
namespace {

TEST(BusLoad, WorstCaseFrameLengthFormula) {
  // 8s + 47 + floor((34 + 8s - 1) / 4), Davis et al. 2007.
  EXPECT_EQ(WorstCaseFrameBits(0), 55U);
  EXPECT_EQ(WorstCaseFrameBits(1), 65U);
  EXPECT_EQ(WorstCaseFrameBits(2), 75U);
  EXPECT_EQ(WorstCaseFrameBits(3), 85U);
  EXPECT_EQ(WorstCaseFrameBits(6), 115U);
  EXPECT_EQ(WorstCaseFrameBits(8), 135U);
  for (std::uint32_t s = 0; s <= 8; ++s) {
    EXPECT_EQ(WorstCaseFrameBits(s), 8 * s + 47 + (34 + 8 * s - 1) / 4) << s;
  }
}

TEST(BusLoad, WorstCaseCanFdFrameLength) {
  // The Linux kernel's table (include/linux/can/length.h, v6.5): a 64-byte FD frame with an
  // 11-bit id and bit stuffing takes 712 bits, intermission included.
  EXPECT_EQ(WorstCaseFdFrameBits(64), 712U);
  EXPECT_EQ(WorstCaseFdFrameBits(0), 27U + 28U + 12U);
  EXPECT_EQ(WorstCaseFdFrameBits(12), 187U);  // 118 + 29 stuff + 28 + 12
  EXPECT_EQ(WorstCaseFdFrameBits(16), 227U);
  EXPECT_EQ(WorstCaseFdFrameBits(20), 272U);  // CRC21 from 20 bytes on
  // One bit rate: the time is the bit count.
  for (std::uint32_t n : {0U, 8U, 12U, 16U, 64U}) {
    EXPECT_DOUBLE_EQ(WorstCaseFdFrameTime_s(n, 1e6, 1e6), WorstCaseFdFrameBits(n) * 1e-6) << n;
  }
  // 1 Mbit/s arbitration, 2 Mbit/s data: 34 slow bits + 153 fast ones.
  EXPECT_DOUBLE_EQ(WorstCaseFdFrameTime_s(12, 1e6, 2e6), 34e-6 + 153 * 0.5e-6);
  EXPECT_LT(WorstCaseFdFrameTime_s(12, 1e6, 2e6), WorstCaseFrameBits(8) * 1e-6);
}

TEST(BusLoad, CatalogueStaysUnderHalfTheBus) {
  std::printf("%-20s %5s %4s %9s %12s %8s\n", "message", "id", "dlc", "cycle ms", "worst us",
              "load %");
  double sum = 0.0;
  double vehicle = 0.0;
  std::vector<const MessageSpec*> all(std::begin(kAllMessages), std::end(kAllMessages));
  all.insert(all.end(), std::begin(bench::kAllMessages), std::end(bench::kAllMessages));
  for (const MessageSpec* m : all) {
    ASSERT_GT(m->cycle_ms, 0) << m->name;
    // A classic frame's bits at the nominal rate; a secured one's 12-byte CAN FD frame with
    // bit-rate switching (docs/secoc.md).
    const double frame_s =
        m->secured
            ? WorstCaseFdFrameTime_s(kSecuredFrameBytes, kNominalBitrate_bit_s, kDataBitrate_bit_s)
            : WorstCaseFrameBits(m->dlc) / static_cast<double>(kNominalBitrate_bit_s);
    const double share = frame_s * 1000.0 / m->cycle_ms;
    if (!m->secured) {
      EXPECT_DOUBLE_EQ(share, WorstCaseBitsPerSecond(*m) / kNominalBitrate_bit_s);
    }
    EXPECT_DOUBLE_EQ(share, WorstCaseLoad(*m)) << m->name;
    sum += share;
    if (FindMessage(m->id) != nullptr) vehicle += share;
    std::printf("%-20s 0x%03X %4u %9u %12.1f %8.2f\n", m->name, unsigned{m->id},
                unsigned{FrameLength(*m)}, unsigned{m->cycle_ms}, frame_s * 1e6, 100.0 * share);
  }
  std::printf("%-20s %42.2f  (limit %.0f %% at %u bit/s)\n", "total", 100.0 * sum,
              100.0 * kMaxBusLoad, kNominalBitrate_bit_s);
  EXPECT_DOUBLE_EQ(WorstCaseBusLoad(), vehicle);
  EXPECT_DOUBLE_EQ(bench::WorstCaseBusLoad(), sum);
  EXPECT_LT(WorstCaseBusLoad(), bench::WorstCaseBusLoad());
  EXPECT_LE(bench::WorstCaseBusLoad(), kMaxBusLoad);
  // The same traffic would not fit a 500 kbit/s bus: the 1 Mbit/s choice is needed.
  EXPECT_GT(bench::WorstCaseBusLoad(500'000), kMaxBusLoad);
}

}  // namespace
}  // namespace dct::can
