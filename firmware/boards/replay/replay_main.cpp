// dct-replay: the TCU firmware on the replay Board, fed a recorded run from a host file.
//
//   qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none
//     -semihosting-config enable=on,target=native,arg=dct-replay.elf,arg=RECORD
//     -kernel dct-replay-mps2-an386.elf
//
// Step 0 of the record is Application::Init(), every further step one Poll(). Each Poll()
// sits between dct_mark_begin() and dct_mark_end() for the instruction-count plugin; the
// first window is empty (the markers' own cost). Exit status: 0 every output bit-identical,
// 1 a mismatch (the first one is printed), 2 the record is unusable, 3 a fault.

#include <cstddef>
#include <cstdint>

#include "board_runtime.hpp"
#include "console.hpp"
#include "dct/replay/reader.hpp"
#include "dct/replay/replay_board.hpp"
#include "firmware_binding.hpp"
#include "semihosting.hpp"
#include "semihosting_source.hpp"

namespace {

using dct::board::Line;
namespace replay = dct::replay;

constexpr std::size_t kCmdlineBytes = 256;

// Static storage: nothing on the heap, nothing large on the stack.
replay::ReplaySession g_session;
replay::ReplayBoard g_board{g_session};
replay::Step g_step;
char g_cmdline[kCmdlineBytes];

// The second word of the semihosting command line ("image record").
const char* RecordPath() {
  if (!dct::board::semihosting::GetCmdline(g_cmdline, kCmdlineBytes)) return nullptr;
  std::size_t i = 0;
  while (i < kCmdlineBytes && g_cmdline[i] != '\0' && g_cmdline[i] != ' ') ++i;
  while (i < kCmdlineBytes && g_cmdline[i] == ' ') ++i;
  if (i >= kCmdlineBytes || g_cmdline[i] == '\0') return nullptr;
  const char* path = &g_cmdline[i];
  while (i < kCmdlineBytes && g_cmdline[i] != '\0' && g_cmdline[i] != ' ') ++i;
  if (i < kCmdlineBytes) g_cmdline[i] = '\0';
  return path;
}

void PrintOutput(const char* what, const replay::Output& o) {
  Line line;
  line.Text("  ").Text(what).Text(": ");
  switch (o.tag) {
    case replay::Tag::kSent:
      line.Text("frame id ").Hex(o.frame.id).Text(" dlc ").Dec(o.frame.dlc).Text(" data");
      for (std::size_t i = 0; i < dct::hal::kCanMaxDlc; ++i) line.Text(" ").Dec(o.frame.data[i]);
      line.Text(" t_us ").Dec(o.frame.timestamp_us);
      break;
    case replay::Tag::kSolenoid:
      line.Text("solenoid ").Dec(o.channel).Text(" current_uA ").Dec(o.value);
      break;
    case replay::Tag::kWatchdogKick:
      line.Text("watchdog kick");
      break;
    case replay::Tag::kNvWrite:
      line.Text("nv write at ")
          .Dec(o.value)
          .Text(" length ")
          .Dec(o.length)
          .Text(" crc ")
          .Hex(o.crc);
      break;
    default:
      line.Text("(none)");
      break;
  }
  line.End();
}

int ReportMismatch() {
  const replay::Mismatch& m = g_session.first_mismatch();
  static constexpr const char* kKinds[] = {"none", "different output", "extra output",
                                           "missing output", "input not consumed"};
  Line()
      .Text("replay MISMATCH: ")
      .Dec(g_session.mismatch_count())
      .Text(" differences; first at step ")
      .Dec(m.step_index)
      .Text(" output ")
      .Dec(m.output_index)
      .Text(": ")
      .Text(kKinds[static_cast<std::size_t>(m.kind)])
      .End();
  PrintOutput("recorded", m.expected);
  PrintOutput("target  ", m.actual);
  return dct::board::kExitMismatch;
}

int BadRecord(const char* what, const char* detail) {
  Line().Text("replay: ").Text(what).Text(": ").Text(detail).End();
  return dct::board::kExitBadInput;
}

}  // namespace

extern "C" int dct_image_main() {
  const char* path = RecordPath();
  if (path == nullptr) return BadRecord("usage", "semihosting command line: IMAGE RECORD");
  dct::board::SemihostingSource source;
  if (!source.Open(path)) return BadRecord("cannot open record", path);
  replay::RecordReader<dct::board::SemihostingSource> reader(source);
  replay::ReadError e = reader.Open(g_session.nv_storage());
  if (e == replay::ReadError::kBadHeader) {
    return BadRecord(path, replay::HeaderErrorText(reader.header_error()));
  }
  if (e != replay::ReadError::kNone) return BadRecord(path, replay::ReadErrorText(e));
  if (reader.header().arithmetic != dct::board::kBuildArithmetic) {
    return BadRecord(path, "recorded with the other arithmetic than this image's build");
  }
  g_session.SetNvSize(reader.header().nv_bytes);
  static dct::board::ReplayApplication app(g_board);

  dct_mark_begin();  // window 0: the markers alone
  dct_mark_end();

  bool done = false;
  e = reader.Next(g_step, done);
  if (e != replay::ReadError::kNone || done) {
    return BadRecord(path, done ? "no Init step" : replay::ReadErrorText(e));
  }
  g_session.Begin(g_step);  // step 0: Init()
  const bool init_ok = dct::board::InitApplication(app);
  g_session.End();

  for (std::uint32_t guard = 0; guard < reader.header().step_count; ++guard) {
    e = reader.Next(g_step, done);
    if (e != replay::ReadError::kNone) return BadRecord(path, replay::ReadErrorText(e));
    if (done) break;
    g_session.Begin(g_step);
    dct_mark_begin();
    app.Poll();
    dct_mark_end();
    g_session.End();
  }
  if (!done) {
    e = reader.Next(g_step, done);  // the trailer: CRC-32 of the whole record
    if (e != replay::ReadError::kNone || !done) {
      return BadRecord(path, done ? replay::ReadErrorText(e) : "steps beyond the header count");
    }
  }
  Line()
      .Text("replay steps ")
      .Dec(g_session.steps_compared())
      .Text(" outputs ")
      .Dec(g_session.outputs_compared())
      .Text(" mismatches ")
      .Dec(g_session.mismatch_count())
      .Text(" init ")
      .Text(init_ok ? "ok" : "failed")
      .Text(" arithmetic ")
      .Text(dct::board::kBuildArithmeticName)
      .End();
  dct::board::PrintStackHighWater();
  return g_session.mismatch_count() == 0 ? dct::board::kExitPass : ReportMismatch();
}
