#include "core/sweep/slurm.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/sweep/child_process.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path submissions_file(const fs::path& sweep_dir) { return sweep_dir / "slurm" / "submissions.json"; }

json read_submissions(const fs::path& sweep_dir) {
  std::ifstream in(submissions_file(sweep_dir));
  if (!in) return json::array();
  try {
    return parse_json(in);
  } catch (const json::exception& e) {
    throw SweepError(submissions_file(sweep_dir).string() + " is damaged: " + e.what());
  }
}

// Single quotes for sh: everything literal, a ' closes, escapes and reopens.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

fs::path write_job_script(const fs::path& sweep_dir, const std::string& rotorlab) {
  const fs::path script = sweep_dir / "slurm" / "task.sh";
  write_file_atomically(script.string(),
                        "#!/bin/sh\n"
                        "# One run of the sweep per array task (written by rotorlab sweep run --slurm).\n"
                        "exec " + shell_quote(rotorlab) + " sweep task " + shell_quote(sweep_dir.string()) +
                            " --index \"$SLURM_ARRAY_TASK_ID\"\n");
  return script;
}

}  // namespace

std::string array_spec(const std::vector<size_t>& indices) {
  std::string out;
  for (size_t i = 0; i < indices.size();) {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + std::to_string(indices[i]);
    if (j > i) out += "-" + std::to_string(indices[j]);
    i = j + 1;
  }
  return out;
}

std::string submit_array(const fs::path& sweep_dir, const std::vector<size_t>& runs, const SlurmOptions& o,
                         const std::string& rotorlab) {
  const fs::path dir = fs::absolute(sweep_dir);
  fs::create_directories(dir / "slurm");
  const fs::path script = write_job_script(dir, rotorlab);
  std::vector<std::string> argv = {"sbatch", "--parsable", "--job-name=rotorlab-sweep",
                                   "--array=" + array_spec(runs),
                                   "--output=" + (dir / "slurm" / "%A_%a.out").string(),
                                   "--cpus-per-task=" + std::to_string(o.cpus_per_task)};
  if (!o.partition.empty()) argv.push_back("--partition=" + o.partition);
  if (!o.time.empty()) argv.push_back("--time=" + o.time);
  if (!o.mem.empty()) argv.push_back("--mem=" + o.mem);
  argv.push_back(script.string());
  std::string output;
  const int code = run_program(argv, output);
  // --parsable prints "JOBID" or "JOBID;CLUSTER".
  const std::string job = output.substr(0, output.find_first_of(";\n"));
  if (code != 0 || job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
    throw SweepError("sbatch refused the job array (exit code " + std::to_string(code) + "): " + output);
  json submissions = read_submissions(dir);
  submissions.push_back({{"job", job}, {"runs", runs}});
  write_file_atomically(submissions_file(dir).string(), submissions.dump(2) + "\n");
  return job;
}

SlurmQueue slurm_queue(const fs::path& sweep_dir, std::string& error) {
  error.clear();
  const json submissions = read_submissions(sweep_dir);
  if (submissions.empty()) return {};
  std::set<std::string> jobs;
  for (const auto& s : submissions) jobs.insert(s.at("job").get<std::string>());
  // All of the user's array elements, one per line, filtered here: asking squeue for
  // job ids it has already forgotten is an error, not an empty answer.
  std::string output;
  try {
    const int code = run_program({"squeue", "--noheader", "--me", "--array", "--format=%F|%K|%T"}, output, false);
    if (code != 0) {
      error = "squeue failed (exit code " + std::to_string(code) + ")";
      return {};
    }
  } catch (const std::runtime_error& e) {
    error = e.what();
    return {};
  }
  SlurmQueue queue;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string job, task, state;
    if (!std::getline(fields, job, '|') || !std::getline(fields, task, '|') || !std::getline(fields, state)) continue;
    if (!jobs.count(job) || task.empty() || task.find_first_not_of("0123456789") != std::string::npos) continue;
    queue[std::stoul(task)] = {job + "_" + task, state};
  }
  return queue;
}

}  // namespace rotorlab
