// `rotorlab track` end to end on a short horizon: one flight writes its CSV and prints
// both errors; --table flies all five controllers on the three periods and prints the
// paper-style table (a barely trained policy crashes: infinity) with the paper's numbers;
// --plot writes one SVG per period; bad input is named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "tests/rotorlab_cli.hpp"

namespace fs = std::filesystem;

namespace {

using rotorlab_cli_test::fresh_dir;
using rotorlab_cli_test::run;


std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(TrackCommand, OneFlightWritesItsPathAndErrors) {
  const fs::path dir = fresh_dir("track_one");
  std::string out;
  ASSERT_EQ(run("track --controller geometric --trajectory lissajous:15 --cycles 1 --seeds 2 --out " +
                    (dir / "flight.csv").string(), &out), 0) << out;
  EXPECT_NE(out.find("geometric on lissajous:15, 2 seeds: RMSE 0.0"), std::string::npos) << out;
  EXPECT_NE(out.find("xy-RMSE"), std::string::npos);
  std::istringstream csv(read(dir / "flight.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "seed,t,x,y,z,qw,qx,qy,qz,rpm1,rpm2,rpm3,rpm4,x_ref,y_ref,z_ref");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    std::vector<double> v;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 16u) << line;
    EXPECT_NEAR(v[5] * v[5] + v[6] * v[6] + v[7] * v[7] + v[8] * v[8], 1.0, 1e-4) << line;  // a unit quaternion
    for (int r = 9; r < 13; ++r) EXPECT_TRUE(v[r] >= 0 && v[r] <= 21702.5) << line;        // the Crazyflie's RPM range
  }
  EXPECT_EQ(rows, 2 * (1 + 200 + 1500));  // 2 seeds x (the start, 2 s settling, one 15 s cycle at 100 Hz)
  // A flight CSV of an earlier rotorlab (no attitude, no rotors) is replaced; another file is not.
  std::ofstream(dir / "old.csv") << "seed,t,x,y,z,x_ref,y_ref,z_ref\n1,0.00,0,0,0,0,0,0\n";
  EXPECT_EQ(run("track --controller geometric --trajectory lissajous:15 --cycles 1 --log " + (dir / "old.csv").string(), &out), 0)
      << out;
  std::ofstream(dir / "notes.txt") << "my notes\n";
  EXPECT_NE(run("track --controller geometric --trajectory lissajous:15 --cycles 1 --log " + (dir / "notes.txt").string(), &out),
            0);
  EXPECT_EQ(read(dir / "notes.txt"), "my notes\n");

  std::ofstream(dir / "points.txt") << "0 0 0 0\n2 0.3 0 0\n4 0 0.3 0\n";
  ASSERT_EQ(run("track --controller pid --trajectory waypoints:" + (dir / "points.txt").string(), &out), 0) << out;
  ASSERT_EQ(run("track --controller indi --trajectory steps:" + (dir / "points.txt").string(), &out), 0) << out;
}

TEST(TrackCommand, TablePrintsAllControllersAndPeriods) {
  const fs::path dir = fresh_dir("track_table");
  std::ofstream(dir / "small.json") << R"({"td3": {"critic_warmup": 1000, "actor_warmup": 2000, "batch_size": 64}})";
  std::string out;
  ASSERT_EQ(run("train --steps 3000 --eval-interval 3000 --eval-episodes 4 --config " + (dir / "small.json").string() +
                    " --out " + (dir / "run").string(), &out), 0) << out;
  ASSERT_EQ(run("track --table --policy " + (dir / "run").string() + " --cycles 1 --settle 0.2 --plot " +
                    (dir / "plots").string(), &out), 0) << out;
  for (const char* row : {"| PID |", "| Geometric |", "| Nonlinear |", "| INDI |", "| Ours, mean of 1 run |",
                          "| Ours, median of 1 run |", "| Ours, minimum of 1 run |", "| Controller | 15 s e | 15 s e_xy |",
                          "5.5 s e_xy", "3.5 s e_xy", "real-flight numbers", "| Ours (policy) | 0.08 | 0.08 | 0.17 |"})
    EXPECT_NE(out.find(row), std::string::npos) << row << "\n" << out;
  // 3000 steps of training cannot fly: the policy's rows are infinite and its crashes listed.
  EXPECT_NE(out.find("| Ours, mean of 1 run | ∞ | ∞ |"), std::string::npos) << out;
  EXPECT_NE(out.find("Ours at 15 s: 1/1 runs crashed"), std::string::npos) << out;
  for (const char* svg : {"lissajous_15s.svg", "lissajous_5.5s.svg", "lissajous_3.5s.svg"}) {
    const std::string text = read(dir / "plots" / svg);
    EXPECT_NE(text.find("<polyline"), std::string::npos) << svg;
    EXPECT_NE(text.find("geometric, T ="), std::string::npos) << svg;
  }
}

// The cells of the table row that starts with `label` (without the label).
std::vector<std::string> row_cells(const std::string& table, const std::string& label) {
  std::vector<std::string> cells;
  const size_t at = table.find("| " + label + " |");
  if (at == std::string::npos) return cells;
  std::istringstream row(table.substr(at + label.size() + 4, table.find('\n', at) - at - label.size() - 4));
  for (std::string cell; std::getline(row, cell, '|');)
    if (cell.size() > 2) cells.push_back(cell.substr(1, cell.size() - 2));
  return cells;
}

// Among runs that keep control everywhere (here all, with no tube), the lowest middle-period RMSE.
TEST(TrackCommand, BestRunIsTheOneWithTheLowestErrorAtTheMiddlePeriod) {
  const fs::path dir = fresh_dir("track_best");
  std::ofstream(dir / "small.json") << R"({"td3": {"critic_warmup": 1000, "actor_warmup": 2000, "batch_size": 64}})";
  std::string out, runs;
  for (const char* seed : {"1", "2", "3"}) {
    const std::string run_dir = (dir / (std::string("run") + seed)).string();
    ASSERT_EQ(run("train --steps 3000 --eval-interval 3000 --eval-episodes 4 --seed " + std::string(seed) +
                      " --config " + (dir / "small.json").string() + " --out " + run_dir, &out), 0) << out;
    runs += " " + run_dir;
  }
  // Untrained policies drift off: with no crash distance they keep finite, different errors.
  ASSERT_EQ(run("track --table --cycles 1 --settle 0.2 --periods 3,2,1 --crash-distance 1e9 --policy" + runs, &out), 0)
      << out;
  const auto best = row_cells(out, "Ours, best run at 2 s"), minimum = row_cells(out, "Ours, minimum of 3 runs"),
             median = row_cells(out, "Ours, median of 3 runs");
  ASSERT_EQ(best.size(), 6u) << out;
  ASSERT_EQ(minimum.size(), 6u) << out;
  EXPECT_EQ(best[2], minimum[2]) << out;  // the 2 s RMSE with z is the runs' minimum
  EXPECT_NE(best[2], median[2]) << out;   // and the three runs differ
  EXPECT_NE(out.find("Ours, best run at 2 s: " + (dir / "run").string()), std::string::npos) << out;
  // With the 2 m tube every untrained run crashes: the best is then chosen among all of them.
  ASSERT_EQ(run("track --table --cycles 1 --settle 0.2 --periods 3,2,1 --policy" + runs, &out), 0) << out;
  EXPECT_EQ(row_cells(out, "Ours, best run at 2 s").size(), 6u) << out;
  EXPECT_NE(out.find("Ours, best run at 2 s at 2 s: 1/1 flights crashed"), std::string::npos) << out;
}

TEST(TrackCommand, BadInputIsNamed) {
  std::string out;
  EXPECT_EQ(run("track --controller lqr", &out), 1);
  EXPECT_NE(out.find("unknown controller \"lqr\""), std::string::npos) << out;
  EXPECT_EQ(run("track --controller pid --trajectory lissajous:-2", &out), 1);
  EXPECT_NE(out.find("period"), std::string::npos) << out;
  EXPECT_EQ(run("track --controller pid --trajectory circle", &out), 1);
  EXPECT_NE(out.find("unknown trajectory \"circle\""), std::string::npos) << out;
  EXPECT_EQ(run("track --controller policy:/nonexistent/run", &out), 1);
  EXPECT_NE(out.find("no trained run at /nonexistent/run"), std::string::npos) << out;
  EXPECT_EQ(run("track --controller pid --trajectory waypoints:/nonexistent/points", &out), 1);
  EXPECT_NE(out.find("cannot open waypoint file"), std::string::npos) << out;
  const fs::path dir = fresh_dir("track_bad");
  std::ofstream(dir / "gains.json") << R"({"position_xy": 1})";
  EXPECT_EQ(run("track --controller pid --gains " + (dir / "gains.json").string(), &out), 1);
  EXPECT_NE(out.find("\"position_z\": missing"), std::string::npos) << out;
  EXPECT_EQ(run("track --table --controller pid", &out), 1);
  EXPECT_NE(out.find("leave out --controller"), std::string::npos) << out;
  ASSERT_EQ(run("track --controller nonlinear --print-gains", &out), 0);
  EXPECT_NE(out.find("\"tilt_time_constant\""), std::string::npos) << out;
}
