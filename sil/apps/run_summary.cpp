#include "run_summary.hpp"

#include <cstdio>

#include "app_common.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/values.hpp"
#include "exit_codes.hpp"

namespace dct::sil::app {
namespace {

constexpr double kKmhPerMs = 3.6;

const nlohmann::json& At(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kNull;
  return j.is_object() && j.contains(key) ? j.at(key) : kNull;
}

// "1.234 s" or "not reached".
std::string Seconds(const nlohmann::json& v, const char* missing = "not reached") {
  if (!v.is_number()) return missing;
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", v.get<double>());
  return text;
}

std::string Number(const nlohmann::json& v, const char* format) {
  if (!v.is_number()) return "-";
  char text[48];
  std::snprintf(text, sizeof text, format, v.get<double>());
  return text;
}

std::string Outcome(int exit_code, const nlohmann::json& m) {
  switch (exit_code) {
    case kExitOk:
      return "OK";
    case kExitStopped:
      return At(At(m, "sil"), "stopped").is_string()
                 ? "STOPPED (" + At(At(m, "sil"), "stopped").get<std::string>() + ")"
                 : "STOPPED";
    default:
      return "FAILED (exit " + std::to_string(exit_code) + ")";
  }
}

void Line(std::string& s, const char* label, const std::string& text) {
  char head[24];
  std::snprintf(head, sizeof head, "  %-10s ", label);
  s += head + text + "\n";
}

// " (SAFE)": the catalogue's name of the value, so nobody looks the number up.
std::string NameInParentheses(const can::SignalSpec& signal, const nlohmann::json& value) {
  if (!value.is_number_unsigned()) return "";
  const char* name = can::ValueNameOf(signal, value.get<std::uint32_t>());
  return name == nullptr ? "" : std::string(" (") + name + ")";
}

std::string TcuLine(const nlohmann::json& tcu) {
  const nlohmann::json& board = At(tcu, "board");
  const nlohmann::json& phase = At(board, "final_phase");
  std::string s =
      "final phase " + Number(phase, "%.0f") + NameInParentheses(can::tcu_status::kPhase, phase);
  const nlohmann::json& code = At(board, "diagnostic_code");
  if (code.is_number() && code.get<int>() != 0) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%02X", code.get<unsigned>());
    s += std::string(", diagnostic ") + hex +
         NameInParentheses(can::tcu_status::kDiagnosticCode, code);
  }
  if (At(board, "fault_latched") == true) s += ", fault latched (safe state)";
  if (At(tcu, "calibration_ok") == false) s += ", calibration REJECTED";
  return s;
}

std::string FaultLine(const nlohmann::json& faults) {
  const nlohmann::json& specs = At(faults, "specs");
  if (!specs.is_array() || specs.empty()) return "none injected";
  std::string s;
  for (const auto& spec : specs) s += (s.empty() ? "" : ", ") + spec.get<std::string>();
  s += " (" + Number(At(faults, "dropped_frames"), "%.0f") + " dropped, " +
       Number(At(faults, "corrupted_frames"), "%.0f") + " corrupted)";
  return s;
}

std::string RunLine(const nlohmann::json& m) {
  const nlohmann::json& run = At(m, "run");
  const nlohmann::json& sil = At(m, "sil");
  std::string s = At(run, "mode").is_string() ? At(run, "mode").get<std::string>() : "?";
  s += ", bus " + (At(sil, "bus").is_string() ? At(sil, "bus").get<std::string>() : "?");
  s += At(sil, "inproc") == true ? " (one process)" : " (two processes)";
  s += ", " + Number(At(run, "simulated_s"), "%.3f") + " s simulated in " +
       Number(At(run, "wall_time_s"), "%.2f") + " s";
  const nlohmann::json& lockstep = At(run, "lockstep");
  if (lockstep.is_object()) s += ", " + Number(At(lockstep, "resends"), "%.0f") + " resends";
  return s;
}

}  // namespace

std::string FormatSummary(const nlohmann::json& m, const std::string& out_dir, int exit_code) {
  const nlohmann::json& scenario = At(m, "scenario");
  std::string s = "dct-sil: " +
                  (At(scenario, "name").is_string() ? At(scenario, "name").get<std::string>()
                                                    : std::string("run")) +
                  ": " + Outcome(exit_code, m) + "\n";
  if (!m.is_object()) {
    Line(s, "outputs", out_dir + "/ (no metrics.json)");
    return s;
  }
  const nlohmann::json& launch = At(m, "launch");
  Line(s, "run", RunLine(m));
  Line(s, "lock-up",
       Seconds(At(launch, "lockup_s"), "none") + " (slip time " +
           Seconds(At(launch, "slip_time_s"), "-") + ")");
  Line(s, "launch",
       "0-20 km/h " + Seconds(At(launch, "time_to_20_kmh_s")) + ", 0-50 km/h " +
           Seconds(At(launch, "time_to_50_kmh_s")) + ", final " +
           Number(
               At(launch, "final_vehicle_speed_m_s").is_number()
                   ? nlohmann::json(At(launch, "final_vehicle_speed_m_s").get<double>() * kKmhPerMs)
                   : nlohmann::json(),
               "%.1f km/h"));
  Line(s, "comfort",
       "peak jerk " + Number(At(launch, "peak_jerk_m_s3"), "%.1f m/s^3") + ", RMS jerk " +
           Number(At(launch, "rms_jerk_m_s3"), "%.2f m/s^3") + ", engine flare " +
           Number(At(launch, "engine_flare_rad_s"), "%.1f rad/s"));
  Line(s, "clutches",
       "friction work " + Number(At(At(launch, "clutch1"), "friction_work_J"), "%.0f J") + " / " +
           Number(At(At(launch, "clutch2"), "friction_work_J"), "%.0f J"));
  Line(s, "faults", FaultLine(At(m, "faults")));
  Line(s, "TCU", TcuLine(At(m, "tcu")));
  if (At(m, "outcome").is_string()) {
    std::string ended = At(m, "outcome").get<std::string>();
    const nlohmann::json& lost = At(m, "lost");
    if (At(lost, "process").is_string() && At(lost, "status").is_string()) {
      ended += ": " + At(lost, "process").get<std::string>() + " " +
               At(lost, "status").get<std::string>();
    }
    Line(s, "ended", ended);
    if (At(m, "tcu_last_state").is_object()) {
      Line(s, "TCU last",
           DescribeSafeState(At(m, "tcu_last_state")) + " (as " +
               (At(At(m, "tcu_last_state"), "source") == "tcu"
                    ? std::string("the TCU recorded it, alone")
                    : std::string("the plant last applied it")) +
               ")");
    }
  }
  Line(s, "outputs", out_dir + "/{trace.csv, bus.log, metrics.json}");
  return s;
}

}  // namespace dct::sil::app
