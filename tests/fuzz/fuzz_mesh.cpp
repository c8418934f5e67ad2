// Any bytes as a mesh file of one format: loaded, or refused with InputError.
#include "core/mesh/mesh_import.h"
#include "core/util/input_error.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cw::core::importMeshBytes(std::string(reinterpret_cast<const char*>(data), size), FUZZ_MESH_EXT, "input");
  } catch (const cw::core::InputError&) {
  }
  return 0;
}
