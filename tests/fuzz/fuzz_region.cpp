// Any bytes as a region file (JSON) for a mesh of eight control vertices: read, or refused
// with InputError.
#include "core/analogy/region_file.h"
#include "core/util/input_error.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cw::core::regionFromJson(std::string(reinterpret_cast<const char*>(data), size), 8);
  } catch (const cw::core::InputError&) {
  }
  return 0;
}
