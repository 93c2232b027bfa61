// The same sweep through a real single-node Slurm cluster (the "slurm" fixture,
// tests/slurm/start.sh): submitted as one job array with the sbatch options passed
// through, a failing task shows as failed, resubmitting sends that task alone, and the
// table equals the local sweep's.
#include <gtest/gtest.h>

#include "sweep_test_support.hpp"

using namespace sweep_test;

namespace {

// The job id from "submitted N run(s) as Slurm job array ID (tasks ...)".
std::string job_id(const std::string& out) {
  const std::string marker = "as Slurm job array ";
  const size_t at = out.find(marker);
  if (at == std::string::npos) return "";
  const size_t start = at + marker.size();
  return out.substr(start, out.find(' ', start) - start);
}

std::string scontrol_show_job(const std::string& job) {
  FILE* pipe = popen(("scontrol show job " + job + " 2>&1").c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  pclose(pipe);
  return out;
}

}  // namespace

TEST(SweepSlurm, RunsAsAJobArrayAndResubmitsFailedTasksAlone) {
  ASSERT_NE(std::getenv("SLURM_CONF"), nullptr) << "run through ctest: the slurm fixture sets SLURM_CONF";
  const fs::path dir = fresh_dir("slurm") / "out";
  // Sabotage one run: a folder where `rotorlab train` writes its metrics file.
  fs::create_directories(run_dir(dir, "no_action_history", 2) / "metrics.csv");
  const std::string run = "sweep run " + kSmallSweep + " --out " + dir.string() +
                          " --slurm --partition test --time 10 --mem 500M --cpus-per-task 1 --wait";
  std::string out;
  EXPECT_EQ(rotorlab_cli(run, &out), 1) << out;
  EXPECT_NE(out.find("submitted 4 run(s) as Slurm job array"), std::string::npos) << out;
  EXPECT_NE(out.find("(tasks 0-3)"), std::string::npos) << out;
  EXPECT_NE(out.find("not every run completed"), std::string::npos) << out;
  // The options reached Slurm (the job stays known for MinJobAge, 300 s by default).
  const std::string job = scontrol_show_job(job_id(out));
  EXPECT_NE(job.find("Partition=test"), std::string::npos) << job;
  EXPECT_NE(job.find("TimeLimit=00:10:00"), std::string::npos) << job;
  EXPECT_NE(job.find("MinMemoryNode=500M"), std::string::npos) << job;
  EXPECT_NE(job.find("JobName=rotorlab-sweep"), std::string::npos) << job;

  ASSERT_EQ(rotorlab_cli("sweep status " + dir.string(), &out), 0) << out;
  EXPECT_NE(out.find("4 runs: 3 done, 0 running, 0 pending, 1 failed"), std::string::npos) << out;
  EXPECT_NE(out.find("failed   no_action_history/seed_2"), std::string::npos) << out;
  EXPECT_NE(out.find("rotorlab train exited with code 1"), std::string::npos) << out;

  // Repaired, the same command submits the failed task and nothing else.
  fs::remove_all(run_dir(dir, "no_action_history", 2));
  ASSERT_EQ(rotorlab_cli(run, &out), 0) << out;
  EXPECT_NE(out.find("submitted 1 run(s) as Slurm job array"), std::string::npos) << out;
  EXPECT_NE(out.find("(tasks 3); 3 already done"), std::string::npos) << out;
  ASSERT_EQ(rotorlab_cli("sweep status " + dir.string(), &out), 0) << out;
  EXPECT_NE(out.find("4 runs: 4 done"), std::string::npos) << out;
  ASSERT_EQ(rotorlab_cli("sweep run " + kSmallSweep + " --out " + dir.string() + " --slurm", &out), 0) << out;
  EXPECT_NE(out.find("nothing to submit: 4 done"), std::string::npos) << out;

  ASSERT_EQ(rotorlab_cli("sweep report " + dir.string(), &out), 0) << out;
  ASSERT_TRUE(fs::exists(kLocalTable)) << "needs the table of sweep_local";
  EXPECT_EQ(read_file(dir / "report.md"), read_file(kLocalTable));
}
