#include "core/library/curve_library.h"

#include "core/util/atomic_file.h"
#include "core/util/input_error.h"
#include "core/util/json_text.h"

#include <cstdint>

#include <filesystem>
#include <nlohmann/json.hpp>

namespace cw::core {
namespace {

using nlohmann::json;

const json& field(const json& obj, const char* name, const std::string& where) {
  auto it = obj.find(name);
  if (it == obj.end()) throw InputError(where + ": missing field '" + name + "'");
  return *it;
}

}  // namespace

std::string CurveLibrary::uniqueName(const std::string& base) const {
  auto taken = [this](const std::string& n) {
    for (const auto& c : curves)
      if (c.name == n) return true;
    return false;
  };
  if (!taken(base)) return base;
  for (int k = 2;; ++k) {
    const std::string n = base + " " + std::to_string(k);
    if (!taken(n)) return n;
  }
}

json curveToJson(const LibraryCurve& curve) {
  json pts = json::array();
  for (const auto& p : curve.controlPoints) pts.push_back({p.x(), p.y()});
  return {{"name", curve.name},
          {"closed", curve.closed},
          {"spline", splineTypeName(curve.spline)},
          {"sample_count", curve.sampleCount},
          {"control_points", pts}};
}

LibraryCurve curveFromJson(const json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + " must be an object");
  LibraryCurve c;
  const json& name = field(j, "name", where);
  if (!name.is_string()) throw InputError(where + ".name must be a string");
  c.name = name.get<std::string>();
  const std::string at = where + " ('" + c.name + "')";
  const json& closed = field(j, "closed", at);
  if (!closed.is_boolean()) throw InputError(at + ".closed must be true or false");
  c.closed = closed.get<bool>();
  const json& spline = field(j, "spline", at);
  if (!spline.is_string()) throw InputError(at + ".spline must be a string");
  try {
    c.spline = splineTypeFromName(spline.get<std::string>());
  } catch (const InputError& e) {
    throw InputError(at + ": " + e.what());
  }
  const json& count = field(j, "sample_count", at);
  if (!count.is_number_integer()) throw InputError(at + ".sample_count must be an integer");
  c.sampleCount = jsonInt(count, at + ".sample_count");
  const json& pts = field(j, "control_points", at);
  if (!pts.is_array()) throw InputError(at + ".control_points must be an array");
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const json& p = pts[i];
    // JSON has no NaN; nlohmann writes non-finite numbers as null, caught here.
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError(at + ".control_points[" + std::to_string(i) + "] must be [x, y] with finite numbers");
    c.controlPoints.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  try {
    validateCurve(c);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  return c;
}

json libraryToJson(const CurveLibrary& library) {
  json curves = json::array();
  for (const auto& c : library.curves) curves.push_back(curveToJson(c));
  return {{"curves", curves}};
}

CurveLibrary libraryFromJson(const json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + " must be an object");
  const json& curves = field(j, "curves", where);
  if (!curves.is_array()) throw InputError(where + ".curves must be an array");
  CurveLibrary lib;
  for (std::size_t i = 0; i < curves.size(); ++i)
    lib.curves.push_back(curveFromJson(curves[i], where + ".curves[" + std::to_string(i) + "]"));
  return lib;
}

std::string libraryFileToText(const CurveLibrary& library) {
  json j = {{"format", kLibraryFormatName}, {"version", kLibraryFormatVersion}};
  j["curves"] = libraryToJson(library)["curves"];
  return j.dump(1) + "\n";
}

static CurveLibrary libraryFromDocument(const json& j) {
  if (!j.is_object()) throw InputError("a library file must hold a JSON object");
  const json& fmt = field(j, "format", "library");
  if (!fmt.is_string() || fmt.get<std::string>() != kLibraryFormatName)
    throw InputError("not a Curvework curve library (format is not '" + std::string(kLibraryFormatName) + "')");
  const json& ver = field(j, "version", "library");
  if (!ver.is_number_integer() || ver.get<std::int64_t>() < 1) throw InputError("library version must be a positive integer");
  if (ver.get<std::int64_t>() > kLibraryFormatVersion)
    throw InputError("library version " + std::to_string(ver.get<std::int64_t>()) + " is newer than this Curvework reads (" +
                     std::to_string(kLibraryFormatVersion) + "); update Curvework to open it");
  return libraryFromJson(j, "library");
}

CurveLibrary libraryFileFromText(const std::string& text) {
  const json j = parseJsonText(text, "library");
  return readJsonDocument("library", [&] { return libraryFromDocument(j); });
}

void saveLibrary(const CurveLibrary& library, const std::string& path) {
  writeFileAtomically(path, libraryFileToText(library));
}

CurveLibrary loadLibrary(const std::string& path) {
  const std::string text = readWholeFile(path);
  try {
    return libraryFileFromText(text);
  } catch (const InputError& e) {
    throw InputError(std::filesystem::path(path).filename().string() + ": " + e.what());
  }
}

}  // namespace cw::core
