#include "core/rl/td3.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/mdp/observation.hpp"

namespace rotorlab {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

nn::Mlp<float> make_network(int inputs, int hidden, int outputs, nn::Activation activation,
                            nn::Activation output, Rng& rng) {
  nn::Mlp<float> net({inputs, hidden, hidden, outputs}, activation, output);
  auto uniform = [&rng] { return rng.uniform(); };
  net.init(uniform);
  return net;
}

}  // namespace

// One critic's update: its own batch, its own random stream and buffers, so the two
// critics can update at the same time on two threads and still be deterministic.
struct Td3::CriticWorker {
  Td3* td3;
  int index;
  Rng rng;
  nn::MlpWorkspace<float> actor_target_ws, target_ws, critic_ws;
  Eigen::MatrixXf input, next_actor, next_input, d_q;
  Eigen::VectorXf reward, bootstrap, target, q_min;
  nn::MlpGradient<float> gradient;
  std::vector<float> scratch;
  bool loss_finite = true;  // of the last update (a read of dL/dQ: no effect on training)

  CriticWorker(Td3* t, int i, uint64_t seed)
      : td3(t), index(i), rng(seed, 10 + static_cast<uint64_t>(i)) {
    const int b = t->config_.td3.batch_size;
    const int actor_dim = t->config_.mdp.actor_observation_dim();
    actor_target_ws = nn::MlpWorkspace<float>(t->actor_target_, b);
    target_ws = nn::MlpWorkspace<float>(t->critic_targets_[0], b);
    critic_ws = nn::MlpWorkspace<float>(t->critics_[i], b);
    input.resize(t->critic_input_dim_, b);
    next_actor.resize(actor_dim, b);
    next_input.resize(t->critic_input_dim_, b);
    d_q.resize(1, b);
    reward.resize(b);
    bootstrap.resize(b);
    target.resize(b);
    q_min.resize(b);
    gradient = nn::MlpGradient<float>(t->critics_[i]);
    scratch.resize(static_cast<size_t>(actor_dim));
  }

  static void run(void* self) { static_cast<CriticWorker*>(self)->update(); }

  void update() {
    const Td3Config& c = td3->config_.td3;
    const ReplayBuffer& buffer = td3->buffer_;
    const int b = c.batch_size;
    const int obs_dim = td3->config_.mdp.critic_observation_dim();
    // Batch: (s, a) for the critic, s' for the target policy and target critics.
    for (int k = 0; k < b; ++k) {
      const int64_t j = buffer.sample(rng);
      const int64_t next = buffer.next(j);
      buffer.critic_observation(j, input.col(k).data());
      std::memcpy(input.col(k).data() + obs_dim, buffer.action(j), 4 * sizeof(float));
      buffer.actor_observation(next, next_actor.col(k).data());
      buffer.critic_observation(next, next_input.col(k).data());
      reward[k] = buffer.reward(j);
      bootstrap[k] = buffer.kind(next) == RecordKind::terminated ? 0.0f : c.gamma;
    }
    // Target policy smoothing: a' = clamp(pi'(s') + clip(noise), -1, 1).
    const auto next_action = td3->actor_target_.forward(next_actor, actor_target_ws);
    for (int k = 0; k < b; ++k)
      for (int i = 0; i < 4; ++i) {
        const float noise = std::clamp(c.target_noise * rng.normal(), -c.target_noise_clip, c.target_noise_clip);
        next_input(obs_dim + i, k) = std::clamp(next_action(i, k) + noise, -1.0f, 1.0f);
      }
    // y = r + gamma (1 - terminated) min(Q1', Q2')(s', a')
    q_min = td3->critic_targets_[0].forward(next_input, target_ws).row(0).transpose();
    q_min = q_min.cwiseMin(td3->critic_targets_[1].forward(next_input, target_ws).row(0).transpose());
    target = reward + bootstrap.cwiseProduct(q_min);
    // Mean squared error: dL/dQ = 2 (Q - y) / B.
    nn::Mlp<float>& critic = td3->critics_[index];
    const auto q = critic.forward(input, critic_ws);
    d_q.row(0) = (q.row(0) - target.transpose()) * (2.0f / static_cast<float>(b));
    loss_finite = d_q.allFinite();
    critic.backward(input, critic_ws, d_q, gradient);
    td3->critic_optimizers_[index].step(critic, gradient);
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
    const ReplayBuffer& buffer = td3->buffer_;
    const MdpConfig& mdp = td3->config_.mdp;
    const int obs_dim = mdp.critic_observation_dim();
    for (int k = 0; k < count; ++k) {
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
};

Td3::Td3(const TrainingConfig& config)
    : config_(config),
      critic_input_dim_(config.mdp.critic_observation_dim() + MdpConfig::action_dim()),
      env_(config.model, config.mdp),
      curriculum_(config.mdp),
      // Room for every transition plus one final state per episode (episodes of at least
      // four steps on average); beyond that the ring overwrites the oldest records.
      buffer_(env_.config(), config.td3.total_steps + config.td3.total_steps / 4 + 2),
      env_rng_(config.seed, 0),
      exploration_rng_(config.seed, 1),
      actor_batch_rng_(config.seed, 2),
      worker_(config.td3.parallel_critics),
      exploration_sigma_(config.td3.exploration_noise) {
  const MdpConfig& mdp = config.mdp;
  const Td3Config& hyper = config.td3;
  Rng init_rng(config.seed, 3);
  const int h = hyper.hidden_units;
  actor_ = make_network(mdp.actor_observation_dim(), h, 4, hyper.activation, hyper.activation, init_rng);
  for (int i = 0; i < 2; ++i)
    critics_[i] = make_network(critic_input_dim_, h, 1, hyper.activation, nn::Activation::identity, init_rng);
  actor_target_ = actor_;
  critic_targets_[0] = critics_[0];
  critic_targets_[1] = critics_[1];
  actor_optimizer_ = nn::Adam<float>(actor_, hyper.actor_optimizer);
  for (int i = 0; i < 2; ++i) critic_optimizers_[i] = nn::Adam<float>(critics_[i], hyper.critic_optimizer);
  for (int i = 0; i < 2; ++i) critic_workers_[i] = std::make_unique<CriticWorker>(this, i, config.seed);

  const int b = hyper.batch_size;
  act_workspace_ = nn::MlpWorkspace<float>(actor_, std::max(b, 256));
  actor_halves_[0] = std::make_unique<ActorHalf>(this, 0, b / 2);
  actor_halves_[1] = std::make_unique<ActorHalf>(this, b / 2, b - b / 2);
  actor_indices_.resize(static_cast<size_t>(b));
  observation_.resize(static_cast<size_t>(mdp.actor_observation_dim()));
  privileged_.resize(static_cast<size_t>(mdp.privileged_observation_dim()));
}

Td3::~Td3() = default;

bool all_finite(const nn::Mlp<float>& net) {
  bool finite = true;
  net.for_each_parameter([&](const auto& values, nn::ParameterKind) { finite = finite && values.allFinite(); });
  return finite;
}

void Td3::diverged(const std::string& what, const char* setting, double value) {
  char likely[160];
  std::snprintf(likely, sizeof likely, "; the likely cause is %s = %g being too high", setting, value);
  divergence_ = "training diverged at step " + std::to_string(step_) + ": " + what + likely;
  throw TrainingDiverged(divergence_);
}

void Td3::observe() {
  // The actor's noisy observation, and the privileged values of the same instant.
  env_.observe(observation_.data(), nullptr, env_rng_);
  env_.write_privileged(privileged_.data());
}

void Td3::reset_episode() {
  env_.reset(env_rng_);
  observe();
  episode_over_ = false;
}

void Td3::act(const float* observations, int n, float* actions) const {
  const Eigen::Map<const Eigen::MatrixXf> input(observations, config_.mdp.actor_observation_dim(), n);
  Eigen::Map<Eigen::MatrixXf>(actions, 4, n) = policy().forward(input, act_workspace_);
}

int64_t Td3::run(int64_t n) {
  if (!divergence_.empty()) throw TrainingDiverged(divergence_);
  const int64_t end = std::min(step_ + n, config_.td3.total_steps);
  const int64_t start = step_;
  while (step_ < end) {
    auto t0 = Clock::now();
    if (episode_over_) reset_episode();
    const int episode_step = env_.steps();

    // Explore with the online actor: a = clamp(pi(s) + N(0, sigma), -1, 1).
    float action[4];
    const Eigen::Map<const Eigen::MatrixXf> input(observation_.data(), config_.mdp.actor_observation_dim(), 1);
    Eigen::Map<Eigen::Vector4f> explored(action);
    explored = actor_.forward(input, act_workspace_).col(0);
    for (float& a : action) a = std::clamp(a + exploration_sigma_ * exploration_rng_.normal(), -1.0f, 1.0f);
    auto t1 = Clock::now();
    timing_.action_inference += std::chrono::duration<double>(t1 - t0).count();

    const StepResult r = env_.step(action, curriculum_.weights());
    buffer_.add_transition(observation_.data(), privileged_.data(), action, r.reward, episode_step);
    observe();
    if (r.terminated || r.truncated) {
      buffer_.add_final(observation_.data(), privileged_.data(),
                        r.terminated ? RecordKind::terminated : RecordKind::truncated, env_.steps());
      episode_over_ = true;
    }
    ++step_;
    timing_.simulation += since(t1);

    // Curriculum at 100k, 200k, ...: harsher weights, and the stored rewards follow.
    if (curriculum_.due(step_)) {
      auto t = Clock::now();
      curriculum_.advance();
      if (config_.mdp.reward_recalculation) buffer_.recalculate_rewards(curriculum_.weights());
      timing_.curriculum += since(t);
    }
    if (config_.mdp.exploration_noise_decay && step_ >= config_.td3.exploration_decay_start &&
        (step_ - config_.td3.exploration_decay_start) % config_.td3.exploration_decay_interval == 0)
      exploration_sigma_ *= config_.td3.exploration_decay;

    // Checked once per update, on values the update computed anyway.
    if (step_ >= config_.td3.critic_warmup && step_ % config_.td3.critic_interval == 0) {
      update_critics();
      for (int i = 0; i < 2; ++i)
        if (!critic_workers_[i]->loss_finite)
          diverged("critic " + std::to_string(i + 1) + "'s loss is not finite", "td3.critic_optimizer.learning_rate",
                   config_.td3.critic_optimizer.learning_rate);
    }
    if (step_ >= config_.td3.actor_warmup && step_ % config_.td3.actor_interval == 0) {
      update_actor();
      if (!all_finite(actor_))
        diverged("the actor's weights are not finite", "td3.actor_optimizer.learning_rate",
                 config_.td3.actor_optimizer.learning_rate);
    }
  }
  return step_ - start;
}

void Td3::update_critics() {
  auto t = Clock::now();
  worker_.start(&CriticWorker::run, critic_workers_[1].get());
  critic_workers_[0]->update();
  worker_.wait();
  for (int i = 0; i < 2; ++i) nn::polyak_update(critic_targets_[i], critics_[i], config_.td3.polyak);
  timing_.critic_updates += since(t);
}

void Td3::update_actor() {
  auto t = Clock::now();
  for (int64_t& j : actor_indices_) j = buffer_.sample(actor_batch_rng_);
  worker_.start(&ActorHalf::run, actor_halves_[1].get());
  actor_halves_[0]->compute();
  worker_.wait();
  nn::MlpGradient<float>& gradient = actor_halves_[0]->gradient;
  for (size_t l = 0; l < gradient.layers.size(); ++l) {
    gradient.layers[l].weight += actor_halves_[1]->gradient.layers[l].weight;
    gradient.layers[l].bias += actor_halves_[1]->gradient.layers[l].bias;
  }
  actor_optimizer_.step(actor_, gradient);
  nn::polyak_update(actor_target_, actor_, config_.td3.polyak);
  timing_.actor_updates += since(t);
}

void Td3::for_each_state(const std::function<void(void*, size_t)>& visit) {
  const auto tensors = [&](auto& net) {
    net.for_each_parameter([&](auto values, nn::ParameterKind) { visit(values.data(), values.size() * sizeof(float)); });
  };
  const auto optimizer = [&](nn::Adam<float>& adam) {
    adam.state().for_each_tensor([&](auto values, nn::ParameterKind) { visit(values.data(), values.size() * sizeof(float)); });
    visit(&adam.state().step, sizeof adam.state().step);
  };
  tensors(actor_);
  tensors(actor_target_);
  for (int i = 0; i < 2; ++i) {
    tensors(critics_[i]);
    tensors(critic_targets_[i]);
    optimizer(critic_optimizers_[i]);
    visit(&critic_workers_[i]->rng, sizeof(Rng));
  }
  optimizer(actor_optimizer_);
  visit(&env_rng_, sizeof(Rng));
  visit(&exploration_rng_, sizeof(Rng));
  visit(&actor_batch_rng_, sizeof(Rng));
  env_.for_each_state(visit);
  visit(observation_.data(), observation_.size() * sizeof(float));
  visit(privileged_.data(), privileged_.size() * sizeof(float));
  visit(&episode_over_, sizeof episode_over_);
  visit(&step_, sizeof step_);
  visit(&exploration_sigma_, sizeof exploration_sigma_);
  RewardWeights weights = curriculum_.weights();
  visit(&weights, sizeof weights);
  curriculum_.set_weights(weights);
  buffer_.for_each_array(visit);
}

}  // namespace rotorlab
