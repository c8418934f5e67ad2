#pragma once
#include <QStringList>

namespace cw::app::cli {

/** Each subcommand takes its own arguments (without the subcommand name) and returns the exit
 *  status: 0 success, 1 bad input or failure (one line on stderr), 2 wrong usage. */
int runInfo(const QStringList& args);
int runRender(const QStringList& args);
int runLimit(const QStringList& args);
int runDemo(const QStringList& args);
int runLibrary(const QStringList& args);
int runPackSphere(const QStringList& args);
int runPack(const QStringList& args);
int runAnalyze(const QStringList& args);
int runProbe(const QStringList& args);
int runExport(const QStringList& args);
int runRepair(const QStringList& args);
int runSketch(const QStringList& args);
int runExportSketch(const QStringList& args);
int runAnalogy(const QStringList& args);
int runSliceAnalogy(const QStringList& args);

}  // namespace cw::app::cli
