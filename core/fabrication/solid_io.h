#pragma once
#include "core/fabrication/solid_mesh.h"

#include <optional>
#include <string>

namespace cw::core {

enum class SolidFormat { Stl, Obj, Ply, ThreeMf };

/** The format a path's extension names (.stl, .obj, .ply, .3mf, any case), or nothing. */
std::optional<SolidFormat> solidFormatFor(const std::string& path);
const char* solidFormatName(SolidFormat format);

/** The file's bytes: binary STL, OBJ text, binary little-endian PLY, or a 3MF package (through
 *  lib3mf, unit millimetre). `name` goes into the header or the object's name. */
std::string encodeSolid(const SolidMesh& mesh, SolidFormat format, const std::string& name);

/** Writes the solid in the format the extension names, atomically (a temporary file renamed
 *  over the target), so a failure never leaves a partial file or damages an existing one.
 *  Throws InputError for an unknown extension or an unwritable path. */
void writeSolid(const SolidMesh& mesh, const std::string& path, const std::string& name = "curvework");

/** Reads the first mesh object of a 3MF file with lib3mf; `millimetres` (optional) tells
 *  whether the package's unit is the millimetre. Throws InputError. */
SolidMesh read3mf(const std::string& path, bool* millimetres = nullptr);

}  // namespace cw::core
