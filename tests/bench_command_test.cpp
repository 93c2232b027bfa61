// `rotorlab bench train --config`: the configuration given is the one timed (its work
// follows its batch), and a bad file is refused by name. Short runs: results, not times.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/rotorlab_cli.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using rotorlab_cli_test::run;

namespace {
// 12000 steps: past the recipe's warm-ups (5k critic, 10k actor), so both kinds of update
// run in the timed configuration.
json bench_train(const std::string& extra) {
  std::string out;
  EXPECT_EQ(run("bench train --steps 12000 --repeats 1 --json" + extra, &out), 0) << out;
  return json::parse(out);
}
}  // namespace

TEST(BenchTrain, TimesTheConfigurationGivenInTheRecipesPlace) {
  const fs::path path = fs::path(testing::TempDir()) / ("half_batch_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << R"({"td3": {"batch_size": 128}})";
  const json recipe = bench_train("");
  const json half = bench_train(" --config " + path.string());
  fs::remove(path);
  // The updates' products scale with the batch; the actions' inference (a few % here)
  // does not, so half the batch is a little over half the work.
  const double ratio = half["flops"].get<double>() / recipe["flops"].get<double>();
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 0.6);
  // The paper preset beside it is the same in both runs.
  EXPECT_EQ(half["paper"]["flops"], recipe["paper"]["flops"]);
}

TEST(BenchTrain, RefusesABadConfigurationByName) {
  std::string out;
  EXPECT_NE(run("bench train --steps 1000 --repeats 1 --config /nonexistent/recipe.json", &out), 0);
  EXPECT_NE(out.find("cannot open config file /nonexistent/recipe.json"), std::string::npos) << out;
  const fs::path path = fs::path(testing::TempDir()) / ("bad_batch_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << R"({"td3": {"batch_size": 0}})";
  EXPECT_NE(run("bench train --steps 1000 --repeats 1 --config " + path.string(), &out), 0);
  fs::remove(path);
  EXPECT_NE(out.find("\"td3.batch_size\": must be positive"), std::string::npos) << out;
}
