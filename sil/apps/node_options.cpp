#include "node_options.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace dct::sil::app {
namespace {

// Shortest text that parses back to the same double.
std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, r.ptr};
}

void Flag(std::vector<std::string>& args, const char* name, bool on) {
  if (on) args.emplace_back(name);
}

void Value(std::vector<std::string>& args, const char* name, const std::string& v) {
  if (v.empty()) return;
  args.emplace_back(name);
  args.push_back(v);
}

// "" when text is a finite number in [lo, hi] (or 0, when zero_allowed), else what is wrong
// with it, naming what is allowed.
std::string CheckNumber(const std::string& text, double lo, double hi, const std::string& allowed,
                        bool zero_allowed) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0') return "'" + text + "' is not a number";
  const bool overflow = errno == ERANGE && std::fabs(v) > 1.0;  // 1e400; 1e-310 is a value
  if (!std::isfinite(v) || overflow) {
    return "'" + text + "' is not a finite number (allowed: " + allowed + ")";
  }
  if (errno == ERANGE && v == 0.0) {  // 1e-400: neither 0 nor a number a double can hold
    return "'" + text + "' is too small to tell from 0 (allowed: " + allowed + ")";
  }
  if (zero_allowed && v == 0.0) return {};
  if (v < lo || v > hi) return "'" + text + "' is outside " + allowed;
  return {};
}

std::string Range(double lo, double hi) {
  return "[" + Num(lo) + ", " + Num(hi) + "]";
}

}  // namespace

CLI::Validator FiniteRange(double lo, double hi) {
  const std::string range = Range(lo, hi);
  return {[lo, hi, range](std::string& text) { return CheckNumber(text, lo, hi, range, false); },
          "NUMBER in " + range};
}

CLI::Validator ZeroOrFiniteRange(double lo, double hi, const std::string& zero_means) {
  const std::string allowed = Range(lo, hi) + " or 0 (" + zero_means + ")";
  return {[lo, hi, allowed](std::string& text) { return CheckNumber(text, lo, hi, allowed, true); },
          "0 or NUMBER in " + Range(lo, hi)};
}

CLI::Validator NonEmpty() {
  return {[](std::string& text) -> std::string {
            return text.empty() ? "must not be empty" : std::string();
          },
          "NON-EMPTY"};
}

LockstepOptions LockstepSettings::ToLockstepOptions() const {
  LockstepOptions o;
  o.ack_timeout = std::chrono::microseconds(static_cast<long>(ack_timeout_ms * 1000.0));
  o.max_resends = max_resends;
  o.startup_timeout = std::chrono::microseconds(static_cast<long>(startup_timeout_s * 1e6));
  o.max_speed = speed;
  return o;
}

void AddBusOption(CLI::App& cli, std::string& bus) {
  cli.add_option("--bus", bus,
                 "CAN address: socketcan:IFACE | udp[:GROUP:PORT] | default "
                 "(socketcan:vcan0 if it exists, else udp)")
      ->check(NonEmpty())
      ->capture_default_str();
}

void AddLockstepOptions(CLI::App& cli, LockstepSettings& s) {
  cli.add_option("--ack-timeout-ms", s.ack_timeout_ms, "lockstep: wait before resending a tick")
      ->check(FiniteRange(0.1, 10000.0))
      ->capture_default_str();
  cli.add_option("--max-resends", s.max_resends, "lockstep: resends of one tick before giving up")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cli.add_option("--startup-timeout", s.startup_timeout_s,
                 "lockstep: seconds to wait for the TCU's first answer")
      ->check(FiniteRange(0.01, 3600.0))
      ->capture_default_str();
  cli.add_option("--speed", s.speed,
                 "lockstep: run no faster than this many times real time, 0.001 (one tick a "
                 "second) to 1e6; 0 = as fast as possible; results do not change")
      ->check(ZeroOrFiniteRange(kMinSpeed, kMaxSpeed, "as fast as possible"))
      ->capture_default_str();
}

void AddArithmeticOption(CLI::App& cli, std::string& arithmetic) {
  cli.add_option("--arithmetic", arithmetic, "firmware build: float or fixed")
      ->check(CLI::IsMember({"float", "fixed"}))
      ->capture_default_str();
}

void AddRecordIoOption(CLI::App& cli, std::string& path) {
  cli.add_option("--record-io", path,
                 "record every HAL input and output of the firmware, step by step, to FILE "
                 "(hal/replay format: replayed on the microcontroller target, docs/porting.md)")
      ->check(NonEmpty());
}

void AddCorruptCalibrationFlag(CLI::App& cli, bool& flag) {
  cli.add_flag("--corrupt-calibration", flag,
               "test: flip a byte of the stored calibration block (the CRC check must catch it)");
}

void AddFaultOption(CLI::App& cli, std::vector<std::string>& faults) {
  cli.add_option("--fault", faults,
                 "inject a fault (repeatable): drop|corrupt|lose|freeze|forge|replay:ID@T, "
                 "delay:ID@T,SECONDS, range:ID.SIGNAL@T, offset:ID.SIGNAL@T,VALUE, "
                 "silence:NODE@T, flood:ID@T, kill|stop:dct-plant@T, kill|stop:dct-tcu@T "
                 "(docs/sil.md); T (s) must lie within the scenario's duration")
      ->check(NonEmpty());
}

void AddKeyFileOption(CLI::App& cli, std::string& path, const std::string& help) {
  cli.add_option("--key-file", path, help)->check(NonEmpty());
}

void AddPlantOptions(CLI::App& cli, PlantOptions& o) {
  AddBusOption(cli, o.bus);
  cli.add_option("--scenario", o.scenario_path, "scenario file (docs/sil.md); required")
      ->check(NonEmpty());
  cli.add_option("--out", o.out_dir, "output folder for trace.csv, bus.log, metrics.json; required")
      ->check(NonEmpty());
  AddFaultOption(cli, o.faults);
  cli.add_flag("--realtime", o.realtime, "1 kHz real time instead of lockstep");
  cli.add_flag("--progress", o.progress, "show simulated time on stderr");
  AddLockstepOptions(cli, o.lockstep);
  AddKeyFileOption(cli, o.key_file,
                   "SecOC key file (docs/secoc.md): the ECM's and ESP's keys this node sends "
                   "with, the TCU's it checks; required");
}

void AddTcuOptions(CLI::App& cli, TcuOptions& o) {
  AddBusOption(cli, o.bus);
  AddArithmeticOption(cli, o.arithmetic);
  cli.add_option("--calibration", o.calibration_image,
                 "calibration image (the NV block a target is flashed with, made by "
                 "dct-calibration); default: the firmware's default calibration")
      ->check(NonEmpty());
  cli.add_flag("--realtime", o.realtime,
               "run every 1 ms on CLOCK_MONOTONIC with the latest frames");
  cli.add_option("--idle-exit", o.idle_exit_s,
                 "exit after this many seconds without plant traffic once started (0 = never)")
      ->check(FiniteRange(0.0, 3600.0));
  cli.add_option("--metrics", o.metrics_path, "write the TCU's run figures (JSON) to this file")
      ->check(NonEmpty());
  AddRecordIoOption(cli, o.record_path);
  AddCorruptCalibrationFlag(cli, o.corrupt_calibration);
  cli.add_option("--fault", o.faults,
                 "test (repeatable): kill:dct-tcu@T or stop:dct-tcu@T, this process sends "
                 "itself SIGKILL or SIGSTOP at the start of tick T, before the firmware steps "
                 "(docs/sil.md); the plant's faults are dct-plant's")
      ->check(NonEmpty());
  AddKeyFileOption(cli, o.key_file,
                   "SecOC key file (docs/secoc.md): the TCU's key and the ECM's and ESP's, "
                   "written into the firmware's NV key store; without it the firmware stays "
                   "in its safe state (KEY_STORE)");
}

std::vector<std::string> ToArgs(const PlantOptions& o) {
  std::vector<std::string> a;
  Value(a, "--bus", o.bus);
  Value(a, "--scenario", o.scenario_path);
  Value(a, "--out", o.out_dir);
  for (const std::string& f : o.faults) Value(a, "--fault", f);
  Flag(a, "--realtime", o.realtime);
  Flag(a, "--progress", o.progress);
  Value(a, "--ack-timeout-ms", Num(o.lockstep.ack_timeout_ms));
  Value(a, "--max-resends", std::to_string(o.lockstep.max_resends));
  Value(a, "--startup-timeout", Num(o.lockstep.startup_timeout_s));
  Value(a, "--speed", Num(o.lockstep.speed));
  Value(a, "--key-file", o.key_file);
  return a;
}

std::vector<std::string> ToArgs(const TcuOptions& o) {
  std::vector<std::string> a;
  Value(a, "--bus", o.bus);
  Value(a, "--arithmetic", o.arithmetic);
  Value(a, "--calibration", o.calibration_image);
  Flag(a, "--realtime", o.realtime);
  Value(a, "--idle-exit", Num(o.idle_exit_s));
  Value(a, "--metrics", o.metrics_path);
  Value(a, "--record-io", o.record_path);
  Flag(a, "--corrupt-calibration", o.corrupt_calibration);
  Value(a, "--key-file", o.key_file);
  for (const std::string& f : o.faults) Value(a, "--fault", f);
  return a;
}

}  // namespace dct::sil::app
