// Issue 28, classes 3, 5 and 7: no user file is replaced (every writer goes through one
// rule), flags that cannot apply on --resume are refused rather than dropped, and legal file
// names up to the file system's 255 bytes work although the temporary adds a suffix.
#include <gtest/gtest.h>

#include "core/util/atomic_file.hpp"
#include "tests/reliability/reliability_support.hpp"

using namespace reliability;

TEST(UserFiles, TrackPlotRefusesAUsersFileOrALinkOfAFiguresName) {
  const fs::path dir = fresh_dir("user_files_plot");
  write_file(dir / "lissajous_5.5s.svg", "my notes\n");
  std::string out;
  EXPECT_EQ(run("track --table --periods 5.5 --plot " + dir.string(), &out), 1) << out;
  EXPECT_TRUE(contains(out, "--plot")) << out;
  EXPECT_EQ(read_file(dir / "lissajous_5.5s.svg"), "my notes\n");
  fs::remove(dir / "lissajous_5.5s.svg");
  write_file(dir / "elsewhere.txt", "keep\n");
  fs::create_symlink(dir / "elsewhere.txt", dir / "lissajous_5.5s.svg");
  EXPECT_EQ(run("track --table --periods 5.5 --plot " + dir.string(), &out), 1) << out;
  EXPECT_EQ(read_file(dir / "elsewhere.txt"), "keep\n");
}

TEST(UserFiles, ANameOf255BytesIsWritten) {
  const fs::path dir = fresh_dir("user_files_long");
  for (const size_t length : {246u, 250u, 255u}) {
    const fs::path file = dir / std::string(length, 'a');
    rotorlab::write_file_atomically(file.string(), "contents\n");
    EXPECT_EQ(read_file(file), "contents\n") << length;
  }
  // The command line's writers take such a name too: export's header.
  ASSERT_EQ(train_small(dir / "run", 1, 1000), 0);
  const fs::path header = dir / (std::string(252, 'h') + ".h");
  std::string out;
  EXPECT_EQ(run("export --checkpoint " + (dir / "run").string() + " --out " + header.string(), &out), 0) << out;
  EXPECT_TRUE(contains(read_file(header), "rotorlab_policy_eval")) << out;
  // Nothing but the outputs is left behind.
  for (const fs::directory_entry& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
}

TEST(UserFiles, ScheduleAndThreadFlagsAreRefusedOnResume) {
  const fs::path dir = fresh_dir("user_files_resume");
  ASSERT_EQ(train_small(dir / "run", 1, 1000), 0);
  for (const char* flag : {"--eval-interval 500", "--eval-episodes 8", "--checkpoint-interval 200", "--threads 1"}) {
    std::string out;
    EXPECT_EQ(run("train --resume " + (dir / "run").string() + " " + flag, &out), 1) << flag << ": " << out;
    EXPECT_TRUE(contains(out, std::string(flag).substr(0, std::string(flag).find(' ')))) << out;
    EXPECT_TRUE(contains(out, "cannot change it")) << out;
  }
}
