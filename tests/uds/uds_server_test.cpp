// The UDS server (firmware/uds) over bytes: every service, every NRC path, sessions with S3,
// SecurityAccess with its attempt counter and delay, the fault memory's status bits.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "dct/can/values.hpp"
#include "dct/uds/data_identifiers.hpp"
#include "dct/uds/dtc_memory.hpp"
#include "dct/uds/identification.hpp"
#include "dct/uds/server.hpp"

namespace dct::uds {
namespace {

using Bytes = std::vector<std::uint8_t>;

class UdsServer : public ::testing::Test {
 protected:
  Bytes Ask(std::initializer_list<std::uint8_t> req, bool functional = false) {
    const Bytes r(req);
    std::uint8_t out[kDtcReportBytes];  // the TCU's send buffer (kDiagResponseBytes)
    const std::size_t n =
        server.Handle(now, r.data(), r.size(), functional, live, dtcs, out, sizeof out);
    return Bytes(out, out + n);
  }
  static Bytes Nrc(std::uint8_t sid, Nrc nrc) {
    return {0x7F, sid, static_cast<std::uint8_t>(nrc)};
  }
  void Unlock() {
    ASSERT_EQ(Ask({0x10, 0x03})[0], 0x50);
    const Bytes seed = Ask({0x27, 0x01});
    ASSERT_EQ(seed.size(), 6U);
    const std::uint32_t s = (std::uint32_t{seed[2]} << 24) | (std::uint32_t{seed[3]} << 16) |
                            (std::uint32_t{seed[4]} << 8) | seed[5];
    const std::uint32_t k = DevelopmentKey(s);
    ASSERT_EQ(
        Ask({0x27, 0x02, static_cast<std::uint8_t>(k >> 24), static_cast<std::uint8_t>(k >> 16),
             static_cast<std::uint8_t>(k >> 8), static_cast<std::uint8_t>(k)}),
        (Bytes{0x67, 0x02}));
  }

  Server server;
  LiveData live;
  DtcMemory dtcs;
  std::uint32_t now = 1000;
};

TEST_F(UdsServer, SessionControlAnnouncesP2AndP2Star) {
  EXPECT_EQ(Ask({0x10, 0x03}), (Bytes{0x50, 0x03, 0x00, 0x32, 0x01, 0xF4}));
  EXPECT_EQ(server.session(), Session::kExtended);
  EXPECT_EQ(Ask({0x10, 0x01}), (Bytes{0x50, 0x01, 0x00, 0x32, 0x01, 0xF4}));
  EXPECT_EQ(server.session(), Session::kDefault);
  EXPECT_TRUE(Ask({0x10, 0x83}).empty()) << "suppressPosRspMsgIndicationBit";
  EXPECT_EQ(server.session(), Session::kExtended);
}

TEST_F(UdsServer, SessionControlRefusals) {
  EXPECT_EQ(Ask({0x10}), Nrc(0x10, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  EXPECT_EQ(Ask({0x10, 0x04}), Nrc(0x10, Nrc::kSubFunctionNotSupported));
  EXPECT_EQ(Ask({0x10, 0x03, 0x00}), Nrc(0x10, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  EXPECT_EQ(Ask({0x10, 0x02}), Nrc(0x10, Nrc::kSecurityAccessDenied));
  EXPECT_EQ(server.session(), Session::kDefault);
}

TEST_F(UdsServer, ProgrammingSessionNeedsSecurityAndStandstill) {
  Unlock();
  live.vehicle_moving = true;
  EXPECT_EQ(Ask({0x10, 0x02}), Nrc(0x10, Nrc::kConditionsNotCorrect));
  live.vehicle_moving = false;
  live.launch_active = true;
  EXPECT_EQ(Ask({0x10, 0x02}), Nrc(0x10, Nrc::kConditionsNotCorrect));
  live.launch_active = false;
  EXPECT_EQ(Ask({0x10, 0x02})[0], 0x50);
  EXPECT_EQ(server.session(), Session::kProgramming);
  EXPECT_FALSE(server.security().unlocked()) << "a session change relocks";
}

TEST_F(UdsServer, S3ReturnsToTheDefaultSession) {
  EXPECT_EQ(Ask({0x10, 0x03})[0], 0x50);
  server.Poll(now + 4999, false);
  EXPECT_EQ(server.session(), Session::kExtended);
  now += 4000;
  EXPECT_EQ(Ask({0x3E, 0x00}), (Bytes{0x7E, 0x00}));  // TesterPresent restarts S3
  server.Poll(now + 4999, false);
  EXPECT_EQ(server.session(), Session::kExtended);
  server.Poll(now + 6000, true);  // a transfer in progress holds S3
  server.Poll(now + 10999, false);
  EXPECT_EQ(server.session(), Session::kExtended);
  server.Poll(now + 11000, false);
  EXPECT_EQ(server.session(), Session::kDefault);
}

TEST_F(UdsServer, TesterPresent) {
  EXPECT_EQ(Ask({0x3E, 0x00}), (Bytes{0x7E, 0x00}));
  EXPECT_TRUE(Ask({0x3E, 0x80}).empty());
  EXPECT_TRUE(Ask({0x3E, 0x80}, true).empty());
  EXPECT_EQ(Ask({0x3E, 0x01}), Nrc(0x3E, Nrc::kSubFunctionNotSupported));
  EXPECT_EQ(Ask({0x3E}), Nrc(0x3E, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  EXPECT_EQ(Ask({0x3E, 0x00, 0x00}), Nrc(0x3E, Nrc::kIncorrectMessageLengthOrInvalidFormat));
}

TEST_F(UdsServer, EcuResetOnlyAtStandstillWithoutLaunch) {
  live.vehicle_moving = true;
  EXPECT_EQ(Ask({0x11, 0x01}), Nrc(0x11, Nrc::kConditionsNotCorrect));
  live.vehicle_moving = false;
  live.launch_active = true;
  EXPECT_EQ(Ask({0x11, 0x03}), Nrc(0x11, Nrc::kConditionsNotCorrect));
  EXPECT_EQ(server.pending_reset(), ResetRequest::kNone);
  live.launch_active = false;
  EXPECT_EQ(Ask({0x11, 0x02}), Nrc(0x11, Nrc::kSubFunctionNotSupported));
  EXPECT_EQ(Ask({0x11, 0x01, 0x00}), Nrc(0x11, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  EXPECT_EQ(Ask({0x11, 0x01}), (Bytes{0x51, 0x01}));
  EXPECT_EQ(server.pending_reset(), ResetRequest::kHard);
  EXPECT_EQ(Ask({0x10, 0x03})[0], 0x50);
  server.OnReset(now);
  EXPECT_EQ(server.pending_reset(), ResetRequest::kNone);
  EXPECT_EQ(server.session(), Session::kDefault);
}

TEST_F(UdsServer, UnsupportedServicesAndFunctionalSuppression) {
  EXPECT_EQ(Ask({0x2E, 0xF1, 0x90, 0x41}), Nrc(0x2E, Nrc::kServiceNotSupported));
  EXPECT_EQ(Ask({0x85, 0x02}), Nrc(0x85, Nrc::kServiceNotSupported));
  EXPECT_TRUE(Ask({0x2E, 0xF1, 0x90}, true).empty()) << "0x11 is not sent to functional requests";
  EXPECT_TRUE(Ask({0x3E, 0x05}, true).empty()) << "0x12 neither";
  EXPECT_TRUE(Ask({0x22, 0x12, 0x34}, true).empty()) << "0x31 neither";
  EXPECT_TRUE(Ask({0x27, 0x01}, true).empty()) << "0x7F neither";
  EXPECT_EQ(Ask({0x3E}, true), Nrc(0x3E, Nrc::kIncorrectMessageLengthOrInvalidFormat))
      << "0x13 is sent";
  EXPECT_EQ(Ask({0x22, 0xF1, 0x90}, true)[0], 0x62) << "functional reads are answered";
  EXPECT_TRUE(Ask({}).empty());
}

TEST_F(UdsServer, ReadDataByIdentifierIdentification) {
  const Bytes vin = Ask({0x22, 0xF1, 0x90});
  ASSERT_EQ(vin.size(), 3U + 17U);
  EXPECT_EQ(Bytes(vin.begin(), vin.begin() + 3), (Bytes{0x62, 0xF1, 0x90}));
  EXPECT_EQ(std::string(vin.begin() + 3, vin.end()), std::string(kVin));
  live.arithmetic = 1;
  EXPECT_EQ(Ask({0x22, 0xF1, 0xA0}), (Bytes{0x62, 0xF1, 0xA0, 0, 1, 0, 1}));
  live.calibration_version = 2;
  live.calibration_crc = 0xDEADBEEF;
  live.strategy = 1;
  live.calibration_ok = true;
  EXPECT_EQ(Ask({0x22, 0xF1, 0xA1}),
            (Bytes{0x62, 0xF1, 0xA1, 0x00, 0x02, 0xDE, 0xAD, 0xBE, 0xEF, 0x01, 0x01}));
  const Bytes two = Ask({0x22, 0xF1, 0x89, 0xF1, 0x97});
  EXPECT_EQ(two, (Bytes{0x62, 0xF1, 0x89, '0', '.', '1', '.', '0', 0xF1, 0x97, 'D', 'C',
                        'T',  ' ',  'L',  'A', 'U', 'N', 'C', 'H', ' ',  'T',  'C', 'U'}));
}

TEST_F(UdsServer, ReadDataByIdentifierLiveValuesBigEndian) {
  live.phase = 2;
  live.mode = 1;
  live.fault_latched = true;
  live.diagnostic = 0x31;
  EXPECT_EQ(Ask({0x22, 0x01, 0x00}), (Bytes{0x62, 0x01, 0x00, 2, 1, 1, 0x31}));
  live.clutch_pressure_kPa[0] = 1234;
  live.clutch_pressure_kPa[1] = 5;
  EXPECT_EQ(Ask({0x22, 0x01, 0x01}), (Bytes{0x62, 0x01, 0x01, 0x04, 0xD2, 0x00, 0x05}));
  live.slip_speed_10mrad_s[0] = -2;
  live.slip_speed_10mrad_s[1] = 300;
  EXPECT_EQ(Ask({0x22, 0x01, 0x04}), (Bytes{0x62, 0x01, 0x04, 0xFF, 0xFE, 0x01, 0x2C}));
  live.clutch_task_runs = 0x01020304;
  live.launches = 3;
  dtcs.Record(0, true);
  const Bytes counters = Ask({0x22, 0x01, 0x10});
  ASSERT_EQ(counters.size(), 3U + 15U);
  EXPECT_EQ(Bytes(counters.begin() + 3, counters.begin() + 7), (Bytes{1, 2, 3, 4}));
  EXPECT_EQ(counters[15], 0);
  EXPECT_EQ(counters[16], 3);
  EXPECT_EQ(counters[17], 1) << "one confirmed DTC";
}

TEST_F(UdsServer, ReadDataByIdentifierRefusals) {
  EXPECT_EQ(Ask({0x22, 0xF1}), Nrc(0x22, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  EXPECT_EQ(Ask({0x22, 0xF1, 0x90, 0x01}), Nrc(0x22, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  EXPECT_EQ(Ask({0x22, 0x12, 0x34}), Nrc(0x22, Nrc::kRequestOutOfRange));
  const Bytes some = Ask({0x22, 0x12, 0x34, 0x01, 0x07});  // the unknown one is left out
  EXPECT_EQ(some, (Bytes{0x62, 0x01, 0x07, 0, 0}));
  // Nine VINs (1 + 9 x 19 = 172 bytes) do not fit the response (kDtcReportBytes, 163 with 40
  // DTCs): responseTooLong.
  EXPECT_EQ(Ask({0x22, 0xF1, 0x90, 0xF1, 0x90, 0xF1, 0x90, 0xF1, 0x90, 0xF1, 0x90, 0xF1, 0x90, 0xF1,
                 0x90, 0xF1, 0x90, 0xF1, 0x90}),
            Nrc(0x22, Nrc::kResponseTooLong));
}

TEST_F(UdsServer, ReadDtcInformation) {
  EXPECT_EQ(Ask({0x19, 0x01, 0x08}), (Bytes{0x59, 0x01, 0x7F, 0x01, 0x00, 0x00}));
  const std::size_t engine_timeout =
      DtcIndexOf(can::FrameDiagnostic(can::kDiagnosticEngineStatusBase, can::FrameFault::kTimeout));
  ASSERT_NE(engine_timeout, kNoDtc);
  dtcs.Record(engine_timeout, true);
  EXPECT_EQ(Ask({0x19, 0x01, 0x08}), (Bytes{0x59, 0x01, 0x7F, 0x01, 0x00, 0x01}));
  EXPECT_EQ(Ask({0x19, 0x02, 0x08}), (Bytes{0x59, 0x02, 0x7F, 0xC1, 0x00, 0x87, 0x2F}))
      << "U0100-87: failed, this cycle, pending, confirmed, failed since clear";
  const Bytes all = Ask({0x19, 0x0A});
  EXPECT_EQ(all.size(), 3U + 4U * kDtcCount);
  EXPECT_EQ(all[3 + 4 * engine_timeout + 3], 0x2F);
  EXPECT_EQ(all[3 + 3], kStatusAfterClear) << "untested: not completed since clear / this cycle";
}

TEST_F(UdsServer, ReadDtcInformationRefusals) {
  EXPECT_EQ(Ask({0x19}), Nrc(0x19, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  EXPECT_EQ(Ask({0x19, 0x04, 0x00, 0x00, 0x00, 0x01}), Nrc(0x19, Nrc::kSubFunctionNotSupported));
  EXPECT_EQ(Ask({0x19, 0x02}), Nrc(0x19, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  EXPECT_EQ(Ask({0x19, 0x0A, 0xFF}), Nrc(0x19, Nrc::kIncorrectMessageLengthOrInvalidFormat));
}

TEST_F(UdsServer, ClearDiagnosticInformation) {
  dtcs.Record(0, true);
  dtcs.Record(1, true);
  EXPECT_EQ(Ask({0x14, 0x06, 0x2F, 0x44}), (Bytes{0x54}));
  EXPECT_EQ(dtcs.status(0), kStatusAfterClear);
  EXPECT_NE(dtcs.status(1) & kConfirmedDtc, 0);
  EXPECT_EQ(Ask({0x14, 0xFF, 0xFF, 0xFF}), (Bytes{0x54}));
  EXPECT_EQ(dtcs.CountMatching(0xFF & ~kStatusAfterClear), 0U);
  EXPECT_EQ(Ask({0x14, 0x12, 0x34, 0x56}), Nrc(0x14, Nrc::kRequestOutOfRange));
  EXPECT_EQ(Ask({0x14, 0xFF, 0xFF}), Nrc(0x14, Nrc::kIncorrectMessageLengthOrInvalidFormat));
}

TEST_F(UdsServer, SecurityAccessSeedKey) {
  EXPECT_EQ(Ask({0x27, 0x01}), Nrc(0x27, Nrc::kServiceNotSupportedInActiveSession));
  ASSERT_EQ(Ask({0x10, 0x03})[0], 0x50);
  EXPECT_EQ(Ask({0x27, 0x02, 0, 0, 0, 0}), Nrc(0x27, Nrc::kRequestSequenceError));
  EXPECT_EQ(Ask({0x27, 0x03}), Nrc(0x27, Nrc::kSubFunctionNotSupported));
  EXPECT_EQ(Ask({0x27, 0x01, 0x00}), Nrc(0x27, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  EXPECT_EQ(Ask({0x27, 0x02, 0x00}), Nrc(0x27, Nrc::kIncorrectMessageLengthOrInvalidFormat));
  Unlock();
  EXPECT_TRUE(server.security().unlocked());
  EXPECT_EQ(Ask({0x27, 0x01}), (Bytes{0x67, 0x01, 0, 0, 0, 0})) << "unlocked: zero seed";
}

TEST_F(UdsServer, SecurityAccessAttemptsAndDelay) {
  ASSERT_EQ(Ask({0x10, 0x03})[0], 0x50);
  for (int attempt = 1; attempt <= 3; ++attempt) {
    const Bytes seed = Ask({0x27, 0x01});
    ASSERT_EQ(seed.size(), 6U);
    EXPECT_NE(Bytes(seed.begin() + 2, seed.end()), (Bytes{0, 0, 0, 0}));
    const Bytes wrong = Ask({0x27, 0x02, 0x00, 0x00, 0x00, 0x00});
    EXPECT_EQ(wrong, Nrc(0x27, attempt < 3 ? Nrc::kInvalidKey : Nrc::kExceededNumberOfAttempts));
    now += 10;
  }
  EXPECT_EQ(Ask({0x27, 0x01}), Nrc(0x27, Nrc::kRequiredTimeDelayNotExpired));
  now += kSecurityDelay_ms - 20;  // the 3rd wrong key came 10 ms ago: 10 ms before the end
  EXPECT_EQ(Ask({0x27, 0x01}), Nrc(0x27, Nrc::kRequiredTimeDelayNotExpired));
  now += 10;
  EXPECT_EQ(Ask({0x27, 0x01}).size(), 6U);
  EXPECT_EQ(server.security().failed_attempts(), 0);
}

TEST_F(UdsServer, SeedsDifferAndTheKeyOfAnOldSeedFails) {
  ASSERT_EQ(Ask({0x10, 0x03})[0], 0x50);
  const Bytes a = Ask({0x27, 0x01});
  now += 1;
  const Bytes b = Ask({0x27, 0x01});
  EXPECT_NE(a, b);
  const std::uint32_t sa =
      (std::uint32_t{a[2]} << 24) | (std::uint32_t{a[3]} << 16) | (std::uint32_t{a[4]} << 8) | a[5];
  const std::uint32_t k = DevelopmentKey(sa);
  EXPECT_EQ(Ask({0x27, 0x02, static_cast<std::uint8_t>(k >> 24), static_cast<std::uint8_t>(k >> 16),
                 static_cast<std::uint8_t>(k >> 8), static_cast<std::uint8_t>(k)}),
            Nrc(0x27, Nrc::kInvalidKey));
}

TEST(UdsSecurity, DevelopmentKeyAsDocumented) {
  // docs/diagnostics.md: key = rotl32(seed ^ 0x54435531, 7).
  EXPECT_EQ(DevelopmentKey(0x00000000U), 0x21AA98AAU);
  EXPECT_EQ(DevelopmentKey(0x12345678U), 0x3B81A4A3U);
}

// ---------------------------------------------------------------------------------------
// Fault memory

TEST(UdsDtcMemory, EveryDiagnosticTheFirmwareLatchesHasOneDtc) {
  std::size_t codes = 0;
  for (const can::ValueName& v : can::kDiagnosticValues) {
    if (v.raw == 0) continue;
    ++codes;
    EXPECT_NE(DtcIndexOf(static_cast<std::uint8_t>(v.raw)), kNoDtc) << v.name;
  }
  EXPECT_EQ(codes, kDtcCount);
  for (std::size_t i = 0; i < kDtcCount; ++i) {
    EXPECT_LE(kDtcTable[i].dtc, 0xFFFFFFU);
    for (std::size_t j = i + 1; j < kDtcCount; ++j) EXPECT_NE(kDtcTable[i].dtc, kDtcTable[j].dtc);
  }
}

TEST(UdsDtcMemory, StatusBitsThroughCyclesAndClear) {
  DtcMemory m;
  EXPECT_EQ(m.status(0), 0x50);
  m.Record(0, false);
  EXPECT_EQ(m.status(0), 0x00) << "tested and passed";
  m.Record(0, true);
  EXPECT_EQ(m.status(0), 0x2F);
  EXPECT_EQ(m.occurrences(0), 1);
  m.Record(0, true);
  EXPECT_EQ(m.occurrences(0), 1) << "still failing: the same occurrence";
  m.Record(0, false);
  EXPECT_EQ(m.status(0), 0x2E) << "testFailed clears, the rest stays";
  m.Record(0, true);
  EXPECT_EQ(m.occurrences(0), 2);
  m.StartOperationCycle();
  EXPECT_EQ(m.status(0), 0x6D) << "new cycle: TFTOC 0, TNCTOC 1, pending kept (it failed)";
  m.Record(0, false);
  m.StartOperationCycle();
  EXPECT_EQ(m.status(0), 0x68) << "a cycle passed: pending clears; confirmed has no aging";
  EXPECT_TRUE(m.Clear(kAllDtcGroups));
  EXPECT_EQ(m.status(0), 0x50);
  EXPECT_EQ(m.occurrences(0), 0);
  EXPECT_FALSE(m.Clear(0x123456));
}

// ---------------------------------------------------------------------------------------
// Fuzz-style robustness: every request of 1..8 random bytes is answered within the buffer.

TEST_F(UdsServer, RandomRequestsNeverOverrunTheResponse) {
  std::uint32_t x = 0x1234567U;
  for (int i = 0; i < 200000; ++i) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    std::uint8_t req[8];
    const std::size_t n = 1 + x % 8;
    std::uint32_t y = x;
    for (std::size_t k = 0; k < n; ++k) {
      y = y * 1103515245U + 12345U;
      req[k] = static_cast<std::uint8_t>(y >> 16);
    }
    if (i % 3 == 0) req[0] = static_cast<std::uint8_t>(0x10 + (x >> 8) % 0x30);
    std::uint8_t out[40];
    const std::size_t len = server.Handle(now++, req, n, (x & 1) != 0, live, dtcs, out, sizeof out);
    ASSERT_LE(len, sizeof out);
    if (len > 0) {
      EXPECT_TRUE(out[0] == 0x7F || out[0] == req[0] + 0x40) << i;
    }
  }
}

}  // namespace
}  // namespace dct::uds
