#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <filesystem>
#include <gtest/gtest.h>

using namespace cw::core;
namespace fs = std::filesystem;

namespace {
int filesIn(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}
}  // namespace

TEST(AtomicFile, ReplacesTheTargetWithTheNewContents) {
  const fs::path dir = fs::temp_directory_path() / "curvework_atomic_a";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "p.cwk").string();
  writeFileAtomically(path, "old");
  writeFileAtomically(path, "new contents");
  EXPECT_EQ(readWholeFile(path), "new contents");
  EXPECT_EQ(filesIn(dir), 1);  // no temporary left behind
  fs::remove_all(dir);
}

TEST(AtomicFile, AFailedSaveLeavesThePreviousFileIntactAndNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "curvework_atomic_b";
  fs::remove_all(dir);
  fs::create_directories(dir / "target.cwk" / "occupied");
  // The target is a non-empty folder, so the final rename must fail.
  EXPECT_THROW(writeFileAtomically((dir / "target.cwk").string(), "x"), InputError);
  EXPECT_TRUE(fs::is_directory(dir / "target.cwk"));
  EXPECT_EQ(filesIn(dir), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, SavingIntoAMissingFolderNamesThePath) {
  try {
    writeFileAtomically("/nonexistent-curvework/x.cwk", "x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-curvework/x.cwk"), std::string::npos);
  }
}
