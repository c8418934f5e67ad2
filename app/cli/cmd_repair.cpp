// curvework-cli repair: a mesh's repairable defects fixed, written as OBJ, with what changed.
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "core/mesh/mesh_export.h"
#include "core/mesh/mesh_import.h"
#include "core/util/atomic_file.h"

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace cw::app::cli {

int runRepair(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Repairs a mesh (.obj .off .ply .stl) as mesh tools do: merges duplicate vertices, removes degenerate and "
      "duplicate faces, splits vertices and edges where several sheets of surface meet, orients the faces "
      "consistently (outward when closed), drops unused vertices and, with --fill-holes, closes small holes. "
      "Writes the result as OBJ; fails (writing nothing) if it is still not a valid control mesh.");
  parser.addPositionalArgument("mesh", "Mesh file.");
  const QCommandLineOption out("out", "OBJ file to write.", "FIXED.obj");
  const QCommandLineOption report("report", "Write what changed as JSON here.", "FILE");
  const QCommandLineOption holes("fill-holes", "Close holes of at most N border edges (default 0: none).", "N", "0");
  parser.addOptions({out, report, holes});
  if (int rc = parseOrExit(parser, "repair", args, 1, 1); rc >= 0) return rc;
  if (!parser.isSet(out)) return usageError("repair", "--out FIXED.obj is required");
  bool ok = false;
  core::MeshImportOptions options;
  options.repair = true;
  options.repairOptions.fillHolesUpTo = parser.value(holes).toInt(&ok);
  if (!ok || options.repairOptions.fillHolesUpTo < 0) return usageError("repair", "--fill-holes must be a count");
  try {
    const std::string input = parser.positionalArguments().first().toStdString();
    const core::MeshImportResult r = core::importMesh(input, options);
    core::writeObj(r.mesh, parser.value(out).toStdString(), "repaired by curvework-cli: " + r.repair.summary());
    if (parser.isSet(report)) {
      const core::MeshRepairReport& c = r.repair;
      const nlohmann::json j = {{"file", std::filesystem::path(input).filename().string()},
                                {"out", parser.value(out).toStdString()},
                                {"summary", c.summary()},
                                {"changes", c.changes()},
                                {"merged_vertices", c.mergedVertices},
                                {"degenerate_faces", c.degenerateFaces},
                                {"duplicate_faces", c.duplicateFaces},
                                {"split_vertices", c.splitVertices},
                                {"flipped_faces", c.flippedFaces},
                                {"isolated_vertices", c.isolatedVertices},
                                {"filled_holes", c.filledHoles},
                                {"vertices", r.mesh.vertexCount()},
                                {"faces", r.mesh.faceCount()}};
      core::writeFileAtomically(parser.value(report).toStdString(), j.dump(1) + "\n");
    }
    std::printf("wrote %s: %d vertices, %d faces; %s\n", qPrintable(parser.value(out)), r.mesh.vertexCount(),
                r.mesh.faceCount(), r.repair.summary().c_str());
    return 0;
  } catch (const std::exception& e) {
    return fail("repair", e.what());
  }
}

}  // namespace cw::app::cli
