#include "common/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "common/io_error.h"
#include "tests/test_util.h"

namespace lw {
namespace {

TEST(AtomicFile, CommitRenamesAndAbandonRemoves) {
  const std::string dir = test::temp_dir("atomic");
  {
    AtomicFile f(dir + "/kept.txt");
    std::ofstream(f.temp_path()) << "x";
    f.commit();
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/kept.txt"));
  std::string temp;
  {
    AtomicFile f(dir + "/dropped.txt");
    temp = f.temp_path();
    std::ofstream(temp) << "x";
  }
  EXPECT_FALSE(std::filesystem::exists(temp));
  EXPECT_FALSE(std::filesystem::exists(dir + "/dropped.txt"));
}

// Issue 11: an interrupted command (Ctrl-C, kill) leaves no temporary.
TEST(AtomicFile, SignalsRemoveTemporariesBeingWritten) {
  const std::string dir = test::temp_dir("atomic_signal");
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    const std::string temp_list = dir + "/temp_" + std::to_string(sig);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      AtomicFile a(dir + "/a.exr"), b(dir + "/b.lws");
      std::ofstream(a.temp_path()) << "partial";
      std::ofstream(b.temp_path()) << "partial";
      std::ofstream(temp_list) << a.temp_path() << "\n" << b.temp_path() << "\n";
      raise(sig);
      _exit(0);  // not reached
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the signal still ends the process";
    EXPECT_EQ(WTERMSIG(status), sig);
    std::ifstream list(temp_list);
    std::string t;
    int n = 0;
    while (std::getline(list, t)) {
      ++n;
      EXPECT_FALSE(std::filesystem::exists(t)) << t;
    }
    EXPECT_EQ(n, 2);
  }
}

TEST(AtomicFile, OutputOverInputIsRefusedAlsoThroughLinks) {
  const std::string dir = test::temp_dir("atomic_same");
  std::ofstream(dir + "/in.png") << "data";
  std::filesystem::create_symlink(dir + "/in.png", dir + "/link.png");
  EXPECT_THROW(refuse_output_over_input(dir + "/in.png", {dir + "/in.png"}), IoError);
  EXPECT_THROW(refuse_output_over_input(dir + "/link.png", {dir + "/other.png", dir + "/in.png"}), IoError);
  EXPECT_THROW(refuse_output_over_input(dir + "/../" + std::filesystem::path(dir).filename().string() + "/in.png",
                                        {dir + "/in.png"}),
               IoError);
  EXPECT_NO_THROW(refuse_output_over_input(dir + "/new.lws", {dir + "/in.png"}));
  EXPECT_NO_THROW(refuse_output_over_input(dir + "/in.lws", {dir + "/in.png"}));
}

}  // namespace
}  // namespace lw
