#pragma once
// The DBC text of the message catalogue (docs/dct.dbc is this, byte for byte; a test checks).
// Deterministic: messages in id order, numbers in their shortest exact decimal form.

#include <string>

namespace dct::dbc {

[[nodiscard]] std::string GenerateDbc();

}  // namespace dct::dbc
