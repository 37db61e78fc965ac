// Application glue: Init with good and bad calibration blocks, the scheduler, the frames the
// TCU sends, and the time from a missing or corrupt frame to the safe state.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dct/can/signal_physical.hpp"
#include "dct/hal/memory/memory_board.hpp"
#include "dct/tcu/application.hpp"
#include "dct/uds/dtc_memory.hpp"
#include "test_frames.hpp"

namespace dct::tcu {
namespace {

using hal::memory::MemoryBoard;
using test::FrameFactory;
using test::SensorValues;

void StoreCalibration(MemoryBoard& board, const CalibrationBlock& block) {
  ASSERT_TRUE(test::StoreCalibration(board.nv, block));
}

template <class A>
class ApplicationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    StoreCalibration(board, DefaultCalibration());
    make.noise = true;
  }
  // One lockstep tick at t = k ms: the plant's frames for the tick, then Poll.
  void Tick(std::uint64_t k, bool fast = true) {
    if (fast) Deliver(make.Fast(v));
    if (k % 10 == 8) Deliver(make.Engine(v));  // as the SIL's ECM: before the strategy run
    if (k % 10 == 4) Deliver(make.Vehicle(v));
    board.tick.Set(k * 1000);
    app.Poll();
  }
  void Deliver(const hal::CanFrame& f) { ASSERT_TRUE(hal::IsOk(board.can.Deliver(f))); }
  // The driver asks for a launch for 100 ms: a latched TCU stays safe, both clutches open.
  void ExpectSafeWhileTheDriverLaunches() {
    v.brake = false;
    v.pedal = 0.5;
    for (std::uint64_t k = 0; k < 100; ++k) Tick(k);
    EXPECT_EQ(app.phase(), Phase::kSafe);
    EXPECT_EQ(board.solenoids.current_uA(hal::SolenoidChannel::kClutch1), 0U);
    EXPECT_EQ(board.solenoids.current_uA(hal::SolenoidChannel::kClutch2), 0U);
  }
  // Drains what the TCU sent; returns how many frames had `id`, keeps the last one.
  int Sent(std::uint32_t id, hal::CanFrame* last = nullptr) {
    int n = 0;
    hal::CanFrame f;
    while (hal::IsOk(board.can.TakeSent(f))) {
      if (f.id == id) {
        ++n;
        if (last != nullptr) *last = f;
      }
    }
    return n;
  }

  MemoryBoard board;
  Application<MemoryBoard, A> app{board};
  FrameFactory make{test::Frames::kSecured};
  SensorValues v;
};
using Arithmetics = ::testing::Types<FloatArith, FixedArith>;
TYPED_TEST_SUITE(ApplicationTest, Arithmetics);

TYPED_TEST(ApplicationTest, GoodCalibrationInitialisesReady) {
  EXPECT_EQ(this->app.Init(), hal::Status::kOk);
  EXPECT_EQ(this->app.phase(), Phase::kReady);
  EXPECT_FALSE(this->app.fault_latched());
  // acceptance filters: only the three sensor frames get in
  hal::CanFrame other;
  other.id = 0x555;
  EXPECT_EQ(this->board.can.Deliver(other), hal::Status::kNotFound);
}

TYPED_TEST(ApplicationTest, CorruptCalibrationLatchesSafeStateWithoutCrashing) {
  this->board.nv.data()[kCalibrationHeaderBytes + 3] ^= 0x01U;
  EXPECT_EQ(this->app.Init(), hal::Status::kDataLoss);
  EXPECT_TRUE(this->app.fault_latched());
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kCalibrationCrc));
  EXPECT_EQ(this->app.phase(), Phase::kSafe);
  this->ExpectSafeWhileTheDriverLaunches();
}

// A block that selects a strategy this firmware does not have: Init names it (0x08) and the
// TCU stays in the safe state, clutches open, whatever the driver does.
TYPED_TEST(ApplicationTest, UnknownStrategyIsRejectedAtInitAndStaysSafe) {
  CalibrationBlock block = DefaultCalibration();
  block.Set(Param::kLaunchStrategy, 2.0F);
  StoreCalibration(this->board, block);
  EXPECT_EQ(this->app.Init(), hal::Status::kDataLoss);
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kCalibrationStrategy));
  this->ExpectSafeWhileTheDriverLaunches();
}

TYPED_TEST(ApplicationTest, PollBeforeInitIsTheSafeState) {
  this->Tick(0);
  EXPECT_TRUE(this->app.fault_latched());
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kNotInitialised));
}

TYPED_TEST(ApplicationTest, OneClutchTaskPerMillisecondAndSlowFramesEveryTenth) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  int requests = 0, statuses = 0;
  for (std::uint64_t k = 0; k < 100; ++k) {
    this->Tick(k);
    this->app.Poll();  // a second Poll in the same millisecond runs nothing
    hal::CanFrame f;
    while (hal::IsOk(this->board.can.TakeSent(f))) {
      if (f.id == can::kTcuEngineRequest.id) {
        ++requests;
        EXPECT_EQ(k % 10, 1U) << "TCU_ENGINE_REQUEST on the 2nd, 12th, ... run";
      }
      if (f.id == can::kTcuStatus.id) {
        ++statuses;
        EXPECT_EQ(k % 10, 2U) << "TCU_STATUS on the 3rd, 13th, ... run";
      }
    }
  }
  EXPECT_EQ(this->app.clutch_task_runs(), 100U);
  EXPECT_EQ(requests, 10);
  EXPECT_EQ(statuses, 10);
  EXPECT_EQ(this->board.watchdog.kicks(), 100U);
  EXPECT_EQ(this->board.watchdog.bites(), 0U) << "every kick inside the window";
  EXPECT_EQ(this->app.withheld_kicks(), 0U);
  EXPECT_EQ(this->board.solenoids.writes(hal::SolenoidChannel::kClutch1), 100U);
  EXPECT_EQ(this->app.overrun_count(), 0U);
}

TYPED_TEST(ApplicationTest, MissedPeriodsAreCountedAsOverrunsNotCaughtUp) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  this->Tick(0);
  this->Tick(1);
  this->board.tick.Set(5000);  // 2, 3 and 4 ms passed without a Poll
  this->app.Poll();
  EXPECT_EQ(this->app.overrun_count(), 3U);
  EXPECT_EQ(this->app.clutch_task_runs(), 3U);
}

// The 10 ms task follows tick time: a missed period moves it within its window, and the next
// window starts on time. TCU_STATUS goes out SecOC-secured two runs after each strategy run
// (counting runs would send it at 2, 13, 23, 33: 1 ms late for ever after each overrun).
TYPED_TEST(ApplicationTest, StrategyCadenceFollowsTimeAfterAnOverrun) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  std::vector<std::uint64_t> status_at;
  for (std::uint64_t k = 0; k < 40; ++k) {
    if (k == 10) continue;  // period 10 passes without a Poll
    this->Tick(k);
    if (this->Sent(can::kTcuStatus.id) > 0) status_at.push_back(k);
  }
  EXPECT_EQ(status_at, (std::vector<std::uint64_t>{2, 13, 22, 32}));
  EXPECT_EQ(this->app.overrun_count(), 1U);
  EXPECT_EQ(this->app.strategy_runs(), 4U);
  EXPECT_EQ(this->app.withheld_kicks(), 0U);
  EXPECT_FALSE(this->app.fault_latched());
}

// Long gaps between Polls (a loaded host): the strategy runs in every 10 ms window that has
// a run, the supervisor never mistakes lateness for a stuck task, and the overruns are counted.
TYPED_TEST(ApplicationTest, LateRunsAreOverrunsNotAStuckTask) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  for (std::uint64_t k = 0; k < 400; k += 7) this->Tick(k);
  EXPECT_EQ(this->app.clutch_task_runs(), 58U);
  EXPECT_EQ(this->app.overrun_count(), 57U * 6U);
  EXPECT_EQ(this->app.strategy_runs(), 40U) << "one per 10 ms window 0 .. 39";
  EXPECT_EQ(this->app.withheld_kicks(), 0U);
  EXPECT_NE(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kTaskSupervision));
}

// A start after the watchdog reset the core: WATCHDOG_RESET latched at Init (safe state,
// clutches open, DTC P0606-47 confirmed), whatever the driver asks; a power-on start passes.
TYPED_TEST(ApplicationTest, AStartAfterAWatchdogResetLatchesTheSafeState) {
  this->board.watchdog.set_reset_cause(hal::ResetCause::kWatchdog);
  EXPECT_EQ(this->app.Init(), hal::Status::kFailedPrecondition);
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kWatchdogReset));
  this->ExpectSafeWhileTheDriverLaunches();
  const std::size_t dtc = uds::DtcIndexOf(static_cast<std::uint8_t>(Diagnostic::kWatchdogReset));
  ASSERT_NE(dtc, uds::kNoDtc);
  EXPECT_EQ(uds::kDtcTable[dtc].dtc, 0x060647U);
  EXPECT_NE(this->app.diagnostics().dtcs().status(dtc) & uds::kConfirmedDtc, 0U);
  EXPECT_EQ(this->board.watchdog.bites(), 0U) << "still kicked: the loop itself is healthy";
}

TYPED_TEST(ApplicationTest, APowerOnStartPassesTheResetCauseTest) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  for (std::uint64_t k = 0; k < 20; ++k) this->Tick(k);
  const std::size_t dtc = uds::DtcIndexOf(static_cast<std::uint8_t>(Diagnostic::kWatchdogReset));
  EXPECT_EQ(this->app.diagnostics().dtcs().status(dtc) & uds::kTestFailed, 0U);
  EXPECT_EQ(this->app.diagnostics().dtcs().status(dtc) & uds::kTestNotCompletedThisOperationCycle,
            0U)
      << "the test ran at Init";
}

// A clutch index other than 0 or 1 is a programmer error: DCT_ASSERT's handler names it
// (the host handler aborts), it is never mapped to clutch 2's value.
TYPED_TEST(ApplicationTest, ABadClutchIndexIsAnAssertNotClutchTwo) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  EXPECT_DEATH(static_cast<void>(this->app.clutch_torque_target(2)),
               "DCT_ASSERT failed at .*application.hpp:[0-9]+: clutch == 0 \\|\\| clutch == 1");
  EXPECT_DEATH(static_cast<void>(this->app.current_command_uA(-1)), "DCT_ASSERT failed");
}

// The memory watchdog itself: a kick inside the window or after the timeout is a bite, and
// no kick for longer than the timeout is expired (what a target would reset on).
TEST(WindowedWatchdog, EarlyAndLateKicksBite) {
  MemoryBoard board;
  board.tick.Set(1000);
  board.watchdog.Kick();
  board.tick.Set(1400);  // 400 us after: before the window opens
  board.watchdog.Kick();
  EXPECT_EQ(board.watchdog.bites(), 1U);
  board.tick.Set(1400 + hal::kWatchdogTimeout_us);
  EXPECT_FALSE(board.watchdog.expired());
  board.tick.Advance(1);
  EXPECT_TRUE(board.watchdog.expired());
  board.watchdog.Kick();
  EXPECT_EQ(board.watchdog.bites(), 2U);
  board.tick.Advance(1000);
  board.watchdog.Kick();
  EXPECT_EQ(board.watchdog.bites(), 2U);
}

TYPED_TEST(ApplicationTest, SentFramesCarryValidE2eAndTheStatus) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  can::E2eReceiver status_rx, request_rx;
  test::TcuFrameOpener ecu;
  int opened = 0;
  for (std::uint64_t k = 0; k < 30; ++k) {
    this->Tick(k);
    hal::CanFrame f;
    while (hal::IsOk(this->board.can.TakeSent(f))) {
      if (f.id == can::kTcuStatus.id || f.id == can::kTcuEngineRequest.id) {
        EXPECT_TRUE(f.fd);
        EXPECT_EQ(f.dlc, can::kSecuredFrameBytes);
        const can::MessageSpec& spec =
            f.id == can::kTcuStatus.id ? can::kTcuStatus : can::kTcuEngineRequest;
        ASSERT_TRUE(ecu.Open(spec, f)) << "an authentic SecOC frame";
        ++opened;
      }
      if (f.id == can::kTcuStatus.id) {
        EXPECT_TRUE(can::E2eStatusIsUsable(status_rx.Check(can::kTcuStatus, f)));
        EXPECT_EQ(can::ExtractRaw(f.data, can::tcu_status::kPhase), can::Raw(Phase::kReady));
        EXPECT_EQ(can::ExtractRaw(f.data, can::tcu_status::kLaunchMode),
                  can::Raw(LaunchMode::kOneClutch));
        EXPECT_EQ(can::ExtractRaw(f.data, can::tcu_status::kFaultLatched), 0U);
      } else if (f.id == can::kTcuEngineRequest.id) {
        EXPECT_TRUE(can::E2eStatusIsUsable(request_rx.Check(can::kTcuEngineRequest, f)));
        EXPECT_EQ(can::ExtractRaw(f.data, can::tcu_engine_request::kRequestActive), 0U);
        EXPECT_EQ(can::ExtractRaw(f.data, can::tcu_engine_request::kTorqueRequestType),
                  can::tcu_engine_request::kTorqueRequestNone);
      }
    }
  }
  EXPECT_EQ(opened, 6);
}

// Stated in docs/controller.md: a missing PT_CLUTCH_FAST reaches the safe state at the first
// 1 ms run with age > 10 ms (11 ms after the last good frame); ENGINE_STATUS and
// VEHICLE_STATUS after 51 ms; a corrupt, wrong-length or out-of-range frame in the run that
// receives it.
TYPED_TEST(ApplicationTest, MissingFastFrameGivesSafeStateElevenMillisecondsAfterTheLastOne) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  this->v.brake = false;
  this->v.pedal = 0.5;
  std::uint64_t k = 0;
  for (; k < 300; ++k) this->Tick(k);
  ASSERT_EQ(this->app.phase(), Phase::kSlip);
  ASSERT_GT(this->board.solenoids.current_uA(hal::SolenoidChannel::kClutch1), 0U);
  const std::uint64_t last_good = k - 1;
  for (; k < last_good + 11; ++k) {
    this->Tick(k, false);
    EXPECT_FALSE(this->app.fault_latched()) << k;
  }
  this->Tick(k, false);  // last_good + 11 ms
  EXPECT_TRUE(this->app.fault_latched());
  EXPECT_EQ(this->app.diagnostic(),
            FrameDiagnostic(kDiagnosticPtClutchFastBase, FrameFault::kTimeout));
  EXPECT_EQ(this->board.solenoids.current_uA(hal::SolenoidChannel::kClutch1), 0U);
  EXPECT_EQ(this->app.phase(), Phase::kSafe);
  EXPECT_TRUE(this->app.throttle_request_active());
  EXPECT_EQ(ToDouble(this->app.throttle_request()), 0.0);
}

TYPED_TEST(ApplicationTest, CorruptFrameGivesSafeStateInTheSameTickAndStatusReportsIt) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  for (std::uint64_t k = 0; k < 20; ++k) this->Tick(k);
  (void)this->Sent(can::kTcuStatus.id);
  hal::CanFrame bad = this->make.Fast(this->v);
  bad.data[3] ^= 0x40U;
  this->Deliver(bad);
  this->board.tick.Set(20 * 1000);
  this->app.Poll();
  EXPECT_TRUE(this->app.fault_latched());
  EXPECT_EQ(this->app.diagnostic(),
            FrameDiagnostic(kDiagnosticPtClutchFastBase, FrameFault::kWrongCrc));
  hal::CanFrame status;
  this->Tick(21);
  this->Tick(22);  // tick 20 is a 10 ms tick: its TCU_STATUS goes out two runs later
  ASSERT_EQ(this->Sent(can::kTcuStatus.id, &status), 1);
  test::TcuFrameOpener ecu;
  ASSERT_TRUE(ecu.Open(can::kTcuStatus, status));  // a new receiver: every FV is fresh to it
  EXPECT_EQ(can::ExtractRaw(status.data, can::tcu_status::kPhase),
            static_cast<std::uint32_t>(Phase::kSafe));
  EXPECT_EQ(can::ExtractRaw(status.data, can::tcu_status::kFaultLatched), 1U);
  EXPECT_EQ(can::ExtractRaw(status.data, can::tcu_status::kDiagnosticCode),
            FrameDiagnostic(kDiagnosticPtClutchFastBase, FrameFault::kWrongCrc));
  // Latched: good frames afterwards change nothing.
  for (std::uint64_t k = 23; k < 100; ++k) this->Tick(k);
  EXPECT_EQ(this->app.phase(), Phase::kSafe);
}

// SecOC (docs/secoc.md): the key store, the MAC before E2E, forgeries and replays.
TYPED_TEST(ApplicationTest, WithoutAKeyStoreInitLatchesKeyStoreAndStaysSafe) {
  std::uint8_t blank[secoc::kKeyStoreRecordBytes] = {};
  ASSERT_TRUE(hal::IsOk(this->board.nv.Write(kKeyStoreNvOffset, blank, sizeof blank)));
  EXPECT_EQ(this->app.Init(), hal::Status::kDataLoss);
  EXPECT_FALSE(this->app.keys_ok());
  EXPECT_EQ(this->app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kKeyStore));
  this->v.brake = false;
  this->v.pedal = 0.5;
  for (std::uint64_t k = 0; k < 100; ++k) this->Tick(k);
  EXPECT_EQ(this->app.phase(), Phase::kSafe);
  EXPECT_EQ(this->board.solenoids.current_uA(hal::SolenoidChannel::kClutch1), 0U);
  EXPECT_EQ(this->Sent(can::kTcuStatus.id), 0) << "nothing unauthenticated goes out";
  // A key store with a flipped bit fails its CRC the same way.
  Application<MemoryBoard, TypeParam> second(this->board);
  ASSERT_TRUE(test::StoreKeys(this->board.nv));
  this->board.nv.data()[kKeyStoreNvOffset + 20] ^= 0x01U;
  EXPECT_EQ(second.Init(), hal::Status::kDataLoss);
  EXPECT_EQ(second.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kKeyStore));
}

TYPED_TEST(ApplicationTest, ForgedVehicleStatusIsDroppedAndLatchesWrongMacAfterThree) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  for (std::uint64_t k = 0; k < 20; ++k) this->Tick(k);
  // A forger's frame: its own valid E2E, pedal pressed, brake off, the MAC of another key;
  // sent two runs after the genuine frame, so both are checked.
  test::FrameFactory forger(test::Frames::kSecured, test::TestKeys(99));
  SensorValues attack = this->v;
  attack.brake = false;
  attack.pedal = 1.0;
  std::uint64_t k = 20;
  for (int n = 1; n <= 3; ++n, k += 10) {
    for (std::uint64_t j = k; j < k + 10; ++j) {
      if (j % 10 == 7) this->Deliver(forger.Vehicle(attack));
      this->Tick(j);
    }
    EXPECT_TRUE(this->app.inputs().brake_pressed) << "the forged frame was not used";
    const SecOcRxCounts c = this->app.secoc_counts(SecuredRx::kVehicleStatus);
    EXPECT_EQ(c.wrong_mac, static_cast<std::uint32_t>(n));
    EXPECT_EQ(this->app.fault_latched(), n == 3) << n;
  }
  EXPECT_EQ(this->app.diagnostic(),
            FrameDiagnostic(kDiagnosticVehicleStatusBase, FrameFault::kWrongMac));
  EXPECT_GE(this->app.secoc_counts(SecuredRx::kVehicleStatus).accepted, 5U);
}

// Three VEHICLE_STATUS frames waiting in one run (a burst on the bus, or the SIL host's stall
// that halts the TCU as a debugger would): only the newest is authenticated, and the two set
// aside are not a lost sequence. Before, the counter jump of 3 latched WRONG_SEQUENCE (0x33).
TYPED_TEST(ApplicationTest, ABurstOfSecuredFramesIsNotAWrongSequence) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  for (std::uint64_t k = 0; k < 50; ++k) this->Tick(k);
  ASSERT_FALSE(this->app.fault_latched());
  for (int n = 0; n < 3; ++n) this->Deliver(this->make.Vehicle(this->v));
  for (std::uint64_t k = 50; k < 100; ++k) this->Tick(k);
  EXPECT_FALSE(this->app.fault_latched()) << static_cast<int>(this->app.diagnostic());
  EXPECT_EQ(this->app.secoc_counts(SecuredRx::kVehicleStatus).superseded, 2U);
}

// ... while frames the bus really lost still count: two lost between authentic frames is one
// more than E2E's MaxDeltaCounter allows.
TYPED_TEST(ApplicationTest, SecuredFramesLostOnTheBusAreAWrongSequence) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  for (std::uint64_t k = 0; k < 50; ++k) this->Tick(k);
  ASSERT_FALSE(this->app.fault_latched());
  for (int n = 0; n < 2; ++n) (void)this->make.Vehicle(this->v);  // never delivered
  this->Deliver(this->make.Vehicle(this->v));
  for (std::uint64_t k = 50; k < 60; ++k) this->Tick(k);  // checked, then latched by Poll
  EXPECT_TRUE(this->app.fault_latched());
  EXPECT_EQ(this->app.diagnostic(),
            FrameDiagnostic(kDiagnosticVehicleStatusBase, FrameFault::kWrongSequence));
}

TYPED_TEST(ApplicationTest, ReplayedEngineStatusIsStaleAndNotUsed) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  this->v.engine_rad_s = 84;
  for (std::uint64_t k = 0; k < 10; ++k) this->Tick(k);
  // Tick 10 by hand, its genuine ENGINE_STATUS recorded by the attacker.
  this->Deliver(this->make.Fast(this->v));
  const hal::CanFrame recorded = this->make.Engine(this->v);
  this->Deliver(recorded);
  this->board.tick.Set(10 * 1000);
  this->app.Poll();
  this->v.engine_rad_s = 200;
  for (std::uint64_t k = 11; k < 40; ++k) {
    if (k % 10 == 3) this->Deliver(recorded);  // replayed into later ticks
    this->Tick(k);
  }
  const SecOcRxCounts c = this->app.secoc_counts(SecuredRx::kEngineStatus);
  EXPECT_EQ(c.stale, 3U) << "3 replays, none accepted";
  EXPECT_EQ(c.accepted, 5U) << "ticks 8, 10 (checked in 11), 18, 28, 38";
  EXPECT_EQ(c.wrong_mac, 0U);
  EXPECT_FALSE(this->app.fault_latched()) << "a replay is dropped, not a fault";
  EXPECT_NEAR(ToDouble(this->app.inputs().engine_speed), 200.0, 0.05);
}

TYPED_TEST(ApplicationTest, MacIsCheckedBeforeE2eAndAValidMacStillNeedsAValidCrc) {
  ASSERT_EQ(this->app.Init(), hal::Status::kOk);
  for (std::uint64_t k = 0; k < 20; ++k) this->Tick(k);
  // The sender's own E2E fault under a valid MAC: the E2E check finds it, in the same run.
  test::FrameFactory sender(test::Frames::kClassic);
  hal::CanFrame bad = this->make.Engine(this->v);
  ASSERT_TRUE(bad.fd);
  // Rebuild: classic frame, CRC broken, secured with the ECM's key at the next FV.
  hal::CanFrame classic = sender.Engine(this->v);
  classic.data[0] = static_cast<std::uint8_t>(~classic.data[0]);
  crypto::Cmac ecm(*test::TestKeys().Find(can::Node::kEcm));
  secoc::Transmitter tx(ecm, can::kEngineStatus.e2e_data_id,
                        this->app.secoc_counts(SecuredRx::kEngineStatus).accepted + 1);
  ASSERT_TRUE(hal::IsOk(secoc::SecureFrame(tx, can::kEngineStatus, classic)));
  this->Tick(20);
  this->Deliver(classic);
  this->board.tick.Set(21 * 1000);  // not a strategy run: the MAC is checked in this one
  this->app.Poll();
  EXPECT_TRUE(this->app.fault_latched());
  EXPECT_EQ(this->app.diagnostic(),
            FrameDiagnostic(kDiagnosticEngineStatusBase, FrameFault::kWrongCrc));
}

TYPED_TEST(ApplicationTest, NvStorageTooSmallIsAReadFailure) {
  struct SmallBoard {
    hal::memory::MemoryCan<> can;
    hal::memory::ManualTick tick;
    hal::memory::MemorySolenoids solenoids;
    hal::memory::WindowedWatchdog watchdog{tick};
    hal::memory::MemoryNv<16> nv;
  } small;
  Application<SmallBoard, TypeParam> small_app(small);
  EXPECT_EQ(small_app.Init(), hal::Status::kDataLoss);
  EXPECT_EQ(small_app.diagnostic(), static_cast<std::uint8_t>(Diagnostic::kCalibrationReadFailed));
}

}  // namespace
}  // namespace dct::tcu
