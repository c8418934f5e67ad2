#pragma once
#include <QCommandLineParser>
#include <QRegularExpression>
#include <QStringList>
#include <cstdio>
#include <string>

namespace cw::app::cli {

/** Parses a subcommand's arguments; prints help or the usage error. Returns -1 to go on, or
 *  the exit status to return (0 after --help, 2 after a usage error). */
inline int parseOrExit(QCommandLineParser& parser, const QString& name, const QStringList& args,
                       int minPositional, int maxPositional) {
  const QCommandLineOption help({"h", "help"}, "Show this help.");
  parser.addOption(help);
  if (!parser.parse(QStringList{name} + args)) {
    std::fprintf(stderr, "curvework-cli %s: %s\n", qPrintable(name), qPrintable(parser.errorText()));
    return 2;
  }
  if (parser.isSet(help)) {
    // Qt names the executable's path in the usage line; name the subcommand instead.
    QString text = parser.helpText();
    text.replace(QRegularExpression("^Usage: \\S+"), "Usage: curvework-cli " + name);
    std::fputs(qPrintable(text), stdout);
    return 0;
  }
  const auto n = parser.positionalArguments().size();
  if (n < minPositional || n > maxPositional) {
    std::fprintf(stderr, "curvework-cli %s: wrong number of arguments (see --help)\n", qPrintable(name));
    return 2;
  }
  return -1;
}

inline int fail(const std::string& command, const std::string& reason) {
  std::fprintf(stderr, "curvework-cli %s: %s\n", command.c_str(), reason.c_str());
  return 1;
}

/** --repair, for every command that reads a mesh file. */
inline QCommandLineOption repairOption() {
  return {"repair", "Repair a mesh file on import (merge duplicate vertices; remove degenerate and duplicate faces; "
                    "split vertices and edges where sheets meet; orient consistently) instead of refusing it."};
}

/** A usage error: one line, exit status 2. */
inline int usageError(const std::string& command, const std::string& reason) {
  std::fprintf(stderr, "curvework-cli %s: %s\n", command.c_str(), reason.c_str());
  return 2;
}

}  // namespace cw::app::cli
