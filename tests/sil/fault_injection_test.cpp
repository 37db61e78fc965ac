// The bench's fault kinds (dct/sil/faults.hpp, docs/sil.md "Fault injection"): every bad spec
// is refused with a message naming what is wrong, and every kind does to the plant's frames
// what its line in the docs says, tick by tick.
#include <csignal>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_codec.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/sil/faults.hpp"

namespace dct::sil {
namespace {

FaultSpec Parse(const std::string& text) {
  const ParsedFault p = ParseFault(text);
  EXPECT_TRUE(p.fault.has_value()) << text << ": " << p.error;
  return p.fault.value_or(FaultSpec{});
}

std::string ErrorOf(const std::string& text) {
  const ParsedFault p = ParseFault(text);
  EXPECT_FALSE(p.fault.has_value()) << text << " was accepted";
  return p.error;
}

// A classic, E2E-protected frame of `m` whose first data byte after the counter is `tag`.
hal::CanFrame Classic(const can::MessageSpec& m, can::E2eSender& e2e, std::uint8_t tag) {
  hal::CanFrame f;
  f.id = m.id;
  f.dlc = m.dlc;
  for (std::size_t i = 2; i < m.dlc; ++i) f.data[i] = static_cast<std::uint8_t>(tag + i);
  e2e.Protect(m, f);
  return f;
}

// A stand-in for a secured frame on the bus: 12-byte FD, FV byte 8, MAC bytes 9..11.
hal::CanFrame Secured(const can::MessageSpec& m, can::E2eSender& e2e, std::uint8_t fv) {
  hal::CanFrame f = Classic(m, e2e, fv);
  f.fd = true;
  f.dlc = can::kSecuredFrameBytes;
  f.data[8] = fv;
  f.data[9] = 0x11;
  f.data[10] = 0x22;
  f.data[11] = static_cast<std::uint8_t>(fv ^ 0x33U);
  return f;
}

bool CrcOk(const can::MessageSpec& m, const hal::CanFrame& f) {
  return f.data[0] == can::E2eCrc(f.data, m.dlc, m.e2e_data_id);
}

TEST(FaultSpecs, EveryKindParses) {
  EXPECT_EQ(Parse("drop:PT_CLUTCH_FAST@1.5").tick, 1500U);
  EXPECT_EQ(Parse("delay:VEHICLE_STATUS@0.5,0.1").delay_ticks, 100U);
  EXPECT_EQ(Parse("freeze:0x100@1").kind, FaultKind::kFreeze);
  EXPECT_EQ(Parse("range:VEHICLE_STATUS.PedalPosition@1").signal,
            &can::vehicle_status::kPedalPosition);
  const FaultSpec o = Parse("offset:ENGINE_STATUS.EngineSpeed@1,-40.5");
  EXPECT_EQ(o.signal, &can::engine_status::kEngineSpeed);
  EXPECT_DOUBLE_EQ(o.offset, -40.5);
  EXPECT_EQ(Parse("forge:VEHICLE_STATUS@1").kind, FaultKind::kForge);
  EXPECT_EQ(Parse("replay:ENGINE_STATUS@1").kind, FaultKind::kReplay);
  // The wiring stand-ins are secured in the SIL, so a foreign node's forgery is a fault too;
  // the TCU's own secured frames at the plant's receiver.
  EXPECT_EQ(Parse("forge:PT_CLUTCH_FAST@1").id, can::kPtClutchFast.id);
  EXPECT_EQ(Parse("replay:PT_CLUTCH_THERMAL@1").id, can::kPtClutchThermal.id);
  EXPECT_EQ(Parse("forge:TCU_SOLENOID_CMD@1").id, can::kTcuSolenoidCmd.id);
  EXPECT_EQ(Parse("replay:TCU_STATUS@1").kind, FaultKind::kReplay);
  EXPECT_EQ(Parse("silence:ECM@1").node, can::Node::kEcm);
  EXPECT_EQ(Parse("flood:0x000@1").id, 0U);
  EXPECT_TRUE(IsProcessFault(Parse("kill:dct-plant@1")));
  EXPECT_TRUE(IsProcessFault(Parse("stop:dct-plant@1")));
  EXPECT_FALSE(IsTcuProcessFault(Parse("kill:dct-plant@1")));
  EXPECT_TRUE(IsTcuProcessFault(Parse("kill:dct-tcu@1")));
  EXPECT_TRUE(IsTcuProcessFault(Parse("stop:dct-tcu@1")));
  EXPECT_EQ(ProcessFaultSignal(Parse("stop:dct-tcu@1")), SIGSTOP);
  EXPECT_EQ(ProcessFaultSignal(Parse("kill:dct-tcu@1")), SIGKILL);
  EXPECT_EQ(ProcessFaultSignal(Parse("drop:PT_CLUTCH_FAST@1")), 0);
  EXPECT_FALSE(IsProcessFault(Parse("lose:SIL_SYNC@1")));
}

TEST(FaultSpecs, BadSpecsNameWhatIsWrong) {
  EXPECT_NE(ErrorOf("melt:PT_CLUTCH_FAST@1").find("KIND one of drop, corrupt, lose, delay"),
            std::string::npos);
  EXPECT_NE(ErrorOf("delay:VEHICLE_STATUS@1").find("delay needs its length"), std::string::npos);
  EXPECT_NE(ErrorOf("delay:VEHICLE_STATUS@1,0").find("from 0.001 to 10"), std::string::npos);
  EXPECT_NE(ErrorOf("delay:VEHICLE_STATUS@1,nan").find("from 0.001 to 10"), std::string::npos);
  EXPECT_NE(ErrorOf("drop:VEHICLE_STATUS@1,2").find("only delay and offset take a value"),
            std::string::npos);
  EXPECT_NE(ErrorOf("offset:ENGINE_STATUS.EngineSpeed@1").find("offset needs the value"),
            std::string::npos);
  EXPECT_NE(ErrorOf("offset:ENGINE_STATUS.EngineSpeed@1,inf").find("not a finite number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("offset:ENGINE_STATUS.EngineSpeed@1,0").find("other than 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("range:VEHICLE_STATUS@1").find("name a signal"), std::string::npos);
  EXPECT_NE(ErrorOf("drop:VEHICLE_STATUS.PedalPosition@1").find("only range and offset"),
            std::string::npos);
  EXPECT_NE(ErrorOf("range:VEHICLE_STATUS.Pedal@1").find("not a signal of VEHICLE_STATUS ("),
            std::string::npos);
  EXPECT_NE(ErrorOf("range:PT_CLUTCH_FAST.Clutch1Pressure@1").find("no raw value outside"),
            std::string::npos);
  EXPECT_NE(ErrorOf("range:PT_CLUTCH_FAST.Counter@1").find("E2E protection"), std::string::npos);
  EXPECT_NE(ErrorOf("offset:VEHICLE_STATUS.BrakePressed@1,1").find("enumerated"),
            std::string::npos);
  EXPECT_NE(ErrorOf("forge:TCU_ADAPTATION@1").find("not SecOC-secured"), std::string::npos);
  EXPECT_NE(ErrorOf("drop:TCU_SOLENOID_CMD@1").find("not a frame the plant sends"),
            std::string::npos);
  EXPECT_NE(ErrorOf("replay:TCU_CLUTCH_THERMAL@1").find("not SecOC-secured"), std::string::npos);
  EXPECT_NE(ErrorOf("silence:TCU@1").find("not a node the plant plays"), std::string::npos);
  EXPECT_NE(ErrorOf("flood:0x800@1").find("11-bit CAN id"), std::string::npos);
  EXPECT_NE(ErrorOf("kill:dct-sil@1").find("name the process dct-plant or dct-tcu"),
            std::string::npos);
  EXPECT_NE(ErrorOf("freeze:SIL_SYNC@1").find("SIL_SYNC can only be lost"), std::string::npos);
  EXPECT_NE(ErrorOf("drop:PT_CLUTCH_FAST@-1").find("time '-1'"), std::string::npos);
  EXPECT_NE(ErrorOf("drop:PT_CLUTCH_FAST").find("expected KIND:ID@TIME_S"), std::string::npos);
}

TEST(FaultInjection, DelayHoldsFramesAndReleasesThemInOrder) {
  FaultInjector inj({Parse("delay:PT_CLUTCH_FAST@0.002,0.003")});
  can::E2eSender e2e;
  std::vector<std::uint8_t> seen;  // tags of the frames that went out, per tick
  for (std::uint64_t tick = 0; tick < 8; ++tick) {
    std::vector<hal::CanFrame> frames{
        Classic(can::kPtClutchFast, e2e, static_cast<std::uint8_t>(tick * 16))};
    (void)inj.Apply(tick, frames);
    seen.push_back(frames.empty() ? 0xFF : static_cast<std::uint8_t>(frames[0].data[2] - 2));
    if (!frames.empty()) {
      if (tick >= 5) {
        EXPECT_EQ(frames[0].timestamp_us, tick * 1000U) << "stamped when sent";
      }
      EXPECT_TRUE(CrcOk(can::kPtClutchFast, frames[0]));
    }
  }
  // Ticks 0, 1 as sent; 2, 3, 4 held (nothing); from 5 on the frames of ticks 2, 3, 4 ...
  EXPECT_EQ(seen, (std::vector<std::uint8_t>{0, 16, 0xFF, 0xFF, 0xFF, 32, 48, 64}));
  EXPECT_EQ(inj.counters().delayed, 6U);
}

TEST(FaultInjection, FreezeRepeatsTheLastSignalsWithAFreshCounter) {
  FaultInjector inj({Parse("freeze:PT_CLUTCH_FAST@0.003")});
  can::E2eSender e2e;
  hal::CanFrame before;
  for (std::uint64_t tick = 0; tick < 6; ++tick) {
    std::vector<hal::CanFrame> frames{
        Classic(can::kPtClutchFast, e2e, static_cast<std::uint8_t>(tick * 16))};
    const std::uint8_t counter = can::E2eCounter(frames[0].data);
    (void)inj.Apply(tick, frames);
    EXPECT_EQ(can::E2eCounter(frames[0].data), counter) << "the counter keeps running";
    EXPECT_TRUE(CrcOk(can::kPtClutchFast, frames[0]));
    if (tick == 2) before = frames[0];
    if (tick >= 3) {
      for (std::size_t i = 2; i < 8; ++i) EXPECT_EQ(frames[0].data[i], before.data[i]);
    }
  }
  EXPECT_EQ(inj.counters().frozen, 3U);
}

TEST(FaultInjection, RangePutsOneFrameOutOfRangeWithAValidCrc) {
  FaultInjector inj({Parse("range:VEHICLE_STATUS.PedalPosition@0.001")});
  can::E2eSender e2e;
  int out_of_range = 0;
  for (std::uint64_t tick = 0; tick < 4; ++tick) {
    std::vector<hal::CanFrame> frames{Classic(can::kVehicleStatus, e2e, 0)};
    (void)inj.Apply(tick, frames);
    EXPECT_TRUE(CrcOk(can::kVehicleStatus, frames[0]));
    if (!can::AllSignalsInRange(can::kVehicleStatus, frames[0].data)) {
      ++out_of_range;
      EXPECT_EQ(tick, 1U);
      EXPECT_EQ(can::ExtractRaw(frames[0].data, can::vehicle_status::kPedalPosition), 251U);
    }
  }
  EXPECT_EQ(out_of_range, 1);
}

TEST(FaultInjection, OffsetBiasesASignalWithinItsRange) {
  FaultInjector inj({Parse("offset:ENGINE_STATUS.EngineSpeed@0,100")});
  can::E2eSender e2e;
  std::vector<hal::CanFrame> frames{Classic(can::kEngineStatus, e2e, 0)};
  const double truth =
      can::DecodePhysical<double>(frames[0].data, can::engine_status::kEngineSpeed);
  (void)inj.Apply(0, frames);
  EXPECT_NEAR(can::DecodePhysical<double>(frames[0].data, can::engine_status::kEngineSpeed),
              truth + 100.0, 0.011);
  EXPECT_TRUE(CrcOk(can::kEngineStatus, frames[0]));
  EXPECT_TRUE(can::AllSignalsInRange(can::kEngineStatus, frames[0].data));
}

TEST(FaultInjection, SilenceFloodAndDropRemoveFrames) {
  can::E2eSender a;
  can::E2eSender b;
  can::E2eSender c;
  const auto tick_frames = [&] {
    return std::vector<hal::CanFrame>{Classic(can::kPtClutchFast, a, 0),
                                      Classic(can::kEngineStatus, b, 0),
                                      Classic(can::kVehicleStatus, c, 0)};
  };
  FaultInjector silence({Parse("silence:ECM@0")});
  std::vector<hal::CanFrame> f = tick_frames();
  (void)silence.Apply(0, f);
  ASSERT_EQ(f.size(), 2U);
  EXPECT_EQ(f[1].id, can::kVehicleStatus.id);

  FaultInjector flood({Parse("flood:0x105@0")});  // above PT_CLUTCH_FAST, below the others
  f = tick_frames();
  (void)flood.Apply(0, f);
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(f[0].id, can::kPtClutchFast.id);
  EXPECT_EQ(flood.counters().flooded, 2U);
}

TEST(FaultInjection, ForgeAndReplayFollowEachGenuineFrame) {
  FaultInjector forge({Parse("forge:VEHICLE_STATUS@0.020")});
  FaultInjector replay({Parse("replay:VEHICLE_STATUS@0.060")});
  can::E2eSender e2e;
  std::vector<hal::CanFrame> genuine;
  std::vector<hal::CanFrame> forged;
  std::vector<hal::CanFrame> replayed;
  for (std::uint64_t tick = 0; tick < 100; ++tick) {
    std::vector<hal::CanFrame> bus;
    if (tick % 10 == 4) {
      bus.push_back(Secured(can::kVehicleStatus, e2e, static_cast<std::uint8_t>(tick / 10 + 1)));
      genuine.push_back(bus.back());
    }
    std::vector<hal::CanFrame> a = bus;
    forge.ApplyOnBus(tick, a);
    for (std::size_t i = bus.size(); i < a.size(); ++i) {
      EXPECT_EQ(tick % 10, 6U) << "2 ms after the genuine frame";
      forged.push_back(a[i]);
    }
    std::vector<hal::CanFrame> b = bus;
    replay.ApplyOnBus(tick, b);
    for (std::size_t i = bus.size(); i < b.size(); ++i) replayed.push_back(b[i]);
  }
  ASSERT_EQ(forged.size(), 8U);  // genuine frames at 24, 34, ... 94 ms
  for (std::size_t k = 0; k < forged.size(); ++k) {
    const hal::CanFrame& g = genuine[k + 2];
    const hal::CanFrame& x = forged[k];
    EXPECT_TRUE(CrcOk(can::kVehicleStatus, x)) << "a valid E2E CRC";
    EXPECT_EQ(can::E2eCounter(x.data), (can::E2eCounter(g.data) + 1) % can::kE2eCounterModulo);
    EXPECT_EQ(x.data[8], static_cast<std::uint8_t>(g.data[8] + 1)) << "the next freshness";
    EXPECT_NE(x.data[9], g.data[9]);
    EXPECT_EQ(can::ExtractRaw(x.data, can::vehicle_status::kBrakePressed), 0U);
    EXPECT_DOUBLE_EQ(can::DecodePhysical<double>(x.data, can::vehicle_status::kPedalPosition), 1.0);
  }
  ASSERT_EQ(replayed.size(), 4U);  // genuine frames at 64 .. 94 ms, each 5 frames back
  for (std::size_t k = 0; k < replayed.size(); ++k) {
    for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(replayed[k].data[i], genuine[k + 1].data[i]);
  }
}

// forge:TCU_SOLENOID_CMD: a foreign node's command (both valves at 2 A, valid E2E, a guessed
// MAC) 2 ms after each genuine one, among the frames the plant received; never on its own bus
// side, and a plant-side forgery never among the received frames.
TEST(FaultInjection, SolenoidForgeriesJoinTheFramesThePlantReceives) {
  FaultInjector inj({Parse("forge:TCU_SOLENOID_CMD@0.010"), Parse("forge:PT_CLUTCH_FAST@0")});
  can::E2eSender tcu;
  can::E2eSender io;
  std::vector<hal::CanFrame> genuine;
  std::size_t forged = 0;
  for (std::uint64_t tick = 0; tick < 30; ++tick) {
    std::vector<hal::CanFrame> received = {
        Secured(can::kTcuSolenoidCmd, tcu, static_cast<std::uint8_t>(tick + 1))};
    genuine.push_back(received.front());
    std::vector<hal::CanFrame> sent = {
        Secured(can::kPtClutchFast, io, static_cast<std::uint8_t>(tick + 1))};
    inj.ApplyOnBus(tick, sent);
    for (const hal::CanFrame& f : sent) EXPECT_EQ(f.id, can::kPtClutchFast.id);
    inj.ApplyOnReceive(tick, received);
    for (std::size_t i = 1; i < received.size(); ++i) {
      const hal::CanFrame& x = received[i];
      const hal::CanFrame& g = genuine[tick - 2];
      EXPECT_GE(tick, 12U) << "from 10 ms on, 2 ms after the genuine one";
      EXPECT_EQ(x.id, can::kTcuSolenoidCmd.id);
      EXPECT_TRUE(CrcOk(can::kTcuSolenoidCmd, x));
      EXPECT_EQ(x.data[8], static_cast<std::uint8_t>(g.data[8] + 1));
      EXPECT_DOUBLE_EQ(
          can::DecodePhysical<double>(x.data, can::tcu_solenoid_cmd::kSolenoid1Current), 2.0);
      EXPECT_DOUBLE_EQ(
          can::DecodePhysical<double>(x.data, can::tcu_solenoid_cmd::kSolenoid2Current), 2.0);
      ++forged;
    }
  }
  EXPECT_EQ(forged, 18U);                       // genuine at 10..27 ms, forgeries at 12..29 ms
  EXPECT_EQ(inj.counters().forged, 20U + 30U);  // held: 20 solenoid (10..29), 30 PT_CLUTCH_FAST
}

TEST(FaultInjection, ProcessFaultsFireOnceAtTheirTick) {
  FaultInjector inj({Parse("stop:dct-plant@0.005"), Parse("kill:dct-plant@0.007")});
  std::vector<int> sigs;
  for (std::uint64_t tick = 0; tick < 10; ++tick) sigs.push_back(inj.ProcessSignalDue(tick));
  EXPECT_EQ(sigs, (std::vector<int>{0, 0, 0, 0, 0, SIGSTOP, 0, SIGKILL, 0, 0}));
}

TEST(FaultInjection, TheTcusProcessFaultsAreNotThePlants) {
  FaultInjector inj({Parse("kill:dct-tcu@0.002"), Parse("stop:dct-tcu@0.003")});
  for (std::uint64_t tick = 0; tick < 10; ++tick) EXPECT_EQ(inj.ProcessSignalDue(tick), 0);
}

}  // namespace
}  // namespace dct::sil
