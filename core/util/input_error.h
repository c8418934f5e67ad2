#pragma once
#include <stdexcept>
#include <string>

namespace cw::core {

/** Thrown for bad input (files, parameters, requests). The message names the problem and,
 *  where known, the element (file line, vertex or face index), in one line for the user. */
class InputError : public std::runtime_error {
public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace cw::core
