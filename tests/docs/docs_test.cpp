// The docs say what is true (label docs): README.md and docs/*.md are read at test time, so the
// checks follow whatever the docs say now, not a frozen list.
//  - no file of the repository cites a file outside it (the shared notes, a machine path);
//  - every repository path named in code (`...` or a fenced block) exists, in the source tree
//    or, for build/<preset>/..., in this build tree;
//  - every project program named in a command exists, and its --help lists every --flag the
//    command uses; every other command a fenced shell block starts with is installed;
//  - every ctest command names its build (--preset or --test-dir: from the source root a bare
//    `ctest -L x` finds no tests);
//  - fenced blocks marked <!-- docs-test: run --> run and exit 0 (in a private network
//    namespace, from a scratch copy of the tree whose build/release is this build).
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kSource = DCT_SOURCE_DIR;
const fs::path kBuild = DCT_BUILD_DIR;

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Doc {
  std::string name;                      // e.g. docs/sil.md
  std::vector<std::string> spans;        // inline `code`
  std::vector<std::string> block_lines;  // lines of fenced and indented blocks
  std::vector<std::string> shell_lines;  // lines of ```sh / ```bash blocks
  std::vector<std::string> run_blocks;   // fenced blocks marked <!-- docs-test: run -->
};

Doc Parse(const fs::path& path) {
  Doc d;
  d.name = fs::relative(path, kSource).string();
  std::istringstream in(ReadFile(path));
  std::string line, block;
  bool in_block = false, run_next = false, run_this = false, shell = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      if (in_block && run_this) d.run_blocks.push_back(block);
      in_block = !in_block;
      run_this = in_block && run_next;
      shell = in_block && (line == "```sh" || line == "```bash" || line == "```shell");
      run_next = false;
      block.clear();
      continue;
    }
    if (in_block) {
      d.block_lines.push_back(line);
      if (shell) d.shell_lines.push_back(line);
      block += line + "\n";
      continue;
    }
    if (line.find("<!-- docs-test: run -->") != std::string::npos) run_next = true;
    // Indented (4 spaces) blocks are code too.
    if (line.rfind("    ", 0) == 0 && line.find_first_not_of(' ') != std::string::npos) {
      d.block_lines.push_back(line.substr(4));
    }
  }
  // Inline spans over the whole text outside fences (may wrap a line).
  std::string text;
  {
    std::istringstream again(ReadFile(path));
    bool fence = false;
    while (std::getline(again, line)) {
      if (line.rfind("```", 0) == 0) {
        fence = !fence;
        continue;
      }
      if (!fence) text += line + "\n";
    }
  }
  static const std::regex span("`([^`]+)`");
  for (std::sregex_iterator it(text.begin(), text.end(), span), end; it != end; ++it) {
    std::string s = (*it)[1];
    std::replace(s.begin(), s.end(), '\n', ' ');
    d.spans.push_back(s);
  }
  return d;
}

std::vector<Doc> Docs() {
  std::vector<Doc> docs{Parse(kSource / "README.md")};
  std::vector<fs::path> pages;
  for (const auto& e : fs::directory_iterator(kSource / "docs")) {
    if (e.path().extension() == ".md") pages.push_back(e.path());
  }
  std::sort(pages.begin(), pages.end());
  for (const auto& p : pages) docs.push_back(Parse(p));
  return docs;
}

std::vector<std::string> Code(const Doc& d) {
  std::vector<std::string> all = d.spans;
  all.insert(all.end(), d.block_lines.begin(), d.block_lines.end());
  return all;
}

// "a_{1,2}_b" -> a_1_b, a_2_b (nested braces are not used in the docs).
std::vector<std::string> ExpandBraces(const std::string& s) {
  const auto open = s.find('{');
  const auto close = s.find('}', open == std::string::npos ? 0 : open);
  if (open == std::string::npos || close == std::string::npos) return {s};
  std::vector<std::string> out;
  std::stringstream alts(s.substr(open + 1, close - open - 1));
  std::string alt;
  while (std::getline(alts, alt, ',')) {
    for (auto& rest : ExpandBraces(s.substr(close + 1))) {
      out.push_back(s.substr(0, open) + alt + rest);
    }
  }
  return out;
}

// build/release/X and build/asan/X are X in this build tree (whichever host preset it is);
// build/arm-m4f/X and build/arm-m3/X are X in the cross builds this host build makes
// (mcu-cortex-m4f/, mcu-cortex-m3/: same presets, same layout).
fs::path Resolve(const std::string& path) {
  if (path.rfind("build/", 0) != 0) return kSource / path;
  const auto slash = path.find('/', 6);
  const std::string preset = path.substr(6, slash == std::string::npos ? slash : slash - 6);
  const std::string rest = slash == std::string::npos ? "" : path.substr(slash + 1);
  if (preset == "arm-m4f") return kBuild / "mcu-cortex-m4f" / rest;
  if (preset == "arm-m3") return kBuild / "mcu-cortex-m3" / rest;
  return kBuild / rest;
}

bool Exists(const std::string& path) {
  const fs::path p = Resolve(path);
  if (path.find('*') == std::string::npos) return fs::exists(p);
  // A glob in the last component.
  const std::string stem = p.filename().string();
  const std::regex glob(std::regex_replace(stem, std::regex(R"(\*)"), ".*"));
  if (!fs::is_directory(p.parent_path())) return false;
  for (const auto& e : fs::directory_iterator(p.parent_path())) {
    if (std::regex_match(e.path().filename().string(), glob)) return true;
  }
  return false;
}

// build/fuzz/ is the fuzz preset's tree (clang, libFuzzer; docs/fuzzing.md): a gcc build has
// none of it, so its paths and programs are not checked here.
const std::string kFuzzBuild = "build/fuzz/";

const std::regex kPathToken(
    R"((?:^|[\s(=:'"])((?:\.ci|cmake|docs|firmware|hal|plant|sil|tests|tools|build)/[A-Za-z0-9_.{},*/+-]*))");

std::vector<std::string> PathsIn(const std::string& code) {
  std::vector<std::string> out;
  for (std::sregex_iterator it(code.begin(), code.end(), kPathToken), end; it != end; ++it) {
    std::string p = (*it)[1];
    while (!p.empty() && (p.back() == '.' || p.back() == ',' || p.back() == ':')) p.pop_back();
    // Placeholders (<x>, NAME, ...) and output folders of a run are not repository paths.
    const std::string after = code.substr(static_cast<std::size_t>(it->position(1)) + p.size());
    if (!after.empty() && (after[0] == '<' || std::isupper(static_cast<unsigned char>(after[0])))) {
      continue;
    }
    if (p == "build/" || p.find("...") != std::string::npos) continue;
    if (p.rfind(kFuzzBuild, 0) == 0) continue;  // the fuzz preset's own tree (clang)
    if (p.rfind("build/", 0) == 0 && std::count(p.begin(), p.end(), '/') < 2) continue;
    out.push_back(p);
  }
  return out;
}

TEST(Docs, NoFileCitesAFileOutsideTheRepository) {
  // Split so that this file does not match itself.
  const std::vector<std::string> banned = {
      std::string("PLATFORM") + ".md", std::string("STYLE") + ".md",
      std::string("REFERENCE") + ".md", std::string("/wo") + "rk/", std::string("../sh") + "ared"};
  std::size_t scanned = 0;
  for (auto it = fs::recursive_directory_iterator(kSource);
       it != fs::recursive_directory_iterator(); ++it) {
    const std::string top = fs::relative(it->path(), kSource).begin()->string();
    if (it->is_directory() && (top == "build" || top == ".git" || top == "results" ||
                               top == ".cache" || it->path().filename() == "__pycache__")) {
      it.disable_recursion_pending();
      continue;
    }
    if (top == ".git" || !it->is_regular_file() || it->file_size() > 2'000'000) continue;
    const std::string text = ReadFile(it->path());
    if (text.find('\0') != std::string::npos) continue;  // binary
    ++scanned;
    for (const auto& b : banned) {
      const auto at = text.find(b);
      EXPECT_EQ(at, std::string::npos)
          << fs::relative(it->path(), kSource).string() << " cites '" << b
          << "', a file outside the repository: copy the fact with its original public source";
    }
  }
  EXPECT_GT(scanned, 100U);
}

TEST(Docs, EveryPathNamedInCodeExists) {
  std::size_t checked = 0;
  for (const Doc& d : Docs()) {
    for (const auto& code : Code(d)) {
      for (const auto& p : PathsIn(code)) {
        for (const auto& one : ExpandBraces(p)) {
          ++checked;
          EXPECT_TRUE(Exists(one))
              << d.name << " names " << one << " (in `" << code << "`), which does not exist";
        }
      }
    }
  }
  EXPECT_GT(checked, 50U);
}

// --- programs and flags --------------------------------------------------------------------

struct Outcome {
  int code = -1;
  std::string output;
};

Outcome Capture(const std::string& command) {
  Outcome r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// The executable a command word names: a repository script, a built program (by path or by
// its bare name), or empty when it is not the project's.
fs::path ProjectProgram(const std::string& word) {
  static std::map<std::string, fs::path> built;
  if (built.empty()) {
    for (auto it = fs::recursive_directory_iterator(kBuild);
         it != fs::recursive_directory_iterator(); ++it) {
      const std::string name = it->path().filename().string();
      if (it->is_directory() && (name == "CMakeFiles" || name.rfind("mcu-", 0) == 0 ||
                                 name == "test-out" || name == "Testing")) {
        it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file() && access(it->path().c_str(), X_OK) == 0 &&
          it->path().extension().empty()) {
        built.emplace(name, it->path());
      }
    }
  }
  if (word.rfind("build/", 0) == 0)
    return word.find('/', 6) == std::string::npos ? fs::path() : Resolve(word);
  if (word.find('/') != std::string::npos) {
    const fs::path p = kSource / word;
    return fs::is_regular_file(p) && access(p.c_str(), X_OK) == 0 ? p : fs::path();
  }
  const auto it = built.find(word);
  return it == built.end() || word.rfind("dct", 0) != 0 ? fs::path() : it->second;
}

std::vector<std::string> Words(const std::string& command) {
  std::istringstream in(command);
  std::vector<std::string> w;
  std::string s;
  while (in >> s) w.push_back(s);
  return w;
}

// Splits a line into simple commands at | ; && || & and strips env assignments and sudo.
std::vector<std::vector<std::string>> Commands(std::string line) {
  line = line.substr(0, line.find(" # "));
  if (line.rfind("#", 0) == 0) line = line.substr(1);
  for (const char* sep : {"&&", "||", "|", ";", "&", "$(", "(", ")", "'"}) {
    for (auto at = line.find(sep); at != std::string::npos; at = line.find(sep, at + 1)) {
      line.replace(at, std::string(sep).size(), std::string(std::string(sep).size(), '\n'));
    }
  }
  std::vector<std::vector<std::string>> out;
  std::istringstream in(line);
  std::string part;
  while (std::getline(in, part)) {
    auto w = Words(part);
    while (!w.empty() && (w[0] == "sudo" || w[0] == "nice" || w[0] == "time" ||
                          w[0].find('=') != std::string::npos)) {
      w.erase(w.begin());
    }
    if (!w.empty()) out.push_back(w);
  }
  return out;
}

bool HandlesHelp(const fs::path& program) {
  // Built programs (CLI11) all do; a script must say so, else --help might run it for real.
  if (program.string().rfind(kBuild.string(), 0) == 0) return true;
  const std::string text = ReadFile(program);
  return text.find("--help)") != std::string::npos || text.find("--help) ") != std::string::npos;
}

TEST(Docs, EveryProgramExistsAndItsHelpListsTheFlagsTheDocsUse) {
  std::map<fs::path, std::string> help;
  std::size_t flags = 0;
  for (const Doc& d : Docs()) {
    for (const auto& code : Code(d)) {
      for (const auto& w : Commands(code)) {
        if (w[0].rfind(kFuzzBuild, 0) == 0) continue;  // built by tools/run-fuzz, not here
        if (w[0].rfind("build/", 0) == 0 && w[0].find('/', 6) != std::string::npos &&
            std::count(w[0].begin(), w[0].end(), '/') >= 2 && w[0].find('.') == std::string::npos) {
          EXPECT_TRUE(fs::exists(ProjectProgram(w[0])))
              << d.name << ": `" << code << "`: no " << w[0] << " in this build";
        }
        const fs::path prog = ProjectProgram(w[0]);
        if (prog.empty() || !fs::exists(prog) || !HandlesHelp(prog)) continue;
        static const std::regex flag(R"(^(--[a-z][a-z0-9-]*)(=.*)?$)");
        for (std::size_t i = 1; i < w.size(); ++i) {
          std::smatch m;
          if (!std::regex_match(w[i], m, flag) || m[1] == "--help") continue;
          if (!help.count(prog)) {
            const Outcome r = Capture(prog.string() + " --help");
            EXPECT_EQ(r.code, 0) << prog << " --help exits " << r.code << ":\n" << r.output;
            help[prog] = r.output;
          }
          ++flags;
          EXPECT_NE(help[prog].find(m[1].str()), std::string::npos)
              << d.name << ": `" << code << "` uses " << m[1] << ", which `" << w[0]
              << " --help` does not list";
        }
      }
    }
  }
  EXPECT_GT(flags, 20U);
}

TEST(Docs, EveryOtherCommandOfAShellBlockIsInstalled) {
  // Shell builtins and words that start a continuation line of a wrapped command.
  const std::set<std::string> builtin = {"cd",   "export", "echo", "for",    "do",   "done", "if",
                                         "then", "fi",     "set",  "source", ".",    "exit", "wait",
                                         "kill", "test",   "[",    "true",   "false"};
  for (const Doc& d : Docs()) {
    bool continued = false;
    for (const auto& line : d.shell_lines) {
      const bool was_continued = continued;
      continued = !line.empty() && line.back() == '\\';
      // Comments, and administration a user does on another machine (sudo ...).
      if (was_continued || line.empty() || line[0] == ' ' || line[0] == '#' ||
          line.rfind("sudo ", 0) == 0) {
        continue;
      }
      const auto cmds = Commands(line);
      if (cmds.empty()) continue;
      const std::string& w = cmds[0][0];
      // Only command-looking first words: lowercase program names or paths.
      if (!std::regex_match(w, std::regex(R"([a-z][a-z0-9_.+-]*|/usr/s?bin/[a-z0-9_.+-]+)")) ||
          builtin.count(w) || !ProjectProgram(w).empty() || w.find('.') != std::string::npos) {
        continue;
      }
      const Outcome r =
          Capture("command -v " + w + " || test -x /usr/sbin/" + w + " || test -x /sbin/" + w);
      EXPECT_EQ(r.code, 0) << d.name << ": `" << line << "` starts with " << w
                           << ", which is not installed (add it to a tools/packages profile)";
    }
  }
}

TEST(Docs, EveryCtestCommandNamesItsBuild) {
  for (const Doc& d : Docs()) {
    for (const auto& code : Code(d)) {
      for (const auto& w : Commands(code)) {
        if (w[0] != "ctest" || w.size() < 2) continue;
        const bool named =
            std::find_if(w.begin(), w.end(), [](const std::string& s) {
              return s == "--preset" || s == "--test-dir" || s.rfind("--preset=", 0) == 0;
            }) != w.end();
        EXPECT_TRUE(named) << d.name << ": `" << code
                           << "`: from the source root ctest finds no tests; add --preset "
                              "release or --test-dir build/release";
      }
    }
  }
}

// A run written twice must work twice: dct-sil refuses an --out that holds an earlier run, so
// a command that names a fixed folder also says --force (or names a placeholder, DIR, <x>).
TEST(Docs, EveryDctSilCommandWithAFixedOutSaysForce) {
  std::size_t checked = 0;
  for (const Doc& d : Docs()) {
    std::string joined;
    for (const auto& line : d.block_lines) {
      joined += line;
      if (!line.empty() && line.back() == '\\') {
        joined.pop_back();
        continue;
      }
      for (const auto& w : Commands(joined)) {
        if (w[0].find("dct-sil") == std::string::npos) continue;
        const auto out = std::find(w.begin(), w.end(), "--out");
        if (out == w.end() || out + 1 == w.end()) continue;
        const std::string& dir = *(out + 1);
        if (dir[0] == '<' || std::isupper(static_cast<unsigned char>(dir[0])) != 0) continue;
        ++checked;
        EXPECT_NE(std::find(w.begin(), w.end(), "--force"), w.end())
            << d.name << ": `" << joined << "` writes the fixed folder " << dir
            << ", so a second run fails without --force";
      }
      joined.clear();
    }
  }
  EXPECT_GE(checked, 2U);
}

// --- runnable blocks -----------------------------------------------------------------------

TEST(Docs, MarkedBlocksRun) {
  // A scratch tree: every top-level entry of the source links back, build/release is this
  // build; the run's outputs (results/, relative --out) stay in the scratch folder.
  const fs::path scratch = kBuild / "docs-test-tree";
  fs::remove_all(scratch);
  fs::create_directories(scratch / "build");
  for (const auto& e : fs::directory_iterator(kSource)) {
    const std::string name = e.path().filename().string();
    if (name == "build" || name == "results" || name == ".git") continue;
    fs::create_symlink(e.path(), scratch / name);
  }
  fs::create_symlink(kBuild, scratch / "build" / "release");
  std::size_t blocks = 0;
  for (const Doc& d : Docs()) {
    for (const auto& block : d.run_blocks) {
      ++blocks;
      const fs::path script = scratch / ("block" + std::to_string(blocks) + ".sh");
      std::ofstream(script) << "set -euo pipefail\ncd '" << scratch.string() << "'\n" << block;
      // Traffic stays in a private network namespace with multicast routed on lo.
      const Outcome r = Capture(
          "unshare -n bash -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && bash " +
          script.string() + "'");
      EXPECT_EQ(r.code, 0) << d.name << ": this block failed (exit " << r.code << "):\n"
                           << block << "--- output:\n"
                           << r.output.substr(0, 4000);
    }
  }
  EXPECT_GE(blocks, 1U) << "no <!-- docs-test: run --> block in README.md or docs/";
}

}  // namespace
