// docs/dct.dbc in Debian's canmatrix: `canconvert` turns it into other formats without error,
// and canmatrix reads back every message and signal, from the DBC and from the converted
// .sym, with the catalogue's start bit, length, factor, offset, range, unit and cycle; and a
// candump log read with python-can decodes, through the DBC, to the physical values the
// catalogue's codec gives (offsets and signed signals included).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "dct/can/bench_messages.hpp"
#include "dct/can/diagnostic_messages.hpp"
#include "dct/can/messages.hpp"
#include "dct/can/signal_codec.hpp"
#include "dct/can/signal_physical.hpp"
#include "dct/hal_host/candump_log.hpp"
#include "support/child_process.hpp"

namespace dct::can {
namespace {

using std::chrono::milliseconds;

const std::string kDbc = std::string(DCT_SOURCE_DIR) + "/docs/dct.dbc";
constexpr milliseconds kToolTimeout{60000};

bool HaveCanmatrix(std::string& why) {
  std::string out;
  if (access("/usr/bin/canconvert", X_OK) != 0) {
    why = "/usr/bin/canconvert missing (tools/install-deps sil installs canmatrix-utils)";
    return false;
  }
  if (test::RunProcess({"/usr/bin/python3", "-c", "import canmatrix.formats"}, out, kToolTimeout) !=
      0) {
    why = "python3-canmatrix missing: " + out;
    return false;
  }
  return true;
}

// One line per frame "F id name dlc cycle fd" and per signal
// "S id name start length factor offset min max signed little unit".
const char* kDumpScript = R"(
import sys, canmatrix.formats
db = canmatrix.formats.loadp_flat(sys.argv[1])
for f in db.frames:
    print("F", f.arbitration_id.id, f.name, f.size, f.cycle_time, int(f.is_fd))
    for s in f.signals:
        print("S", f.arbitration_id.id, s.name, s.get_startbit(bit_numbering=1, start_little=True),
              s.size, s.factor, s.offset, s.min, s.max, int(s.is_signed), int(s.is_little_endian),
              s.unit or "-")
        for raw, name in sorted(s.values.items(), key=lambda kv: int(kv[0])):
            print("V", f.arbitration_id.id, s.name, int(raw), name)
)";

// check_fd: the CAN FD flag of the secured messages survives (the DBC's VFrameFormat;
// canmatrix's .sym writer does not write it, so a converted .sym reads every frame as classic).
template <std::size_t N>
void CheckDump(const std::string& dump, const std::string& source, bool has_cycle,
               const MessageSpec* const (&messages)[N], bool check_fd = true) {
  std::map<std::string, std::string> lines;  // key "F id" / "S id name" -> rest
  std::istringstream in(dump);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string kind, id, name;
    w >> kind >> id >> name;
    if (kind == "F") lines["F " + id] = line;
    if (kind == "S") lines["S " + id + " " + name] = line;
    if (kind == "V") lines["V " + id + " " + name] += line.substr(line.find(name) + name.size());
  }
  for (const MessageSpec* m : messages) {
    const std::string id = std::to_string(m->id);
    ASSERT_EQ(lines.count("F " + id), 1U) << source << " lacks " << m->name << "\n" << dump;
    std::istringstream f(lines["F " + id]);
    std::string kind, fid, name;
    int size = 0;
    double cycle = 0;
    int fd = -1;
    f >> kind >> fid >> name >> size >> cycle >> fd;
    EXPECT_EQ(name, m->name) << source;
    EXPECT_EQ(size, can::FrameLength(*m)) << source << " " << m->name;
    if (check_fd) {
      EXPECT_EQ(fd, m->secured ? 1 : 0) << source << " " << m->name << ": CAN FD iff secured";
    }
    if (has_cycle) {
      EXPECT_EQ(cycle, m->cycle_ms) << source << " " << m->name;
    }
    for (std::size_t i = 0; i < m->signal_count; ++i) {
      const SignalSpec& s = *m->signals[i];
      const std::string key = "S " + id + " " + s.name;
      ASSERT_EQ(lines.count(key), 1U) << source << " lacks " << m->name << "." << s.name;
      std::istringstream sl(lines[key]);
      std::string k, sid, sname, unit;
      int start = -1, length = -1, is_signed = -1, little = -1;
      double factor = 0, offset = 0, lo = 0, hi = 0;
      sl >> k >> sid >> sname >> start >> length >> factor >> offset >> lo >> hi >> is_signed >>
          little >> unit;
      const std::string where = source + " " + m->name + "." + s.name;
      EXPECT_EQ(start, s.start_bit) << where;
      EXPECT_EQ(length, s.length_bits) << where;
      EXPECT_DOUBLE_EQ(factor, s.scale) << where;
      EXPECT_DOUBLE_EQ(offset, s.offset) << where;
      EXPECT_NEAR(lo, s.minimum, 1e-9 * (1 + std::fabs(s.minimum))) << where;
      EXPECT_NEAR(hi, s.maximum, 1e-9 * (1 + std::fabs(s.maximum))) << where;
      EXPECT_EQ(is_signed, s.is_signed ? 1 : 0) << where;
      EXPECT_EQ(little, 1) << where;
      EXPECT_EQ(unit, s.unit[0] == '\0' ? "-" : s.unit) << where;
      // The catalogue's value table as " raw NAME" pairs, raw ascending (as the dump sorts
      // them; a table's order in the catalogue and the DBC carries no meaning).
      std::vector<ValueName> sorted(s.values, s.values + s.value_count);
      std::sort(sorted.begin(), sorted.end(),
                [](const ValueName& a, const ValueName& b) { return a.raw < b.raw; });
      std::string values;
      for (const ValueName& v : sorted) {
        values.append(" ").append(std::to_string(v.raw)).append(" ");
        values.append(v.name);
      }
      EXPECT_EQ(lines["V " + id + " " + s.name], values) << where << " value table";
    }
  }
}

class Canmatrix : public testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!HaveCanmatrix(why)) GTEST_SKIP() << why;
  }
};

TEST_F(Canmatrix, ReadsEveryMessageAndSignalOfTheDbc) {
  std::string dump;
  ASSERT_EQ(test::RunProcess({"/usr/bin/python3", "-c", kDumpScript, kDbc}, dump, kToolTimeout), 0)
      << dump;
  CheckDump(dump, "dct.dbc", true, kAllMessages);
  CheckDump(dump, "dct.dbc", true, diag::kAllMessages);
}

// One line "P index id signal physical" per decoded signal of every frame of a candump log.
const char* kDecodeScript = R"(
import sys, can, canmatrix.formats
db = canmatrix.formats.loadp_flat(sys.argv[1])
for i, m in enumerate(can.CanutilsLogReader(sys.argv[2])):
    f = db.frame_by_id(canmatrix.ArbitrationId(m.arbitration_id))
    for name, s in f.decode(bytes(m.data)).items():
        print("P", i, m.arbitration_id, name, repr(float(s.phys_value)))
)";

// Every catalogue message three times, every signal at its raw minimum, maximum and middle,
// written as candump writes it (FD for the secured ones) and decoded by python-can and
// canmatrix from docs/dct.dbc: each signal's physical value is the codec's, so a tool user
// reads e.g. TCU_MU_SLOPE's negative slopes (offset -0.01024) as the firmware sends them.
TEST_F(Canmatrix, PythonCanDecodesACandumpLogToTheCodecsPhysicalValues) {
  std::string out;
  if (test::RunProcess({"/usr/bin/python3", "-c", "import can"}, out, kToolTimeout) != 0) {
    GTEST_SKIP() << "python3-can missing: " << out;
  }
  const std::string log =
      testing::TempDir() + "/dct_canmatrix_decode_" + std::to_string(getpid()) + ".log";
  std::map<std::string, double> expected;  // "index signal" -> physical value
  {
    std::ofstream file(log);
    ASSERT_TRUE(file) << log;
    int index = 0;
    for (const MessageSpec* m : kAllMessages) {
      for (int pattern = 0; pattern < 3; ++pattern, ++index) {
        hal::CanFrame f{};
        f.id = m->id;
        f.fd = m->secured;
        f.dlc = FrameLength(*m);
        for (std::size_t i = 0; i < m->signal_count; ++i) {
          const SignalSpec& s = *m->signals[i];
          const std::int64_t lo = RawMinimum(s);
          const std::int64_t hi = RawMaximum(s);
          const std::int64_t raw = pattern == 0 ? lo : pattern == 1 ? hi : lo + (hi - lo) / 2;
          InsertRaw(f.data, s, static_cast<std::uint32_t>(raw));
          expected[std::to_string(index) + " " + s.name] =
              ToPhysical<double>(ExtractRawSigned(f.data, s), s);
        }
        file << hal_host::FormatCandumpLine(1000000ULL + 1000ULL * static_cast<unsigned>(index),
                                            "vcan0", f)
             << "\n";
      }
    }
  }
  ASSERT_EQ(
      test::RunProcess({"/usr/bin/python3", "-c", kDecodeScript, kDbc, log}, out, kToolTimeout), 0)
      << out;
  std::remove(log.c_str());
  std::istringstream in(out);
  std::string line;
  std::size_t matched = 0;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string kind, index, id, name;
    double physical = 0;
    if (!(w >> kind >> index >> id >> name >> physical) || kind != "P") continue;
    const auto it = expected.find(index + " " + name);
    if (it == expected.end()) continue;  // a signal only the DBC has (SecOC freshness, MAC)
    ++matched;
    EXPECT_NEAR(physical, it->second, 1e-9 * (1 + std::fabs(it->second)))
        << "frame " << index << " (id " << id << ") " << name;
  }
  EXPECT_EQ(matched, expected.size()) << out;
}

TEST_F(Canmatrix, ReadsEveryFrameOfTheBenchDbc) {
  const std::string bench = std::string(DCT_SOURCE_DIR) + "/docs/sil-bench.dbc";
  std::string dump;
  ASSERT_EQ(test::RunProcess({"/usr/bin/python3", "-c", kDumpScript, bench}, dump, kToolTimeout), 0)
      << dump;
  CheckDump(dump, "sil-bench.dbc", true, bench::kAllMessages);
}

TEST_F(Canmatrix, CanconvertToJsonAndSymSucceedsAndSymReadsBackTheSame) {
  const std::string dir = testing::TempDir() + "/dct_canmatrix_" + std::to_string(getpid());
  ASSERT_EQ(system(("mkdir -p '" + dir + "'").c_str()), 0);
  for (const std::string ext : {"json", "sym"}) {
    const std::string out_file = dir + "/dct." + ext;
    std::string log;
    const int rc = test::RunProcess({"/usr/bin/canconvert", kDbc, out_file}, log, kToolTimeout);
    ASSERT_EQ(rc, 0) << "canconvert " << kDbc << " " << out_file << ":\n" << log;
    // The cyclic messages and the diagnostic frames (dct/can/diagnostic_messages.hpp).
    EXPECT_NE(log.find(std::to_string(kMessageCount + diag::kMessageCount) + " Frames found"),
              std::string::npos)
        << log;
    EXPECT_EQ(access(out_file.c_str(), R_OK), 0) << out_file;
  }
  std::string dump;
  ASSERT_EQ(test::RunProcess({"/usr/bin/python3", "-c", kDumpScript, dir + "/dct.sym"}, dump,
                             kToolTimeout),
            0)
      << dump;
  CheckDump(dump, "dct.sym (converted)", true, kAllMessages, false);
  (void)system(("rm -rf '" + dir + "'").c_str());
}

}  // namespace
}  // namespace dct::can
