// The diagnostic port wired into the application (dct/tcu/diagnostic_port.hpp): UDS requests
// on 0x7E1 / 0x7DF answered on 0x7E9 through the board's CAN controller, at most one frame a
// run, live values and the fault memory from the firmware's own monitors, refusals during a
// launch, ECUReset, and nothing at all on the bus without a tester.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "dct/bytes/little_endian.hpp"
#include "dct/can/diagnostic_messages.hpp"
#include "dct/hal/memory/memory_board.hpp"
#include "dct/tcu/application.hpp"
#include "dct/uds/identification.hpp"
#include "test_frames.hpp"

namespace dct::tcu {
namespace {

using Bytes = std::vector<std::uint8_t>;
using hal::memory::MemoryBoard;

template <class A>
class DiagnosticPortTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(test::StoreCalibration(board.nv));
    ASSERT_EQ(app.Init(), hal::Status::kOk);
    make.noise = true;  // a launch: its signals move
  }
  // Ticks until the next run may serve a request: neither the strategy nor a SecOC MAC, the
  // signal plausibility checks or the fault-memory record (phase 6 of the 10 ms cycle: strategy
  // at 0, the secured frames' MACs at 1, 2, 4 and 8, plausibility at 3, fault memory at 5).
  void ToRunWithoutMac() {
    while (k % 10 != 6) Tick();
  }
  // One 1 ms tick with the plant's frames (unless `sensors` is false), then Poll; returns the
  // diagnostic frames the TCU sent in it.
  std::vector<Bytes> Tick(bool sensors = true) {
    if (sensors) {
      Deliver(make.Fast(v));
      if (k % 10 == 8) Deliver(make.Engine(v));
      if (k % 10 == 4) Deliver(make.Vehicle(v));
    }
    board.tick.Set(k * 1000);
    app.Poll();
    ++k;
    std::vector<Bytes> out;
    hal::CanFrame f;
    while (hal::IsOk(board.can.TakeSent(f))) {
      if (f.id == can::diag::kTcuResponse.id) {
        EXPECT_EQ(f.dlc, 8);
        out.emplace_back(f.data, f.data + f.dlc);
      }
      EXPECT_TRUE(f.id != can::diag::kTcuRequest.id && f.id != can::diag::kFunctionalRequest.id);
    }
    return out;
  }
  void Deliver(const hal::CanFrame& f) { ASSERT_TRUE(hal::IsOk(board.can.Deliver(f))); }
  void Frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
    hal::CanFrame f;
    f.id = id;
    f.dlc = static_cast<std::uint8_t>(bytes.size());
    std::size_t i = 0;
    for (std::uint8_t b : bytes) f.data[i++] = b;
    Deliver(f);
  }
  // A single-frame request and the whole response (FC sent for a segmented one).
  Bytes Ask(std::initializer_list<std::uint8_t> request, bool functional = false) {
    Bytes sf = {static_cast<std::uint8_t>(request.size())};
    sf.insert(sf.end(), request.begin(), request.end());
    hal::CanFrame f;
    f.id = functional ? can::diag::kFunctionalRequest.id : can::diag::kTcuRequest.id;
    f.dlc = static_cast<std::uint8_t>(sf.size());
    for (std::size_t i = 0; i < sf.size(); ++i) f.data[i] = sf[i];
    Deliver(f);
    Bytes message;
    std::size_t expected = 0;
    for (int t = 0; t < 200; ++t) {
      const std::vector<Bytes> frames = Tick();
      EXPECT_LE(frames.size(), 1U) << "one diagnostic frame per run at most";
      for (const Bytes& fr : frames) {
        const int type = fr[0] >> 4;
        if (type == 0) return Bytes(fr.begin() + 1, fr.begin() + 1 + (fr[0] & 0x0F));
        if (type == 1) {
          expected = static_cast<std::size_t>(((fr[0] & 0x0F) << 8) | fr[1]);
          message.assign(fr.begin() + 2, fr.end());
          Frame(can::diag::kTcuRequest.id, {0x30, 0x00, 0x00});
        }
        if (type == 2) {
          for (std::size_t i = 1; i < 8 && message.size() < expected; ++i) message.push_back(fr[i]);
          if (message.size() == expected) return message;
        }
      }
    }
    return {};
  }

  MemoryBoard board;
  Application<MemoryBoard, A> app{board};
  test::FrameFactory make{test::Frames::kSecured};
  test::SensorValues v;
  std::uint64_t k = 0;
};
using Arithmetics = ::testing::Types<FloatArith, FixedArith>;
TYPED_TEST_SUITE(DiagnosticPortTest, Arithmetics);

TYPED_TEST(DiagnosticPortTest, NoTesterNoFrame) {
  for (int t = 0; t < 3000; ++t) ASSERT_TRUE(this->Tick().empty());
  EXPECT_EQ(this->app.diagnostics().requests_served(), 0U);
}

TYPED_TEST(DiagnosticPortTest, SingleFrameAnsweredInTheSameRun) {
  this->ToRunWithoutMac();
  this->Frame(can::diag::kTcuRequest.id, {0x02, 0x3E, 0x00});
  const auto frames = this->Tick();
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0], (Bytes{0x02, 0x7E, 0x00, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC}));
}

TYPED_TEST(DiagnosticPortTest, StrategyRunsServeNoRequest) {
  while (this->k % 10 != 0) this->Tick();  // the next run is a strategy run
  this->Frame(can::diag::kTcuRequest.id, {0x02, 0x3E, 0x00});
  EXPECT_TRUE(this->Tick().empty()) << "strategy run: the request waits";
  EXPECT_TRUE(this->Tick().empty()) << "TCU_ENGINE_REQUEST's MAC: the request waits";
  EXPECT_TRUE(this->Tick().empty()) << "TCU_STATUS's MAC: the request waits";
  EXPECT_TRUE(this->Tick().empty()) << "signal plausibility checks: the request waits";
  EXPECT_TRUE(this->Tick().empty()) << "VEHICLE_STATUS's MAC: the request waits";
  EXPECT_TRUE(this->Tick().empty()) << "fault-memory record: the request waits";
  const auto frames = this->Tick();
  ASSERT_EQ(frames.size(), 1U) << "answered in the next run without any of these";
  EXPECT_EQ(frames[0][1], 0x7E);
}

TYPED_TEST(DiagnosticPortTest, SegmentedVinOneConsecutiveFramePerRun) {
  this->ToRunWithoutMac();
  this->Frame(can::diag::kTcuRequest.id, {0x03, 0x22, 0xF1, 0x90});
  auto frames = this->Tick();
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(Bytes(frames[0].begin(), frames[0].begin() + 5), (Bytes{0x10, 20, 0x62, 0xF1, 0x90}));
  this->Frame(can::diag::kTcuRequest.id, {0x30, 0x00, 0x00});
  const auto cf1 = this->Tick();
  EXPECT_TRUE(this->Tick().empty()) << "ENGINE_STATUS's MAC run sends no diagnostic frame";
  const auto cf2 = this->Tick();
  ASSERT_EQ(cf1.size(), 1U);
  ASSERT_EQ(cf2.size(), 1U);
  EXPECT_EQ(cf1[0][0], 0x21);
  EXPECT_EQ(cf2[0][0], 0x22);
  Bytes vin(frames[0].begin() + 5, frames[0].end());
  vin.insert(vin.end(), cf1[0].begin() + 1, cf1[0].end());
  vin.insert(vin.end(), cf2[0].begin() + 1, cf2[0].end());  // 20 bytes = 6 + 7 + 7
  EXPECT_EQ(vin, Bytes(uds::kVin, uds::kVin + 17));
  EXPECT_TRUE(this->Tick().empty()) << "nothing after the last CF";
}

TYPED_TEST(DiagnosticPortTest, SegmentedRequestGetsOurFlowControl) {
  while (this->k % 10 != 5) this->Tick();  // FF here, CF in 6: two runs without a MAC
  // 0x22 with four DIDs: 9 bytes, FF + CF.
  this->Frame(can::diag::kTcuRequest.id, {0x10, 0x09, 0x22, 0x01, 0x00, 0x01, 0x01, 0x01});
  const auto fc = this->Tick();
  ASSERT_EQ(fc.size(), 1U);
  EXPECT_EQ(fc[0], (Bytes{0x30, 0x08, 0x00, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC}));
  this->Frame(can::diag::kTcuRequest.id, {0x21, 0x04, 0x01, 0x05});
  const auto ff = this->Tick();
  ASSERT_EQ(ff.size(), 1U);
  EXPECT_EQ(ff[0][0], 0x10);
  EXPECT_EQ(ff[0][1], 1 + 4 * 2 + 4 + 4 + 4 + 6) << "62, four DIDs, their records";
}

TYPED_TEST(DiagnosticPortTest, LiveValuesComeFromTheFirmware) {
  this->make.quiet_fast = true;  // no LSB of drum noise: the slip read back is exact
  this->v.p1_Pa = 512000;
  this->v.drum_rad_s = 100;
  this->v.shaft1_rad_s = 40;
  for (int t = 0; t < 20; ++t) this->Tick();
  const Bytes state = this->Ask({0x22, 0x01, 0x00});
  EXPECT_EQ(state, (Bytes{0x62, 0x01, 0x00, 0, static_cast<std::uint8_t>(this->app.mode()), 0, 0}));
  const Bytes p = this->Ask({0x22, 0x01, 0x01});
  EXPECT_EQ(p, (Bytes{0x62, 0x01, 0x01, 0x02, 0x00, 0x00, 0x00})) << "512 kPa, 0 kPa";
  const Bytes slip = this->Ask({0x22, 0x01, 0x04});
  ASSERT_EQ(slip.size(), 7U);
  EXPECT_EQ((slip[3] << 8) | slip[4], 6000) << "60 rad/s in 0.01 rad/s";
  const Bytes cal = this->Ask({0x22, 0xF1, 0xA1});
  ASSERT_EQ(cal.size(), 11U);
  std::uint8_t bytes[kCalibrationBlockBytes] = {};
  SerialiseCalibration(DefaultCalibration(), bytes);
  const std::uint32_t crc = dct::bytes::GetU32(&bytes[kCalibrationBlockBytes - 4]);
  EXPECT_EQ(Bytes(cal.begin() + 5, cal.begin() + 9),
            (Bytes{static_cast<std::uint8_t>(crc >> 24), static_cast<std::uint8_t>(crc >> 16),
                   static_cast<std::uint8_t>(crc >> 8), static_cast<std::uint8_t>(crc)}));
  EXPECT_EQ(cal[10], 1) << "calibration accepted";
}

TYPED_TEST(DiagnosticPortTest, FaultMemoryFromTheReceiveMonitors) {
  for (int t = 0; t < 20; ++t) this->Tick();
  EXPECT_EQ(this->Ask({0x19, 0x01, 0x08}), (Bytes{0x59, 0x01, 0x7F, 0x01, 0x00, 0x00}));
  // VEHICLE_STATUS stops: timeout after 50 ms, safe state, U0121-87.
  for (int t = 0; t < 80; ++t) {
    this->Deliver(this->make.Fast(this->v));
    if (this->k % 10 == 8) this->Deliver(this->make.Engine(this->v));
    this->Tick(false);
  }
  EXPECT_EQ(this->app.phase(), Phase::kSafe);
  EXPECT_EQ(this->Ask({0x19, 0x02, 0x08}), (Bytes{0x59, 0x02, 0x7F, 0xC1, 0x21, 0x87, 0x2F}));
  EXPECT_EQ(this->Ask({0x14, 0xFF, 0xFF, 0xFF}), (Bytes{0x54}));
  for (int t = 0; t < 12; ++t) this->Tick();
  EXPECT_EQ(this->Ask({0x19, 0x02, 0x08}), (Bytes{0x59, 0x02, 0x7F, 0xC1, 0x21, 0x87, 0x2F}))
      << "the fault is still there: failed and confirmed again within 10 ms";
}

TYPED_TEST(DiagnosticPortTest, CalibrationFaultIsADtc) {
  this->board.nv.data()[kCalibrationHeaderBytes + 3] ^= 0x01U;
  EXPECT_EQ(this->app.Init(), hal::Status::kDataLoss);
  EXPECT_EQ(this->Ask({0x19, 0x02, 0x08}), (Bytes{0x59, 0x02, 0x7F, 0x06, 0x01, 0x46, 0x2F}))
      << "P0601-46";
}

TYPED_TEST(DiagnosticPortTest, ResetAndProgrammingRefusedDuringALaunch) {
  this->v.brake = false;
  this->v.pedal = 0.5;
  for (int t = 0; t < 30 && this->app.phase() == Phase::kReady; ++t) this->Tick();
  ASSERT_NE(this->app.phase(), Phase::kReady);
  const Phase during = this->app.phase();
  EXPECT_EQ(this->Ask({0x11, 0x01}), (Bytes{0x7F, 0x11, 0x22}));
  EXPECT_EQ(this->Ask({0x10, 0x02}), (Bytes{0x7F, 0x10, 0x22}));
  EXPECT_EQ(this->app.diagnostics().server().pending_reset(), uds::ResetRequest::kNone);
  EXPECT_NE(this->app.phase(), Phase::kReady) << "the launch went on";
  (void)during;
}

TYPED_TEST(DiagnosticPortTest, EcuResetAtStandstillRestartsTheApplication) {
  for (int t = 0; t < 100; ++t) this->Tick();
  EXPECT_EQ(this->Ask({0x10, 0x03})[0], 0x50);
  const std::uint32_t runs_before = this->app.clutch_task_runs();
  EXPECT_EQ(this->Ask({0x11, 0x01}), (Bytes{0x51, 0x01}));
  this->Tick();
  EXPECT_LT(this->app.clutch_task_runs(), runs_before);
  EXPECT_LE(this->app.clutch_task_runs(), 2U);
  EXPECT_EQ(this->app.diagnostics().server().session(), uds::Session::kDefault);
  EXPECT_EQ(this->app.phase(), Phase::kReady);
  EXPECT_FALSE(this->app.fault_latched());
  EXPECT_EQ(this->Ask({0x3E, 0x00}), (Bytes{0x7E, 0x00})) << "serving again after the reset";
}

TYPED_TEST(DiagnosticPortTest, FunctionalRequests) {
  this->Tick();
  EXPECT_EQ(this->Ask({0x22, 0xF1, 0xA0}, true)[0], 0x62);
  this->Frame(can::diag::kFunctionalRequest.id, {0x02, 0x3E, 0x80});
  EXPECT_TRUE(this->Tick().empty());
  this->Frame(can::diag::kFunctionalRequest.id, {0x03, 0x2E, 0xF1, 0x90});
  EXPECT_TRUE(this->Tick().empty()) << "no NRC 0x11 to a functional request";
  this->Frame(can::diag::kFunctionalRequest.id, {0x10, 0x09, 0x22, 0x01, 0x00, 0x01, 0x01, 0x01});
  EXPECT_TRUE(this->Tick().empty()) << "no segmentation on 0x7DF";
}

}  // namespace
}  // namespace dct::tcu
