// Class 2: output is complete or the command fails. Write errors on standard output (a
// full disk, a closed descriptor), read errors on input, and states no JSON can hold
// end with a non-zero exit and a message.
#include <gtest/gtest.h>

#include "tests/reliability/reliability_support.hpp"

using namespace reliability;

namespace {

const std::string kHover =
    R"({"state":{"position":[0,0,0],"orientation":[1,0,0,0],"linear_velocity":[0,0,0],"angular_velocity":[0,0,0],)"
    R"("rpm":[14476,14476,14476,14476]},"actions":[[0.334,0.334,0.334,0.334],[0.334,0.334,0.334,0.334]]})";

fs::path rollouts(const std::string& name, int lines) {
  const fs::path file = fresh_dir("complete_output") / name;
  std::string text;
  for (int i = 0; i < lines; ++i) text += kHover + "\n";
  write_file(file, text);
  return file;
}

}  // namespace

TEST(CompleteOutput, SimulateIntoAFullDiskFails) {
  std::string out;
  // Small and large outputs: the error may come at the last flush or in the middle.
  for (int lines : {1, 2000}) {
    EXPECT_NE(run("simulate " + rollouts("full.jsonl", lines).string(), &out, "/dev/full"), 0) << lines;
    EXPECT_TRUE(contains(out, "cannot write")) << out;
  }
}

TEST(CompleteOutput, SimulateWithStandardOutputClosedFails) {
  std::string out;
  EXPECT_NE(run("simulate " + rollouts("closed.jsonl", 3).string(), &out, "&-"), 0);
  EXPECT_TRUE(contains(out, "cannot write")) << out;
}

TEST(CompleteOutput, EvalAndTrackOnAnUnwritableStandardOutputFail) {
  const fs::path dir = fresh_dir("complete_output_eval") / "run";
  std::string out;
  ASSERT_EQ(train_small(dir, 1, 1000, &out), 0) << out;
  EXPECT_NE(run("eval --checkpoint " + dir.string() + " --episodes 4", &out, "/dev/full"), 0);
  EXPECT_TRUE(contains(out, "cannot write")) << out;
  EXPECT_NE(run("eval --checkpoint " + dir.string() + " --episodes 4 --json", &out, "/dev/full"), 0);
  EXPECT_NE(run("track --controller pid --trajectory hover --hover-seconds 0.5", &out, "/dev/full"), 0);
  EXPECT_TRUE(contains(out, "cannot write")) << out;
  EXPECT_NE(run("track --controller pid --trajectory hover --hover-seconds 0.5 --json", &out, "&-"), 0);
}

TEST(CompleteOutput, SimulateOnAFolderIsAReadError) {
  std::string out;
  EXPECT_NE(run("simulate " + fresh_dir("complete_output_folder").string(), &out), 0);
  EXPECT_TRUE(contains(out, "cannot read")) << out;
  // Standard input that is a folder: the read fails, it is not an empty input.
  EXPECT_NE(run("simulate < " + fresh_dir("complete_output_folder2").string(), &out), 0);
  EXPECT_TRUE(contains(out, "cannot read")) << out;
}

TEST(CompleteOutput, ADivergingStateIsAnErrorNamingRolloutAndStep) {
  // Finite input whose spin overflows float within the first step.
  const std::string wild =
      R"({"state":{"position":[0,0,0],"orientation":[1,0,0,0],"linear_velocity":[0,0,0],)"
      R"("angular_velocity":[3e38,3e38,-3e38],"rpm":[14476,14476,14476,14476]},"actions":[[0,0,0,0],[0,0,0,0]]})";
  const fs::path file = fresh_dir("complete_output_wild") / "wild.jsonl";
  write_file(file, kHover + "\n" + wild + "\n");
  std::string out;
  EXPECT_NE(run("simulate " + file.string(), &out), 0);
  EXPECT_TRUE(contains(out, "line 2")) << out;
  EXPECT_TRUE(contains(out, "actions[0]")) << out;
  EXPECT_TRUE(contains(out, "not finite")) << out;
  EXPECT_FALSE(contains(out, "inf")) << out;
  EXPECT_FALSE(contains(out, "nan")) << out;
}
