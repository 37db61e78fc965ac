#include "markdown_tables.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <sstream>
#include <vector>

#include "dct/can/bench_messages.hpp"
#include "dct/can/bus.hpp"
#include "dct/can/diagnostic_messages.hpp"
#include "dct/can/messages.hpp"

namespace dct::dbc {

namespace {

using can::MessageSpec;
using can::SignalSpec;

std::string Number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  return std::string(buf, r.ptr);
}

std::string Hex(unsigned value, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, value);
  return buf;
}

std::string Percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100.0 * fraction);
  return buf;
}

template <std::size_t N>
std::vector<const MessageSpec*> ById(const MessageSpec* const (&all)[N]) {
  std::vector<const MessageSpec*> v(std::begin(all), std::end(all));
  std::sort(v.begin(), v.end(),
            [](const MessageSpec* a, const MessageSpec* b) { return a->id < b->id; });
  return v;
}

void MessageTable(std::ostringstream& out, const std::vector<const MessageSpec*>& messages) {
  out << "| id | message | dlc | frame | cycle | timeout | sender -> receiver | E2E Data ID | "
         "content |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  for (const MessageSpec* m : messages) {
    out << "| " << Hex(m->id, 3) << " | " << m->name << " | " << int{m->dlc} << " | "
        << (!m->secured          ? "classic"
            : m->wiring_stand_in ? "12 B CAN FD, SecOC (SIL; a wire on a board)"
                                 : "12 B CAN FD, SecOC")
        << " | " << (m->cycle_ms > 0 ? std::to_string(m->cycle_ms) + " ms" : std::string("event"))
        << " | " << (m->timeout_ms > 0 ? std::to_string(m->timeout_ms) + " ms" : "-") << " | "
        << can::NodeName(m->sender) << " -> " << can::NodeName(m->receiver) << " | "
        << (m->has_e2e ? Hex(m->e2e_data_id, 4) : std::string("none")) << " | " << m->comment
        << " |\n";
  }
}

void SignalTable(std::ostringstream& out, const std::vector<const MessageSpec*>& messages) {
  out << "| message | signal | start bit | bits | signed | scale | offset | min | max | unit |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MessageSpec* m : messages) {
    for (std::size_t i = 0; i < m->signal_count; ++i) {
      const SignalSpec& s = *m->signals[i];
      out << "| " << m->name << " | " << s.name << " | " << int{s.start_bit} << " | "
          << int{s.length_bits} << " | " << (s.is_signed ? "yes" : "no") << " | " << Number(s.scale)
          << " | " << Number(s.offset) << " | " << Number(s.minimum) << " | " << Number(s.maximum)
          << " | " << (s.unit[0] != '\0' ? s.unit : "-") << " |\n";
    }
  }
}

void LoadRows(std::ostringstream& out, const std::vector<const MessageSpec*>& messages) {
  for (const MessageSpec* m : messages) {
    const double frame_us = can::WorstCaseFrameTime_s(*m) * 1e6;
    out << "| " << m->name << " | " << int{can::FrameLength(*m)}
        << (m->secured ? " (FD, secured)" : "") << " | "
        << (m->secured ? can::WorstCaseFdFrameBits(can::FrameLength(*m))
                       : can::WorstCaseFrameBits(m->dlc))
        << " | " << Number(frame_us) << " | " << m->cycle_ms << " ms | "
        << Percent(can::WorstCaseLoad(*m)) << " |\n";
  }
}

void LoadTotal(std::ostringstream& out, const char* label, double load) {
  out << "| **" << label << "** | | | | | **" << Percent(load) << "** (limit "
      << Percent(can::kMaxBusLoad) << ") |\n";
}

// The vehicle's messages, their subtotal, then the bench frames and the SIL bus total.
void LoadTable(std::ostringstream& out, const std::vector<const MessageSpec*>& messages,
               const std::vector<const MessageSpec*>& bench) {
  out << "| message | bytes | worst-case bits | worst-case time (us) | cycle | share of the bus ("
      << can::kNominalBitrate_bit_s / 1000 << " kbit/s, FD data phase "
      << can::kDataBitrate_bit_s / 1000 << " kbit/s) |\n|---|---|---|---|---|---|\n";
  LoadRows(out, messages);
  LoadTotal(out, "vehicle messages", can::WorstCaseBusLoad());
  LoadRows(out, bench);
  LoadTotal(out, "SIL bus (vehicle + bench)", can::bench::WorstCaseBusLoad());
}

void ValueTable(std::ostringstream& out, const std::vector<const MessageSpec*>& messages) {
  out << "| message | signal | raw | name |\n|---|---|---|---|\n";
  for (const MessageSpec* m : messages) {
    for (std::size_t i = 0; i < m->signal_count; ++i) {
      const SignalSpec& s = *m->signals[i];
      for (std::size_t v = 0; v < s.value_count; ++v) {
        out << "| " << m->name << " | " << s.name << " | " << Hex(s.values[v].raw, 2) << " | "
            << s.values[v].name << " |\n";
      }
    }
  }
}

}  // namespace

std::string GenerateMarkdownTables() {
  const std::vector<const MessageSpec*> messages = ById(can::kAllMessages);
  const std::vector<const MessageSpec*> bench = ById(can::bench::kAllMessages);
  std::ostringstream out;
  out << kMarkdownBegin << "\n\n### Messages\n\n";
  MessageTable(out, messages);
  out << "\n### Bench frames (SIL only; docs/sil-bench.dbc)\n\n";
  MessageTable(out, bench);
  out << "\n### Diagnostic frames (ISO-TP / UDS, docs/diagnostics.md; in docs/dct.dbc)\n\n";
  MessageTable(out, ById(can::diag::kAllMessages));
  out << "\n### Signals (all Intel byte order, DBC @1; physical = raw x scale + offset)\n\n";
  std::vector<const MessageSpec*> both = messages;
  both.insert(both.end(), bench.begin(), bench.end());
  SignalTable(out, both);
  out << "\n### Value tables (DBC VAL_; docs/can-values.json)\n\n";
  ValueTable(out, messages);
  out << "\n### Worst-case bus load at " << can::kNominalBitrate_bit_s / 1000 << " kbit/s\n\n";
  LoadTable(out, messages, bench);
  out << "\n" << kMarkdownEnd << "\n";
  return out.str();
}

}  // namespace dct::dbc
