// The training loop's network calls must not touch the heap. Eigen allocates with
// std::malloc, not operator new, and EIGEN_RUNTIME_NO_MALLOC is unusable here (it is
// compiled out by NDEBUG and, defined in one file only, breaks the one-definition rule),
// so this file counts calls of malloc itself: on glibc an executable's own malloc takes
// precedence over the C library's, and this one forwards to glibc's after counting.
// Counting is off except inside HeapCallCounter, so the rest of the test binary is
// unaffected. Skipped where that replacement is not available (other C libraries,
// sanitizers, which replace malloc themselves).
#include <cstdlib>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>
#include <random>

#include "core/nn/adam.hpp"
#include "core/nn/mlp.hpp"
#include "core/mdp/environment.hpp"
#include "core/sim/model_presets.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define ROTORLAB_NN_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ROTORLAB_NN_SANITIZED 1
#endif
#if defined(__GLIBC__) && !defined(ROTORLAB_NN_SANITIZED)
#define ROTORLAB_NN_COUNT_MALLOC 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_heap_calls{0};
}  // namespace

#ifdef ROTORLAB_NN_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);

void* malloc(std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
}
#endif

namespace rotorlab::nn {
namespace {

using Eigen::Index;
using FloatMatrix = Mlp<float>::Matrix;

// Heap calls made while an instance is alive.
class HeapCallCounter {
 public:
  HeapCallCounter() : start_(g_heap_calls.load()) { g_counting = true; }
  ~HeapCallCounter() { g_counting = false; }
  long calls() const { return g_heap_calls.load() - start_; }

 private:
  long start_;
};

#ifndef ROTORLAB_NN_COUNT_MALLOC
#define SKIP_WITHOUT_COUNTER() GTEST_SKIP() << "malloc cannot be counted on this platform"
#else
#define SKIP_WITHOUT_COUNTER() (void)0
#endif

// Without this the test below could pass because nothing is counted.
TEST(NnNoAllocation, CounterSeesEigenAndOperatorNewAllocations) {
  SKIP_WITHOUT_COUNTER();
  volatile float sink = 0;
  {
    HeapCallCounter counter;
    FloatMatrix m(100, 100);
    m(3, 4) = 1.0f;
    sink = sink + m(3, 4);
    EXPECT_GE(counter.calls(), 1);
  }
  {
    HeapCallCounter counter;
    std::vector<int> v(1000, 1);  // operator new ends in malloc too
    sink = sink + float(v[999]);
    EXPECT_GE(counter.calls(), 1);
  }
  EXPECT_EQ(sink, 2.0f);
}

// One TD3-shaped round of every network operation, at full, partial and single batches.
struct Td3Shaped {
  std::mt19937 rng{30};
  Mlp<float> actor{{146, 64, 64, 4}, Activation::fast_tanh, Activation::fast_tanh};
  Mlp<float> critic{{32, 64, 64, 1}, Activation::fast_tanh, Activation::identity};
  Mlp<float> exact{{32, 64, 64, 4}, Activation::tanh, Activation::tanh};
  Mlp<float> actor_target, critic_target;
  Mlp<float>::Workspace actor_ws{actor, 256}, critic_ws{critic, 256}, inference_ws{actor, 1},
      exact_ws{exact, 256};
  Mlp<float>::Gradient actor_grad{actor}, critic_grad{critic}, exact_grad{exact};
  Adam<float> actor_adam{actor}, critic_adam{critic};
  FloatMatrix observation = FloatMatrix::Random(146, 256), critic_input = FloatMatrix::Random(32, 256),
         d_q = FloatMatrix::Constant(1, 256, -1.0f / 256), d_action = FloatMatrix(4, 256),
         d_exact = FloatMatrix::Random(4, 256), d_exact_input = FloatMatrix(32, 256);

  Td3Shaped() {
    std::uniform_real_distribution<float> dist(0.0f, 1.0f);
    auto u = [&] { return dist(rng); };
    actor.init(u);
    critic.init(u);
    exact.init(u);
    actor_target = actor;
    critic_target = critic;
  }

  float round(Index batch) {
    const auto obs = observation.leftCols(batch);
    auto input = critic_input.leftCols(batch);
    // Critic step on (s, a).
    const auto q = critic.forward(input, critic_ws);
    critic.backward(input, critic_ws, d_q.leftCols(batch), critic_grad);
    critic_adam.step(critic, critic_grad);
    // Actor step through the critic's action rows.
    input.bottomRows(4) = actor.forward(obs, actor_ws);
    critic.forward(input, critic_ws);
    critic.backward_input(critic_ws, d_q.leftCols(batch), d_action.leftCols(batch), 28);
    actor.backward(obs, actor_ws, d_action.leftCols(batch), actor_grad);
    actor_adam.step(actor, actor_grad);
    // Targets, a policy step, exact tanh with a full input gradient, enumeration.
    polyak_update(actor_target, actor, 0.995f);
    polyak_update(critic_target, critic, 0.995f);
    copy_parameters(critic_target, critic);
    const auto action = actor.forward(observation.col(0), inference_ws);
    exact.forward(input, exact_ws);
    exact.backward(input, exact_ws, d_exact.leftCols(batch), exact_grad,
                   d_exact_input.leftCols(batch));
    float sum = 0;
    actor.for_each_parameter([&](auto values, ParameterKind) { sum += values[0]; });
    return sum + q(0, 0) + action(0, 0);
  }
};

TEST(NnNoAllocation, TrainingRoundMakesNoHeapCalls) {
  SKIP_WITHOUT_COUNTER();
  Td3Shaped td3;
  float sink = td3.round(256);  // first touch outside the count
  {
    HeapCallCounter counter;
    for (Index batch : {256, 100, 1, 256}) sink += td3.round(batch);
    EXPECT_EQ(counter.calls(), 0);
  }
  EXPECT_TRUE(std::isfinite(sink));
}

// The same for the environment of the training loop with domain randomisation: each reset
// draws a model and rebuilds the integrator's constants in place.
TEST(NnNoAllocation, RandomisedEnvironmentEpisodesMakeNoHeapCalls) {
  SKIP_WITHOUT_COUNTER();
  MdpConfig c;
  c.randomisation = {0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, true};
  Environment env(model_preset("crazyflie_brushless"), c);
  Rng rng(4);
  std::vector<float> actor(c.actor_observation_dim()), critic(c.critic_observation_dim());
  env.reset(rng);
  float sink = 0;
  {
    HeapCallCounter counter;
    for (int t = 0; t < 3000; ++t) {
      if (t % 100 == 0) env.reset(rng);
      env.observe(actor.data(), critic.data(), rng);
      const float a[4] = {0.2f, 0.1f, 0.3f, 0.2f};
      sink += env.step(a, c.reward.weights.target).reward;
    }
    EXPECT_EQ(counter.calls(), 0);
  }
  volatile float keep = sink;  // the steps are not optimised away
  (void)keep;
}

}  // namespace
}  // namespace rotorlab::nn
