// Class 4: fail fast, never finish on garbage. Training stops at the update where a loss
// or the actor's weights become non-finite, names the likely setting, and leaves the
// folder's last sound checkpoint; a checkpoint with non-finite weights is never loaded.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rl/checkpoint.hpp"
#include "core/rl/td3.hpp"
#include "tests/reliability/reliability_support.hpp"

using namespace reliability;

namespace {

rotorlab::TrainingConfig small() {
  rotorlab::TrainingConfig c;
  c.hidden_units = 16;
  c.td3.batch_size = 32;
  c.td3.critic_warmup = 200;
  c.td3.actor_warmup = 400;
  c.total_steps = 5000;
  return c;
}

}  // namespace

TEST(Divergence, StopsAtTheUpdateWhereTheCriticLossBecomesNonFinite) {
  rotorlab::TrainingConfig c = small();
  c.td3.critic_optimizer.learning_rate = 1e30;
  rotorlab::Td3 td3(c);
  try {
    td3.run(5000);
    FAIL() << "trained to the end on non-finite values";
  } catch (const rotorlab::TrainingDiverged& e) {
    const std::string what = e.what();
    EXPECT_TRUE(contains(what, "training diverged at step " + std::to_string(td3.step()))) << what;
    EXPECT_TRUE(contains(what, "loss is not finite")) << what;
    EXPECT_TRUE(contains(what, "td3.critic_optimizer.learning_rate = 1e+30")) << what;
  }
  EXPECT_LT(td3.step(), 5000);
  EXPECT_EQ(td3.step() % c.td3.critic_interval, 0);  // an update step
  // And it stays stopped: no further steps on garbage.
  const int64_t at = td3.step();
  EXPECT_THROW(td3.run(100), rotorlab::TrainingDiverged);
  EXPECT_EQ(td3.step(), at);
}

TEST(Divergence, SoundTrainingIsNotStopped) {
  rotorlab::Td3 td3(small());
  EXPECT_EQ(td3.run(5000), 5000);
  EXPECT_TRUE(rotorlab::all_finite(td3.actor()));
}

TEST(Divergence, TrainCommandFailsThereAndKeepsTheLastSoundCheckpoint) {
  const fs::path dir = fresh_dir("divergence") / "run";
  std::string out;
  const int code = train_small(dir, 1, 6000, &out,
                               R"({"td3": {"critic_warmup": 1500, "actor_warmup": 3000, "batch_size": 32, "hidden_units": 16,
                                           "critic_optimizer": {"learning_rate": 1e30}}})");
  EXPECT_NE(code, 0);
  EXPECT_TRUE(contains(out, "training diverged at step")) << out;
  EXPECT_TRUE(contains(out, "td3.critic_optimizer.learning_rate")) << out;
  // The checkpoint at step 1000 came before the first update and is sound.
  std::unique_ptr<rotorlab::Trainer> kept;
  ASSERT_NO_THROW(kept = rotorlab::load_checkpoint((dir / "checkpoint").string())) << out;
  EXPECT_LT(kept->step(), 6000);
  EXPECT_TRUE(rotorlab::all_finite(kept->policy()));
}

TEST(Divergence, CheckpointWithNonFiniteWeightsIsRefused) {
  rotorlab::Td3 td3(small());
  td3.run(10);
  bool first = true;  // the first state visited is the actor's first weight
  td3.for_each_state([&](const char*, void* data, size_t) {
    if (first) static_cast<float*>(data)[0] = NAN;
    first = false;
  });
  const std::string bytes = rotorlab::checkpoint_bytes(td3);
  try {
    rotorlab::checkpoint_from_bytes(bytes);
    FAIL() << "loaded non-finite weights";
  } catch (const rotorlab::CheckpointError& e) {
    EXPECT_TRUE(contains(e.what(), "non-finite network weights")) << e.what();
  }
}
