// dct-sil starts the two processes with ToArgs(options): the command line each program
// parses must give back exactly the options dct-sil meant (no option lost or changed).
#include <gtest/gtest.h>

#include "node_options.hpp"

namespace dct::sil::app {
namespace {

template <typename Options, typename Add>
Options ParseBack(const std::vector<std::string>& args, Add add) {
  Options parsed;
  CLI::App cli;
  add(cli, parsed);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  cli.parse(reversed);
  return parsed;
}

TEST(NodeOptions, PlantOptionsSurviveTheCommandLine) {
  PlantOptions o;
  o.bus = "udp:239.1.2.3:4000";
  o.scenario_path = "/a b/s.toml";
  o.out_dir = "/tmp/out dir";
  o.faults = {"drop:PT_CLUTCH_FAST@1.0", "lose:VEHICLE_STATUS@0.7"};
  o.realtime = true;
  o.progress = true;
  o.lockstep = {12.345678901, 7, 0.25, 1.5};
  const auto p = ParseBack<PlantOptions>(ToArgs(o), AddPlantOptions);
  EXPECT_EQ(p.bus, o.bus);
  EXPECT_EQ(p.scenario_path, o.scenario_path);
  EXPECT_EQ(p.out_dir, o.out_dir);
  EXPECT_EQ(p.faults, o.faults);
  EXPECT_TRUE(p.realtime);
  EXPECT_TRUE(p.progress);
  EXPECT_EQ(p.lockstep.ack_timeout_ms, o.lockstep.ack_timeout_ms);
  EXPECT_EQ(p.lockstep.max_resends, o.lockstep.max_resends);
  EXPECT_EQ(p.lockstep.startup_timeout_s, o.lockstep.startup_timeout_s);
  EXPECT_EQ(p.lockstep.speed, o.lockstep.speed);
}

TEST(NodeOptions, TcuOptionsSurviveTheCommandLine) {
  TcuOptions o;
  o.bus = "socketcan:vcan3";
  o.arithmetic = "fixed";
  o.calibration_image = "/tmp/cal.bin";
  o.metrics_path = "/tmp/tcu.json";
  o.record_path = "/tmp/io.rec";
  o.realtime = true;
  o.corrupt_calibration = true;
  o.idle_exit_s = 2.5;
  o.faults = {"kill:dct-tcu@1.5"};
  const auto t = ParseBack<TcuOptions>(ToArgs(o), AddTcuOptions);
  EXPECT_EQ(t.bus, o.bus);
  EXPECT_EQ(t.arithmetic, o.arithmetic);
  EXPECT_EQ(t.calibration_image, o.calibration_image);
  EXPECT_EQ(t.metrics_path, o.metrics_path);
  EXPECT_EQ(t.record_path, o.record_path);
  EXPECT_TRUE(t.realtime);
  EXPECT_TRUE(t.corrupt_calibration);
  EXPECT_EQ(t.idle_exit_s, o.idle_exit_s);
  EXPECT_EQ(t.faults, o.faults);
}

TEST(NodeOptions, DefaultsSurviveTheCommandLine) {
  const auto p = ParseBack<PlantOptions>(ToArgs(PlantOptions{}), AddPlantOptions);
  EXPECT_EQ(p.lockstep.ack_timeout_ms, LockstepSettings{}.ack_timeout_ms);
  EXPECT_FALSE(p.realtime);
  const auto t = ParseBack<TcuOptions>(ToArgs(TcuOptions{}), AddTcuOptions);
  EXPECT_EQ(t.arithmetic, "float");
  EXPECT_FALSE(t.corrupt_calibration);
}

}  // namespace
}  // namespace dct::sil::app
