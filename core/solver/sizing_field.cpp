#include "core/solver/sizing_field.h"

#include "core/util/input_error.h"
#include "core/util/json_text.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cw::core {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::vector<double> fromJson(const std::string& text, const std::string& what) {
  const nlohmann::json doc = parseJsonText(text, what);
  return readJsonDocument(what, [&] {
    const nlohmann::json& a = doc.is_object() ? doc.at("sizing") : doc;
    if (!a.is_array()) throw InputError(what + ": expected an array of numbers (or {\"sizing\": [...]})");
    std::vector<double> out;
    out.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_number())
        throw InputError(what + ": value " + std::to_string(i) + " is not a number");
      out.push_back(a[i].get<double>());
    }
    return out;
  });
}

std::vector<double> fromWords(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::istringstream lines(text);
  std::string line;
  for (int lineNo = 1; std::getline(lines, line); ++lineNo) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    std::istringstream words(line);
    std::string w;
    while (words >> w) {
      char* end = nullptr;
      const double v = std::strtod(w.c_str(), &end);
      if (end == w.c_str() || *end != '\0')
        throw InputError(what + ", line " + std::to_string(lineNo) + ": \"" + w.substr(0, 40) + "\" is not a number");
      out.push_back(v);
    }
  }
  return out;
}

}  // namespace

void validateSizing(std::span<const double> values, int vertexCount, const std::string& what) {
  if (int(values.size()) != vertexCount)
    throw InputError(what + " has " + std::to_string(values.size()) + " values, but the mesh has " +
                     std::to_string(vertexCount) + " control vertices (one value per vertex)");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!(std::isfinite(values[i]) && values[i] > 0))
      throw InputError(what + ": the size at vertex " + std::to_string(i) + " is " + num(values[i]) +
                       "; sizes must be positive numbers");
}

std::vector<double> parseSizing(const std::string& text, int vertexCount, const std::string& what) {
  const auto first = text.find_first_not_of(" \t\r\n");
  const bool json = first != std::string::npos && (text[first] == '[' || text[first] == '{');
  std::vector<double> values = json ? fromJson(text, what) : fromWords(text, what);
  validateSizing(values, vertexCount, what);
  return values;
}

std::vector<double> loadSizingFile(const std::string& path, int vertexCount) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read the sizing file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError("cannot read the sizing file " + path);
  return parseSizing(text.str(), vertexCount, "sizing file " + path);
}

}  // namespace cw::core
