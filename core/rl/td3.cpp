#include "core/rl/td3.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/mdp/observation.hpp"
#include "core/nn/flop_count.hpp"

namespace rotorlab {
namespace {

// How many samples ahead a batch gather asks for a record's memory: enough to cover a
// memory access with the gathering of the samples between.
constexpr int kPrefetchAhead = 8;

}  // namespace

// A critic update's batch: (s, a) for the critic, s' for the target policy and target
// critics, and the regression target y, one column per sample.
struct Td3::CriticBatch {
  std::vector<int64_t> indices;  // the records
  Eigen::MatrixXf input, next_actor, next_input;
  Eigen::VectorXf reward, bootstrap, target;

  CriticBatch(const Td3& t, int b)
      : indices(static_cast<size_t>(b)),
        input(t.critic_input_dim_, b),
        next_actor(t.config_.mdp.actor_observation_dim(), b),
        next_input(t.critic_input_dim_, b),
        reward(b),
        bootstrap(b),
        target(b) {}
};

// One critic's update, with its own random stream and buffers, so the two critics can
// update at the same time on two threads and still be deterministic. With per-critic
// batches (Td3Config::shared_critic_batch false) it samples and targets a batch of its
// own; with a shared batch each worker computes the targets of half of it, then each
// regresses its critic on all of it.
struct Td3::CriticWorker {
  Td3* td3;
  int index;
  Rng rng;
  nn::MlpWorkspace<float> actor_target_ws, target_ws, critic_ws;
  Eigen::MatrixXf d_q;
  Eigen::VectorXf q_min;
  nn::MlpGradient<float> gradient;
  CriticBatch own;  // empty when the batch is shared
  bool loss_finite = true;  // of the last update (a read of dL/dQ: no effect on training)

  CriticWorker(Td3* t, int i, uint64_t seed)
      : td3(t),
        index(i),
        rng(seed, 10 + static_cast<uint64_t>(i)),
        own(*t, t->config_.td3.shared_critic_batch ? 0 : t->config_.td3.batch_size) {
    const int b = t->config_.td3.batch_size;
    actor_target_ws = nn::MlpWorkspace<float>(t->actor_target_, b);
    target_ws = nn::MlpWorkspace<float>(t->critic_targets_[0], b);
    critic_ws = nn::MlpWorkspace<float>(t->critics_[i], b);
    d_q.resize(1, b);
    q_min.resize(b);
    gradient = nn::MlpGradient<float>(t->critics_[i]);
  }

  // Per-critic batches: sample, target and learn from a batch of its own.
  static void run_own_batch(void* self) {
    CriticWorker& w = *static_cast<CriticWorker*>(self);
    for (int64_t& j : w.own.indices) j = w.td3->experience_.buffer().sample(w.rng);
    w.targets(w.own, 0, static_cast<int>(w.own.indices.size()));
    w.learn(w.own);
  }
  // Shared batch: worker i targets half i of it, then learns from all of it.
  static void run_shared_targets(void* self) {
    CriticWorker& w = *static_cast<CriticWorker*>(self);
    const int b = w.td3->config_.td3.batch_size;
    w.targets(*w.td3->shared_batch_, w.index == 0 ? 0 : b / 2, w.index == 0 ? b / 2 : b - b / 2);
  }
  static void run_shared_learn(void* self) {
    CriticWorker& w = *static_cast<CriticWorker*>(self);
    w.learn(*w.td3->shared_batch_);
  }

  // Columns first .. first + count of the batch: gathered from the buffer, then their
  // targets y = r + gamma (1 - terminated) min(Q1', Q2')(s', a').
  void targets(CriticBatch& batch, int first, int count) {
    const Td3Config& c = td3->config_.td3;
    const ReplayBuffer& buffer = td3->experience_.buffer();
    const int obs_dim = td3->config_.mdp.critic_observation_dim();
    // Each record's memory is asked for a few samples before it is read.
    for (int k = first; k < first + kPrefetchAhead && k < first + count; ++k) buffer.prefetch_transition(batch.indices[k]);
    for (int k = first; k < first + count; ++k) {
      if (k + kPrefetchAhead < first + count) buffer.prefetch_transition(batch.indices[k + kPrefetchAhead]);
      const int64_t j = batch.indices[k];
      const int64_t next = buffer.next(j);
      buffer.critic_observation(j, batch.input.col(k).data());
      std::memcpy(batch.input.col(k).data() + obs_dim, buffer.action(j), 4 * sizeof(float));
      buffer.actor_observation(next, batch.next_actor.col(k).data());
      buffer.critic_observation(next, batch.next_input.col(k).data());
      batch.reward[k] = buffer.reward(j);
      batch.bootstrap[k] = buffer.kind(next) == RecordKind::terminated ? 0.0f : c.gamma;
    }
    // Target policy smoothing: a' = clamp(pi'(s') + clip(noise), -1, 1).
    const auto next_action = td3->actor_target_.forward(batch.next_actor.middleCols(first, count), actor_target_ws);
    for (int k = 0; k < count; ++k)
      for (int i = 0; i < 4; ++i) {
        const float noise = std::clamp(c.target_noise * rng.normal(), -c.target_noise_clip, c.target_noise_clip);
        batch.next_input(obs_dim + i, first + k) = std::clamp(next_action(i, k) + noise, -1.0f, 1.0f);
      }
    const auto next_input = batch.next_input.middleCols(first, count);
    auto q = q_min.head(count);
    q = td3->critic_targets_[0].forward(next_input, target_ws).row(0).transpose();
    q = q.cwiseMin(td3->critic_targets_[1].forward(next_input, target_ws).row(0).transpose());
    batch.target.segment(first, count) = batch.reward.segment(first, count) + batch.bootstrap.segment(first, count).cwiseProduct(q);
  }

  // One Adam step of this critic on the batch's mean squared error: dL/dQ = 2 (Q - y) / B.
  void learn(const CriticBatch& batch) {
    const int b = td3->config_.td3.batch_size;
    nn::Mlp<float>& critic = td3->critics_[index];
    const auto q = critic.forward(batch.input, critic_ws);
    d_q.row(0) = (q.row(0) - batch.target.transpose()) * (2.0f / static_cast<float>(b));
    loss_finite = d_q.allFinite();
    critic.backward(batch.input, critic_ws, d_q, gradient);
    td3->critic_optimizers_[index].step(critic, gradient);
  }

  // The matrix products of targets(count columns) and of learn(), in the order they run.
  double targets_flops(int count) const {
    return nn::forward_flops(td3->actor_target_, count) + nn::forward_flops(td3->critic_targets_[0], count) +
           nn::forward_flops(td3->critic_targets_[1], count);
  }
  double learn_flops() const {
    const int b = td3->config_.td3.batch_size;
    const nn::Mlp<float>& critic = td3->critics_[index];
    return nn::forward_flops(critic, b) + nn::backward_flops(critic, b, true, 0);
  }
};

// Half of the actor's batch: the loss -mean Q1(s_priv, pi(s)) is a sum over samples, so
// two halves give two partial gradients that add up to the batch's.
struct Td3::ActorHalf {
  Td3* td3;
  int first, count;  // columns of the batch
  nn::MlpWorkspace<float> actor_ws, critic_ws;
  Eigen::MatrixXf observation, critic_input, d_q, d_action;
  nn::MlpGradient<float> gradient;

  ActorHalf(Td3* t, int first_column, int columns) : td3(t), first(first_column), count(columns) {
    actor_ws = nn::MlpWorkspace<float>(t->actor_, columns);
    critic_ws = nn::MlpWorkspace<float>(t->critics_[0], columns);
    observation.resize(t->config_.mdp.actor_observation_dim(), columns);
    critic_input.resize(t->critic_input_dim_, columns);
    d_q = Eigen::MatrixXf::Constant(1, columns, -1.0f / static_cast<float>(t->config_.td3.batch_size));
    d_action.resize(4, columns);
    gradient = nn::MlpGradient<float>(t->actor_);
  }

  static void run(void* self) { static_cast<ActorHalf*>(self)->compute(); }

  void compute() {
    const ReplayBuffer& buffer = td3->experience_.buffer();
    const MdpConfig& mdp = td3->config_.mdp;
    const int obs_dim = mdp.critic_observation_dim();
    for (int k = 0; k < kPrefetchAhead && k < count; ++k) buffer.prefetch_transition(td3->actor_indices_[first + k]);
    for (int k = 0; k < count; ++k) {
      if (k + kPrefetchAhead < count) buffer.prefetch_transition(td3->actor_indices_[first + k + kPrefetchAhead]);
      const int64_t j = td3->actor_indices_[first + k];
      float* actor = observation.col(k).data();
      buffer.actor_observation(j, actor);
      const auto copy_actor = [&](float* out) { std::memcpy(out, actor, static_cast<size_t>(obs_dim) * sizeof(float)); };
      write_critic_observation(mdp, buffer.privileged(j), copy_actor, critic_input.col(k).data());
    }
    // Back through the critic to its action inputs, then through the actor.
    critic_input.bottomRows(4) = td3->actor_.forward(observation, actor_ws);
    td3->critics_[0].forward(critic_input, critic_ws);
    td3->critics_[0].backward_input(critic_ws, d_q, d_action, obs_dim);
    td3->actor_.backward(observation, actor_ws, d_action, gradient);
  }

  // The matrix products of one compute(), in the order it runs them.
  double flops() const {
    const nn::Mlp<float>& critic = td3->critics_[0];
    return nn::forward_flops(td3->actor_, count) + nn::forward_flops(critic, count) +
           nn::backward_flops(critic, count, false, MdpConfig::action_dim()) +
           nn::backward_flops(td3->actor_, count, true, 0);
  }
};

Td3::Td3(const TrainingConfig& config)
    : OffPolicyTrainer(config),
      critic_input_dim_(config.mdp.critic_observation_dim() + MdpConfig::action_dim()),
      exploration_rng_(config.seed, 1),
      actor_batch_rng_(config.seed, 2),
      exploration_sigma_(config.td3.exploration_noise) {
  const MdpConfig& mdp = config.mdp;
  const Td3Config& hyper = config.td3;
  Rng init_rng(config.seed, 3);
  const int h = config.hidden_units;
  actor_ = make_network(mdp.actor_observation_dim(), h, 4, config.activation, config.activation, init_rng);
  for (int i = 0; i < 2; ++i)
    critics_[i] = make_network(critic_input_dim_, h, 1, config.activation, nn::Activation::identity, init_rng);
  actor_target_ = actor_;
  critic_targets_[0] = critics_[0];
  critic_targets_[1] = critics_[1];
  actor_optimizer_ = nn::Adam<float>(actor_, hyper.actor_optimizer);
  for (int i = 0; i < 2; ++i) critic_optimizers_[i] = nn::Adam<float>(critics_[i], hyper.critic_optimizer);
  for (int i = 0; i < 2; ++i) critic_workers_[i] = std::make_unique<CriticWorker>(this, i, config.seed);
  shared_batch_ = std::make_unique<CriticBatch>(*this, hyper.shared_critic_batch ? hyper.batch_size : 0);

  const int b = hyper.batch_size;
  act_workspace_ = nn::MlpWorkspace<float>(actor_, std::max(b, 256));
  actor_halves_[0] = std::make_unique<ActorHalf>(this, 0, b / 2);
  actor_halves_[1] = std::make_unique<ActorHalf>(this, b / 2, b - b / 2);
  actor_indices_.resize(static_cast<size_t>(b));
}

Td3::~Td3() = default;

bool Td3::finite() const {
  bool finite = true;
  for (const nn::Mlp<float>* net : {&actor_, &actor_target_, &critics_[0], &critics_[1], &critic_targets_[0], &critic_targets_[1]})
    finite = finite && all_finite(*net);
  return finite;
}

void Td3::act(const float* observations, int n, float* actions) const {
  const Eigen::Map<const Eigen::MatrixXf> input(observations, config_.mdp.actor_observation_dim(), n);
  Eigen::Map<Eigen::MatrixXf>(actions, 4, n) = policy().forward(input, act_workspace_);
}

int64_t Td3::run(int64_t n) {
  experience_.check();
  const int64_t start = experience_.step(), end = std::min(start + n, config_.total_steps);
  while (experience_.step() < end) {
    // Explore with the online actor: a = clamp(pi(s) + N(0, sigma), -1, 1).
    const auto t0 = TimingClock::now();
    const std::vector<float>& observation = experience_.observation_to_act_on();
    float action[4];
    const Eigen::Map<const Eigen::MatrixXf> input(observation.data(), config_.mdp.actor_observation_dim(), 1);
    Eigen::Map<Eigen::Vector4f> explored(action);
    explored = actor_.forward(input, act_workspace_).col(0);
    for (float& a : action) a = std::clamp(a + exploration_sigma_ * exploration_rng_.normal(), -1.0f, 1.0f);
    ++work_.actions;
    work_.flops += nn::forward_flops(actor_, 1);
    timing_.action_inference += seconds_since(t0);
    experience_.take(action, timing_);

    const int64_t step = experience_.step();
    if (config_.td3.exploration_noise_decay && step >= config_.td3.exploration_decay_start &&
        (step - config_.td3.exploration_decay_start) % config_.td3.exploration_decay_interval == 0)
      exploration_sigma_ *= config_.td3.exploration_decay;

    // Checked once per update, on values the update computed anyway.
    if (step >= config_.td3.critic_warmup && step % config_.td3.critic_interval == 0) {
      for (auto& o : critic_optimizers_)
        o.config().learning_rate = config_.td3.critic_optimizer.learning_rate * learning_rate_scale(step);
      update_critics();
      for (int i = 0; i < 2; ++i)
        if (!critic_workers_[i]->loss_finite)
          experience_.diverged("critic " + std::to_string(i + 1) + "'s loss is not finite",
                               "td3.critic_optimizer.learning_rate", config_.td3.critic_optimizer.learning_rate);
    }
    if (step >= config_.td3.actor_warmup && step % config_.td3.actor_interval == 0) {
      actor_optimizer_.config().learning_rate = config_.td3.actor_optimizer.learning_rate * learning_rate_scale(step);
      update_actor();
      if (!all_finite(actor_))
        experience_.diverged("the actor's weights are not finite", "td3.actor_optimizer.learning_rate",
                             config_.td3.actor_optimizer.learning_rate);
    }
  }
  return experience_.step() - start;
}

void Td3::update_critics() {
  auto t = TimingClock::now();
  CriticWorker& first = *critic_workers_[0];
  CriticWorker& second = *critic_workers_[1];
  const int b = config_.td3.batch_size;
  if (config_.td3.shared_critic_batch) {
    // One batch for both critics: its records drawn here, the targets in two halves, one
    // per thread, then each critic's step on the whole batch.
    for (int64_t& j : shared_batch_->indices) j = experience_.buffer().sample(first.rng);
    worker_.start(&CriticWorker::run_shared_targets, &second);
    CriticWorker::run_shared_targets(&first);
    worker_.wait();
    worker_.start(&CriticWorker::run_shared_learn, &second);
    CriticWorker::run_shared_learn(&first);
    worker_.wait();
    work_.flops += first.targets_flops(b / 2) + second.targets_flops(b - b / 2);
  } else {
    worker_.start(&CriticWorker::run_own_batch, &second);
    CriticWorker::run_own_batch(&first);
    worker_.wait();
    work_.flops += first.targets_flops(b) + second.targets_flops(b);
  }
  work_.flops += first.learn_flops() + second.learn_flops();
  ++work_.critic_updates;
  for (int i = 0; i < 2; ++i) nn::polyak_update(critic_targets_[i], critics_[i], config_.td3.polyak);
  timing_.critic_updates += seconds_since(t);
}

void Td3::update_actor() {
  auto t = TimingClock::now();
  for (int64_t& j : actor_indices_) j = experience_.buffer().sample(actor_batch_rng_);
  worker_.start(&ActorHalf::run, actor_halves_[1].get());
  actor_halves_[0]->compute();
  worker_.wait();
  nn::MlpGradient<float>& gradient = actor_halves_[0]->gradient;
  gradient.add(actor_halves_[1]->gradient);
  actor_optimizer_.step(actor_, gradient);
  nn::polyak_update(actor_target_, actor_, config_.td3.polyak);
  ++work_.actor_updates;
  work_.flops += actor_halves_[0]->flops() + actor_halves_[1]->flops();
  timing_.actor_updates += seconds_since(t);
}

void Td3::visit_state(const StateVisitor& visit, ReplayBuffer::Layout layout) {
  static constexpr const char* kCritic[2] = {"critic_1", "critic_2"};
  static constexpr const char* kCriticTarget[2] = {"critic_target_1", "critic_target_2"};
  static constexpr const char* kCriticOptimizer[2] = {"critic_optimizer_1", "critic_optimizer_2"};
  static constexpr const char* kCriticSampler[2] = {"critic_sampler_1", "critic_sampler_2"};
  visit_network(visit, actor_, "actor");
  visit_network(visit, actor_target_, "actor_target");
  for (int i = 0; i < 2; ++i) {
    visit_network(visit, critics_[i], kCritic[i]);
    visit_network(visit, critic_targets_[i], kCriticTarget[i]);
    visit_optimizer(visit, critic_optimizers_[i], kCriticOptimizer[i]);
    visit(kCriticSampler[i], &critic_workers_[i]->rng, sizeof(Rng));
  }
  visit_optimizer(visit, actor_optimizer_, "actor_optimizer");
  experience_.visit_random_stream(visit);
  visit("random_streams", &exploration_rng_, sizeof(Rng));
  visit("random_streams", &actor_batch_rng_, sizeof(Rng));
  experience_.visit_environment_and_acting(visit);
  visit("acting", &exploration_sigma_, sizeof exploration_sigma_);
  experience_.visit_curriculum_and_buffer(visit, layout);
}

}  // namespace rotorlab
