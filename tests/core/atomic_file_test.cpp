#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <csignal>
#include <filesystem>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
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

TEST(AtomicFile, AWriteThatFailsMidwaySaysWhyAndLeavesTheOldFile) {
  // A real failing write, as on a full disk: the kernel refuses the bytes beyond a file size
  // limit (EFBIG), set in a child process so the test runner keeps its own limits.
  const fs::path dir = fs::temp_directory_path() / ("curvework_atomic_full_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "p.cwk").string();
  writeFileAtomically(path, "the old project");
  int pipeFd[2];
  ASSERT_EQ(::pipe(pipeFd), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipeFd[0]);
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    std::string message = "(no error)";
    try {
      writeFileAtomically(path, std::string(1 << 20, 'x'));
    } catch (const InputError& e) {
      message = e.what();
    }
    (void)!::write(pipeFd[1], message.data(), message.size());
    ::_exit(0);
  }
  ::close(pipeFd[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipeFd[0], buffer, sizeof buffer)) > 0;) message.append(buffer, static_cast<std::size_t>(n));
  ::close(pipeFd[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_NE(message.find("cannot save " + path + ": File too large"), std::string::npos) << message;
  EXPECT_EQ(readWholeFile(path), "the old project");
  EXPECT_EQ(filesIn(dir), 1);  // the partial temporary was removed
  fs::remove_all(dir);
}
