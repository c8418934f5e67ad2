// Any bytes as a project file (.cwk): loaded, or refused with InputError.
#include "core/project/project.h"
#include "core/util/input_error.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cw::core::projectFromJson(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const cw::core::InputError&) {
  }
  return 0;
}
