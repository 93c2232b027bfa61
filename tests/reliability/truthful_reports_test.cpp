// Class 7: reports say what is true. A result that does not fit the sweep (sweep.json
// edited) or that is damaged is reported as such, not as a killed run; impossible values
// are refused rather than printed; a flight that never flew has no RMSE.
#include <gtest/gtest.h>

#include "core/run/run_metrics.hpp"
#include "core/sweep/run_files.hpp"
#include "core/sweep/run_status.hpp"
#include "core/sweep/sweep_report.hpp"
#include "tests/reliability/reliability_support.hpp"

using namespace reliability;

namespace {

const char* kSweep = R"({"steps": 2000, "seeds": [1], "eval_interval": 1000, "configurations": [{"name": "base"}]})";

// A sweep folder whose one run is complete (files as a finished task leaves them).
fs::path finished_sweep(const std::string& name, rotorlab::SweepDefinition& sweep, const char* definition = kSweep) {
  const fs::path dir = fresh_dir(name);
  sweep = rotorlab::parse_sweep(definition, "sweep.json");
  rotorlab::init_sweep_dir(dir, sweep);
  const rotorlab::RunFiles f = rotorlab::run_files(dir, sweep, 0);
  fs::create_directories(f.dir);
  write_file(f.metrics, "step,wall_seconds,eval_length_mean,eval_length_std,eval_return_mean,eval_return_std\n"
                        "1000,1.0,10,1,5,1\n2000,2.0,20,1,9,1\n");
  rotorlab::write_result(f.result, {2000, 64, 1, 0.5, 0.1, 0.05});
  return dir;
}

}  // namespace

TEST(TruthfulReports, StatusOfAnEditedSweepSaysSo) {
  rotorlab::SweepDefinition sweep;
  const fs::path dir = finished_sweep("reports_edited", sweep);
  EXPECT_EQ(rotorlab::run_status(dir, sweep, 0, {}).state, rotorlab::RunState::done);
  rotorlab::SweepDefinition edited = sweep;
  edited.steps = 3000;
  const rotorlab::RunStatus s = rotorlab::run_status(dir, edited, 0, {});
  EXPECT_EQ(s.state, rotorlab::RunState::failed);
  EXPECT_TRUE(contains(s.detail, "result.json is for 2000 steps, but sweep.json says 3000")) << s.detail;
  EXPECT_FALSE(contains(s.detail, "killed")) << s.detail;
}

TEST(TruthfulReports, StatusOfACorruptResultSaysSo) {
  rotorlab::SweepDefinition sweep;
  const fs::path dir = finished_sweep("reports_corrupt", sweep);
  const rotorlab::RunFiles f = rotorlab::run_files(dir, sweep, 0);
  write_file(f.result, "{\"steps\": 2000, \"hover_");
  rotorlab::RunStatus s = rotorlab::run_status(dir, sweep, 0, {});
  EXPECT_EQ(s.state, rotorlab::RunState::failed);
  EXPECT_TRUE(contains(s.detail, "result.json is not valid JSON")) << s.detail;
  EXPECT_FALSE(contains(s.detail, "killed")) << s.detail;
  write_file(f.result, "{\"steps\": 2000}");
  s = rotorlab::run_status(dir, sweep, 0, {});
  EXPECT_TRUE(contains(s.detail, "lacks a field")) << s.detail;
}

TEST(TruthfulReports, ReportRefusesAnImpossibleSurvival) {
  rotorlab::SweepDefinition sweep;
  const fs::path dir = finished_sweep("reports_survival", sweep);
  const rotorlab::RunFiles f = rotorlab::run_files(dir, sweep, 0);
  std::string result = read_file(f.result);
  result.replace(result.find("\"hover_survival\": 0.5"), 21, "\"hover_survival\": 7");
  write_file(f.result, result);
  try {
    const rotorlab::SweepReport report = rotorlab::build_report(dir, sweep);
    FAIL() << rotorlab::report_markdown(report);
  } catch (const rotorlab::SweepError& e) {
    EXPECT_TRUE(contains(e.what(), "hover_survival 7, outside [0, 1]")) << e.what();
  }
  std::string out;
  EXPECT_NE(run("sweep report " + dir.string(), &out), 0);
  EXPECT_FALSE(contains(out, "700 %")) << out;
  EXPECT_EQ(rotorlab::run_status(dir, sweep, 0, {}).state, rotorlab::RunState::failed);
}

TEST(TruthfulReports, AFlightShorterThanOneStepHasNoError) {
  std::string out;
  for (const char* spec : {"lissajous:1e-300", "lissajous:0.001"}) {
    EXPECT_NE(run(std::string("track --controller pid --trajectory ") + spec + " --cycles 1", &out), 0) << spec;
    EXPECT_TRUE(contains(out, "there is nothing to fly")) << out;
    EXPECT_FALSE(contains(out, "RMSE 0.000")) << out;
  }
  EXPECT_NE(run("track --controller pid --trajectory lissajous:1e300", &out), 0);
  EXPECT_TRUE(contains(out, "longer than the limit")) << out;
}

TEST(TruthfulReports, ReportRefusesMetricsNoRunWrites) {
  rotorlab::SweepDefinition sweep;
  const fs::path dir = finished_sweep("reports_metrics", sweep);
  const rotorlab::RunFiles f = rotorlab::run_files(dir, sweep, 0);
  const std::string header = "step,wall_seconds,eval_length_mean,eval_length_std,eval_return_mean,eval_return_std\n";
  const auto report_error = [&] {
    try {
      return "no error: " + rotorlab::report_markdown(rotorlab::build_report(dir, sweep));
    } catch (const rotorlab::SweepError& e) {
      return std::string(e.what());
    }
  };
  write_file(f.metrics, header + "1000,1.0,-5,1,5,1\n2000,2.0,20,1,9,1\n");
  EXPECT_TRUE(contains(report_error(), "line 2: eval_length_mean -5 is negative")) << report_error();
  // A duplicate row would have blanked the step's column.
  write_file(f.metrics, header + "1000,1.0,10,1,5,1\n1000,1.0,10,1,5,1\n2000,2.0,20,1,9,1\n");
  EXPECT_TRUE(contains(report_error(), "line 3: step 1000 does not follow step 1000")) << report_error();
  write_file(f.metrics, header + "1000,1.0,ten,1,5,1\n2000,2.0,20,1,9,1\n");
  EXPECT_TRUE(contains(report_error(), "eval_length_mean \"ten\" is not a finite number")) << report_error();
  // Emptied: the report and the status both say so (they showed dashes and "done").
  write_file(f.metrics, "");
  EXPECT_TRUE(contains(report_error(), "metrics.csv holds no evaluation")) << report_error();
  const rotorlab::RunStatus s = rotorlab::run_status(dir, sweep, 0, {});
  EXPECT_EQ(s.state, rotorlab::RunState::failed);
  EXPECT_TRUE(contains(s.detail, "holds no evaluation")) << s.detail;
}

TEST(TruthfulReports, ALabelWithAPipeStaysOneCell) {
  rotorlab::SweepDefinition sweep;
  const fs::path dir = finished_sweep("reports_label", sweep,
                                      R"({"steps": 2000, "seeds": [1], "eval_interval": 1000,
                                          "configurations": [{"name": "base", "label": "TD3 | 64 units"}]})");
  const std::string table = rotorlab::report_markdown(rotorlab::build_report(dir, sweep));
  std::istringstream lines(table);
  std::string header, rule, row;
  std::getline(lines, header), std::getline(lines, rule), std::getline(lines, row);
  const auto cells = [](const std::string& line) {
    int n = 0;
    for (size_t i = 0; i < line.size(); ++i) n += line[i] == '|' && (i == 0 || line[i - 1] != '\\');
    return n;
  };
  EXPECT_TRUE(contains(row, "TD3 \\| 64 units")) << row;
  EXPECT_EQ(cells(row), cells(header)) << table;
}

TEST(TruthfulReports, HelpIntoAFullDiskFails) {
  std::string out;
  EXPECT_EQ(run("--help", &out, "/dev/null"), 0) << out;
  EXPECT_NE(run("--help", &out, "/dev/full"), 0) << out;
  EXPECT_TRUE(contains(out, "cannot write the output")) << out;
  EXPECT_NE(run("train --help", &out, "/dev/full"), 0) << out;
}

// metrics.csv says how each flight check ended: not run, stopped by the hover screen (its
// numbers, no episodes), its episodes short of the bar (no hover test), flown whole; and
// the file still reads back.
TEST(TruthfulReports, MetricsSayHowEachFlightCheckEnded) {
  const auto episodes = [](double length) {
    rotorlab::EvaluationResult e;
    e.episodes = 256;
    e.length_mean = length;
    return e;
  };
  const auto hover = [](int n, double survival, double xy) {
    rotorlab::HoverResult h;
    h.episodes = n;
    h.survival = survival;
    h.position_error_xy_m = h.position_error_m = xy;
    return h;
  };
  rotorlab::FlightCheckResult flew, missed, screened;
  flew.screen = hover(32, 1.0, 0.01);
  flew.episodes = episodes(490);
  flew.hover = hover(256, 0.996, 0.012);
  flew.flies = true;
  missed.screen = hover(32, 1.0, 0.01);
  missed.episodes = episodes(470);
  screened.screen = hover(32, 31.0 / 32, 0.0542);
  const fs::path path = fresh_dir("reports_check_cells") / "metrics.csv";
  write_file(path, rotorlab::kMetricsHeader);
  {
    rotorlab::MetricsWriter w(path);
    const rotorlab::RewardWeights weights{};
    w.append(10000, 1.0, episodes(400), weights, std::nullopt);
    w.append(20000, 2.0, episodes(480), weights, screened);
    w.append(30000, 3.0, episodes(480), weights, missed);
    w.append(40000, 4.0, episodes(490), weights, flew);
  }
  std::ifstream in(path);
  std::vector<std::string> ends;  // each row's check cells: length, survival, xy, flies
  for (std::string line; std::getline(in, line);) {
    size_t at = line.size();
    for (int commas = 0; commas < 4; ++commas) at = line.rfind(',', at - 1);
    ends.push_back(line.substr(at + 1));
  }
  ASSERT_EQ(ends.size(), 5u);
  EXPECT_EQ(ends[1], ",,,-");
  EXPECT_EQ(ends[2], ",0.9688,0.0542,screened out");
  EXPECT_EQ(ends[3], "470.00,,,no");
  EXPECT_EQ(ends[4], "490.00,0.9960,0.0120,yes");
  EXPECT_EQ(rotorlab::read_metrics(path).size(), 4u);
}
