// Faults from outside: a process killed with SIGKILL in the middle of saving, or in the middle of
// a live solve, leaves either the complete old file or the complete new one, and a recovery
// file the next session restores.
#include "commands/autosave.h"
#include "commands/document.h"
#include "core/project/project.h"
#include "core/util/atomic_file.h"

#include <QDir>
#include <QElapsedTimer>
#include <QProcess>
#include <QTemporaryDir>
#include <gtest/gtest.h>

#include <random>
#include <thread>

using namespace cw;

namespace {

// 300 kills take about 40 s; an instrumented build (./build.sh asan) is ten times slower and
// asks for fewer through CURVEWORK_CRASH_KILLS, which still land inside saves there.
const int kKills =
    qEnvironmentVariableIsSet("CURVEWORK_CRASH_KILLS") ? qEnvironmentVariableIntValue("CURVEWORK_CRASH_KILLS") : 300;

/** Starts the helper and waits until it prints `line`. */
bool startHelper(QProcess& p, const QString& mode, const QString& dir, const QByteArray& line) {
  p.start(CURVEWORK_CRASH_HELPER, {mode, dir});
  if (!p.waitForStarted(10000)) return false;
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < 30000) {
    if (p.canReadLine() && p.readLine().trimmed() == line) return true;
    p.waitForReadyRead(100);
  }
  return false;
}

}  // namespace

TEST(CrashSafety, SigkillDuringSavesAlwaysLeavesTheOldOrTheNewFile) {
  QTemporaryDir dir;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> delayUs(0, 40000);
  int complete = 0, leftovers = 0;
  std::string a, b;
  for (int kill = 0; kill < kKills; ++kill) {
    QProcess p;
    ASSERT_TRUE(startHelper(p, "save-loop", dir.path(), "ready")) << "kill " << kill;
    if (a.empty()) a = core::readWholeFile(dir.filePath("a.ref").toStdString()), b = core::readWholeFile(dir.filePath("b.ref").toStdString());
    std::this_thread::sleep_for(std::chrono::microseconds(delayUs(rng)));
    p.kill();  // SIGKILL
    p.waitForFinished(10000);
    const QString target = dir.filePath("p.cwk");
    if (!QFile::exists(target)) continue;  // killed before its first save ever finished
    const std::string now = core::readWholeFile(target.toStdString());
    ASSERT_TRUE(now == a || now == b) << "kill " << kill << ": a damaged file of " << now.size() << " bytes";
    ++complete;
    for (const QString& f : QDir(dir.path()).entryList({".p.cwk.saving-*"}, QDir::Hidden | QDir::Files)) {
      ++leftovers;  // a save that was cut short: its temporary, never the target
      QFile::remove(dir.filePath(f));
    }
  }
  EXPECT_GT(complete, kKills / 2);
  EXPECT_GT(leftovers, 0) << "no kill landed inside a save: the test proves nothing";
  RecordProperty("kills_inside_a_save", leftovers);
  EXPECT_NO_THROW(core::loadProject(dir.filePath("p.cwk").toStdString()));
}

TEST(CrashSafety, AutosaveRecoversAfterASigkillInTheMiddleOfALiveSolve) {
  QTemporaryDir dir;
  QProcess p;
  ASSERT_TRUE(startHelper(p, "live-solve", dir.path(), "autosaved"));
  QElapsedTimer t;
  t.start();
  int autosaves = 1;
  while (autosaves < 4 && t.elapsed() < 30000) {
    if (p.canReadLine() && p.readLine().trimmed() == "autosaved") ++autosaves;
    else p.waitForReadyRead(100);
  }
  ASSERT_GE(autosaves, 4);
  p.kill();
  p.waitForFinished(10000);
  commands::Document next;
  commands::Autosave autosave(next, dir.path(), 60000);
  ASSERT_TRUE(autosave.recoveryAvailable());
  next.restoreFromRecovery(autosave.recoveryFile(), autosave.recoveredOriginalPath());
  const core::Project original = core::loadProject(CURVEWORK_TEST_DATA_DIR "/solver/stuck_connection.cwk");
  EXPECT_EQ(next.network().curveCount(), original.network.curveCount());
  EXPECT_EQ(next.network().connections().size(), original.network.connections().size());
  EXPECT_FALSE(next.network() == original.network);  // the solve had moved the curves
  EXPECT_TRUE(next.isModified());
}
