#include "commands/autosave.h"
#include "commands/document.h"
#include "tests/test_paths.h"

#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <gtest/gtest.h>

using cw::commands::Autosave;
using cw::commands::Document;

TEST(Autosave, WritesOnlyWhileThereAreUnsavedChanges) {
  QTemporaryDir dir;
  Document doc;
  Autosave autosave(doc, dir.path(), 60000);
  EXPECT_FALSE(autosave.saveNow());  // nothing to protect yet
  EXPECT_FALSE(autosave.recoveryAvailable());
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
  EXPECT_TRUE(autosave.saveNow());
  EXPECT_TRUE(autosave.recoveryAvailable());
}

TEST(Autosave, TimerFiresAtTheConfiguredInterval) {
  QTemporaryDir dir;
  Document doc;
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("torus.obj")));
  Autosave autosave(doc, dir.path(), 50);
  QSignalSpy saved(&autosave, &Autosave::autosaved);
  EXPECT_TRUE(saved.wait(2000));
  EXPECT_TRUE(QFile::exists(autosave.recoveryFile()));
}

// The crash path: a session autosaves and dies without discard(); the next one restores.
TEST(Autosave, RecoveryAfterACrashRestoresTheUnsavedWork) {
  QTemporaryDir dir;
  cw::core::Project lost;
  {
    Document doc;
    Autosave autosave(doc, dir.path(), 60000);
    doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
    cw::core::ProjectParameters p = doc.project().parameters;
    p.rodRadius = 0.123;
    doc.setParameters(p);
    ASSERT_TRUE(autosave.saveNow());
    lost = doc.project();
  }  // "crash": no discard()
  Document next;
  Autosave autosave(next, dir.path(), 60000);
  ASSERT_TRUE(autosave.recoveryAvailable());
  EXPECT_TRUE(autosave.recoveredOriginalPath().isEmpty());  // it was untitled
  next.restoreFromRecovery(autosave.recoveryFile(), autosave.recoveredOriginalPath());
  EXPECT_TRUE(next.project() == lost);
  EXPECT_TRUE(next.isModified());  // restored work is unsaved until the user saves it
  autosave.discard();
  EXPECT_FALSE(autosave.recoveryAvailable());
}

TEST(Autosave, RecoveryRemembersWhichFileTheWorkBelongedTo) {
  QTemporaryDir dir;
  Document doc;
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
  doc.save(dir.filePath("work.cwk"));
  cw::core::ProjectParameters p = doc.project().parameters;
  p.modelSizeMm = 42;
  doc.setParameters(p);
  Autosave autosave(doc, dir.filePath("recovery"), 60000);
  ASSERT_TRUE(autosave.saveNow());
  EXPECT_EQ(autosave.recoveredOriginalPath(), doc.filePath());
}

TEST(Autosave, TheRecoveryFileHoldsTheCameraOfTheMomentItWasWritten) {
  QTemporaryDir dir;
  Document doc;
  Autosave autosave(doc, dir.path(), 60000);
  cw::core::CameraView now;
  QObject::connect(&doc, &Document::aboutToWrite, [&doc, &now] { doc.setCameraView(now); });
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
  now.position = {0, -4, 0.5};
  now.viewUp = {0, 0, 1};
  ASSERT_TRUE(autosave.saveNow());
  const cw::core::Project recovered = cw::core::loadProject(autosave.recoveryFile().toStdString());
  ASSERT_TRUE(recovered.settings.camera);
  EXPECT_TRUE(*recovered.settings.camera == now);
}
