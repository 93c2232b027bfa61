// The fork-join helper: every task offered runs exactly once, on the helper or taken back
// by the waiting thread, and its results are visible after wait() either way.
#include "core/rl/worker_thread.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace rotorlab {
namespace {

struct Count {
  std::vector<int> runs;  // how often task i ran
  int current = 0;
  std::atomic<int> on_helper{0};
  std::thread::id caller;
  static void task(void* self) {
    auto& c = *static_cast<Count*>(self);
    ++c.runs[static_cast<size_t>(c.current)];
    if (std::this_thread::get_id() != c.caller) ++c.on_helper;
  }
};

TEST(WorkerThread, EveryTaskRunsExactlyOnceWhereverItRuns) {
  constexpr int kTasks = 20000;
  WorkerThread helper(true);
  ASSERT_TRUE(helper.enabled());
  Count c;
  c.runs.assign(kTasks, 0);
  c.caller = std::this_thread::get_id();
  for (int i = 0; i < kTasks; ++i) {
    c.current = i;
    helper.start(&Count::task, &c);
    if (i % 2) std::this_thread::yield();  // some offers are taken by the helper, some back
    helper.wait();
    ASSERT_EQ(c.runs[static_cast<size_t>(i)], 1) << "task " << i;
  }
  // Each task ran on exactly one of the two threads, and the caller counted its own.
  EXPECT_EQ(c.on_helper.load() + helper.taken_back(), kTasks);
}

TEST(WorkerThread, DisabledRunsInline) {
  WorkerThread none(false);
  Count c;
  c.runs.assign(1, 0);
  c.caller = std::this_thread::get_id();
  none.start(&Count::task, &c);
  EXPECT_EQ(c.runs[0], 1);  // already, before wait()
  none.wait();
  EXPECT_EQ(c.on_helper.load(), 0);
  EXPECT_EQ(none.taken_back(), 0);
}

}  // namespace
}  // namespace rotorlab
