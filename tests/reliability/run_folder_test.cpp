// Class 1: a run folder belongs to one run. A second train is kept out by the lock, a new
// run never overwrites files it did not write, --resume checks that checkpoint, config and
// metrics are this run's, and --out of export never replaces a checkpoint, link or device.
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/rl/checkpoint.hpp"
#include "core/rl/td3.hpp"
#include "core/run/run_lock.hpp"
#include "tests/reliability/reliability_support.hpp"

using namespace reliability;

namespace {

// Two short finished runs (seeds 1 and 2), trained once for the suite; each test works
// on copies.
class RunFolder : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = fresh_dir("run_folder");
    std::string out;
    ASSERT_EQ(train_small(base_ / "one", 1, 2000, &out), 0) << out;
    ASSERT_EQ(train_small(base_ / "two", 2, 2000, &out), 0) << out;
  }
  static fs::path copy_of(const std::string& run, const std::string& name) {
    const fs::path to = base_ / name;
    fs::remove_all(to);
    fs::copy(base_ / run, to, fs::copy_options::recursive);
    return to;
  }
  static inline fs::path base_;
};

}  // namespace

TEST_F(RunFolder, SecondTrainIntoALockedFolderIsRefused) {
  const fs::path dir = base_ / "locked";
  fs::remove_all(dir);
  fs::create_directories(dir);
  rotorlab::RunLock lock;  // as a train that is running there holds it
  ASSERT_TRUE(lock.try_acquire(dir / "train.lock"));
  std::string out;
  EXPECT_NE(train_small(dir, 1, 2000, &out), 0);
  EXPECT_TRUE(contains(out, "is in use")) << out;
  EXPECT_FALSE(fs::exists(dir / "metrics.csv"));
  EXPECT_FALSE(fs::exists(dir / "config.json"));
}

TEST_F(RunFolder, ResumeIntoALockedFolderIsRefused) {
  const fs::path dir = copy_of("one", "locked_resume");
  const std::string metrics = read_file(dir / "metrics.csv");
  rotorlab::RunLock lock;
  ASSERT_TRUE(lock.try_acquire(dir / "train.lock"));
  std::string out;
  EXPECT_NE(run("train --resume " + dir.string(), &out), 0);
  EXPECT_TRUE(contains(out, "is in use")) << out;
  EXPECT_EQ(read_file(dir / "metrics.csv"), metrics);
}

TEST_F(RunFolder, NewRunNeverOverwritesAUsersFiles) {
  for (const char* name : {"policy.h", "config.json", "metrics.csv", "run.json"}) {
    const fs::path dir = base_ / (std::string("users_") + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_file(dir / name, "the user's own file\n");
    std::string out;
    EXPECT_NE(train_small(dir, 1, 2000, &out), 0) << name;
    EXPECT_TRUE(contains(out, "already holds")) << out;
    EXPECT_EQ(read_file(dir / name), "the user's own file\n") << name;
    EXPECT_FALSE(fs::exists(dir / "checkpoint"));
  }
}

TEST_F(RunFolder, OutThatIsAFileIsRefused) {
  const fs::path file = base_ / "a_file";
  write_file(file, "data");
  std::string out;
  EXPECT_NE(train_small(file, 1, 2000, &out), 0);
  EXPECT_TRUE(contains(out, "is not a folder")) << out;
  EXPECT_EQ(read_file(file), "data");
}

TEST_F(RunFolder, ResumeRefusesACheckpointOfAnotherRun) {
  const fs::path dir = copy_of("one", "foreign_checkpoint");
  fs::copy_file(base_ / "two" / "checkpoint", dir / "checkpoint", fs::copy_options::overwrite_existing);
  const std::string metrics = read_file(dir / "metrics.csv");
  std::string out;
  EXPECT_NE(run("train --resume " + dir.string(), &out), 0);
  EXPECT_TRUE(contains(out, "belongs to another run")) << out;
  EXPECT_EQ(read_file(dir / "metrics.csv"), metrics);
}

TEST_F(RunFolder, ResumeRefusesAnEditedConfig) {
  const fs::path dir = copy_of("one", "edited_config");
  std::string config = read_file(dir / "config.json");
  const size_t at = config.find("\"batch_size\": 32");
  ASSERT_NE(at, std::string::npos) << config;
  config.replace(at, 16, "\"batch_size\": 64");
  write_file(dir / "config.json", config);
  std::string out;
  EXPECT_NE(run("train --resume " + dir.string(), &out), 0);
  EXPECT_TRUE(contains(out, "/td3/batch_size is 64 in the file but 32 in the checkpoint")) << out;
  // A config.json that is no configuration at all is refused too.
  write_file(dir / "config.json", "{\"td3\": {\"batch_size\": 0}}");
  EXPECT_NE(run("train --resume " + dir.string(), &out), 0);
  EXPECT_TRUE(contains(out, "no longer holds this run's configuration")) << out;
}

TEST_F(RunFolder, ResumeRefusesMetricsOfAnotherRun) {
  const fs::path dir = copy_of("one", "foreign_metrics");
  fs::copy_file(base_ / "two" / "metrics.csv", dir / "metrics.csv", fs::copy_options::overwrite_existing);
  std::string out;
  EXPECT_NE(run("train --resume " + dir.string(), &out), 0);
  EXPECT_TRUE(contains(out, "metrics.csv is not this run's")) << out;
}

TEST_F(RunFolder, ResumeOfItsOwnFilesSucceedsAndCleansStaleTemporaries) {
  const fs::path dir = copy_of("one", "own");
  write_file(dir / "checkpoint.tmp.99999999", "half a checkpoint");
  write_file(dir / "notes.tmp.1", "not a run file");
  std::string out;
  EXPECT_EQ(run("train --resume " + dir.string(), &out), 0) << out;
  EXPECT_FALSE(fs::exists(dir / "checkpoint.tmp.99999999"));
  EXPECT_TRUE(fs::exists(dir / "notes.tmp.1"));
}

TEST_F(RunFolder, ResumeRefusesRunFilesThatAreLinks) {
  const fs::path dir = copy_of("one", "linked");
  const fs::path elsewhere = base_ / "elsewhere_policy.h";
  write_file(elsewhere, "kept\n");
  fs::remove(dir / "policy.h");
  fs::create_symlink(elsewhere, dir / "policy.h");
  std::string out;
  EXPECT_NE(run("train --resume " + dir.string(), &out), 0);
  EXPECT_TRUE(contains(out, "is not a regular file")) << out;
  EXPECT_TRUE(fs::is_symlink(dir / "policy.h"));
}

TEST_F(RunFolder, ExportNeverReplacesACheckpointLinkOrDevice) {
  const fs::path dir = copy_of("one", "export");
  const std::string checkpoint = read_file(dir / "checkpoint");
  std::string out;
  EXPECT_NE(run("export --checkpoint " + dir.string() + " --out " + (dir / "checkpoint").string(), &out), 0);
  EXPECT_TRUE(contains(out, "is not a policy header")) << out;
  EXPECT_EQ(read_file(dir / "checkpoint"), checkpoint);

  fs::create_symlink(dir / "config.json", dir / "link.h");
  EXPECT_NE(run("export --checkpoint " + dir.string() + " --out " + (dir / "link.h").string(), &out), 0);
  EXPECT_TRUE(contains(out, "not a regular file")) << out;
  EXPECT_TRUE(fs::is_symlink(dir / "link.h"));

  EXPECT_NE(run("export --checkpoint " + dir.string() + " --out /dev/null", &out), 0);
  EXPECT_TRUE(contains(out, "not a regular file")) << out;
  EXPECT_NE(run("export --checkpoint " + dir.string() + " --out " + dir.string(), &out), 0);
  EXPECT_TRUE(contains(out, "is a folder")) << out;

  // A header rotorlab wrote is replaced: exporting again is normal.
  EXPECT_EQ(run("export --checkpoint " + dir.string() + " --out " + (dir / "policy.h").string(), &out), 0) << out;
  EXPECT_EQ(run("export --checkpoint " + dir.string() + " --out " + (dir / "new.h").string(), &out), 0) << out;
  EXPECT_EQ(read_file(dir / "new.h"), read_file(dir / "policy.h"));
}

TEST_F(RunFolder, TrackOutNeverReplacesAnotherFile) {
  const fs::path dir = copy_of("one", "track_out");
  const std::string checkpoint = read_file(dir / "checkpoint");
  std::string out;
  EXPECT_NE(run("track --controller pid --trajectory hover --hover-seconds 0.5 --out " + (dir / "checkpoint").string(), &out), 0);
  EXPECT_TRUE(contains(out, "is not a flight CSV")) << out;
  EXPECT_EQ(read_file(dir / "checkpoint"), checkpoint);
  const fs::path csv = dir / "flight.csv";
  EXPECT_EQ(run("track --controller pid --trajectory hover --hover-seconds 0.5 --out " + csv.string(), &out), 0) << out;
  EXPECT_EQ(run("track --controller pid --trajectory hover --hover-seconds 0.5 --out " + csv.string(), &out), 0) << out;
}

TEST(RunIdentity, TheCheckpointCarriesIt) {
  rotorlab::TrainingConfig c;
  c.hidden_units = 16;
  c.total_steps = 1000;
  rotorlab::Td3 td3(c);
  td3.run(10);
  std::string id;
  rotorlab::checkpoint_from_bytes(rotorlab::checkpoint_bytes(td3, "abc123"), &id);
  EXPECT_EQ(id, "abc123");
  // Without one (the browser's downloads) it reads back empty.
  EXPECT_NO_THROW(rotorlab::checkpoint_from_bytes(rotorlab::checkpoint_bytes(td3), &id));
  EXPECT_EQ(id, "");
}
