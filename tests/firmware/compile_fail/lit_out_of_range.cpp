// Compiled by ctest, not built: a fixed-point literal outside its format must not compile
// (firmware_lit_out_of_range_does_not_compile), and the same file with one that fits must
// (firmware_lit_in_range_compiles, so the first test fails for the right reason only).
#include "dct/tcu/arithmetic.hpp"

#if defined(DCT_LITERAL_FITS)
constexpr auto kSpeed = dct::tcu::Lit<dct::tcu::fx::Q<20>>(2000.0);  // Q<20> holds +-2048
#else
constexpr auto kSpeed = dct::tcu::Lit<dct::tcu::fx::Q<20>>(3000.0);
#endif

int main() {
  return kSpeed.raw() > 0 ? 0 : 1;
}
