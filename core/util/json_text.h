#pragma once
#include "core/util/input_error.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace cw::core {

/** Parses JSON text; any failure (bad syntax, a number too large for a double, ...) becomes an
 *  InputError "malformed WHAT JSON at byte N: ...", never a library exception. */
nlohmann::json parseJsonText(const std::string& text, const std::string& what);

/** An integer JSON value as an int; InputError naming `where` when it is not an integer or
 *  does not fit (a cast would silently wrap 4294967297 to 1). */
int jsonInt(const nlohmann::json& v, const std::string& where);

/** Runs `read` (which walks a parsed document) and turns any nlohmann::json exception it lets
 *  through (a wrong type, a missing key read with at(), a number out of range) into an
 *  InputError naming `what`, so a malformed file is refused like any other bad input. */
template <class F>
auto readJsonDocument(const std::string& what, F&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw InputError("malformed " + what + ": " + e.what());
  }
}

}  // namespace cw::core
