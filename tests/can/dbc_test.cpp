// docs/dct.dbc is the catalogue: regenerating it gives the committed file byte for byte, and
// every message and signal line says what the catalogue says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "dbc_writer.hpp"
#include "dct/can/bench_messages.hpp"
#include "dct/can/diagnostic_messages.hpp"
#include "dct/can/messages.hpp"
#include "markdown_tables.hpp"
#include "values_json.hpp"

namespace dct::dbc {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kCommitted = std::string(DCT_SOURCE_DIR) + "/docs/dct.dbc";

TEST(Dbc, CommittedFileEqualsTheGeneratedOne) {
  const std::string committed = ReadFile(kCommitted);
  ASSERT_FALSE(committed.empty()) << kCommitted << " is missing or empty";
  const std::string generated = GenerateDbc();
  EXPECT_TRUE(committed == generated)
      << kCommitted << " is stale: the catalogue changed. Regenerate it with\n"
      << "  cmake --build BUILD --target dct-dbc && BUILD/hal/host/dct-dbc --output docs/dct.dbc";
}

TEST(Dbc, CommittedBenchFileEqualsTheGeneratedOne) {
  const std::string path = std::string(DCT_SOURCE_DIR) + "/docs/sil-bench.dbc";
  const std::string committed = ReadFile(path);
  ASSERT_FALSE(committed.empty()) << path << " is missing or empty";
  EXPECT_TRUE(committed == GenerateBenchDbc())
      << path << " is stale: regenerate it with dct-dbc --bench --output docs/sil-bench.dbc";
}

// The vehicle DBC names the ECUs and nothing of the bench; the bench DBC only the bench.
TEST(Dbc, NodesAreTheEcusAndTheBenchStaysApart) {
  const std::string dbc = GenerateDbc();
  EXPECT_NE(dbc.find("\nBU_: TCU ECM ESP DCT_IO TESTER\n"), std::string::npos)
      << dbc.substr(0, 900);
  EXPECT_EQ(dbc.find("SIL_"), std::string::npos);
  EXPECT_EQ(dbc.find("Plant"), std::string::npos);
  const std::string bench = GenerateBenchDbc();
  EXPECT_NE(bench.find("\nBU_: SIL_PLANT SIL_TCU\n"), std::string::npos) << bench.substr(0, 900);
  for (const can::MessageSpec* m : can::kAllMessages) {
    EXPECT_EQ(bench.find(m->name), std::string::npos) << m->name;
  }
}

// The bench frames keep out of the OBD/UDS diagnostic range 0x7DF..0x7EF (ISO 15765-4) and
// collide with no vehicle frame.
TEST(Dbc, BenchFramesAreOutsideTheDiagnosticRange) {
  for (const can::MessageSpec* m : can::bench::kAllMessages) {
    EXPECT_TRUE(m->id < 0x7DF || m->id > 0x7EF) << m->name;
    EXPECT_EQ(can::FindMessage(m->id), nullptr) << m->name;
  }
}

TEST(Dbc, CanBusDocTablesEqualTheGeneratedOnes) {
  const std::string path = std::string(DCT_SOURCE_DIR) + "/docs/can-bus.md";
  const std::string doc = ReadFile(path);
  const std::size_t begin = doc.find(kMarkdownBegin);
  const std::size_t end = doc.find(kMarkdownEnd);
  ASSERT_NE(begin, std::string::npos) << path << " lacks the generated section";
  ASSERT_NE(end, std::string::npos) << path << " lacks the end of the generated section";
  const std::string section = doc.substr(begin, end + std::string(kMarkdownEnd).size() + 1 - begin);
  EXPECT_TRUE(section == GenerateMarkdownTables())
      << path << " tables are stale: replace the generated section with `dct-dbc --markdown`";
}

TEST(Dbc, CommittedValuesJsonEqualsTheGeneratedOne) {
  const std::string path = std::string(DCT_SOURCE_DIR) + "/docs/can-values.json";
  const std::string committed = ReadFile(path);
  ASSERT_FALSE(committed.empty()) << path << " is missing or empty";
  EXPECT_TRUE(committed == GenerateValuesJson())
      << path << " is stale: regenerate it with dct-dbc --values-json --output " << path;
}

// Every enumerated signal has one VAL_ line naming each raw value of its table, in the
// signal's range, each raw value and name once.
TEST(Dbc, EveryValueTableIsOneValLine) {
  const std::string dbc = GenerateDbc();
  std::size_t tables = 0;
  for (const can::MessageSpec* m : can::kAllMessages) {
    for (std::size_t i = 0; i < m->signal_count; ++i) {
      const can::SignalSpec& s = *m->signals[i];
      const std::string head = "\nVAL_ " + std::to_string(m->id) + " " + s.name + " ";
      if (s.value_count == 0) {
        EXPECT_EQ(dbc.find(head), std::string::npos) << m->name << "." << s.name;
        continue;
      }
      ++tables;
      std::string expected = head;
      for (std::size_t v = 0; v < s.value_count; ++v) {
        expected += std::to_string(s.values[v].raw) + " \"" + s.values[v].name + "\" ";
        EXPECT_LE(s.values[v].raw * s.scale + s.offset, s.maximum) << s.values[v].name;
        EXPECT_GE(s.values[v].raw * s.scale + s.offset, s.minimum) << s.values[v].name;
        for (std::size_t w = v + 1; w < s.value_count; ++w) {
          EXPECT_NE(s.values[v].raw, s.values[w].raw) << m->name << "." << s.name;
          EXPECT_STRNE(s.values[v].name, s.values[w].name) << m->name << "." << s.name;
        }
      }
      EXPECT_NE(dbc.find(expected + ";\n"), std::string::npos) << expected;
    }
  }
  EXPECT_GE(tables, 4U);  // at least phase, launch mode (x2) and diagnostic code
}

TEST(Dbc, IsDeterministic) {
  EXPECT_EQ(GenerateDbc(), GenerateDbc());
}

template <std::size_t N>
void ExpectLinesMatch(const std::string& dbc, const can::MessageSpec* const (&messages)[N]) {
  for (const can::MessageSpec* m : messages) {
    const std::string sender = can::NodeName(m->sender);
    const std::string bo = "\nBO_ " + std::to_string(m->id) + " " + m->name + ": " +
                           std::to_string(can::FrameLength(*m)) + " " + sender + "\n";
    const std::size_t at = dbc.find(bo);
    ASSERT_NE(at, std::string::npos) << "no BO_ line for " << m->name;
    const std::size_t end = dbc.find("\n\n", at + 1);
    const std::size_t body = at + bo.size();  // a message without signals has an empty block
    const std::string block = end >= body ? dbc.substr(body, end - body) : std::string();
    std::size_t lines = 0;
    for (std::size_t i = 0; i < m->signal_count; ++i) {
      const can::SignalSpec& s = *m->signals[i];
      const std::string prefix = std::string(" SG_ ") + s.name + " : ";
      const std::size_t line_at = block.find(prefix);
      ASSERT_NE(line_at, std::string::npos) << m->name << "." << s.name << " in\n" << block;
      const std::string line = block.substr(line_at, block.find('\n', line_at) - line_at);
      // " SG_ name : start|length@1+ (factor,offset) [min|max] "unit" receiver"
      int start = -1, length = -1;
      char sign = '?';
      double factor = 0, offset = 0, lo = 0, hi = 0;
      ASSERT_EQ(std::sscanf(line.c_str() + prefix.size(), "%d|%d@1%c (%lf,%lf) [%lf|%lf]", &start,
                            &length, &sign, &factor, &offset, &lo, &hi),
                7)
          << line;
      const std::size_t q1 = line.find('"');
      const std::size_t q2 = line.find('"', q1 + 1);
      ASSERT_TRUE(q1 != std::string::npos && q2 != std::string::npos) << line;
      EXPECT_EQ(start, s.start_bit) << s.name;
      EXPECT_EQ(length, s.length_bits) << s.name;
      EXPECT_EQ(sign == '-', s.is_signed) << s.name;
      EXPECT_TRUE(sign == '-' || sign == '+') << line;
      EXPECT_DOUBLE_EQ(factor, s.scale) << s.name;
      EXPECT_DOUBLE_EQ(offset, s.offset) << s.name;
      EXPECT_DOUBLE_EQ(lo, s.minimum) << s.name;
      EXPECT_DOUBLE_EQ(hi, s.maximum) << s.name;
      EXPECT_EQ(line.substr(q1 + 1, q2 - q1 - 1), s.unit) << s.name;
      EXPECT_EQ(line.substr(q2 + 2), can::NodeName(m->receiver)) << s.name;
      ++lines;
    }
    if (m->secured) {  // the SecOC authenticator's two signals follow the payload's
      EXPECT_NE(block.find(" SG_ SecOC_Freshness : 64|8@1+ (1,0) [0|255] "), std::string::npos)
          << block;
      EXPECT_NE(block.find(" SG_ SecOC_Mac : 72|24@1+ (1,0) [0|16777215] "), std::string::npos)
          << block;
      EXPECT_NE(dbc.find("BA_ \"VFrameFormat\" BO_ " + std::to_string(m->id) + " 14;"),
                std::string::npos)
          << m->name << " is a CAN FD frame";
      lines += 2;
    }
    EXPECT_EQ(block.empty()
                  ? 0U
                  : static_cast<std::size_t>(std::count(block.begin(), block.end(), '\n') + 1),
              lines)
        << m->name << ": extra SG_ lines";
    EXPECT_NE(dbc.find("BA_ \"GenMsgCycleTime\" BO_ " + std::to_string(m->id) + " " +
                       std::to_string(m->cycle_ms) + ";"),
              std::string::npos)
        << m->name;
  }
}

TEST(Dbc, EveryMessageAndSignalLineMatchesTheCatalogue) {
  ExpectLinesMatch(GenerateDbc(), can::kAllMessages);
  ExpectLinesMatch(GenerateDbc(), can::diag::kAllMessages);
  ExpectLinesMatch(GenerateBenchDbc(), can::bench::kAllMessages);
}

}  // namespace
}  // namespace dct::dbc
