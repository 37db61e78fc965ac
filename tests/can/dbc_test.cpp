// docs/dct.dbc is the catalogue: regenerating it gives the committed file byte for byte, and
// every message and signal line says what the catalogue says.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "catalogue/messages.hpp"
#include "dbc_writer.hpp"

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

TEST(Dbc, IsDeterministic) { EXPECT_EQ(GenerateDbc(), GenerateDbc()); }

double Num(const std::string& s) { return std::stod(s); }

TEST(Dbc, EveryMessageAndSignalLineMatchesTheCatalogue) {
  const std::string dbc = GenerateDbc();
  for (const can::MessageSpec* m : can::kAllMessages) {
    const std::string sender = m->sender == can::Node::kTcu ? "TCU" : "Plant";
    const std::string bo = "\nBO_ " + std::to_string(m->id) + " " + m->name + ": " +
                           std::to_string(m->dlc) + " " + sender + "\n";
    const std::size_t at = dbc.find(bo);
    ASSERT_NE(at, std::string::npos) << "no BO_ line for " << m->name;
    const std::size_t end = dbc.find("\n\n", at + 1);
    const std::string block = dbc.substr(at + bo.size(), end - at - bo.size());
    std::size_t lines = 0;
    for (std::size_t i = 0; i < m->signal_count; ++i) {
      const can::SignalSpec& s = *m->signals[i];
      const std::regex re(std::string(" SG_ ") + s.name +
                          R"re( : (\d+)\|(\d+)@1([+-]) \(([-0-9.]+),([-0-9.]+)\) \[([-0-9.]+)\|([-0-9.]+)\] "([^"]*)" (\w+))re");
      std::smatch g;
      ASSERT_TRUE(std::regex_search(block, g, re)) << m->name << "." << s.name << " in\n" << block;
      EXPECT_EQ(std::stoi(g[1]), s.start_bit) << s.name;
      EXPECT_EQ(std::stoi(g[2]), s.length_bits) << s.name;
      EXPECT_EQ(g[3] == "-", s.is_signed) << s.name;
      EXPECT_DOUBLE_EQ(Num(g[4]), s.scale) << s.name;
      EXPECT_DOUBLE_EQ(Num(g[5]), s.offset) << s.name;
      EXPECT_DOUBLE_EQ(Num(g[6]), s.minimum) << s.name;
      EXPECT_DOUBLE_EQ(Num(g[7]), s.maximum) << s.name;
      EXPECT_EQ(g[8], s.unit) << s.name;
      EXPECT_EQ(g[9], m->sender == can::Node::kTcu ? "Plant" : "TCU") << s.name;
      ++lines;
    }
    EXPECT_EQ(static_cast<std::size_t>(std::count(block.begin(), block.end(), '\n') + 1), lines)
        << m->name << ": extra SG_ lines";
    EXPECT_NE(dbc.find("BA_ \"GenMsgCycleTime\" BO_ " + std::to_string(m->id) + " " +
                       std::to_string(m->cycle_ms) + ";"),
              std::string::npos)
        << m->name;
  }
}

}  // namespace
}  // namespace dct::dbc
