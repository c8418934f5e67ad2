#pragma once
// Runs curvework-cli as a script would and collects what it said.
#include <QByteArray>
#include <QProcess>
#include <QProcessEnvironment>
#include <QStringList>

namespace cw::test {

struct CliRun {
  int exitCode;  ///< -1 when the process crashed or did not finish
  QByteArray out, err;
};

inline CliRun runCli(const QStringList& args,
                     const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment(), int timeoutMs = 120000) {
  QProcess p;
  p.setProcessEnvironment(env);
  p.start(CURVEWORK_CLI, args);
  p.waitForFinished(timeoutMs);
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
          p.readAllStandardError()};
}

}  // namespace cw::test
