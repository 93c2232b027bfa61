// `rotorlab train` end to end: same seed gives the same metrics, Ctrl-C leaves a
// checkpoint that resumes to the same result, existing runs are not overwritten, bad
// configurations are rejected by name.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/rotorlab_cli.hpp"

namespace fs = std::filesystem;

namespace {

using rotorlab_cli_test::kRotorlab;
using rotorlab_cli_test::fresh_dir;
using rotorlab_cli_test::run;

// A short schedule so the run is quick but trains (critic and actor updates happen).
fs::path small_config(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path path = dir / "small.json";
  std::ofstream(path) << R"({"td3": {"critic_warmup": 1000, "actor_warmup": 2000, "batch_size": 64}})";
  return path;
}


// metrics.csv without the wall-clock column.
std::string metrics_without_wall_clock(const fs::path& dir) {
  std::ifstream in(dir / "metrics.csv");
  std::string line, out;
  while (std::getline(in, line)) {
    const size_t a = line.find(','), b = line.find(',', a + 1);
    out += line.substr(0, a) + line.substr(b) + "\n";
  }
  return out;
}

}  // namespace

TEST(TrainCommand, SameSeedSameMetrics) {
  const fs::path base = fresh_dir("same_seed");
  const fs::path config = small_config(base);
  const std::string common = " --seed 4 --steps 6000 --eval-interval 2000 --eval-episodes 32 --config " + config.string();
  std::string out;
  ASSERT_EQ(run("train --out " + (base / "a").string() + common, &out), 0) << out;
  ASSERT_EQ(run("train --out " + (base / "b").string() + common), 0);
  const std::string a = metrics_without_wall_clock(base / "a");
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 4) << a;  // header + 3 evaluations
  EXPECT_EQ(a, metrics_without_wall_clock(base / "b"));
  EXPECT_TRUE(fs::exists(base / "a" / "checkpoint"));
  EXPECT_TRUE(fs::exists(base / "a" / "policy.h"));
  // An existing run is never overwritten.
  EXPECT_NE(run("train --out " + (base / "a").string() + common, &out), 0);
  EXPECT_NE(out.find("already holds a run"), std::string::npos) << out;
  fs::remove_all(base);
}

TEST(TrainCommand, InterruptedRunResumesToTheSameResult) {
  const fs::path base = fresh_dir("interrupt");
  const fs::path config = small_config(base);
  const std::string common = " --seed 2 --steps 20000 --eval-interval 5000 --eval-episodes 16 --config " + config.string();
  ASSERT_EQ(run("train --out " + (base / "straight").string() + common), 0);

  const fs::path dir = base / "interrupted";
  const pid_t child = fork();
  if (child == 0) {
    const std::string out = dir.string(), cfg = config.string();
    execl(kRotorlab.c_str(), "rotorlab", "train", "--out", out.c_str(), "--seed", "2", "--steps", "20000",
          "--eval-interval", "5000", "--eval-episodes", "16", "--config", cfg.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once the first evaluation is written, well before the end.
  for (int i = 0; i < 600; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::ifstream metrics(dir / "metrics.csv");
    std::string text((std::istreambuf_iterator<char>(metrics)), std::istreambuf_iterator<char>());
    if (std::count(text.begin(), text.end(), '\n') >= 2) break;
  }
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130) << "expected the interrupted exit code";
  std::string out;
  ASSERT_EQ(run("train --resume " + dir.string(), &out), 0) << out;
  EXPECT_NE(out.find("resuming"), std::string::npos);
  EXPECT_EQ(metrics_without_wall_clock(dir), metrics_without_wall_clock(base / "straight"));
  fs::remove_all(base);
}

TEST(TrainCommand, RejectsBadConfigurationByName) {
  const fs::path base = fresh_dir("bad_config");
  fs::create_directories(base);
  std::ofstream(base / "bad.json") << R"({"mdp": {"action_histroy": 0}})";
  std::string out;
  EXPECT_NE(run("train --out " + (base / "run").string() + " --config " + (base / "bad.json").string(), &out), 0);
  EXPECT_NE(out.find("config field \"mdp.action_histroy\": unknown field"), std::string::npos) << out;
  std::ofstream(base / "bad2.json") << R"({"td3": {"batch_size": 0}})";
  EXPECT_NE(run("train --out " + (base / "run").string() + " --config " + (base / "bad2.json").string(), &out), 0);
  EXPECT_NE(out.find("td3.batch_size"), std::string::npos) << out;
  std::ofstream(base / "bad3.json") << R"({"mdp": {"curriculum": "yes"}})";
  EXPECT_NE(run("train --out " + (base / "run").string() + " --config " + (base / "bad3.json").string(), &out), 0);
  EXPECT_NE(out.find("\"mdp.curriculum\": must be true or false"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(base / "run" / "checkpoint"));
  fs::remove_all(base);
}

TEST(EvalCommand, PrintsJsonKeysAndRejectsBadCheckpoint) {
  const fs::path base = fresh_dir("eval");
  const fs::path config = small_config(base);
  ASSERT_EQ(run("train --out " + (base / "run").string() + " --steps 3000 --eval-interval 3000 --eval-episodes 8 --config " +
                config.string()),
            0);
  std::string out;
  ASSERT_EQ(run("eval --checkpoint " + (base / "run").string() + " --episodes 16 --json", &out), 0) << out;
  for (const char* key : {"episode_length_mean", "episode_length_std", "return_mean", "hover_survival",
                          "hover_position_error_m", "hover_position_error_xy_m"})
    EXPECT_NE(out.find(key), std::string::npos) << key;
  std::ofstream(base / "garbage") << "not a checkpoint";
  EXPECT_NE(run("eval --checkpoint " + (base / "garbage").string(), &out), 0);
  EXPECT_NE(out.find("not a rotorlab checkpoint"), std::string::npos) << out;
  ASSERT_EQ(run("export --checkpoint " + (base / "run").string() + " --out " + (base / "p.h").string()), 0);
  EXPECT_TRUE(fs::exists(base / "p.h"));
  // The exported header flies as the checkpoint does, number for number.
  std::string from_checkpoint, from_header;
  ASSERT_EQ(run("eval --checkpoint " + (base / "run").string() + " --episodes 16 --json", &from_checkpoint), 0);
  ASSERT_EQ(run("eval --header " + (base / "p.h").string() + " --episodes 16 --json", &from_header), 0) << from_header;
  EXPECT_EQ(from_header, from_checkpoint);
  EXPECT_NE(run("eval --header " + (base / "garbage").string(), &out), 0);
  EXPECT_NE(out.find("not a rotorlab policy header"), std::string::npos) << out;
  EXPECT_NE(run("eval --header " + (base / "p.h").string() + " --checkpoint " + (base / "run").string(), &out), 0);
  EXPECT_NE(out.find("give one of them"), std::string::npos) << out;
  fs::remove_all(base);
}

// The command a user types, `rotorlab train --seed N --out DIR`, trains until the policy
// passes the flight check and stops there; `eval` then says the same policy flies.
TEST(TrainCommand, TrainsUntilItFliesAndEvalAgrees) {
  const fs::path base = fresh_dir("until_flying");
  std::string out;
  ASSERT_EQ(run("train --seed 1 --out " + (base / "run").string(), &out), 0) << out;
  const size_t at = out.find("flew at step ");
  ASSERT_NE(at, std::string::npos) << out;
  const long long step = std::stoll(out.substr(at + 13));
  EXPECT_LT(step, 300001) << "it stopped before the budget";
  EXPECT_NE(out.find("trained " + std::to_string(step) + " steps"), std::string::npos) << out;
  std::ifstream metrics(base / "run" / "metrics.csv");
  std::string line, last;
  std::getline(metrics, line);
  EXPECT_NE(line.find(",flies"), std::string::npos) << line;
  while (std::getline(metrics, line)) last = line;
  EXPECT_EQ(last.rfind(",yes"), last.size() - 4) << last;
  EXPECT_EQ(last.substr(0, last.find(',')), std::to_string(step));
  ASSERT_EQ(run("eval --checkpoint " + (base / "run").string() + " --json", &out), 0) << out;
  EXPECT_NE(out.find("\"flies\":true"), std::string::npos) << out;
  EXPECT_NE(out.find("\"flew_at\":{\"seconds\":"), std::string::npos) << out;
  EXPECT_NE(out.find("\"step\":" + std::to_string(step)), std::string::npos) << out;
  fs::remove_all(base);
}

TEST(TrainCommand, ARunThatNeverFliesSaysSoWithinItsBudget) {
  const fs::path base = fresh_dir("never_flies");
  const fs::path config = small_config(base);
  std::string out;
  ASSERT_EQ(run("train --seed 3 --max-steps 4000 --eval-interval 2000 --eval-episodes 8 --config " + config.string() +
                    " --out " + (base / "run").string(),
                &out),
            0)
      << out;
  EXPECT_NE(out.find("trained 4000 steps"), std::string::npos) << out;
  EXPECT_NE(out.find("did NOT fly within its budget of 4000 steps"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(base / "run" / "policy.h"));
  std::ifstream metrics(base / "run" / "metrics.csv");
  std::string line;
  std::getline(metrics, line);
  int rows = 0;
  while (std::getline(metrics, line)) {
    ++rows;
    EXPECT_EQ(line.substr(line.size() - 5), ",,,,-") << "no check ran: " << line;
  }
  EXPECT_EQ(rows, 2);
  std::ifstream schedule(base / "run" / "run.json");
  const std::string text((std::istreambuf_iterator<char>(schedule)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"until_flying\": true"), std::string::npos) << text;
  EXPECT_NE(run("train --steps 1000 --max-steps 2000 --out " + (base / "other").string(), &out), 0);
  EXPECT_NE(out.find("give one of them"), std::string::npos) << out;
  fs::remove_all(base);
}
