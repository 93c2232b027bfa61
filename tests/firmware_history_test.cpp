// The action history at 100 Hz while the policy runs at 500 Hz: the observation holds only
// completed 10 ms windows (oldest first, newest last), each the mean of its 5 outputs.
extern "C" {
#include "rotorlab_history.h"
}

#include <gtest/gtest.h>

#include <vector>

namespace {

std::vector<float> written(const rotorlab_history_t& h) {
  std::vector<float> out(static_cast<std::size_t>(h.length * ROTORLAB_ACTION_DIM), -99.0f);
  rotorlab_history_write(&h, out.data());
  return out;
}

TEST(firmware_history, InitFillsWithZeroAndRejectsBadSizes) {
  rotorlab_history_t h;
  ASSERT_EQ(rotorlab_history_init(&h, 32, 5), 0);
  for (float v : written(h)) EXPECT_EQ(v, 0.0f);
  EXPECT_EQ(rotorlab_history_init(&h, ROTORLAB_HISTORY_CAPACITY + 1, 5), -1);
  EXPECT_EQ(rotorlab_history_init(&h, -1, 5), -1);
  EXPECT_EQ(rotorlab_history_init(&h, 32, 0), -1);
}

TEST(firmware_history, ShiftsOnlyEveryFifthOutputWithTheWindowMean) {
  rotorlab_history_t h;
  ASSERT_EQ(rotorlab_history_init(&h, 3, 5), 0);
  const std::vector<float> before = written(h);
  // Outputs 1..5 (per motor offset m/10): their mean is 3 + m/10.
  for (int n = 1; n <= 5; ++n) {
    const float a[4] = {n + 0.0f, n + 0.1f, n + 0.2f, n + 0.3f};
    const int shifted = rotorlab_history_push(&h, a);
    EXPECT_EQ(shifted, n == 5 ? 1 : 0) << n;
    if (n < 5) {
      EXPECT_EQ(written(h), before) << "the window in progress must not show in the observation";
    }
  }
  const std::vector<float> after = written(h);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(after[static_cast<std::size_t>(j)], 0.0f);            // oldest
    EXPECT_EQ(after[static_cast<std::size_t>(4 + j)], 0.0f);
    EXPECT_NEAR(after[static_cast<std::size_t>(8 + j)], 3.0f + 0.1f * j, 1e-6f);  // newest
  }
}

TEST(firmware_history, OldestFirstNewestLastAndOldestDropped) {
  rotorlab_history_t h;
  ASSERT_EQ(rotorlab_history_init(&h, 4, 1), 0);  // decimation 1: every output is an entry
  for (int n = 1; n <= 6; ++n) {
    const float a[4] = {static_cast<float>(n), 0, 0, 0};
    rotorlab_history_push(&h, a);
  }
  const std::vector<float> out = written(h);
  EXPECT_EQ(out[0], 3.0f);
  EXPECT_EQ(out[4], 4.0f);
  EXPECT_EQ(out[8], 5.0f);
  EXPECT_EQ(out[12], 6.0f);
}

TEST(firmware_history, FillSetsEveryEntryAndRestartsTheWindow) {
  rotorlab_history_t h;
  ASSERT_EQ(rotorlab_history_init(&h, 32, 5), 0);
  const float a[4] = {1, 1, 1, 1};
  for (int n = 0; n < 3; ++n) rotorlab_history_push(&h, a);  // a partial window
  const float fill[4] = {0.25f, -0.5f, 0.75f, 0.0f};
  rotorlab_history_fill(&h, fill);
  const std::vector<float> out = written(h);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], fill[i % 4]);
  // The partial window was discarded: 4 more outputs do not complete a window, the 5th does.
  for (int n = 0; n < 4; ++n) EXPECT_EQ(rotorlab_history_push(&h, a), 0);
  EXPECT_EQ(rotorlab_history_push(&h, a), 1);
}

TEST(firmware_history, ZeroLengthHistoryIsAllowed) {
  rotorlab_history_t h;
  ASSERT_EQ(rotorlab_history_init(&h, 0, 5), 0);
  const float a[4] = {1, 2, 3, 4};
  for (int n = 0; n < 10; ++n) rotorlab_history_push(&h, a);
  float sentinel = 42.0f;
  rotorlab_history_write(&h, &sentinel);
  EXPECT_EQ(sentinel, 42.0f);
}

}  // namespace
