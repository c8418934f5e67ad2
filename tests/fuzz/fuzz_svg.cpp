// Any bytes as an SVG file: its curves imported, or refused with InputError.
#include "core/library/svg_io.h"
#include "core/util/input_error.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cw::core::importSvgText(std::string(reinterpret_cast<const char*>(data), size), "input.svg");
  } catch (const cw::core::InputError&) {
  }
  return 0;
}
