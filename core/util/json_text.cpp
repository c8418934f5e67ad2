#include "core/util/json_text.h"

#include "core/util/input_error.h"

#include <cstdint>
#include <limits>

namespace cw::core {

nlohmann::json parseJsonText(const std::string& text, const std::string& what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("malformed " + what + " JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError("malformed " + what + " JSON: " + e.what());
  }
}

int jsonInt(const nlohmann::json& v, const std::string& where) {
  if (!v.is_number_integer()) throw InputError(where + " must be an integer");
  const bool fits = v.is_number_unsigned()
                        ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                        : v.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                              v.get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) throw InputError(where + " is out of range (" + v.dump() + ")");
  return static_cast<int>(v.get<std::int64_t>());
}

}  // namespace cw::core
