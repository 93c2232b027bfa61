// The C interface JavaScript calls (web/src/wasm-api.js wraps it). Small and explicit:
//   rl_constants() -> JSON: dt, episode_steps (of an evaluation: the page's curves and
//       flights; training episodes may be shorter), frame_values, start_values,
//       default_total_steps, evaluation_interval, paper_config and tracking_config (the
//       paper's training configuration's and the tracking recipe's mdp and td3; the page
//       reads these, not copies)
//   rl_threads()                               rl_last_error()
//   rl_create(config json) -> session | 0      rl_destroy(session)
//   rl_set_schedule(session, n, until_flying)  rl_train(session, n) -> 1 at an evaluation
//   rl_run(session, n) -> steps taken          rl_step / rl_total_steps / rl_finished
//   rl_kept_step(session) -> the step of the policy the header exports (TrainingRun::kept_step)
//   rl_flops(session) -> matrix-product FLOPs trained so far (Trainer::work), for GFLOP/s
//   rl_config(session) -> JSON                 rl_timing(session) -> JSON
//   rl_evaluate(session, episodes, seed) -> JSON, or in pieces:
//   rl_eval_start(session, episodes, seed) -> job; rl_eval_advance(job, steps) -> done;
//   rl_eval_result(job) -> JSON; rl_eval_destroy(job)
//   rl_evaluated(session, job) -> 1 when the flight check is due after that curve evaluation;
//   rl_check_start(session) -> check; rl_check_advance(check, steps) -> done;
//   rl_check_result(check) -> JSON; rl_checked(session, check, seconds); rl_check_destroy(check)
//   rl_flight(session) -> JSON: null, or when the run first flew (step, seconds, check)
//   rl_rollout_sampled(session, drones, steps, seed) / rl_rollout(session, starts, ...)
//       -> float buffer: drones lengths, then frames (see session.hpp)
//   rl_figure_eight(session, period, scale, cycles, seed) -> JSON (rmse, rmse_xy, crashed), float buffer
//   rl_live_start(session, drones, spacing, seed) -> 1 | 0: the current policy flying live
//   toward a setpoint (core/control/live_flight.hpp); rl_live_stop(session);
//   rl_live_setpoint(session, x, y, z) -> 1 | 0; rl_live_push(session, drone, velocity (3),
//   angular velocity (3), seconds) -> 1 | 0; rl_live_advance(session, steps) -> 1 | 0;
//   rl_live_frame(session) -> floats (kLiveHeaderValues + drones x kLiveDroneValues, session.hpp)
//   | 0, in a buffer of the flight's own; rl_live_log(session) -> 1 | 0, the log in the float
//   buffer (drones x samples x kLiveLogRowValues, drone-major)
//   rl_readiness_start(session, suite json or "") -> job | 0 (the readiness suite on the kept
//   policy, readiness.hpp; "": configs/readiness.json);
//   rl_readiness_advance(job) -> done (one condition or figure eight per call);
//   rl_readiness_progress(job) -> pieces flown; rl_readiness_total(job);
//   rl_readiness_result(job) -> JSON; rl_readiness_to_header(session, job): the header's
//   comment carries its table from then on; rl_readiness_destroy(job)
//   rl_export_header(session) -> text
//   rl_bench_gemm(repeats) -> JSON: the matrix kernels on the recipe's shapes beside this
//       module's own FMA peak (core/rl/gemm_benchmark.hpp)
//   rl_checkpoint(session) -> bytes (rl_bytes_size, rl_release_bytes)
//   rl_checkpoint_input(size) -> where to write a file; rl_load_checkpoint() -> session | 0
// Every call that can fail returns 0 (or -1) and leaves the reason in rl_last_error().
// Results live in one buffer per kind, valid until the next call of that kind: read
// them (texts right away; floats through rl_floats / rl_floats_size) before the next.
#include <emscripten/emscripten.h>

#include <cmath>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>

#include "core/rl/evaluation.hpp"
#include "core/rl/flight_check.hpp"
#include "core/rl/gemm_benchmark.hpp"
#include "core/sim/model_presets.hpp"
#include "core/sim/quadrotor_model_json.hpp"
#include "wasm/session.hpp"
#include "core/util/json_limits.hpp"

using rotorlab::FlightCheck;
using rotorlab::PolicyEvaluation;
using rotorlab::ReadinessRun;
using rotorlab::web::TrainerSession;

namespace {

#ifdef __EMSCRIPTEN_PTHREADS__
constexpr bool kThreads = true;
#else
constexpr bool kThreads = false;
#endif

std::string g_error;
std::string g_text;           // JSON and header results
std::string g_bytes;          // checkpoint out
std::string g_input;          // checkpoint in
std::vector<float> g_floats;  // rollouts

template <class F>
auto guarded(F&& f, decltype(f()) failure) -> decltype(f()) {
  g_error.clear();
  try {
    return f();
  } catch (const std::exception& e) {
    g_error = e.what();
  } catch (...) {
    g_error = "unknown error";
  }
  return failure;
}

const char* text(std::string s) {
  g_text = std::move(s);
  return g_text.c_str();
}

void put_rollout(const rotorlab::web::Rollout& r) {
  g_floats.assign(r.length.begin(), r.length.end());
  g_floats.insert(g_floats.end(), r.frames.begin(), r.frames.end());
}

// JSON has no infinity or NaN; a diverged evaluation reads as 0 on the page.
const char* finite_json(nlohmann::json j) {
  for (auto& value : j)
    if (value.is_number_float() && !std::isfinite(value.get<double>())) value = 0.0;
  return text(j.dump());
}

const char* evaluation_json(const rotorlab::EvaluationResult& r) { return finite_json(rotorlab::evaluation_to_json(r)); }

rotorlab::LiveFlight& live_of(TrainerSession* s) {
  if (!s->live()) throw std::logic_error("no live flight: start one first");
  return *s->live();
}

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE const char* rl_last_error() { return g_error.c_str(); }
EMSCRIPTEN_KEEPALIVE const char* rl_bench_gemm(int repeats) {
  return guarded(
      [&] {
        if (repeats < 1 || repeats > 100) throw std::invalid_argument("bench gemm: 1 to 100 repeats");
        return text(rotorlab::gemm_benchmark(rotorlab::TrainingConfig{}, repeats).dump());
      },
      nullptr);
}
EMSCRIPTEN_KEEPALIVE int rl_threads() { return kThreads ? 1 : 0; }
EMSCRIPTEN_KEEPALIVE const char* rl_constants() {
  // The paper's preset and the tracking recipe as the page offers them: what a run changes
  // (MDP and TD3), so the page's seed and airframe stay its own.
  const auto sections = [](const rotorlab::TrainingConfig& c) {
    const nlohmann::json j = rotorlab::training_config_to_json(c);
    return nlohmann::json{{"mdp", j["mdp"]}, {"td3", j["td3"]}};
  };
  const rotorlab::TrainingConfig defaults;
  // The airframe presets (models/*.json) for the page's picker, each as the core writes it.
  nlohmann::json presets = nlohmann::json::object();
  for (const std::string& name : rotorlab::model_preset_names())
    presets[name] = rotorlab::model_to_json(rotorlab::model_preset(name));
  return text(nlohmann::json{{"dt", defaults.model.dt},
                             {"model_presets", presets},
                             {"episode_steps", rotorlab::under_paper_conditions(defaults.mdp).episode_steps},
                             {"frame_values", rotorlab::web::kFrameValues},
                             {"start_values", rotorlab::web::kStartValues},
                             {"live", {{"header_values", rotorlab::web::kLiveHeaderValues},
                                       {"drone_values", rotorlab::web::kLiveDroneValues},
                                       {"log_row_values", rotorlab::web::kLiveLogRowValues},
                                       {"max_drones", rotorlab::kMaxLiveDrones},
                                       {"max_spacing", rotorlab::kMaxLiveSpacing},
                                       {"setpoint_limit", rotorlab::kLiveSetpointLimit},
                                       {"setpoint_speed", rotorlab::kLiveSetpointSpeed},
                                       {"max_push_speed", rotorlab::kMaxPushSpeed},
                                       {"max_push_spin", rotorlab::kMaxPushSpin},
                                       {"max_push_seconds", rotorlab::kMaxPushSeconds},
                                       {"log_steps", rotorlab::kLiveLogSteps}}},
                             {"default_total_steps", rotorlab::web::kDefaultTotalSteps},
                             {"evaluation_interval", rotorlab::kDefaultEvaluationInterval},
                             {"paper_config", sections(rotorlab::paper_training_config())},
                             {"tracking_config", sections(rotorlab::tracking_training_config())}}
                  .dump());
}

// An airframe file the page was given, checked by the core's strict loader: the model as the
// core reads it, or null with the error naming the field (rl_last_error).
EMSCRIPTEN_KEEPALIVE const char* rl_check_model(const char* model_json) {
  return guarded(
      [&] { return text(rotorlab::model_to_json(rotorlab::model_from_json(rotorlab::parse_json(std::string(model_json)))).dump()); },
      static_cast<const char*>(nullptr));
}

EMSCRIPTEN_KEEPALIVE TrainerSession* rl_create(const char* config_json) {
  return guarded([&] { return new TrainerSession(config_json, kThreads); }, nullptr);
}

EMSCRIPTEN_KEEPALIVE void rl_destroy(TrainerSession* s) { delete s; }

EMSCRIPTEN_KEEPALIVE double rl_run(TrainerSession* s, double steps) {
  return guarded([&] { return static_cast<double>(s->run(static_cast<int64_t>(steps))); }, -1.0);
}

EMSCRIPTEN_KEEPALIVE int rl_set_schedule(TrainerSession* s, double interval, int until_flying) {
  return guarded(
      [&] {
        s->set_schedule(static_cast<int64_t>(interval), until_flying != 0);
        return 1;
      },
      0);
}

// Trains up to `steps` steps, stopping at the next evaluation: 1 when one is due there.
EMSCRIPTEN_KEEPALIVE int rl_train(TrainerSession* s, double steps) {
  return guarded([&] { return s->train(static_cast<int64_t>(steps)) ? 1 : 0; }, -1);
}

EMSCRIPTEN_KEEPALIVE double rl_step(TrainerSession* s) { return static_cast<double>(s->step()); }
EMSCRIPTEN_KEEPALIVE double rl_total_steps(TrainerSession* s) { return static_cast<double>(s->total_steps()); }
EMSCRIPTEN_KEEPALIVE int rl_finished(TrainerSession* s) { return s->finished() ? 1 : 0; }
EMSCRIPTEN_KEEPALIVE double rl_kept_step(TrainerSession* s) { return static_cast<double>(s->kept_step()); }
EMSCRIPTEN_KEEPALIVE double rl_flops(TrainerSession* s) { return s->trainer().work().flops; }

EMSCRIPTEN_KEEPALIVE const char* rl_config(TrainerSession* s) {
  return guarded([&] { return text(s->config_json()); }, nullptr);
}

EMSCRIPTEN_KEEPALIVE const char* rl_evaluate(TrainerSession* s, int episodes, double seed) {
  return guarded([&] { return evaluation_json(s->evaluate(episodes, static_cast<uint64_t>(seed))); }, nullptr);
}

EMSCRIPTEN_KEEPALIVE PolicyEvaluation* rl_eval_start(TrainerSession* s, int episodes, double seed) {
  return guarded(
      [&] {
        if (episodes < 1 || episodes > 4096) throw std::invalid_argument("evaluation episodes must be 1 to 4096");
        return s->start_evaluation(episodes, static_cast<uint64_t>(seed)).release();
      },
      nullptr);
}
EMSCRIPTEN_KEEPALIVE int rl_eval_advance(PolicyEvaluation* job, int steps) { return job->advance(steps) ? 1 : 0; }
EMSCRIPTEN_KEEPALIVE const char* rl_eval_result(PolicyEvaluation* job) { return evaluation_json(job->result()); }
EMSCRIPTEN_KEEPALIVE void rl_eval_destroy(PolicyEvaluation* job) { delete job; }

EMSCRIPTEN_KEEPALIVE int rl_evaluated(TrainerSession* s, PolicyEvaluation* job) {
  return s->evaluated(job->result()) ? 1 : 0;
}
EMSCRIPTEN_KEEPALIVE FlightCheck* rl_check_start(TrainerSession* s) {
  return guarded([&] { return s->start_flight_check().release(); }, nullptr);
}
EMSCRIPTEN_KEEPALIVE int rl_check_advance(FlightCheck* check, int steps) { return check->advance(steps) ? 1 : 0; }
EMSCRIPTEN_KEEPALIVE const char* rl_check_result(FlightCheck* check) {
  return finite_json(rotorlab::flight_check_to_json(check->result()));
}
EMSCRIPTEN_KEEPALIVE void rl_checked(TrainerSession* s, FlightCheck* check, double seconds) {
  s->checked(check->result(), seconds);
}
EMSCRIPTEN_KEEPALIVE void rl_check_destroy(FlightCheck* check) { delete check; }
EMSCRIPTEN_KEEPALIVE const char* rl_flight(TrainerSession* s) {
  const auto& f = s->flight();
  if (!f) return text("null");
  return finite_json({{"step", f->step}, {"seconds", f->seconds}, {"check", rotorlab::flight_check_to_json(f->check)}});
}

EMSCRIPTEN_KEEPALIVE const char* rl_timing(TrainerSession* s) {
  const auto& t = s->trainer().timing();
  return text(nlohmann::json{{"simulation", t.simulation},
                             {"action_inference", t.action_inference},
                             {"critic_updates", t.critic_updates},
                             {"actor_updates", t.actor_updates},
                             {"curriculum", t.curriculum},
                             {"helper_tasks_taken_back", s->helper_tasks_taken_back()}}
                  .dump());
}

EMSCRIPTEN_KEEPALIVE int rl_rollout_sampled(TrainerSession* s, int drones, int steps, double seed) {
  return guarded(
      [&] {
        put_rollout(s->rollout_sampled(drones, steps, static_cast<uint64_t>(seed)));
        return 1;
      },
      0);
}

// starts: drones x kStartValues floats (session.hpp). Rotor speeds start mid-range, as in
// training.
EMSCRIPTEN_KEEPALIVE int rl_rollout(TrainerSession* s, const float* starts, int drones, int steps, double seed) {
  return guarded(
      [&] {
        const auto& model = s->trainer().model();
        const float rpm = static_cast<float>(model.rpm_setpoint(0.0));
        std::vector<rotorlab::EpisodeStart> list(static_cast<size_t>(drones));
        for (int i = 0; i < drones; ++i) {
          const float* v = starts + rotorlab::web::kStartValues * i;
          auto& st = list[i].state;
          for (int k = 0; k < 13; ++k) st[k] = v[k];
          for (int k = 0; k < 4; ++k) st.rpm()[k] = rpm;
          const float* q = st.orientation();
          const float norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
          if (!(norm > 1e-6f)) throw std::invalid_argument("start " + std::to_string(i) + ": orientation is not a quaternion");
          for (int k = 0; k < 4; ++k) st.orientation()[k] /= norm;
          for (int k = 0; k < 3; ++k) {
            list[i].disturbance.force[k] = v[13 + k];
            list[i].disturbance.torque[k] = v[16 + k];
          }
        }
        put_rollout(s->rollout(list, steps, static_cast<uint64_t>(seed)));
        return 1;
      },
      0);
}

EMSCRIPTEN_KEEPALIVE const char* rl_figure_eight(TrainerSession* s, double period, double scale, int cycles, double seed) {
  return guarded(
      [&] {
        if (!(period >= 1.0 && period <= 60.0)) throw std::invalid_argument("figure-eight period must be 1 to 60 s");
        if (!(scale > 0.0 && scale <= 5.0)) throw std::invalid_argument("figure-eight scale must be in (0, 5] m");
        if (cycles < 1 || cycles > 20) throw std::invalid_argument("figure-eight cycles must be 1 to 20");
        rotorlab::web::FigureEightOptions o;
        o.period = period;
        o.scale = scale;
        o.cycles = cycles;
        o.seed = static_cast<uint64_t>(seed);
        const auto r = s->figure_eight(o);
        // Buffer: length, frames, then the reference (3 per frame). A crash's RMSE is
        // infinite, which JSON writes as null.
        put_rollout(r.flight);
        g_floats.insert(g_floats.end(), r.reference.begin(), r.reference.end());
        return text(nlohmann::json{{"rmse", r.rmse},
                                   {"rmse_xy", r.rmse_xy},
                                   {"crashed", r.crashed},
                                   {"steps", r.flight.steps},
                                   {"period", period},
                                   {"scale", scale},
                                   {"cycles", cycles}}
                        .dump());
      },
      nullptr);
}

EMSCRIPTEN_KEEPALIVE int rl_live_start(TrainerSession* s, int drones, double spacing, double seed) {
  return guarded(
      [&] {
        s->start_live(drones, spacing, static_cast<uint64_t>(seed));
        return 1;
      },
      0);
}
EMSCRIPTEN_KEEPALIVE void rl_live_stop(TrainerSession* s) { s->stop_live(); }

EMSCRIPTEN_KEEPALIVE int rl_live_setpoint(TrainerSession* s, double x, double y, double z) {
  return guarded(
      [&] {
        live_of(s).set_setpoint({x, y, z});
        return 1;
      },
      0);
}
EMSCRIPTEN_KEEPALIVE int rl_live_push(TrainerSession* s, int drone, double vx, double vy, double vz, double wx, double wy,
                                      double wz, double seconds) {
  return guarded(
      [&] {
        live_of(s).push(drone, {vx, vy, vz}, {wx, wy, wz}, seconds);
        return 1;
      },
      0);
}
// At most 10 s of flight per call: the caller owes real time, not a backlog.
EMSCRIPTEN_KEEPALIVE int rl_live_advance(TrainerSession* s, int steps) {
  return guarded(
      [&] {
        if (steps < 0 || steps > 1000) throw std::invalid_argument("live flight: advance 0 to 1000 steps at a time");
        live_of(s).advance(steps);
        return 1;
      },
      0);
}
EMSCRIPTEN_KEEPALIVE const float* rl_live_frame(TrainerSession* s) {
  return guarded([&] { return s->live_frame().data(); }, static_cast<const float*>(nullptr));
}
EMSCRIPTEN_KEEPALIVE int rl_live_log(TrainerSession* s) {
  return guarded(
      [&] {
        g_floats = s->live_log();
        return 1;
      },
      0);
}

EMSCRIPTEN_KEEPALIVE const float* rl_floats() { return g_floats.data(); }
EMSCRIPTEN_KEEPALIVE int rl_floats_size() { return static_cast<int>(g_floats.size()); }

EMSCRIPTEN_KEEPALIVE ReadinessRun* rl_readiness_start(TrainerSession* s, const char* suite_json) {
  return guarded([&] { return s->start_readiness(suite_json ? suite_json : "").release(); }, nullptr);
}
EMSCRIPTEN_KEEPALIVE int rl_readiness_advance(ReadinessRun* job) {
  return guarded([&] { return job->advance() ? 1 : 0; }, -1);
}
EMSCRIPTEN_KEEPALIVE int rl_readiness_progress(ReadinessRun* job) { return job->done_pieces(); }
EMSCRIPTEN_KEEPALIVE int rl_readiness_total(ReadinessRun* job) { return job->total(); }
EMSCRIPTEN_KEEPALIVE const char* rl_readiness_result(ReadinessRun* job) {
  return finite_json(rotorlab::readiness_to_json(job->report()));
}
EMSCRIPTEN_KEEPALIVE void rl_readiness_to_header(TrainerSession* s, ReadinessRun* job) {
  s->set_header_notes(rotorlab::readiness_notes(job->report()));
}
EMSCRIPTEN_KEEPALIVE void rl_readiness_destroy(ReadinessRun* job) { delete job; }

EMSCRIPTEN_KEEPALIVE const char* rl_export_header(TrainerSession* s) {
  return guarded([&] { return text(s->export_header()); }, nullptr);
}

// Bytes of the checkpoint; rl_bytes_size() says how many. rl_release_bytes() frees them.
EMSCRIPTEN_KEEPALIVE const char* rl_checkpoint(TrainerSession* s) {
  return guarded(
      [&] {
        g_bytes = s->checkpoint();
        return g_bytes.data();
      },
      nullptr);
}
EMSCRIPTEN_KEEPALIVE double rl_bytes_size() { return static_cast<double>(g_bytes.size()); }
EMSCRIPTEN_KEEPALIVE void rl_release_bytes() { std::string().swap(g_bytes); }

// Loading: JavaScript writes the file straight into this buffer (no second copy), then
// calls rl_load_checkpoint.
EMSCRIPTEN_KEEPALIVE char* rl_checkpoint_input(double size) {
  return guarded(
      [&] {
        g_input.assign(static_cast<size_t>(size), '\0');
        return g_input.data();
      },
      nullptr);
}

EMSCRIPTEN_KEEPALIVE TrainerSession* rl_load_checkpoint() {
  TrainerSession* s = guarded([&] { return TrainerSession::from_checkpoint(g_input).release(); }, nullptr);
  std::string().swap(g_input);
  return s;
}

}  // extern "C"
