// A sweep on this machine: every (configuration, seed) trains as its own process, the
// report aggregates exactly what the runs wrote, a second `sweep run` has nothing left
// to do, and a sweep killed half way resumes without redoing its finished runs and ends
// with the same table. The local table is kept for the Slurm test to compare against.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "core/sweep/run_files.hpp"
#include "sweep_test_support.hpp"

using namespace sweep_test;

namespace {

// The table's cells of the row that starts with `label`.
std::vector<std::string> row_of(const std::string& table, const std::string& label) {
  const size_t start = table.find("| " + label + " |");
  if (start == std::string::npos) return {};
  std::istringstream cells(table.substr(start + 1, table.find('\n', start) - start - 1));
  std::vector<std::string> out;
  for (std::string cell; std::getline(cells, cell, '|');) out.push_back(cell.substr(1, cell.size() - 2));
  return out;
}

// The report's hover-error cell for two seeds: mean / median / min of the finite ones.
std::string error_cell(double a, double b) {
  std::vector<double> v;
  for (double x : {a, b})
    if (std::isfinite(x)) v.push_back(x);
  if (v.empty()) return "∞";
  char s[96];
  const double mean = v.size() == 2 ? (a + b) / 2 : v[0], minimum = *std::min_element(v.begin(), v.end());
  std::snprintf(s, sizeof s, "%.3f / %.3f / %.3f%s", mean, mean, minimum, v.size() == 2 ? "" : " (1 seeds with survivors)");
  return s;
}

std::string one_decimal(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

bool eventually(const std::function<bool()>& condition, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

}  // namespace

TEST(SweepLocal, RunsEveryRunAndReportsWhatTheyWrote) {
  const fs::path dir = fresh_dir("local") / "out";
  std::string out;
  ASSERT_EQ(rotorlab_cli("sweep run " + kSmallSweep + " --out " + dir.string() + " --jobs 2", &out), 0) << out;
  EXPECT_NE(out.find("4 runs (2 configurations x 2 seeds): 0 complete, 4 to run, 2 at a time"), std::string::npos) << out;
  EXPECT_NE(out.find("4/4 runs done"), std::string::npos) << out;

  // Each run trained its own configuration and seed.
  const std::string config = read_file(run_dir(dir, "no_action_history", 2) / "config.json");
  EXPECT_NE(config.find("\"action_history\": 0"), std::string::npos);
  EXPECT_NE(config.find("\"seed\": 2"), std::string::npos);
  EXPECT_NE(read_file(run_dir(dir, "baseline", 1) / "config.json").find("\"action_history\": 32"), std::string::npos);

  ASSERT_EQ(rotorlab_cli("sweep report " + dir.string(), &out), 0) << out;
  const std::string table = read_file(dir / "report.md");
  EXPECT_NE(table.find("| Configuration | Seeds | N 10k | R 10k | N 20k | R 20k |"), std::string::npos) << table;
  // The cells are the mean over seeds of the evaluations the runs wrote.
  for (const auto& [name, label] : {std::pair<std::string, std::string>{"baseline", "All components"},
                                    {"no_action_history", "Action history"}}) {
    const auto a = rotorlab::read_metrics(run_dir(dir, name, 1) / "metrics.csv");
    const auto b = rotorlab::read_metrics(run_dir(dir, name, 2) / "metrics.csv");
    ASSERT_EQ(a.size(), 10u);
    ASSERT_EQ(b.size(), 10u);
    const auto row = row_of(table, label);
    ASSERT_EQ(row.size(), 9u) << table;
    EXPECT_EQ(row[1], "2/2");
    EXPECT_EQ(row[2], one_decimal((a[4].length_mean + b[4].length_mean) / 2));  // step 10000
    EXPECT_EQ(row[3], one_decimal((a[4].return_mean + b[4].return_mean) / 2));
    EXPECT_EQ(row[4], one_decimal((a[9].length_mean + b[9].length_mean) / 2));  // step 20000
    EXPECT_EQ(row[5], one_decimal((a[9].return_mean + b[9].return_mean) / 2));
    // Hover errors: 3-D and xy, mean / median / min over the two seeds' results.
    const auto r1 = rotorlab::read_result(run_dir(dir, name, 1) / "result.json");
    const auto r2 = rotorlab::read_result(run_dir(dir, name, 2) / "result.json");
    ASSERT_TRUE(r1.has_value() && r2.has_value());
    EXPECT_EQ(row[7], error_cell(r1->hover_position_error_m, r2->hover_position_error_m)) << table;
    EXPECT_EQ(row[8], error_cell(r1->hover_position_error_xy_m, r2->hover_position_error_xy_m)) << table;
    EXPECT_LE(r1->hover_position_error_xy_m, r1->hover_position_error_m);
  }
  const std::string svg = read_file(dir / "learning_curves.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("<title>Action history</title>"), std::string::npos);

  // Nothing left to do, and nothing redone.
  const auto written = fs::last_write_time(run_dir(dir, "baseline", 1) / "result.json");
  ASSERT_EQ(rotorlab_cli("sweep run " + kSmallSweep + " --out " + dir.string(), &out), 0) << out;
  EXPECT_NE(out.find("4 complete, 0 to run"), std::string::npos) << out;
  EXPECT_EQ(fs::last_write_time(run_dir(dir, "baseline", 1) / "result.json"), written);
  ASSERT_EQ(rotorlab_cli("sweep status " + dir.string(), &out), 0) << out;
  EXPECT_NE(out.find("4 runs: 4 done, 0 running, 0 pending, 0 failed"), std::string::npos) << out;

  fs::copy_file(dir / "report.md", kLocalTable, fs::copy_options::overwrite_existing);
}

TEST(SweepLocal, RefusesToMixTwoSweepsInOneFolder) {
  const fs::path dir = fresh_dir("mixed");
  std::string text = read_file(kSmallSweep);
  std::ofstream(dir / "a.json") << text;
  text.replace(text.find("[1, 2]"), 6, "[1, 3]");
  std::ofstream(dir / "b.json") << text;
  std::string out;
  ASSERT_EQ(rotorlab_cli("sweep status " + (dir / "out").string(), &out), 1);
  EXPECT_NE(out.find("holds no sweep"), std::string::npos) << out;
  rotorlab::init_sweep_dir(dir / "out", rotorlab::load_sweep_file((dir / "a.json").string()));
  EXPECT_EQ(rotorlab_cli("sweep run " + (dir / "b.json").string() + " --out " + (dir / "out").string(), &out), 1);
  EXPECT_NE(out.find("already holds a different sweep (it differs in: seeds)"), std::string::npos) << out;
}

TEST(SweepLocal, EvaluatesUnderTheSweepsEvaluationOverrides) {
  // Trained without rotor delay, evaluated under the paper's conditions (with it: the
  // default) and, through the sweep's overrides, in its own simulator: the same training
  // (the same policy), different evaluations.
  const fs::path dir = fresh_dir("evaluation");
  const std::string sweep = R"({"steps": 4000, "seeds": [1], "eval_interval": 2000, "eval_episodes": 16,
    "hover_episodes": 8, "base": {"td3": {"critic_warmup": 1000, "actor_warmup": 2000, "batch_size": 64}},
    "configurations": [{"name": "no_rotor_delay", "overrides": {"mdp": {"rotor_delay": false}}}])";
  std::ofstream(dir / "own.json") << sweep << R"(, "evaluation_overrides": {"mdp": {"rotor_delay": false}}})";
  std::ofstream(dir / "physical.json") << sweep << "}";
  std::string out;
  for (const char* name : {"own", "physical"})
    ASSERT_EQ(rotorlab_cli("sweep run " + (dir / (std::string(name) + ".json")).string() + " --out " +
                               (dir / name).string() + " --jobs 2",
                           &out),
              0)
        << out;
  const fs::path own = run_dir(dir / "own", "no_rotor_delay", 1), physical = run_dir(dir / "physical", "no_rotor_delay", 1);
  EXPECT_EQ(read_file(own / "policy.h"), read_file(physical / "policy.h"));
  EXPECT_NE(rotorlab::read_metrics(own / "metrics.csv")[1].return_mean,
            rotorlab::read_metrics(physical / "metrics.csv")[1].return_mean);
  EXPECT_NE(read_file(own / "run.json").find("\"rotor_delay\": false"), std::string::npos);
}

TEST(SweepResume, AKilledSweepResumesWithoutRedoingFinishedRuns) {
  const fs::path dir = fresh_dir("resume") / "out";
  const fs::path first = run_dir(dir, "baseline", 1), second = run_dir(dir, "no_action_history", 1);
  const pid_t runner = fork();
  if (runner == 0) {
    freopen("/dev/null", "w", stdout);
    execl(kRotorlab.c_str(), "rotorlab", "sweep", "run", kSmallSweep.c_str(), "--out", dir.c_str(), "--jobs", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Runs go seed by seed: baseline/seed_1, then no_action_history/seed_1. Kill the
  // runner (no chance to clean up) once the first is complete and the second trains.
  const bool midway = eventually(
      [&] { return fs::exists(first / "result.json") && rotorlab::last_metrics_step(second / "metrics.csv") > 0; }, 120);
  kill(runner, SIGKILL);
  waitpid(runner, nullptr, 0);
  ASSERT_TRUE(midway);
  // The training it left behind stops at a checkpoint and says so.
  ASSERT_TRUE(eventually([&] { return fs::exists(second / "failure.json"); }, 60));
  const auto failure = rotorlab::read_failure(second / "failure.json");
  ASSERT_TRUE(failure && failure->interrupted) << read_file(second / "failure.json");
  EXPECT_FALSE(fs::exists(second / "result.json"));

  std::string out;
  ASSERT_EQ(rotorlab_cli("sweep status " + dir.string(), &out), 0) << out;
  EXPECT_NE(out.find("4 runs: 1 done, 0 running, 3 pending, 0 failed"), std::string::npos) << out;
  EXPECT_NE(out.find("no_action_history/seed_1"), std::string::npos) << out;

  const std::string first_metrics = read_file(first / "metrics.csv");
  const auto first_written = fs::last_write_time(first / "result.json");
  ASSERT_EQ(rotorlab_cli("sweep run " + kSmallSweep + " --out " + dir.string() + " --jobs 2", &out), 0) << out;
  EXPECT_NE(out.find("1 complete, 3 to run"), std::string::npos) << out;
  EXPECT_EQ(fs::last_write_time(first / "result.json"), first_written) << "a finished run was redone";
  EXPECT_EQ(read_file(first / "metrics.csv"), first_metrics);
  EXPECT_NE(read_file(dir / "logs" / "no_action_history-seed_1.log").find("resuming from its checkpoint"),
            std::string::npos);

  // Resuming is exact, so the table is the uninterrupted sweep's.
  ASSERT_EQ(rotorlab_cli("sweep report " + dir.string(), &out), 0) << out;
  ASSERT_TRUE(fs::exists(kLocalTable)) << "needs the table of sweep_local";
  EXPECT_EQ(read_file(dir / "report.md"), read_file(kLocalTable));
}
