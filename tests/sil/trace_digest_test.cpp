// The behaviour digest: every standard scenario (sil/scenarios/*.toml), float and fixed-point
// firmware, run on the bench in this process over both links (direct, and the lockstep
// protocol over the in-process bus as dct-sil --inproc runs it), and the FNV-1a 64 of each
// trace.csv compared with the digest recorded in tests/sil/trace_digests.txt. A refactor never
// changes a digest. A change that alters lockstep behaviour on purpose (new plant physics, a new
// controller default) regenerates the file in the same commit and says why in the message:
//
//   DCT_TRACE_DIGESTS_WRITE=tests/sil/trace_digests.txt build/release/tests/sil/sil_digest_test
//
// (run from the repository root; the test prints the new line of every digest that differs).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "dct/sil/bench/bench.hpp"
#include "trace_digest.hpp"

namespace dct::sil {
namespace {

struct Case {
  std::string scenario;    // file stem in sil/scenarios
  std::string arithmetic;  // "float" or "fixed"
  std::string link;        // "direct" or "lockstep" (over the in-process bus)
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.scenario << ' ' << c.arithmetic;
}

std::vector<Case> StandardCases() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(DCT_SIL_SCENARIO_DIR)) {
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::vector<Case> cases;
  for (const std::string& n : names) {
    for (const char* a : {"float", "fixed"}) {
      for (const char* l : {"direct", "lockstep"}) cases.push_back({n, a, l});
    }
  }
  return cases;
}

// Runs one scenario on the bench; writes its trace.csv into out_dir. "" or what went wrong.
std::string RunOnBench(const Case& c, const std::string& out_dir) {
  std::string error;
  auto launch = LoadLaunch(std::string(DCT_SIL_SCENARIO_DIR) + "/" + c.scenario + ".toml", error);
  if (!launch) return error;
  launch->arithmetic = replay::ArithmeticFromName(c.arithmetic);
  launch->link = c.link == "direct" ? Link::kDirect : Link::kInprocLockstep;
  std::filesystem::create_directories(out_dir);
  TraceFile trace;
  if (!trace.Open(out_dir + "/trace.csv", error)) return error;
  const LaunchResult r = RunLaunch(*launch, {&trace});
  if (!r.ok) return r.error;
  return r.write_error;
}

const std::map<std::string, std::string>& Recorded() {
  static const std::map<std::string, std::string> digests = test::ReadDigests(DCT_SIL_DIGEST_FILE);
  return digests;
}

// DCT_TRACE_DIGESTS_WRITE=FILE: every digest computed in this run, written to FILE at exit.
class DigestWriter : public ::testing::Environment {
 public:
  static std::map<std::string, std::string>& Computed() {
    static std::map<std::string, std::string> computed;
    return computed;
  }
  void TearDown() override {
    const char* path = std::getenv("DCT_TRACE_DIGESTS_WRITE");
    if (path == nullptr || *path == '\0') return;
    std::ofstream out(path);
    out << "# FNV-1a 64 of trace.csv per standard scenario and arithmetic, lockstep.\n"
        << "# Written by tests/sil/sil_digest_test (see trace_digest_test.cpp).\n";
    for (const auto& [key, digest] : Computed()) out << key << ' ' << digest << '\n';
    std::printf("wrote %zu digests to %s\n", Computed().size(), path);
  }
};
const auto* const kWriter = ::testing::AddGlobalTestEnvironment(new DigestWriter);

class TraceDigest : public ::testing::TestWithParam<Case> {};

TEST_P(TraceDigest, LockstepTraceMatchesTheRecordedDigest) {
  const Case& c = GetParam();
  const std::string dir =
      testing::TempDir() + "/dct_sil_digest/" + c.scenario + "_" + c.arithmetic + "_" + c.link;
  std::filesystem::remove_all(dir);
  ASSERT_EQ(RunOnBench(c, dir), "");
  const std::string digest = test::FileDigest(dir + "/trace.csv");
  ASSERT_FALSE(digest.empty()) << dir << "/trace.csv";
  const std::string key = test::DigestKey(c.scenario, c.arithmetic);
  DigestWriter::Computed()[key] = digest;
  const auto it = Recorded().find(key);
  ASSERT_NE(it, Recorded().end()) << "no recorded digest; the new line is:\n"
                                  << key << ' ' << digest;
  EXPECT_EQ(digest, it->second) << "lockstep behaviour changed; if on purpose, the new line is:\n"
                                << key << ' ' << digest;
  std::filesystem::remove_all(dir);
}

std::string Name(const ::testing::TestParamInfo<Case>& info) {
  return info.param.scenario + "_" + info.param.arithmetic + "_" + info.param.link;
}

INSTANTIATE_TEST_SUITE_P(StandardScenarios, TraceDigest, ::testing::ValuesIn(StandardCases()),
                         Name);

// No stale lines: every recorded digest belongs to a scenario that still exists.
TEST(TraceDigests, EveryRecordedDigestHasAScenario) {
  std::map<std::string, bool> known;
  for (const Case& c : StandardCases()) known[test::DigestKey(c.scenario, c.arithmetic)] = true;
  ASSERT_FALSE(Recorded().empty()) << DCT_SIL_DIGEST_FILE << " is missing or empty";
  for (const auto& [key, digest] : Recorded()) EXPECT_TRUE(known.count(key)) << key;
}

}  // namespace
}  // namespace dct::sil
