// dct-dbc: writes the message catalogue as a DBC file (docs/dct.dbc), or checks that a file
// is up to date with the catalogue.
//   dct-dbc                      DBC text to stdout
//   dct-dbc --output docs/dct.dbc
//   dct-dbc --bench --output docs/sil-bench.dbc   the bench catalogue's DBC
//   dct-dbc --check docs/dct.dbc exit 1 (and say so) when the file differs
//   dct-dbc --markdown           the catalogue and bus-load tables of docs/can-bus.md
//   dct-dbc --values-json        the value tables as JSON (docs/can-values.json)
// Exit codes: 0 written / up to date, 1 --check: the file differs, 2 bad option or --check
// file (not a regular file of at most 1 MiB), 3 cannot write --output or stdout.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "dbc_writer.hpp"
#include "dct/hal_host/input_file.hpp"
#include "markdown_tables.hpp"
#include "values_json.hpp"

int main(int argc, char** argv) {
  constexpr int kDiffers = 1;
  constexpr int kUsage = 2;
  constexpr int kCannotWrite = 3;
  CLI::App app{
      "Generate the DBC file of the DCT CAN message catalogue (hal/catalogue).\n"
      "Exit codes: 0 written or up to date, 1 --check: the file differs, 2 bad option or "
      "--check file, 3 cannot write the output."};
  std::string output;
  std::string check;
  app.add_option("-o,--output", output, "write the DBC to this file instead of stdout");
  app.add_option("--check", check, "compare this file with the catalogue; exit 1 if it differs")
      ->excludes(app.get_option("--output"));
  bool markdown = false;
  app.add_flag("--markdown", markdown,
               "write the Markdown tables of docs/can-bus.md instead of the DBC");
  bool bench = false;
  app.add_flag(
      "--bench", bench,
      "the bench catalogue (SIL_SYNC, SIL_ACK: docs/sil-bench.dbc) instead of the vehicle's");
  bool values_json = false;
  app.add_flag("--values-json", values_json,
               "write the value tables as JSON (docs/can-values.json) instead of the DBC")
      ->excludes(app.get_option("--markdown"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "dct-dbc: " << e.what() << "\nRun with --help for the options.\n";
    return kUsage;
  }

  const std::string dbc = markdown      ? dct::dbc::GenerateMarkdownTables()
                          : values_json ? dct::dbc::GenerateValuesJson()
                          : bench       ? dct::dbc::GenerateBenchDbc()
                                        : dct::dbc::GenerateDbc();
  if (!check.empty()) {
    // A device or FIFO would never end; a DBC is a few tens of KiB.
    constexpr std::uintmax_t kMaxDbcBytes = std::uintmax_t{1} << 20U;
    if (const std::string why = dct::hal_host::InputFileProblem(check, kMaxDbcBytes);
        !why.empty()) {
      std::cerr << "dct-dbc: --check " << check << ": " << why << "\n";
      return kUsage;
    }
    std::ifstream in(check, std::ios::binary);
    if (!in) {
      std::cerr << "dct-dbc: cannot read " << check << "\n";
      return kUsage;
    }
    std::stringstream have;
    have << in.rdbuf();
    if (have.str() != dbc) {
      std::cerr << "dct-dbc: " << check << " differs from the catalogue; regenerate with "
                << "dct-dbc --output " << check << "\n";
      return kDiffers;
    }
    return 0;
  }
  if (output.empty()) {
    std::cout << dbc;
    return std::cout ? 0 : kCannotWrite;
  }
  std::ofstream out(output, std::ios::binary | std::ios::trunc);
  out << dbc;
  out.close();
  if (!out) {
    std::cerr << "dct-dbc: cannot write " << output << "\n";
    return kCannotWrite;
  }
  return 0;
}
