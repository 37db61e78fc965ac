#pragma once
// One row of trace.csv per 1 ms tick, and the writer. Numbers are written with
// std::to_chars (shortest text that reads back to the same double), so a lockstep run's
// trace.csv is bit-identical whenever the computation is; nothing wall-clock is written.
// The file ends on a whole line even when the process is killed (LineFile).
// time_s is the exact decimal of the nearest microsecond (0.009, not 0.009000000000000001).

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "dct/sil/crash_safe_file.hpp"

namespace dct::sil {

struct TraceRow {
  double time_s = 0.0;
  double engine_speed_rad_s = 0.0;
  double drum_speed_rad_s = 0.0;
  double hub1_speed_rad_s = 0.0;  // clutch hub 1 = input shaft 1
  double hub2_speed_rad_s = 0.0;  // clutch hub 2 = input shaft 2
  double output_shaft_speed_rad_s = 0.0;
  double vehicle_speed_m_s = 0.0;
  double vehicle_accel_m_s2 = 0.0;
  double jerk_m_s3 = 0.0;
  double clutch1_pressure_Pa = 0.0;
  double clutch2_pressure_Pa = 0.0;
  double clutch1_torque_Nm = 0.0;
  double clutch2_torque_Nm = 0.0;
  double clutch1_slip_rad_s = 0.0;
  double clutch2_slip_rad_s = 0.0;
  int clutch1_state = 0;  // plant::ClutchState: 0 open, 1 slipping, 2 locked
  int clutch2_state = 0;
  double engine_torque_Nm = 0.0;
  double throttle = 0.0;  // actual throttle position, 0..1
  double throttle_request = 0.0;
  int throttle_request_active = 0;
  double pedal = 0.0;
  double brake_torque_Nm = 0.0;      // the DRIVER's brake (the scenario's), not the ESP's hold
  double solenoid1_current_A = 0.0;  // commanded (as the plant applied it)
  double solenoid2_current_A = 0.0;
  int tcu_phase = 0;  // TCU_STATUS Phase (see docs/controller.md)
  int tcu_fault = 0;  // TCU_STATUS FaultLatched
  int tcu_diagnostic = 0;
  // Lumped clutch pack temperatures (plant truth; PT_CLUTCH_THERMAL carries them at 100 ms).
  double clutch1_temperature_C = 0.0;
  double clutch2_temperature_C = 0.0;
  // The ESP's hill-hold brake torque beyond the driver's (plant truth, docs/plant-model.md
  // section 17); the brakes hold with max(brake_torque_Nm, this).
  double hill_hold_torque_Nm = 0.0;
};

// The CSV header: column names carry the unit ("_rad_s", "_Pa", ...; "_1" = dimensionless).
[[nodiscard]] const char* TraceHeader();

// The text of each column's last value, so a value repeated from the row before (pedal, brake,
// a locked clutch's slip, the phase) is copied instead of formatted again: shortest round-trip
// formatting of every double was most of the cost of writing a trace. The text is the same.
class TraceCellCache {
 public:
  struct Cell {
    std::uint64_t bits = 0;  // the double's bits, or the int's value
    bool valid = false;
    std::uint8_t size = 0;
    char text[30] = {};  // a double's shortest text is at most 24 characters
  };
  [[nodiscard]] Cell& at(std::size_t column);

 private:
  std::vector<Cell> cells_;
};

// Appends one CSV line (with '\n') to out.
void AppendTraceLine(const TraceRow& row, std::string& out);
void AppendTraceLine(const TraceRow& row, std::string& out, TraceCellCache& cache);

class TraceWriter {
 public:
  TraceWriter() = default;
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;
  ~TraceWriter();

  // False (and error() set) when the file cannot be created.
  [[nodiscard]] bool Open(const std::string& path);
  void Write(const TraceRow& row);
  [[nodiscard]] bool Close();  // false when a write failed
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  LineFile file_;  // whole lines only, whatever ends the process
  std::string line_;
  TraceCellCache cache_;
  std::string error_;
};

// Reads a trace.csv written by TraceWriter (tests, report tools). Empty + error on failure.
[[nodiscard]] std::vector<TraceRow> ReadTraceFile(const std::string& path, std::string& error);

}  // namespace dct::sil
