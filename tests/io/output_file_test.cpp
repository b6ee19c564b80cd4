// Output paths and temporaries (io/output_file.hpp): what a path may name, the symlink
// policy, the stale-temporary rule, and a target that changes between the check and the rename.
// Only FIFOs and symlinks made in a test directory stand in for special files.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/output_file.hpp"

namespace coldgas {
namespace output_file_test {

namespace fs = std::filesystem;

class OutputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("coldgas_output_file_test_" + std::string(test->name()) + "_" +
                                        std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> Listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

TEST_F(OutputFileTest, ResolveFollowsRelativeAndAbsoluteLinks) {
  fs::create_directories(dir_ / "runs");
  fs::create_symlink("runs/b.h5", dir_ / "a.h5");         // relative to the link's directory
  fs::create_symlink(Path("runs/c.h5"), dir_ / "runs" / "b.h5");  // absolute
  EXPECT_EQ(ResolveOutputPath(Path("a.h5")), Path("runs/c.h5"));
  EXPECT_EQ(ResolveOutputPath(Path("plain.h5")), Path("plain.h5"));
}

TEST_F(OutputFileTest, CheckAcceptsRegularFilesNothingAndDanglingLinks) {
  std::ofstream(dir_ / "old.h5") << "old";
  fs::create_symlink("missing.h5", dir_ / "dangling.h5");
  EXPECT_NO_THROW(CheckOutputPath(Path("old.h5")));
  EXPECT_NO_THROW(CheckOutputPath(Path("new.h5")));
  EXPECT_NO_THROW(CheckOutputPath(Path("dangling.h5")));
  EXPECT_NO_THROW(CheckOutputPath(""));
}

TEST_F(OutputFileTest, CheckRefusesWhatIsNotARegularFile) {
  ASSERT_EQ(mkfifo(Path("fifo").c_str(), 0600), 0);
  fs::create_symlink("fifo", dir_ / "to_fifo.h5");
  fs::create_symlink("loop_b", dir_ / "loop_a");
  fs::create_symlink("loop_a", dir_ / "loop_b");
  fs::create_directories(dir_ / "folder");
  const auto message = [](const std::string& path) {
    try {
      CheckOutputPath(path);
    } catch (const OutputPathError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(Path("fifo")).find("is a FIFO, not a regular file"), std::string::npos) << message(Path("fifo"));
  EXPECT_NE(message(Path("to_fifo.h5")).find("a link to"), std::string::npos) << message(Path("to_fifo.h5"));
  EXPECT_NE(message(Path("loop_a")).find("more than 40 symbolic links"), std::string::npos) << message(Path("loop_a"));
  EXPECT_NE(message(Path("folder")).find("is a directory"), std::string::npos);
  EXPECT_NE(message(Path("no/such/dir/x.h5")).find("does not exist"), std::string::npos);
  EXPECT_TRUE(fs::is_fifo(Path("fifo")));
}

// The target turns into a FIFO after the up-front check: the rename refuses it.
TEST_F(OutputFileTest, CommitRefusesATargetThatIsNoLongerARegularFile) {
  TemporaryFile temporary(Path("run.h5"));
  std::ofstream(temporary.path()) << "new";
  ASSERT_EQ(mkfifo(Path("run.h5").c_str(), 0600), 0);
  EXPECT_THROW(temporary.Commit(), FileWriteError);
  EXPECT_EQ(Listing(), std::vector<std::string>{"run.h5"});
  EXPECT_TRUE(fs::is_fifo(Path("run.h5")));
}

// Through a link: the file the link names is replaced, the link stays; the temporary was beside
// the file, not beside the link.
TEST_F(OutputFileTest, CommitThroughALinkReplacesTheFileItNames) {
  fs::create_directories(dir_ / "runs");
  std::ofstream(dir_ / "runs" / "7.h5") << "old";
  fs::create_symlink("runs/7.h5", dir_ / "latest.h5");
  TemporaryFile temporary(Path("latest.h5"));
  EXPECT_EQ(fs::path(temporary.path()).parent_path(), dir_ / "runs");
  std::ofstream(temporary.path()) << "new";
  temporary.Commit();
  EXPECT_TRUE(fs::is_symlink(dir_ / "latest.h5"));
  std::ifstream file(dir_ / "runs" / "7.h5");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(file), {}), "new");
}

// Stale: the temporary of the same file, named by a PID that is no live process, a regular file.
TEST_F(OutputFileTest, StaleTemporariesOfDeadProcessesOnlyAreRemoved) {
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const std::string d = std::to_string(dead), me = std::to_string(getpid());
  const std::vector<std::string> kept = {
      ".run.h5." + me + ".999.tmp",   // a live process (this one; N above what it made)
      ".other.h5." + d + ".1.tmp",    // another file's
      ".run.h5." + d + ".x.tmp",      // not the pattern
      ".run.h5.1.tmp",                // not the pattern
  };
  for (const auto& name : kept) std::ofstream(dir_ / name) << "partial";
  std::ofstream(dir_ / (".run.h5." + d + ".1.tmp")) << "stale";
  std::ofstream(dir_ / (".run.h5." + d + ".12.tmp")) << "stale";
  fs::create_directories(dir_ / (".run.h5." + d + ".2.tmp"));  // not a regular file: kept
  {
    TemporaryFile temporary(Path("run.h5"));
  }
  std::vector<std::string> expected = kept;
  expected.push_back(".run.h5." + d + ".2.tmp");
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(Listing(), expected);
}

}  // namespace
}  // namespace coldgas
