#include "dct/sil/trace.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace dct::sil {
namespace {

// Column table: the one place that binds a header name to a field, in file order.
enum class Kind { kTime, kDouble, kInt };
struct Column {
  const char* name;
  Kind kind;
  double TraceRow::*d;
  int TraceRow::*i;
};

constexpr Column T(const char* n, double TraceRow::*f) {
  return {n, Kind::kTime, f, nullptr};
}
constexpr Column D(const char* n, double TraceRow::*f) {
  return {n, Kind::kDouble, f, nullptr};
}
constexpr Column I(const char* n, int TraceRow::*f) {
  return {n, Kind::kInt, nullptr, f};
}

const Column kColumns[] = {
    T("time_s", &TraceRow::time_s),
    D("engine_speed_rad_s", &TraceRow::engine_speed_rad_s),
    D("drum_speed_rad_s", &TraceRow::drum_speed_rad_s),
    D("hub1_speed_rad_s", &TraceRow::hub1_speed_rad_s),
    D("hub2_speed_rad_s", &TraceRow::hub2_speed_rad_s),
    D("output_shaft_speed_rad_s", &TraceRow::output_shaft_speed_rad_s),
    D("vehicle_speed_m_s", &TraceRow::vehicle_speed_m_s),
    D("vehicle_accel_m_s2", &TraceRow::vehicle_accel_m_s2),
    D("jerk_m_s3", &TraceRow::jerk_m_s3),
    D("clutch1_pressure_Pa", &TraceRow::clutch1_pressure_Pa),
    D("clutch2_pressure_Pa", &TraceRow::clutch2_pressure_Pa),
    D("clutch1_torque_Nm", &TraceRow::clutch1_torque_Nm),
    D("clutch2_torque_Nm", &TraceRow::clutch2_torque_Nm),
    D("clutch1_slip_rad_s", &TraceRow::clutch1_slip_rad_s),
    D("clutch2_slip_rad_s", &TraceRow::clutch2_slip_rad_s),
    I("clutch1_state_enum", &TraceRow::clutch1_state),
    I("clutch2_state_enum", &TraceRow::clutch2_state),
    D("engine_torque_Nm", &TraceRow::engine_torque_Nm),
    D("throttle_1", &TraceRow::throttle),
    D("throttle_request_1", &TraceRow::throttle_request),
    I("throttle_request_active_bool", &TraceRow::throttle_request_active),
    D("pedal_1", &TraceRow::pedal),
    D("brake_torque_Nm", &TraceRow::brake_torque_Nm),
    D("solenoid1_current_A", &TraceRow::solenoid1_current_A),
    D("solenoid2_current_A", &TraceRow::solenoid2_current_A),
    I("tcu_phase_enum", &TraceRow::tcu_phase),
    I("tcu_fault_bool", &TraceRow::tcu_fault),
    I("tcu_diagnostic_code", &TraceRow::tcu_diagnostic),
    D("clutch1_temperature_C", &TraceRow::clutch1_temperature_C),
    D("clutch2_temperature_C", &TraceRow::clutch2_temperature_C),
    D("hill_hold_torque_Nm", &TraceRow::hill_hold_torque_Nm),
};

std::string BuildHeader() {
  std::string h;
  for (const Column& c : kColumns) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h;
}

void AppendDouble(double v, std::string& out) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// Times lie on the 1 ms tick grid, but the plant's clock is a sum of 1 ms steps
// (0.009000000000000001 s after 9 of them). Printed as the exact decimal of the nearest whole
// microsecond: 0.009, 2.205. (us / 1e6 is the double nearest that decimal, and to_chars'
// shortest text of it is the decimal itself: fewer than 15 significant digits.)
void AppendTime(double t_s, std::string& out) {
  constexpr double kMicrosecondsPerSecond = 1e6;
  constexpr double kMaxExact_s = 1e8;  // far longer than any run; beyond it print as it is
  if (!(std::fabs(t_s) < kMaxExact_s)) {
    AppendDouble(t_s, out);
    return;
  }
  AppendDouble(
      static_cast<double>(std::llround(t_s * kMicrosecondsPerSecond)) / kMicrosecondsPerSecond,
      out);
}

}  // namespace

const char* TraceHeader() {
  static const std::string header = BuildHeader();
  return header.c_str();
}

TraceCellCache::Cell& TraceCellCache::at(std::size_t column) {
  if (column >= cells_.size()) cells_.resize(column + 1);
  return cells_[column];
}

namespace {

// One cell's text, as AppendTraceLine writes it.
void AppendCell(const Column& c, const TraceRow& row, std::string& out) {
  if (c.kind == Kind::kTime) {
    AppendTime(row.*(c.d), out);
  } else if (c.kind == Kind::kDouble) {
    AppendDouble(row.*(c.d), out);
  } else {
    out += std::to_string(row.*(c.i));
  }
}

std::uint64_t CellBits(const Column& c, const TraceRow& row) {
  if (c.kind == Kind::kInt)
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(row.*(c.i)));
  std::uint64_t bits = 0;
  const double v = row.*(c.d);
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

}  // namespace

void AppendTraceLine(const TraceRow& row, std::string& out) {
  bool first = true;
  for (const Column& c : kColumns) {
    if (!first) out += ',';
    first = false;
    AppendCell(c, row, out);
  }
  out += '\n';
}

void AppendTraceLine(const TraceRow& row, std::string& out, TraceCellCache& cache) {
  std::size_t column = 0;
  for (const Column& c : kColumns) {
    if (column != 0) out += ',';
    TraceCellCache::Cell& cell = cache.at(column++);
    const std::uint64_t bits = CellBits(c, row);
    if (!cell.valid || cell.bits != bits) {
      const std::size_t start = out.size();
      AppendCell(c, row, out);
      const std::size_t size = out.size() - start;
      cell.valid = size <= sizeof cell.text;  // longer never happens; then it is not cached
      if (cell.valid) {
        cell.bits = bits;
        cell.size = static_cast<std::uint8_t>(size);
        std::memcpy(cell.text, out.data() + start, size);
      }
    } else {
      out.append(cell.text, cell.size);
    }
  }
  out += '\n';
}

TraceWriter::~TraceWriter() {
  (void)file_.Close();
}

bool TraceWriter::Open(const std::string& path) {
  if (!file_.Open(path)) {
    error_ = path + ": cannot create trace file";
    return false;
  }
  line_ = TraceHeader();
  line_ += '\n';
  file_.Append(line_);
  return true;
}

void TraceWriter::Write(const TraceRow& row) {
  if (!file_.is_open()) return;
  line_.clear();
  AppendTraceLine(row, line_, cache_);
  file_.Append(line_);
}

bool TraceWriter::Close() {
  if (file_.is_open() && !file_.Close()) error_ = file_.error();
  if (error_.empty() && !file_.error().empty()) error_ = file_.error();
  return error_.empty();
}

std::vector<TraceRow> ReadTraceFile(const std::string& path, std::string& error) {
  std::vector<TraceRow> rows;
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return {};
  }
  std::string line;
  if (!std::getline(in, line) || line != TraceHeader()) {
    error = path + ": header differs from this build's trace format";
    return {};
  }
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    TraceRow row;
    std::size_t pos = 0;
    for (const Column& c : kColumns) {
      const std::size_t end = line.find(',', pos);
      const std::string cell = line.substr(pos, end == std::string::npos ? end : end - pos);
      const char* b = cell.data();
      const char* e = b + cell.size();
      std::from_chars_result r{};
      if (c.kind != Kind::kInt) {
        r = std::from_chars(b, e, row.*(c.d));
      } else {
        r = std::from_chars(b, e, row.*(c.i));
      }
      if (r.ec != std::errc{} || r.ptr != e) {
        error = path + ":" + std::to_string(line_no) + ": bad value in column " + c.name;
        return {};
      }
      pos = (end == std::string::npos) ? line.size() : end + 1;
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace dct::sil
