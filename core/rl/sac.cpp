#include "core/rl/sac.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/mdp/observation.hpp"
#include "core/nn/flop_count.hpp"
#include "core/rl/squashed_gaussian.hpp"

namespace rotorlab {
namespace {

constexpr int kActions = MdpConfig::action_dim();

squashed_gaussian::Bounds bounds(const SacConfig& c) { return {c.log_std_min, c.log_std_max}; }

}  // namespace

// One update's samples, whole-batch matrices the halves fill and read, allocated once.
struct Sac::Batch {
  std::vector<int64_t> indices;
  // Critics: (s, a), s' for the policy and the target critics, the soft target y.
  Eigen::MatrixXf input, next_actor, next_input, next_noise;
  Eigen::VectorXf reward, bootstrap, target;
  // Actor: s for the actor, s_priv with the sampled action for the critics.
  Eigen::MatrixXf observation, critic_input, noise;
  Eigen::VectorXf log_prob;

  Batch(const Sac& s, int b)
      : indices(static_cast<size_t>(b)),
        input(s.critic_input_dim_, b),
        next_actor(s.config_.mdp.actor_observation_dim(), b),
        next_input(s.critic_input_dim_, b),
        next_noise(kActions, b),
        reward(b),
        bootstrap(b),
        target(b),
        observation(s.config_.mdp.actor_observation_dim(), b),
        critic_input(s.critic_input_dim_, b),
        noise(kActions, b),
        log_prob(b) {}
};

// Columns first .. first + count of the batch, on one thread: their soft targets, and their
// part of the actor's gradient (the losses are sums over samples, so two halves' gradients
// add up to the batch's).
struct Sac::Half {
  Sac* sac;
  int first, count;
  nn::MlpWorkspace<float> actor_ws, target_ws, critic_ws[2];
  Eigen::MatrixXf next_actions, actions, d_q[2], d_actions[2], d_out;
  Eigen::VectorXf next_log_prob, q_min, d_log_prob;
  nn::MlpGradient<float> actor_gradient;

  Half(Sac* s, int first_column, int columns)
      : sac(s),
        first(first_column),
        count(columns),
        actor_ws(s->actor_, columns),
        target_ws(s->critic_targets_[0], columns),
        next_actions(kActions, columns),
        actions(kActions, columns),
        d_out(2 * kActions, columns),
        next_log_prob(columns),
        q_min(columns),
        d_log_prob(columns),
        actor_gradient(s->actor_) {
    for (int i = 0; i < 2; ++i) {
      critic_ws[i] = nn::MlpWorkspace<float>(s->critics_[i], columns);
      d_q[i].resize(1, columns);
      d_actions[i].resize(kActions, columns);
    }
  }

  // y = r + gamma (1 - terminated) (min Q'(s', a') - alpha log pi(a'|s')), a' ~ pi(s').
  static void targets(void* self) {
    Half& h = *static_cast<Half*>(self);
    Sac& sac = *h.sac;
    Batch& b = *sac.batch_;
    const ReplayBuffer& buffer = sac.experience_.buffer();
    const int obs_dim = sac.config_.mdp.critic_observation_dim();
    for (int k = h.first; k < h.first + h.count; ++k) {
      const int64_t j = b.indices[k], next = buffer.next(j);
      buffer.critic_observation(j, b.input.col(k).data());
      std::memcpy(b.input.col(k).data() + obs_dim, buffer.action(j), kActions * sizeof(float));
      buffer.actor_observation(next, b.next_actor.col(k).data());
      buffer.critic_observation(next, b.next_input.col(k).data());
      b.reward[k] = buffer.reward(j);
      b.bootstrap[k] = buffer.kind(next) == RecordKind::terminated ? 0.0f : sac.config_.sac.gamma;
    }
    const auto out = sac.actor_.forward(b.next_actor.middleCols(h.first, h.count), h.actor_ws);
    squashed_gaussian::sample(out, b.next_noise.middleCols(h.first, h.count), bounds(sac.config_.sac), h.next_actions,
                              h.next_log_prob);
    auto next_input = b.next_input.middleCols(h.first, h.count);
    next_input.bottomRows(kActions) = h.next_actions;
    h.q_min = sac.critic_targets_[0].forward(next_input, h.target_ws).row(0).transpose();
    h.q_min = h.q_min.cwiseMin(sac.critic_targets_[1].forward(next_input, h.target_ws).row(0).transpose());
    b.target.segment(h.first, h.count) =
        b.reward.segment(h.first, h.count) +
        b.bootstrap.segment(h.first, h.count).cwiseProduct(h.q_min - sac.temperature() * h.next_log_prob);
  }

  // dL/d(actor) of L = mean(alpha log pi(a|s) - min(Q1, Q2)(s_priv, a)), a = tanh(mean + std eps),
  // over this half's samples.
  static void actor(void* self) {
    Half& h = *static_cast<Half*>(self);
    Sac& sac = *h.sac;
    Batch& b = *sac.batch_;
    const ReplayBuffer& buffer = sac.experience_.buffer();
    const MdpConfig& mdp = sac.config_.mdp;
    const int obs_dim = mdp.critic_observation_dim();
    for (int k = h.first; k < h.first + h.count; ++k) {
      const int64_t j = b.indices[k];
      float* actor = b.observation.col(k).data();
      buffer.actor_observation(j, actor);
      const auto copy_actor = [&](float* out) { std::memcpy(out, actor, static_cast<size_t>(obs_dim) * sizeof(float)); };
      write_critic_observation(mdp, buffer.privileged(j), copy_actor, b.critic_input.col(k).data());
    }
    const auto observation = b.observation.middleCols(h.first, h.count);
    const auto noise = b.noise.middleCols(h.first, h.count);
    const auto out = sac.actor_.forward(observation, h.actor_ws);
    auto log_prob = b.log_prob.segment(h.first, h.count);
    squashed_gaussian::sample(out, noise, bounds(sac.config_.sac), h.actions, log_prob);
    auto critic_input = b.critic_input.middleCols(h.first, h.count);
    critic_input.bottomRows(kActions) = h.actions;
    const auto q1 = sac.critics_[0].forward(critic_input, h.critic_ws[0]);
    const auto q2 = sac.critics_[1].forward(critic_input, h.critic_ws[1]);
    // The gradient of the min goes through the smaller critic of each sample.
    const float scale = 1.0f / static_cast<float>(b.indices.size());
    for (int k = 0; k < h.count; ++k) {
      const bool first = q1(0, k) <= q2(0, k);
      h.d_q[0](0, k) = first ? -scale : 0.0f;
      h.d_q[1](0, k) = first ? 0.0f : -scale;
    }
    for (int i = 0; i < 2; ++i) sac.critics_[i].backward_input(h.critic_ws[i], h.d_q[i], h.d_actions[i], obs_dim);
    h.d_actions[0] += h.d_actions[1];
    h.d_log_prob.setConstant(sac.temperature() * scale);
    squashed_gaussian::backward(out, noise, bounds(sac.config_.sac), h.actions, h.d_actions[0], h.d_log_prob, h.d_out);
    sac.actor_.backward(observation, h.actor_ws, h.d_out, h.actor_gradient);
  }
};

// One critic's regression on the batch's targets, on a thread of its own.
struct Sac::CriticLearner {
  Sac* sac;
  int index;
  nn::MlpWorkspace<float> ws;
  Eigen::MatrixXf d_q;
  nn::MlpGradient<float> gradient;
  bool loss_finite = true;

  CriticLearner(Sac* s, int i, int b) : sac(s), index(i), ws(s->critics_[i], b), d_q(1, b), gradient(s->critics_[i]) {}

  // One Adam step on the mean squared error: dL/dQ = 2 (Q - y) / B.
  static void run(void* self) {
    CriticLearner& l = *static_cast<CriticLearner*>(self);
    const Batch& batch = *l.sac->batch_;
    nn::Mlp<float>& critic = l.sac->critics_[l.index];
    const auto q = critic.forward(batch.input, l.ws);
    l.d_q.row(0) = (q.row(0) - batch.target.transpose()) * (2.0f / static_cast<float>(batch.indices.size()));
    l.loss_finite = l.d_q.allFinite();
    critic.backward(batch.input, l.ws, l.d_q, l.gradient);
    l.sac->critic_optimizers_[l.index].step(critic, l.gradient);
  }
};

Sac::Sac(const TrainingConfig& config)
    : OffPolicyTrainer(config),
      critic_input_dim_(config.mdp.critic_observation_dim() + kActions),
      log_temperature_(std::log(config.sac.initial_temperature)),
      exploration_rng_(config.seed, 1),
      batch_rng_(config.seed, 2),
      target_rng_(config.seed, 4),
      actor_rng_(config.seed, 5) {
  const MdpConfig& mdp = config.mdp;
  Rng init_rng(config.seed, 3);
  const int h = config.hidden_units;
  actor_ = make_network(mdp.actor_observation_dim(), h, 2 * kActions, config.activation, nn::Activation::identity, init_rng);
  for (int i = 0; i < 2; ++i)
    critics_[i] = make_network(critic_input_dim_, h, 1, config.activation, nn::Activation::identity, init_rng);
  critic_targets_[0] = critics_[0];
  critic_targets_[1] = critics_[1];
  actor_optimizer_ = nn::Adam<float>(actor_, config.sac.actor_optimizer);
  for (int i = 0; i < 2; ++i) critic_optimizers_[i] = nn::Adam<float>(critics_[i], config.sac.critic_optimizer);
  policy_ = nn::Mlp<float>({mdp.actor_observation_dim(), h, h, kActions}, config.activation, nn::Activation::tanh);
  deploy();
  const int b = config.sac.batch_size;
  batch_ = std::make_unique<Batch>(*this, b);
  halves_[0] = std::make_unique<Half>(this, 0, b / 2);
  halves_[1] = std::make_unique<Half>(this, b / 2, b - b / 2);
  for (int i = 0; i < 2; ++i) learners_[i] = std::make_unique<CriticLearner>(this, i, b);
  act_workspace_ = nn::MlpWorkspace<float>(actor_, 1);
  policy_workspace_ = nn::MlpWorkspace<float>(policy_, std::max(b, 256));
}

Sac::~Sac() = default;

// The deployed network: the actor's hidden layers and the means' rows of its output layer,
// tanh after it (the squashed mean, the policy's most likely action).
void Sac::deploy() {
  for (int l = 0; l < actor_.layer_count(); ++l) {
    const auto& from = actor_.layer(l);
    auto& to = policy_.layer(l);
    const Eigen::Index rows = to.output_size();
    to.weight = from.weight.topRows(rows);
    to.bias = from.bias.head(rows);
  }
}

bool Sac::finite() const {
  bool finite = std::isfinite(log_temperature_);
  for (const nn::Mlp<float>* net : {&actor_, &critics_[0], &critics_[1], &critic_targets_[0], &critic_targets_[1]})
    finite = finite && all_finite(*net);
  return finite;
}

void Sac::act(const float* observations, int n, float* actions) const {
  const Eigen::Map<const Eigen::MatrixXf> input(observations, config_.mdp.actor_observation_dim(), n);
  Eigen::Map<Eigen::MatrixXf>(actions, kActions, n) = policy_.forward(input, policy_workspace_);
}

int64_t Sac::run(int64_t n) {
  experience_.check();
  const SacConfig& c = config_.sac;
  const int64_t start = experience_.step(), end = std::min(start + n, config_.total_steps);
  while (experience_.step() < end) {
    // Explore by sampling the policy: a = tanh(mean + std eps).
    const auto t0 = TimingClock::now();
    const std::vector<float>& observation = experience_.observation_to_act_on();
    const Eigen::Map<const Eigen::MatrixXf> input(observation.data(), config_.mdp.actor_observation_dim(), 1);
    const auto out = actor_.forward(input, act_workspace_);
    Eigen::Matrix<float, kActions, 1> noise, action;
    for (int i = 0; i < kActions; ++i) noise[i] = exploration_rng_.normal();
    float log_prob[1];
    squashed_gaussian::sample(out, noise, bounds(c), action, log_prob);
    ++work_.actions;
    work_.flops += nn::forward_flops(actor_, 1);
    timing_.action_inference += seconds_since(t0);
    experience_.take(action.data(), timing_);

    const int64_t step = experience_.step();
    if (step >= c.critic_warmup && step % c.critic_interval == 0) {
      update_critics();
      for (int i = 0; i < 2; ++i)
        if (!learners_[i]->loss_finite)
          experience_.diverged("critic " + std::to_string(i + 1) + "'s loss is not finite",
                               "sac.critic_optimizer.learning_rate", c.critic_optimizer.learning_rate);
    }
    if (step >= c.actor_warmup && step % c.actor_interval == 0) {
      update_actor();
      if (!all_finite(actor_) || !std::isfinite(log_temperature_))
        experience_.diverged("the actor's weights or the temperature are not finite", "sac.actor_optimizer.learning_rate",
                             c.actor_optimizer.learning_rate);
    }
  }
  return experience_.step() - start;
}

// The batch's records and its standard-normal noise, drawn here before the halves start:
// they draw nothing, so the numbers are the same on one thread or two.
void Sac::draw_batch(Eigen::MatrixXf& noise, Rng& noise_rng) {
  for (int64_t& j : batch_->indices) j = experience_.buffer().sample(batch_rng_);
  for (Eigen::Index k = 0; k < noise.cols(); ++k)
    for (Eigen::Index i = 0; i < noise.rows(); ++i) noise(i, k) = noise_rng.normal();
}

void Sac::update_critics() {
  const auto t = TimingClock::now();
  const SacConfig& c = config_.sac;
  const int n = c.batch_size;
  draw_batch(batch_->next_noise, target_rng_);
  worker_.start(&Half::targets, halves_[1].get());
  Half::targets(halves_[0].get());
  worker_.wait();
  // Both critics regress on the targets, one per thread.
  worker_.start(&CriticLearner::run, learners_[1].get());
  CriticLearner::run(learners_[0].get());
  worker_.wait();
  for (int i = 0; i < 2; ++i) nn::polyak_update(critic_targets_[i], critics_[i], c.polyak);
  work_.flops += nn::forward_flops(actor_, n) + 2 * nn::forward_flops(critic_targets_[0], n) +
                 2 * (nn::forward_flops(critics_[0], n) + nn::backward_flops(critics_[0], n, true, 0));
  ++work_.critic_updates;
  timing_.critic_updates += seconds_since(t);
}

void Sac::update_actor() {
  const auto t = TimingClock::now();
  const SacConfig& c = config_.sac;
  Batch& b = *batch_;
  const int n = c.batch_size;
  draw_batch(b.noise, actor_rng_);
  worker_.start(&Half::actor, halves_[1].get());
  Half::actor(halves_[0].get());
  worker_.wait();
  nn::MlpGradient<float>& gradient = halves_[0]->actor_gradient;
  gradient.add(halves_[1]->actor_gradient);
  actor_optimizer_.step(actor_, gradient);
  deploy();
  // The temperature: L(log alpha) = -mean(log alpha (log pi + target entropy)), by Adam.
  if (c.learn_temperature) {
    const double g = -(b.log_prob.mean() + c.target_entropy);
    const nn::AdamConfig& o = c.temperature_optimizer;
    ++temperature_steps_;
    const double steps = static_cast<double>(temperature_steps_);
    temperature_m_ = static_cast<float>(o.beta1 * temperature_m_ + (1 - o.beta1) * g);
    temperature_v_ = static_cast<float>(o.beta2 * temperature_v_ + (1 - o.beta2) * g * g);
    const double m = temperature_m_ / (1 - std::pow(o.beta1, steps)), v = temperature_v_ / (1 - std::pow(o.beta2, steps));
    log_temperature_ -= static_cast<float>(o.learning_rate * m / (std::sqrt(v) + o.epsilon));
  }
  work_.flops += nn::forward_flops(actor_, n) + 2 * nn::forward_flops(critics_[0], n) +
                 2 * nn::backward_flops(critics_[0], n, false, kActions) + nn::backward_flops(actor_, n, true, 0);
  ++work_.actor_updates;
  timing_.actor_updates += seconds_since(t);
}

void Sac::visit_state(const StateVisitor& visit, ReplayBuffer::Layout layout) {
  static constexpr const char* kCritic[2] = {"critic_1", "critic_2"};
  static constexpr const char* kCriticTarget[2] = {"critic_target_1", "critic_target_2"};
  static constexpr const char* kCriticOptimizer[2] = {"critic_optimizer_1", "critic_optimizer_2"};
  visit_network(visit, actor_, "actor");
  for (int i = 0; i < 2; ++i) {
    visit_network(visit, critics_[i], kCritic[i]);
    visit_network(visit, critic_targets_[i], kCriticTarget[i]);
    visit_optimizer(visit, critic_optimizers_[i], kCriticOptimizer[i]);
  }
  visit_optimizer(visit, actor_optimizer_, "actor_optimizer");
  visit("temperature", &log_temperature_, sizeof log_temperature_);
  visit("temperature", &temperature_m_, sizeof temperature_m_);
  visit("temperature", &temperature_v_, sizeof temperature_v_);
  visit("temperature", &temperature_steps_, sizeof temperature_steps_);
  experience_.visit_random_stream(visit);
  for (Rng* rng : {&exploration_rng_, &batch_rng_, &target_rng_, &actor_rng_}) visit("random_streams", rng, sizeof(Rng));
  experience_.visit_environment_and_acting(visit);
  experience_.visit_curriculum_and_buffer(visit, layout);
  deploy();  // after a load, the deployed policy follows the loaded actor
}

}  // namespace rotorlab
