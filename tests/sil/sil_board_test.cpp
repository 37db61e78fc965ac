// The SIL board: receive FIFO with acceptance filters and overflow, solenoid commands packed
// into an E2E-protected TCU_SOLENOID_CMD, NV bounds; the I/O adapter that authenticates the
// wiring stand-ins at the SIL's boundary.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/secoc/secured_frame.hpp"
#include "dct/sil/board/sil_board.hpp"
#include "dct/sil/board/stand_in_secoc.hpp"
#include "dct/sil/keys.hpp"

namespace dct::sil {
namespace {

TEST(SilBoard, ReceiveQueueIsFifoFilteredAndBounded) {
  SilBoard b;
  hal::CanFrame f;
  hal::CanFrame out;
  EXPECT_EQ(b.can.Receive(out), hal::Status::kNotFound);
  for (std::uint32_t i = 0; i < SilCan::kRxCapacity + 3; ++i) {
    f.id = 0x100 + (i % 4);
    b.can.Push(f);
  }
  EXPECT_EQ(b.can.rx_overflow(), 3U);
  ASSERT_EQ(b.can.Receive(out), hal::Status::kOk);
  EXPECT_EQ(out.id, 0x100U);
  ASSERT_EQ(b.can.Receive(out), hal::Status::kOk);
  EXPECT_EQ(out.id, 0x101U);

  SilBoard filtered;
  ASSERT_EQ(filtered.can.SetAcceptanceFilter(0, 0x110, 0x7FF), hal::Status::kOk);
  EXPECT_EQ(filtered.can.SetAcceptanceFilter(8, 0, 0), hal::Status::kInvalidArgument);
  f.id = 0x100;
  EXPECT_FALSE(filtered.can.Push(f));
  f.id = 0x110;
  EXPECT_TRUE(filtered.can.Push(f));
}

TEST(SilBoard, SolenoidCommandsBecomeOneProtectedFramePerUpdate) {
  SilBoard b;
  hal::CanFrame f;
  EXPECT_FALSE(b.solenoids.PackFrame(f));  // nothing commanded yet
  EXPECT_EQ(b.solenoids.SetCurrentCommand(hal::SolenoidChannel::kClutch1, 812'350),
            hal::Status::kOk);
  EXPECT_EQ(b.solenoids.SetCurrentCommand(hal::SolenoidChannel::kClutch2, 2'500'000),
            hal::Status::kOutOfRange);  // clamped to the 2 A driver limit
  ASSERT_TRUE(b.solenoids.PackFrame(f));
  EXPECT_FALSE(b.solenoids.PackFrame(f));
  EXPECT_EQ(f.id, can::kTcuSolenoidCmd.id);
  EXPECT_EQ(f.dlc, can::kTcuSolenoidCmd.dlc);
  EXPECT_NEAR(can::DecodePhysical<double>(f.data, can::tcu_solenoid_cmd::kSolenoid1Current),
              0.81235, 25e-6);
  EXPECT_NEAR(can::DecodePhysical<double>(f.data, can::tcu_solenoid_cmd::kSolenoid2Current), 2.0,
              1e-9);
  can::E2eReceiver rx;
  EXPECT_EQ(rx.Check(can::kTcuSolenoidCmd, f), can::E2eStatus::kInitial);
  ASSERT_EQ(b.solenoids.SetCurrentCommand(hal::SolenoidChannel::kClutch1, 0), hal::Status::kOk);
  ASSERT_TRUE(b.solenoids.PackFrame(f));
  EXPECT_EQ(rx.Check(can::kTcuSolenoidCmd, f), can::E2eStatus::kOk);  // counter advanced
}

TEST(SilBoard, NvStorageBounds) {
  SilBoard b;
  std::uint8_t bytes[4] = {1, 2, 3, 4};
  std::uint8_t back[4] = {};
  EXPECT_EQ(b.nv.Write(b.nv.size() - 4, bytes, 4), hal::Status::kOk);
  EXPECT_EQ(b.nv.Read(b.nv.size() - 4, back, 4), hal::Status::kOk);
  EXPECT_EQ(back[3], 4);
  EXPECT_EQ(b.nv.Write(b.nv.size() - 3, bytes, 4), hal::Status::kOutOfRange);
  EXPECT_EQ(b.nv.Read(b.nv.size() + 1, back, 0), hal::Status::kOutOfRange);
}

TEST(SilBoard, TickNeverGoesBack) {
  SilBoard b;
  b.tick.Set(5000);
  b.tick.Set(4000);
  EXPECT_EQ(b.tick.NowUs(), 5000U);
}

// PT_CLUTCH_FAST as the plant (DCT_IO) sends it: classic with E2E, then secured.
class DctIo {
 public:
  explicit DctIo(const secoc::KeyFile& keys) : key_(*keys.Find(can::Node::kDctIo)) {}
  hal::CanFrame Fast(double clutch1_pressure_Pa) {
    hal::CanFrame f{};
    f.id = can::kPtClutchFast.id;
    f.dlc = can::kPtClutchFast.dlc;
    EXPECT_TRUE(
        can::EncodeInto(f.data, can::pt_clutch_fast::kClutch1Pressure, clutch1_pressure_Pa));
    e2e_.Protect(can::kPtClutchFast, f);
    EXPECT_TRUE(hal::IsOk(secoc::SecureFrame(tx_, can::kPtClutchFast, f)));
    return f;
  }

 private:
  crypto::Cmac key_;
  can::E2eSender e2e_;
  secoc::Transmitter tx_{key_, can::kPtClutchFast.e2e_data_id};
};

// Issue 13's target for the stand-ins: 100 % of frames without a valid MAC rejected, 0
// replays accepted, every genuine frame through as the classic frame the firmware expects.
TEST(StandInSecOc, OnlyGenuineFreshSensorFramesReachTheBoard) {
  const secoc::KeyFile keys = GenerateKeys();
  StandInSecOc adapter;
  ASSERT_TRUE(adapter.SetKeys(keys));
  DctIo plant(keys);
  DctIo forger(GenerateKeys());  // a node without DCT_IO's key
  std::mt19937 rng(13);
  std::vector<hal::CanFrame> genuine;
  std::uint64_t forged = 0;
  std::uint64_t replayed = 0;
  for (int k = 0; k < 2000; ++k) {
    genuine.push_back(plant.Fast(1000.0 * k));
    hal::CanFrame g = genuine.back();
    ASSERT_TRUE(adapter.Open(g)) << k;
    EXPECT_FALSE(g.fd);
    EXPECT_EQ(g.dlc, can::kPtClutchFast.dlc);
    EXPECT_NEAR(can::DecodePhysical<double>(g.data, can::pt_clutch_fast::kClutch1Pressure),
                1000.0 * k, 1.0);
    // A random MAC with the right freshness byte, another key's MAC, a classic frame.
    hal::CanFrame guess = genuine.back();
    guess.data[8] = static_cast<std::uint8_t>(guess.data[8] + 1U);
    for (int i = 9; i < 12; ++i) guess.data[i] = static_cast<std::uint8_t>(rng());
    hal::CanFrame other = forger.Fast(0.0);
    hal::CanFrame classic{};
    classic.id = can::kPtClutchFast.id;
    classic.dlc = can::kPtClutchFast.dlc;
    for (hal::CanFrame* f : {&guess, &other, &classic}) {
      EXPECT_FALSE(adapter.Open(*f)) << k;
      ++forged;
    }
    for (const std::size_t age : {std::size_t{1}, std::size_t{5}, std::size_t{200}}) {
      if (genuine.size() > age) {
        hal::CanFrame old = genuine[genuine.size() - 1 - age];
        EXPECT_FALSE(adapter.Open(old)) << k;
        ++replayed;
      }
    }
    hal::CanFrame again = genuine.back();  // the same frame twice
    EXPECT_FALSE(adapter.Open(again));
    ++replayed;
  }
  const StandInRxCounts& c = adapter.pt_clutch_fast();
  EXPECT_EQ(c.accepted, 2000U);
  EXPECT_EQ(c.wrong_mac + c.wrong_length, forged);
  EXPECT_EQ(c.wrong_length, 2000U);  // the classic ones
  EXPECT_EQ(c.stale, replayed);      // every replay within 256 freshness values ...
  // ... is stale; the 200-old ones too, so no replay is a "forgery" either.
  hal::CanFrame other_id{};
  other_id.id = can::kEngineStatus.id;
  EXPECT_TRUE(adapter.Open(other_id)) << "not a stand-in: the firmware's own SecOC checks it";
}

TEST(StandInSecOc, SolenoidCommandIsSecuredWithTheTcusKeyAndNothingPassesUnkeyed) {
  const secoc::KeyFile keys = GenerateKeys();
  SilBoard b;
  hal::CanFrame f;
  ASSERT_EQ(b.solenoids.SetCurrentCommand(hal::SolenoidChannel::kClutch1, 500'000),
            hal::Status::kOk);
  ASSERT_TRUE(b.solenoids.PackFrame(f));
  StandInSecOc unkeyed;
  hal::CanFrame copy = f;
  EXPECT_FALSE(unkeyed.Secure(copy)) << "nothing it cannot authenticate goes out";
  EXPECT_EQ(unkeyed.solenoid_cmd_unsent(), 1U);
  DctIo plant(keys);
  hal::CanFrame fast = plant.Fast(0.0);
  EXPECT_FALSE(unkeyed.Open(fast));
  EXPECT_EQ(unkeyed.pt_clutch_fast().unkeyed, 1U);

  StandInSecOc adapter;
  ASSERT_TRUE(adapter.SetKeys(keys));
  ASSERT_TRUE(adapter.Secure(f));
  EXPECT_TRUE(f.fd);
  EXPECT_EQ(f.dlc, can::kSecuredFrameBytes);
  crypto::Cmac tcu(*keys.Find(can::Node::kTcu));
  secoc::Receiver rx(tcu, can::kTcuSolenoidCmd.e2e_data_id);
  ASSERT_EQ(secoc::OpenFrame(rx, can::kTcuSolenoidCmd, f), secoc::Verification::kOk);
  EXPECT_NEAR(can::DecodePhysical<double>(f.data, can::tcu_solenoid_cmd::kSolenoid1Current), 0.5,
              25e-6);
  EXPECT_EQ(adapter.solenoid_cmd_sent(), 1U);

  secoc::KeyFile no_io = keys;
  no_io.count = 1;  // only the first key (TCU, as GenerateKeys orders them)
  StandInSecOc partial;
  EXPECT_FALSE(partial.SetKeys(no_io));
}

}  // namespace
}  // namespace dct::sil
