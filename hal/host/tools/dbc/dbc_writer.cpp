#include "dbc_writer.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>
#include <vector>

#include "dct/can/bench_messages.hpp"
#include "dct/can/bus.hpp"
#include "dct/can/diagnostic_messages.hpp"
#include "dct/can/messages.hpp"

namespace dct::dbc {

namespace {

using can::MessageSpec;
using can::Node;
using can::SignalSpec;

// Shortest decimal that reads back as the same double, never in exponent form.
std::string Number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  std::string s(buf, r.ptr);
  if (s == "-0") s = "0";
  return s;
}

std::string Quoted(const std::string& text) {
  std::string s = "\"";
  for (char c : text) s += (c == '"') ? '\'' : c;
  return s + "\"";
}

template <std::size_t N>
std::vector<const MessageSpec*> ById(const MessageSpec* const (&all)[N]) {
  std::vector<const MessageSpec*> v(std::begin(all), std::end(all));
  std::sort(v.begin(), v.end(),
            [](const MessageSpec* a, const MessageSpec* b) { return a->id < b->id; });
  return v;
}

constexpr const char* kNewSymbols[] = {"NS_DESC_",     "CM_",
                                       "BA_DEF_",      "BA_",
                                       "VAL_",         "CAT_DEF_",
                                       "CAT_",         "FILTER",
                                       "BA_DEF_DEF_",  "EV_DATA_",
                                       "ENVVAR_DATA_", "SGTYPE_",
                                       "SGTYPE_VAL_",  "BA_DEF_SGTYPE_",
                                       "BA_SGTYPE_",   "SIG_TYPE_REF_",
                                       "VAL_TABLE_",   "SIG_GROUP_",
                                       "SIG_VALTYPE_", "SIGTYPE_VALTYPE_",
                                       "BO_TX_BU_",    "BA_DEF_REL_",
                                       "BA_REL_",      "BA_DEF_DEF_REL_",
                                       "BU_SG_REL_",   "BU_EV_REL_",
                                       "BU_BO_REL_",   "SG_MUL_VAL_"};

// Every node that sends or receives one of the messages, in the enum's order.
std::vector<Node> Nodes(const std::vector<const MessageSpec*>& messages) {
  std::vector<Node> nodes;
  for (const MessageSpec* m : messages) {
    for (Node n : {m->sender, m->receiver}) {
      if (std::find(nodes.begin(), nodes.end(), n) == nodes.end()) nodes.push_back(n);
    }
  }
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}

const char* NodeComment(Node n) {
  switch (n) {
    case Node::kTcu:
      return "Transmission control unit (the firmware; in SIL: dct-tcu)";
    case Node::kEcm:
      return "Engine control module (in SIL: played by dct-plant)";
    case Node::kEsp:
      return "Brake and stability control: wheel speed, brake switch (in SIL: dct-plant)";
    case Node::kDctIo:
      return "The transmission's sensors and solenoid driver, the SIL's I/O stand-in (dct-plant)";
    case Node::kSilPlant:
      return "SIL bench only: the plant process (dct-plant) closing a lockstep tick";
    case Node::kSilTcu:
      return "SIL bench only: the TCU process (dct-tcu) acknowledging a tick";
    case Node::kTester:
      return "A diagnostic tester (scan tool) speaking UDS over ISO-TP (docs/diagnostics.md)";
  }
  return "";
}

void WriteHeader(std::ostringstream& out, const std::vector<Node>& nodes) {
  out << "VERSION \"\"\n\n\nNS_ :\n";
  for (const char* s : kNewSymbols) out << "\t" << s << "\n";
  out << "\nBS_:\n\nBU_:";
  for (Node n : nodes) out << " " << can::NodeName(n);
  out << "\n\n\n";
}

// The SecOC authenticator of a secured message (docs/secoc.md): the 8 low bits of the
// freshness value and the first 24 bits of the AES-128-CMAC, as they stand in the frame (the
// MAC's bytes are big-endian, so the Intel raw value is them reversed: an opaque value).
constexpr SignalSpec kSecOcFreshness{
    "SecOC_Freshness", can::kSecuredFreshnessBit, 8, false, 1, 0, 0, 255, ""};
constexpr SignalSpec kSecOcMac{"SecOC_Mac", can::kSecuredMacBit, 24, false, 1, 0, 0, 16777215, ""};

void WriteSignal(std::ostringstream& out, const MessageSpec& m, const SignalSpec& s) {
  out << " SG_ " << s.name << " : " << int{s.start_bit} << "|" << int{s.length_bits} << "@1"
      << (s.is_signed ? "-" : "+") << " (" << Number(s.scale) << "," << Number(s.offset) << ") ["
      << Number(s.minimum) << "|" << Number(s.maximum) << "] " << Quoted(s.unit) << " "
      << can::NodeName(m.receiver) << "\n";
}

std::string SignalComment(const MessageSpec& m, const SignalSpec& s) {
  char id[8];
  std::snprintf(id, sizeof id, "0x%04X", static_cast<unsigned>(m.e2e_data_id));
  if (m.has_e2e && s.start_bit == can::kE2eCrcStartBit && std::string(s.name) == "CRC") {
    return std::string("AUTOSAR E2E profile 01 CRC-8 (poly 0x1D) over Data ID ") + id +
           " (low byte, high byte) and payload bytes 1.." + std::to_string(m.dlc - 1);
  }
  if (m.has_e2e && std::string(s.name) == "Counter") {
    return "AUTOSAR E2E profile 01 alive counter, 0..14, +1 per transmission";
  }
  if (&s == &kSecOcFreshness) {
    return "SecOC: low 8 bits of the sender's 32-bit freshness counter (docs/secoc.md)";
  }
  if (&s == &kSecOcMac) {
    return std::string("SecOC: first 24 bits of AES-128-CMAC (sender's key) over Data ID ") + id +
           " (big-endian), payload bytes 0..7 and the 32-bit freshness value; bytes 9..11 "
           "hold the MAC big-endian";
  }
  return "";
}

void WriteComments(std::ostringstream& out, const std::vector<const MessageSpec*>& messages,
                   const std::vector<Node>& nodes, const char* what) {
  const bool fd = std::any_of(messages.begin(), messages.end(),
                              [](const MessageSpec* m) { return m->secured; });
  out << "CM_ \"" << what << ": " << (fd ? "CAN FD" : "classic CAN") << ", 11-bit ids, "
      << can::kNominalBitrate_bit_s / 1000 << " kbit/s";
  if (fd) {
    out << " (data phase " << can::kDataBitrate_bit_s / 1000
        << " kbit/s; the SecOC-secured messages are 12-byte CAN FD frames)";
  }
  out << ". Generated from hal/catalogue by dct-dbc; do not edit, regenerate.\";\n";
  for (Node n : nodes) {
    out << "CM_ BU_ " << can::NodeName(n) << " " << Quoted(NodeComment(n)) << ";\n";
  }
  for (const MessageSpec* m : messages) {
    std::string text = m->comment;
    text += m->cycle_ms > 0 ? ". Cycle " + std::to_string(m->cycle_ms) + " ms" : ". Event-driven";
    if (m->timeout_ms > 0) text += ", receiver timeout " + std::to_string(m->timeout_ms) + " ms";
    if (m->has_e2e) text += ", E2E profile 01";
    if (m->secured) text += ", SecOC (24-bit CMAC, 8-bit freshness; CAN FD)";
    if (m->wiring_stand_in) {
      text += "; a wiring stand-in: a wire on a board, secured by the SIL's boundary";
    }
    out << "CM_ BO_ " << m->id << " " << Quoted(text) << ";\n";
    std::vector<const SignalSpec*> signals(m->signals, m->signals + m->signal_count);
    if (m->secured) signals.insert(signals.end(), {&kSecOcFreshness, &kSecOcMac});
    for (const SignalSpec* sig : signals) {
      const std::string c = SignalComment(*m, *sig);
      if (!c.empty()) out << "CM_ SG_ " << m->id << " " << sig->name << " " << Quoted(c) << ";\n";
    }
  }
}

void WriteAttributes(std::ostringstream& out, const std::vector<const MessageSpec*>& messages) {
  const bool fd = std::any_of(messages.begin(), messages.end(),
                              [](const MessageSpec* m) { return m->secured; });
  const char* bus_type = fd ? "CAN FD" : "CAN";
  out << "BA_DEF_  \"BusType\" STRING ;\n";
  out << "BA_DEF_  \"Baudrate\" INT 0 1000000;\n";
  out << "BA_DEF_ BO_  \"GenMsgCycleTime\" INT 0 65535;\n";
  out << "BA_DEF_ BO_  \"DctTimeoutMs\" INT 0 65535;\n";
  out << "BA_DEF_ BO_  \"DctE2eDataId\" INT 0 65535;\n";
  if (fd) {  // Vector's frame-format attribute, as canmatrix reads and writes it
    out << "BA_DEF_ BO_  \"VFrameFormat\" ENUM  \"StandardCAN\",\"ExtendedCAN\",\"reserved\","
           "\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\","
           "\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"StandardCAN_FD\","
           "\"ExtendedCAN_FD\";\n";
  }
  out << "BA_DEF_DEF_  \"BusType\" \"CAN\";\n";
  out << "BA_DEF_DEF_  \"Baudrate\" 1000000;\n";
  out << "BA_DEF_DEF_  \"GenMsgCycleTime\" 0;\n";
  out << "BA_DEF_DEF_  \"DctTimeoutMs\" 0;\n";
  out << "BA_DEF_DEF_  \"DctE2eDataId\" 0;\n";
  if (fd) out << "BA_DEF_DEF_  \"VFrameFormat\" \"StandardCAN\";\n";
  out << "BA_ \"BusType\" \"" << bus_type << "\";\n";
  out << "BA_ \"Baudrate\" " << can::kNominalBitrate_bit_s << ";\n";
  for (const MessageSpec* m : messages) {
    out << "BA_ \"GenMsgCycleTime\" BO_ " << m->id << " " << m->cycle_ms << ";\n";
    out << "BA_ \"DctTimeoutMs\" BO_ " << m->id << " " << m->timeout_ms << ";\n";
    if (m->has_e2e) out << "BA_ \"DctE2eDataId\" BO_ " << m->id << " " << m->e2e_data_id << ";\n";
    if (fd) {
      constexpr int kStandardCan = 0, kStandardCanFd = 14;  // the enum's indices above
      out << "BA_ \"VFrameFormat\" BO_ " << m->id << " "
          << (m->secured ? kStandardCanFd : kStandardCan) << ";\n";
    }
  }
}

// VAL_ <id> <signal> <raw> "<name>" ... ; for every signal with a value table.
void WriteValueTables(std::ostringstream& out, const std::vector<const MessageSpec*>& messages) {
  for (const MessageSpec* m : messages) {
    for (std::size_t i = 0; i < m->signal_count; ++i) {
      const SignalSpec& s = *m->signals[i];
      if (s.value_count == 0) continue;
      out << "VAL_ " << m->id << " " << s.name;
      for (std::size_t v = 0; v < s.value_count; ++v) {
        out << " " << s.values[v].raw << " " << Quoted(s.values[v].name);
      }
      out << " ;\n";
    }
  }
}

std::string Generate(const std::vector<const MessageSpec*>& messages, const char* what) {
  std::ostringstream out;
  const std::vector<Node> nodes = Nodes(messages);
  WriteHeader(out, nodes);
  for (const MessageSpec* m : messages) {
    out << "BO_ " << m->id << " " << m->name << ": " << int{can::FrameLength(*m)} << " "
        << can::NodeName(m->sender) << "\n";
    for (std::size_t i = 0; i < m->signal_count; ++i) WriteSignal(out, *m, *m->signals[i]);
    if (m->secured) {
      WriteSignal(out, *m, kSecOcFreshness);
      WriteSignal(out, *m, kSecOcMac);
    }
    out << "\n";
  }
  out << "\n";
  WriteComments(out, messages, nodes, what);
  WriteAttributes(out, messages);
  WriteValueTables(out, messages);
  return out.str();
}

}  // namespace

std::string GenerateDbc() {
  std::vector<const MessageSpec*> messages = ById(can::kAllMessages);
  const std::vector<const MessageSpec*> diag = ById(can::diag::kAllMessages);
  messages.insert(messages.end(), diag.begin(), diag.end());  // 0x7DF.. above every cyclic id
  return Generate(messages, "DCT launch-control TCU vehicle bus");
}

std::string GenerateBenchDbc() {
  return Generate(ById(can::bench::kAllMessages),
                  "DCT SIL bench frames (lockstep), on the SIL bus beside docs/dct.dbc");
}

}  // namespace dct::dbc
