// Thermal derating (firmware/include/dct/tcu/thermal.hpp), both arithmetics: the factor's
// calibration points, PT_CLUTCH_THERMAL checked and applied through the Application (launch
// target and two-clutch split away from the hot clutch, only in ready), TCU_CLUTCH_THERMAL
// reporting it, a corrupted frame ignored and a lost one leaving the derating in force.
#include <gtest/gtest.h>

#include <cstdint>

#include "dct/can/e2e.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_codec.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/hal/memory/memory_board.hpp"
#include "dct/tcu/application.hpp"
#include "dct/tcu/calibration.hpp"
#include "dct/tcu/controller_params.hpp"
#include "dct/tcu/thermal.hpp"
#include "test_frames.hpp"

namespace dct::tcu {
namespace {

using hal::memory::MemoryBoard;

TEST(ThermalFactor, CalibrationPoints) {
  using thermal_detail::Factor_e4;
  EXPECT_EQ(Factor_e4(-400), 10000);
  EXPECT_EQ(Factor_e4(1300), 10000);  // 130 C: not yet
  EXPECT_EQ(Factor_e4(1301), 9992);   // 0.1 C over: 1 - 0.4 / 500
  EXPECT_EQ(Factor_e4(1550), 8000);   // half-way: 1 - 0.5 x 0.4
  EXPECT_EQ(Factor_e4(1700), 6800);
  EXPECT_EQ(Factor_e4(1800), 6000);  // 180 C: d_min
  EXPECT_EQ(Factor_e4(3695), 6000);  // the catalogue's maximum
}

hal::CanFrame ThermalFrame(double t1_C, double t2_C, can::E2eSender& sender) {
  namespace m = can::pt_clutch_thermal;
  hal::CanFrame f;
  f.id = can::kPtClutchThermal.id;
  f.dlc = can::kPtClutchThermal.dlc;
  EXPECT_TRUE(can::EncodeInto(f.data, m::kClutch1Temperature, t1_C));
  EXPECT_TRUE(can::EncodeInto(f.data, m::kClutch2Temperature, t2_C));
  EXPECT_TRUE(can::EncodeInto(f.data, m::kOilTemperature, 40.0));
  sender.Protect(can::kPtClutchThermal, f);
  return f;
}

template <class A>
class ThermalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(test::StoreCalibration(board.nv));
    ASSERT_TRUE(hal::IsOk(app.Init()));
    cal = app.params();
  }
  // Ticks k0 .. k1 - 1 as the SIL's plant sends them, PT_CLUTCH_THERMAL at k % 100 == 7
  // (when `thermal`); collects the TCU_CLUTCH_THERMAL frames sent.
  void Run(std::uint64_t k0, std::uint64_t k1, double t1_C, double t2_C, bool thermal = true,
           bool corrupt = false) {
    for (std::uint64_t k = k0; k < k1; ++k) {
      ASSERT_TRUE(hal::IsOk(board.can.Deliver(make.Fast(v))));
      if (k % 10 == 8) {
        ASSERT_TRUE(hal::IsOk(board.can.Deliver(make.Engine(v))));
      }
      if (k % 10 == 4) {
        ASSERT_TRUE(hal::IsOk(board.can.Deliver(make.Vehicle(v))));
      }
      if (thermal && k % 100 == 7) {
        hal::CanFrame f = ThermalFrame(t1_C, t2_C, plant_thermal);
        if (corrupt) f.data[2] ^= 0x10U;  // the CRC no longer matches
        ASSERT_TRUE(hal::IsOk(board.can.Deliver(f)));
      }
      board.tick.Set(k * 1000);
      app.Poll();
      hal::CanFrame f;
      while (hal::IsOk(board.can.TakeSent(f))) {
        if (f.id != can::kTcuClutchThermal.id) continue;
        EXPECT_EQ(k % kThermalFrameDivider, kThermalFramePhase) << k;
        EXPECT_FALSE(f.fd);
        EXPECT_EQ(f.dlc, can::kTcuClutchThermal.dlc);
        EXPECT_TRUE(can::E2eStatusIsUsable(report_rx.Check(can::kTcuClutchThermal, f))) << k;
        EXPECT_TRUE(can::AllSignalsInRange(can::kTcuClutchThermal, f.data)) << k;
        last_report = f;
        ++reports;
      }
    }
  }
  [[nodiscard]] double Report(const can::SignalSpec& s) const {
    return can::DecodePhysical<double>(last_report.data, s);
  }
  [[nodiscard]] std::uint32_t ReportRaw(const can::SignalSpec& s) const {
    return can::ExtractRaw(last_report.data, s);
  }
  [[nodiscard]] double Target(double pedal) const {
    return ToDouble(app.params().target.Lookup(Lit<typename A::Ratio>(pedal)));
  }
  [[nodiscard]] double CalTarget(double pedal) const {
    return ToDouble(cal.target.Lookup(Lit<typename A::Ratio>(pedal)));
  }
  // Every derated parameter exactly the calibration's.
  void ExpectCalibration() const {
    const ControllerParams<A>& p = app.params();
    EXPECT_EQ(p.two_clutch_share, cal.two_clutch_share);
    EXPECT_EQ(p.share_release_step, cal.share_release_step);
    for (int i = 0; i < kTargetTablePoints; ++i) {
      EXPECT_EQ(p.target.x[i], cal.target.x[i]) << i;
      EXPECT_EQ(p.target.y[i], cal.target.y[i]) << i;
    }
    for (int i = 0; i + 1 < kTargetTablePoints; ++i) {
      if constexpr (std::is_same_v<A, FloatArith>) {
        EXPECT_EQ(p.target.slope[i], cal.target.slope[i]) << i;
      } else {
        EXPECT_EQ(p.target.slope[i].mantissa, cal.target.slope[i].mantissa) << i;
        EXPECT_EQ(p.target.slope[i].shift, cal.target.slope[i].shift) << i;
      }
    }
  }

  MemoryBoard board;
  Application<MemoryBoard, A> app{board};
  ControllerParams<A> cal;
  test::FrameFactory make{test::Frames::kSecured};
  test::SensorValues v;
  can::E2eSender plant_thermal;
  can::E2eReceiver report_rx;
  hal::CanFrame last_report{};
  int reports = 0;
};
using Arithmetics = ::testing::Types<FloatArith, FixedArith>;
TYPED_TEST_SUITE(ThermalTest, Arithmetics);

TYPED_TEST(ThermalTest, ColdClutchesChangeNothing) {
  this->Run(0, 300, 90.0, 129.9);
  EXPECT_FALSE(this->app.fault_latched());
  this->ExpectCalibration();
  ASSERT_EQ(this->reports, 3);
  namespace m = can::tcu_clutch_thermal;
  EXPECT_NEAR(this->Report(m::kClutch1Temperature), 90.0, 1e-9);
  EXPECT_NEAR(this->Report(m::kClutch2Temperature), 129.9, 1e-9);
  EXPECT_EQ(this->ReportRaw(m::kClutch1Derated), 0U);
  EXPECT_EQ(this->ReportRaw(m::kClutch2Derated), 0U);
  EXPECT_NEAR(this->Report(m::kLaunchDerating), 1.0, 1e-9);
  EXPECT_EQ(this->ReportRaw(m::kTemperatureValid), 1U);
}

// Clutch 1 at 170 C: d_1 = 0.68, so the launch target's excess over idle x 0.68 and the share
// of clutch 2 0.4 + 0.32 x (0.8 - 0.4) = 0.528; the release time stays (step x 0.528 / 0.4).
TYPED_TEST(ThermalTest, HotClutch1ShiftsTheSplitToClutch2AndDeratesTheLaunch) {
  this->Run(0, 100, 170.0, 60.0);
  EXPECT_FALSE(this->app.fault_latched());
  const double idle = ToDouble(this->cal.idle_speed);
  for (const double pedal : {0.0, 0.1, 0.3, 0.5, 0.77, 1.0}) {
    EXPECT_NEAR(this->Target(pedal), idle + 0.68 * (this->CalTarget(pedal) - idle), 1e-3) << pedal;
  }
  EXPECT_NEAR(ToDouble(this->app.params().two_clutch_share), 0.528, 1e-6);
  EXPECT_NEAR(ToDouble(this->app.params().share_release_step),
              ToDouble(this->cal.share_release_step) * 0.528 / 0.4, 1e-7);
  ASSERT_EQ(this->reports, 1);
  namespace m = can::tcu_clutch_thermal;
  EXPECT_NEAR(this->Report(m::kClutch1Temperature), 170.0, 1e-9);
  EXPECT_EQ(this->ReportRaw(m::kClutch1Derated), 1U);
  EXPECT_EQ(this->ReportRaw(m::kClutch2Derated), 0U);
  EXPECT_NEAR(this->Report(m::kLaunchDerating), 0.680, 1e-9);
}

// Clutch 2 at 155 C: d_2 = 0.8, its share x 0.8 = 0.32 and the launch x 0.8. Both hot (clutch
// 1 at 170 C, clutch 2 at 155 C): the split moves by the difference, 0.8 - 0.68 = 0.12, to
// clutch 2, and the launch follows the hotter. Cooling below 130 C restores the calibration.
TYPED_TEST(ThermalTest, HotClutch2TakesLessBothHotMoveByTheDifferenceAndCoolingRestores) {
  const double idle = ToDouble(this->cal.idle_speed);
  this->Run(0, 100, 60.0, 155.0);
  EXPECT_NEAR(ToDouble(this->app.params().two_clutch_share), 0.32, 1e-6);
  EXPECT_NEAR(this->Target(0.5), idle + 0.8 * (this->CalTarget(0.5) - idle), 1e-3);
  EXPECT_EQ(this->ReportRaw(can::tcu_clutch_thermal::kClutch2Derated), 1U);
  this->Run(100, 200, 170.0, 155.0);
  EXPECT_NEAR(ToDouble(this->app.params().two_clutch_share), 0.4 + 0.12 * 0.4, 1e-6);
  EXPECT_NEAR(this->Target(0.5), idle + 0.68 * (this->CalTarget(0.5) - idle), 1e-3);
  this->Run(200, 300, 60.0, 120.0);
  this->ExpectCalibration();
  EXPECT_EQ(this->ReportRaw(can::tcu_clutch_thermal::kClutch2Derated), 0U);
}

// A frame with a wrong CRC is not used; a lost frame (no good one for > 500 ms) makes the
// temperatures invalid on the bus and keeps the derating in force; no fault either way.
TYPED_TEST(ThermalTest, CorruptedFramesAreIgnoredAndALostSensorKeepsTheDerating) {
  this->Run(0, 100, 170.0, 60.0, true, true);
  this->ExpectCalibration();
  this->Run(100, 200, 170.0, 60.0);
  EXPECT_NEAR(ToDouble(this->app.params().two_clutch_share), 0.528, 1e-6);
  this->Run(200, 900, 0.0, 0.0, false);
  EXPECT_FALSE(this->app.fault_latched());
  EXPECT_FALSE(this->app.thermal().valid());
  EXPECT_EQ(this->app.thermal().timeouts(), 1U);
  EXPECT_NEAR(ToDouble(this->app.params().two_clutch_share), 0.528, 1e-6);
  namespace m = can::tcu_clutch_thermal;
  EXPECT_EQ(this->ReportRaw(m::kTemperatureValid), 0U);
  EXPECT_EQ(this->ReportRaw(m::kClutch1Derated), 1U);
}

// A frame of the wrong length or sent as CAN FD is not used either (every 12-bit raw value
// is a temperature in the catalogue's range, so the range check cannot fail here).
TYPED_TEST(ThermalTest, MalformedFramesAreIgnored) {
  Thermal<TypeParam> t;
  ControllerParams<TypeParam> p = this->cal;
  t.Reset(p, 0);
  can::E2eSender s;
  hal::CanFrame shorter = ThermalFrame(180.0, 40.0, s);
  shorter.dlc = 5;
  t.Accept(shorter, 7000);
  hal::CanFrame fd = ThermalFrame(180.0, 40.0, s);
  fd.fd = true;
  t.Accept(fd, 7000);
  EXPECT_FALSE(t.valid());
  EXPECT_FALSE(t.Step(p, true, kThermalApplySlot, 7000));
  EXPECT_EQ(p.two_clutch_share, this->cal.two_clutch_share);
  t.Accept(ThermalFrame(180.0, 40.0, s), 7000);  // the same sender's next frame: used
  EXPECT_TRUE(t.valid());
  EXPECT_TRUE(t.Step(p, true, kThermalApplySlot, 7000));
}

// Never under a launch: a factor that changes outside ready waits for ready, and only slot 7
// applies it.
TYPED_TEST(ThermalTest, AppliesOnlyInReadyOnSlot7) {
  Thermal<TypeParam> t;
  ControllerParams<TypeParam> p = this->cal;
  t.Reset(p, 0);
  can::E2eSender s;
  t.Accept(ThermalFrame(180.0, 40.0, s), 7000);
  EXPECT_FALSE(t.Step(p, false, kThermalApplySlot, 7000));     // not ready
  EXPECT_FALSE(t.Step(p, true, kThermalApplySlot - 1, 8000));  // not its slot
  EXPECT_EQ(p.two_clutch_share, this->cal.two_clutch_share);
  EXPECT_TRUE(t.Step(p, true, kThermalApplySlot, 17000));
  EXPECT_NEAR(ToDouble(p.two_clutch_share), 0.4 + 0.4 * 0.4, 1e-6);  // d_1 = 0.6
  EXPECT_FALSE(t.Step(p, true, kThermalApplySlot, 27000));           // nothing new
}

}  // namespace
}  // namespace dct::tcu
