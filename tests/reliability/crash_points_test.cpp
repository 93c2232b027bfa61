// Class 2: a run can always be resumed or started again. A short train is killed just
// before its k-th change to a file, for every k until it no longer reaches k; then the
// folder must be accepted by `train --resume` (when it holds a checkpoint) or by the same
// `train` started again (when it does not), and the run it completes must write what an
// uninterrupted run writes: metrics.csv (the wall-clock column aside) and policy.h. And
// what is sure to fail only at the end, the header, fails before training starts.
#include <gtest/gtest.h>

#include "tests/reliability/reliability_support.hpp"

using namespace reliability;

namespace {

// metrics.csv without its wall-clock column (the second).
std::string without_wall_clock(const std::string& csv) {
  std::string out;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    const size_t first = line.find(','), second = line.find(',', first + 1);
    out += line.substr(0, first) + line.substr(second) + "\n";
  }
  return out;
}

std::string train_args(const fs::path& dir) {
  const fs::path config = dir.parent_path() / "crash_config.json";
  write_file(config, kSmallTd3);
  return "train --out " + dir.string() + " --config " + config.string() +
         " --seed 3 --steps 2000 --eval-interval 500 --eval-episodes 4 --checkpoint-interval 1000";
}

}  // namespace

TEST(CrashPoints, EveryCrashLeavesAFolderThatResumesOrStartsAgainToTheSameRun) {
  const fs::path base = fresh_dir("crash_points");
  std::string out;
  ASSERT_EQ(run(train_args(base / "whole"), &out), 0) << out;
  const std::string metrics = without_wall_clock(read_file(base / "whole" / "metrics.csv"));
  const std::string policy = read_file(base / "whole" / "policy.h");
  int crashes = 0, resumed = 0;
  for (int k = 1; k < 1000; ++k) {
    const fs::path dir = base / ("k" + std::to_string(k));
    const int code = run_env("ROTORLAB_CRASH_AT=" + std::to_string(k) + " LD_PRELOAD=" + ROTORLAB_CRASH_AT_WRITE,
                             train_args(dir), &out);
    if (code == 0) break;  // the run makes fewer than k changes
    ASSERT_EQ(code, 128 + 9) << "k = " << k << ": " << out;
    ++crashes;
    const bool has_checkpoint = fs::exists(dir / "checkpoint");
    resumed += has_checkpoint;
    const std::string again = has_checkpoint ? "train --resume " + dir.string() : train_args(dir);
    ASSERT_EQ(run(again, &out), 0) << "killed before file change " << k << ", then `" << again << "`: " << out;
    EXPECT_EQ(without_wall_clock(read_file(dir / "metrics.csv")), metrics) << "k = " << k;
    EXPECT_EQ(read_file(dir / "policy.h"), policy) << "k = " << k;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir))
      EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
    fs::remove_all(dir);
  }
  // Both ways back were taken, at many points (a shim that never fired would crash none).
  EXPECT_GT(crashes, 20);
  EXPECT_GT(resumed, 5);
  EXPECT_GT(crashes - resumed, 3);
}

TEST(CrashPoints, AStartStoppedBeforeItsFirstCheckpointIsNoUsersFiles) {
  // A stopped start is replaced only while it is recognisably one: with a policy.h (which
  // only follows a checkpoint) or a run.json that is no run's, the folder is refused.
  const fs::path dir = fresh_dir("crash_points_stopped") / "run";
  std::string out;
  // The first crash point after run.json is in place.
  for (int k = 1; !fs::exists(dir / "run.json"); ++k) {
    fs::remove_all(dir);
    ASSERT_EQ(run_env("ROTORLAB_CRASH_AT=" + std::to_string(k) + " LD_PRELOAD=" + ROTORLAB_CRASH_AT_WRITE, train_args(dir),
                      &out), 128 + 9) << out;
  }
  ASSERT_FALSE(fs::exists(dir / "checkpoint"));
  EXPECT_NE(run("train --resume " + dir.string(), &out), 0);
  EXPECT_TRUE(contains(out, "stopped before its first checkpoint: start it again")) << out;
  write_file(dir / "policy.h", "the user's own policy\n");
  EXPECT_NE(run(train_args(dir), &out), 0);
  EXPECT_TRUE(contains(out, "already holds")) << out;
  EXPECT_EQ(read_file(dir / "policy.h"), "the user's own policy\n");
  fs::remove(dir / "policy.h");
  EXPECT_EQ(run(train_args(dir), &out), 0) << out;
  EXPECT_TRUE(contains(out, "stopped before its first checkpoint")) << out;
}

TEST(CrashPoints, AHeaderThatCannotBeWrittenFailsBeforeTraining) {
  // A control step of 1e-7 s: 10 MHz, beyond what a header declares; found at the end of
  // the whole training before.
  const fs::path base = fresh_dir("crash_points_header");
  std::string model = read_file(fs::path(ROTORLAB_SOURCE_DIR) / "models" / "crazyflie.json");
  const size_t at = model.find("\"dt\": 0.01");
  ASSERT_NE(at, std::string::npos) << model;
  model.replace(at, 10, "\"dt\": 1e-07");
  write_file(base / "fast.json", model);
  std::string out;
  EXPECT_NE(run("train --model " + (base / "fast.json").string() + " --steps 300000 --out " + (base / "run").string(), &out), 0);
  EXPECT_TRUE(contains(out, "could not write its policy.h")) << out;
  EXPECT_TRUE(contains(out, "control_hz")) << out;
  EXPECT_FALSE(fs::exists(base / "run" / "run.json"));
  EXPECT_FALSE(fs::exists(base / "run" / "checkpoint"));
}
