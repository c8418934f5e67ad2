#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "core/project/info_report.h"
#include "core/util/input_error.h"

#include <iostream>
#include <nlohmann/json.hpp>

namespace cw::app::cli {

int runInfo(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Prints JSON facts about a mesh (.obj .off .ply .stl) or a project (.cwk): counts, boundary "
      "loops, components, Euler characteristic, genus, valences, bounding box, findings.");
  parser.addPositionalArgument("file", "Mesh or project file.");
  const QCommandLineOption repair = repairOption();
  parser.addOption(repair);
  if (int rc = parseOrExit(parser, "info", args, 1, 1); rc >= 0) return rc;
  try {
    core::MeshImportOptions options;
    options.repair = parser.isSet(repair);
    std::cout << core::fileInfoJson(parser.positionalArguments().first().toStdString(), options).dump(2) << "\n";
    return 0;
  } catch (const core::InputError& e) {
    return fail("info", e.what());
  }
}

}  // namespace cw::app::cli
