// Any bytes as a mesh file of one format: loaded, or refused with InputError; with the last
// byte odd, also through the repair.
#include "core/mesh/mesh_import.h"
#include "core/util/input_error.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    cw::core::MeshImportOptions options;
    options.repair = size > 0 && (data[size - 1] & 1);
    cw::core::importMeshBytes(std::string(reinterpret_cast<const char*>(data), size), FUZZ_MESH_EXT, "input", options);
  } catch (const cw::core::InputError&) {
  }
  return 0;
}
