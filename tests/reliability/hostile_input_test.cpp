// Issue 28, class 1: no input crashes rotorlab or exhausts the machine. JSON nested far
// deeper than any real file (200,000 levels, 400 KB) used to overflow the stack of every
// reader that walks the value (the checks and their error messages recurse); now each
// reader stops at one depth and one size limit (core/util/json_limits.hpp), naming it.
#include <gtest/gtest.h>

#include "core/rl/checkpoint.hpp"
#include "core/util/json_limits.hpp"
#include "tests/reliability/reliability_support.hpp"

using namespace reliability;

namespace {

std::string nested(int depth) { return std::string(static_cast<size_t>(depth), '[') + std::string(static_cast<size_t>(depth), ']'); }

const char* kTooDeep = "nested deeper than 100 levels, rotorlab's limit for JSON input";

}  // namespace

TEST(HostileInput, TheJsonLimitsAcceptRealFilesAndNameWhatTheyRefuse) {
  EXPECT_NO_THROW(rotorlab::parse_json(nested(100)));
  EXPECT_NO_THROW(rotorlab::parse_json(R"({"td3": {"actor_optimizer": {"learning_rate": 0.001}}})"));
  try {
    rotorlab::parse_json(nested(101));
    ADD_FAILURE() << "101 levels were accepted";
  } catch (const nlohmann::json::parse_error& e) {
    EXPECT_TRUE(contains(e.what(), kTooDeep)) << e.what();
  }
  try {
    rotorlab::parse_json(std::string(rotorlab::kMaxJsonBytes + 1, ' '));
    ADD_FAILURE() << "a text over the size limit was accepted";
  } catch (const nlohmann::json::parse_error& e) {
    EXPECT_TRUE(contains(e.what(), "longer than 64 MiB")) << e.what();
  }
}

TEST(HostileInput, EveryJsonReaderOfTheCommandLineRefusesADeepFileInWords) {
  const fs::path dir = fresh_dir("hostile_input");
  const fs::path deep = dir / "deep.json";
  write_file(deep, nested(200000));
  const std::string d = deep.string();
  std::vector<std::string> commands = {
      "train --out " + (dir / "a").string() + " --config " + d,
      "train --out " + (dir / "b").string() + " --model " + d,
      "model show " + d,
      "bench gemm --config " + d,
      "track --controller pid --gains " + d,
      "sweep run " + d + " --out " + (dir / "sweep").string(),
  };
  // A run to evaluate with deep overrides, and whose run file is then replaced by one.
  ASSERT_EQ(train_small(dir / "run", 1, 1000), 0);
  commands.push_back("eval --checkpoint " + (dir / "run").string() + " --eval-overrides " + d);
  commands.push_back("train --out " + (dir / "c").string() + " --steps 1000 --eval-overrides " + d);
  for (const std::string& c : commands) {
    std::string out;
    EXPECT_EQ(run(c, &out), 1) << c << ": " << out;  // an error, not a crash (128 + signal)
    EXPECT_TRUE(contains(out, kTooDeep)) << c << ": " << out;
  }
  write_file(dir / "run" / "run.json", nested(200000));
  std::string out;
  EXPECT_EQ(run("train --resume " + (dir / "run").string(), &out), 1) << out;
  EXPECT_TRUE(contains(out, kTooDeep)) << out;
}

TEST(HostileInput, ACheckpointWithADeepConfigurationIsRefused) {
  // A well-formed checkpoint whose embedded configuration is replaced, checksum and all.
  const fs::path dir = fresh_dir("hostile_checkpoint");
  ASSERT_EQ(train_small(dir / "run", 1, 1000), 0);
  std::string bytes = read_file(dir / "run" / "checkpoint");
  const size_t magic = std::string("ROTORLAB-CHECKPOINT\n").size();
  uint64_t config_size;
  std::memcpy(&config_size, bytes.data() + magic + 4, 8);
  const std::string deep = nested(200000);
  const uint64_t deep_size = deep.size();
  bytes.replace(magic + 4 + 8, config_size, deep);
  std::memcpy(bytes.data() + magic + 4, &deep_size, 8);
  bytes.resize(bytes.size() - 4);
  const uint32_t crc = rotorlab::checkpoint_crc32(bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&crc), 4);
  try {
    rotorlab::checkpoint_from_bytes(bytes);
    ADD_FAILURE() << "the checkpoint was loaded";
  } catch (const rotorlab::CheckpointError& e) {
    EXPECT_TRUE(contains(e.what(), kTooDeep)) << e.what();
  }
}

TEST(HostileInput, CountsPastTrainsLimitsAndFilesThatNeverEndAreRefusedInWords) {
  const fs::path dir = fresh_dir("hostile_counts");
  // Each count is checked against the same limits as train's and eval's before anything is
  // allocated; each text input stops reading at the size limit; a checkpoint is a file.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bench sim --width 2000000000", "--width: must be a whole number from 1 to 100000"},
      {"bench sim --steps 2000000000", "--steps: must be a whole number from 1 to 100000000"},
      {"bench train --steps 2000000000", "--steps: must be a whole number from 1 to 100000000"},
      {"bench train --repeats 2000000000", "--repeats: must be a whole number from 1 to 1000"},
      {"bench gemm --repeats 0", "--repeats: must be a whole number from 1 to 1000"},
      {"train --threads 3 --out " + (dir / "t").string(), "--threads: must be a whole number from 1 to 2"},
      {"eval --checkpoint /dev/zero", "/dev/zero is not a regular file"},
      {"eval --header /dev/zero", "/dev/zero is longer than 64 MiB"},
      {"track --controller pid --trajectory waypoints:/dev/zero", "waypoint file /dev/zero is longer than 64 MiB"},
      {"sweep run /dev/zero --out " + (dir / "sweep").string(), "longer than 64 MiB"},
  };
  for (const auto& [command, message] : cases) {
    std::string out;
    const int code = run(command, &out);
    EXPECT_TRUE(code > 0 && code < 128) << command << ": exit " << code << ": " << out;  // an error, not a crash
    EXPECT_TRUE(contains(out, message)) << command << ": " << out;
  }
}
