// dct-selftest: the catalogue workload on the target, printed for tests/mcu to compare with
// the host. Two instruction-count windows (empty, workload). Output, then exit status 0:
//   selftest frames 0x........ decoded 0x........ crc8 0x0000004b count N
//   stack high-water B of R

#include "board_runtime.hpp"
#include "catalogue_digest.hpp"
#include "console.hpp"

extern "C" int dct_image_main() {
  dct_mark_begin();  // window 0: empty, the markers' own cost
  dct_mark_end();
  dct_mark_begin();  // window 1: the workload
  const dct::board::selftest::Digests d = dct::board::selftest::ComputeDigests();
  dct_mark_end();
  dct::board::Line()
      .Text("selftest frames ")
      .Hex(d.frames)
      .Text(" decoded ")
      .Hex(d.decoded)
      .Text(" crc8 ")
      .Hex(d.crc8_check)
      .Text(" count ")
      .Dec(d.frame_count)
      .End();
  dct::board::PrintStackHighWater();
  return dct::board::kExitPass;
}
