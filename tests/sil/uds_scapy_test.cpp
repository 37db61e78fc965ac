// The TCU's diagnostics against a client nobody here wrote: python3-scapy's UDS layer over its
// ISOTPSoftSocket on a python-can udp_multicast bus (uds_scapy_client.py), while dct-sil runs a
// launch over the UDP bus at real-time pace, inside a private network namespace this process
// creates. The client reads identification, changes sessions and unlocks security, reads all
// DTCs with its own block size and STmin, sends functional requests, resets the TCU at
// standstill, is refused during the launch, and reads and clears the DTC of a dropped frame.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>
#include <vector>

#include "support/child_process.hpp"
#include "support/netns.hpp"

namespace dct {
namespace {

using std::chrono::milliseconds;
using test::ChildProcess;

constexpr const char* kPython = "/usr/bin/python3";
constexpr const char* kGroup = "239.74.163.2";
constexpr const char* kPort = "43141";  // any: the namespace is private

// Standstill with the brake held for 6 s (ECUReset allowed), a 50 % launch from 6.3 s, then
// VEHICLE_STATUS dropped at 9 s: the TCU latches its safe state with U0121-87 by 9.05 s.
constexpr const char* kScenario = R"(
[scenario]
name = "uds_scapy"
description = "standstill, a launch, then a lost VEHICLE_STATUS"
duration_s = 14.0
launch_mode = "two_clutch"

[driver]
pedal = { time_s = [0.0, 6.2, 6.4], value = [0.0, 0.0, 0.5] }
brake_torque_Nm = { time_s = [0.0, 6.0, 6.1], value = [1500.0, 1500.0, 0.0] }

[road]
grade_percent = 0

[tcu]
calibration = "default"
)";

TEST(UdsScapy, ScapyUdsClientOverIsoTpSoftSocketOnTheUdpBus) {
  std::string why;
  if (!test::EnterPrivateNetworkNamespace(why)) GTEST_SKIP() << "no private netns: " << why;
  std::string out;
  ASSERT_EQ(test::RunProcess({kPython, "-c",
                              "import scapy, can; from scapy.contrib.isotp import "
                              "ISOTPSoftSocket; print(scapy.__version__)"},
                             out, milliseconds{30000}),
            0)
      << "python3-scapy and python3-can are needed (tools/install-deps sil): " << out;

  const std::string dir = testing::TempDir() + "uds_scapy";
  const std::string scenario = testing::TempDir() + "uds_scapy.toml";
  std::ofstream(scenario) << kScenario;
  const std::string bus = std::string("udp:") + kGroup + ":" + kPort;

  ChildProcess sil;
  ASSERT_TRUE(sil.Start({std::string(DCT_SIL_BIN_DIR) + "/dct-sil", "--scenario", scenario, "--bus",
                         bus, "--speed", "1", "--fault", "drop:VEHICLE_STATUS@9", "--out", dir,
                         "--force", "--quiet", "--timeout", "120"},
                        why))
      << why;
  // scapy's ISO-TP runs in Python threads: on a host busy with compilers its flow control can
  // come later than the TCU's N_Bs (1 s; seen: 1.1 to 2.2 s at a load average of 12 on two
  // cores). Raised priority where allowed (root, as in CI); nice only warns elsewhere.
  ChildProcess client;
  ASSERT_TRUE(client.Start(
      {"/usr/bin/nice", "-n", "-15", kPython, DCT_UDS_SCAPY_CLIENT, kGroup, kPort}, why))
      << why;
  const std::string log = client.ReadAll(milliseconds{90000});
  const int client_status = client.Wait(milliseconds{5000});
  const int sil_status = sil.Wait(milliseconds{60000});
  std::printf("%s", log.c_str());
  EXPECT_EQ(client_status, 0) << log;
  for (const char* sequence :
       {"tester-present", "read-identification", "session-security", "segmented-bs2-stmin5",
        "functional-0x7DF", "ecu-reset-standstill", "refused-during-launch", "dtcs-after-fault"}) {
    EXPECT_NE(log.find(std::string("PASS ") + sequence + "\n"), std::string::npos) << sequence;
  }
  EXPECT_EQ(sil_status, 0) << sil.ReadAll(milliseconds{1000});
}

}  // namespace
}  // namespace dct
