#pragma once
#include "core/library/library_curve.h"

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace cw::core {

/** The library of planar example curves a project designs with; order is the designer's. */
struct CurveLibrary {
  std::vector<LibraryCurve> curves;

  int size() const { return static_cast<int>(curves.size()); }
  bool empty() const { return curves.empty(); }
  /** `base` if no curve has that name, else "base 2", "base 3", ... */
  std::string uniqueName(const std::string& base) const;
  bool operator==(const CurveLibrary&) const = default;
};

inline constexpr const char* kLibraryFormatName = "curvework-library";
inline constexpr int kLibraryFormatVersion = 1;

/** One curve as JSON: {"name", "closed", "spline", "sample_count", "control_points": [[x, y]...]}. */
nlohmann::json curveToJson(const LibraryCurve& curve);
/** Parses and validates one curve; `where` names it in errors (e.g. "curves[3]"). */
LibraryCurve curveFromJson(const nlohmann::json& j, const std::string& where);

/** The library body {"curves": [...]}, as a project embeds it. */
nlohmann::json libraryToJson(const CurveLibrary& library);
/** Parses a library body; throws InputError naming the curve and field. */
CurveLibrary libraryFromJson(const nlohmann::json& j, const std::string& where);

/** A `.cwlib` file: {"format": "curvework-library", "version": 1, "curves": [...]}. */
std::string libraryFileToText(const CurveLibrary& library);
/** Parses a `.cwlib` file's text; throws InputError (malformed JSON with its byte position,
 *  wrong format name, newer version, bad curve). */
CurveLibrary libraryFileFromText(const std::string& text);

/** Atomic save (temp file + rename) and load of a `.cwlib` file. */
void saveLibrary(const CurveLibrary& library, const std::string& path);
CurveLibrary loadLibrary(const std::string& path);

}  // namespace cw::core
