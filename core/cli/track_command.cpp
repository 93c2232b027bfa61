// `rotorlab track`: fly a trajectory with the learned policy or a classical controller
// in the simulator (reference §5), print the tracking error and write the flown path;
// or, with --table, fly the paper's comparison and print its table; with --plot DIR,
// draw the comparison's paths.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>

#include "core/cli/commands.hpp"
#include "core/cli/number_options.hpp"
#include "core/cli/output_file.hpp"
#include "core/cli/track_comparison.hpp"
#include "core/cli/track_plot.hpp"
#include "core/control/classical_controllers.hpp"
#include "core/control/waypoint_file.hpp"
#include "core/util/atomic_file.hpp"

namespace rotorlab::cli {
namespace {

struct TrackOptions {
  std::string controller, trajectory = "lissajous:5.5", gains, out, plot, model;
  std::vector<std::string> policies;
  std::vector<double> periods = {15.0, 5.5, 3.5};
  int cycles = 4, seeds = 1;
  double hover_s = 10, hold_s = 3;
  bool table = false, json = false, print_gains = false;
  ClipOptions clip;
  TrackingConditions conditions;
};

double positive_number(const std::string& text, const std::string& what) {
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(x > 0) || !std::isfinite(x))
    throw CommandError(what + " must be a positive number of seconds, got \"" + text + "\"");
  return x;
}

// lissajous:T | hover | waypoints:FILE | steps:FILE
std::unique_ptr<Trajectory> parse_trajectory(const TrackOptions& o) {
  const std::string& spec = o.trajectory;
  const size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon), argument = colon == std::string::npos ? "" : spec.substr(colon + 1);
  try {
    if (kind == "lissajous" && colon != std::string::npos)
      return std::make_unique<LissajousTrajectory>(positive_number(argument, "the figure-eight period"), o.cycles);
    if (kind == "hover" && colon == std::string::npos) return std::make_unique<HoverTrajectory>(o.hover_s);
    if (kind == "waypoints" && !argument.empty())
      return std::make_unique<WaypointTrajectory>(load_waypoint_file(argument));
    if (kind == "steps" && !argument.empty())
      return std::make_unique<StepTrajectory>(load_waypoint_file(argument), o.hold_s);
  } catch (const TrajectoryError& e) {
    throw CommandError(e.what());
  }
  throw CommandError("unknown trajectory \"" + spec + "\" (expected lissajous:T, hover, waypoints:FILE or steps:FILE)");
}

// The flight log: per step, the time (s, negative while settling), position (m), attitude
// (quaternion w x y z, body to world), rotor speeds (RPM) and the setpoint (m).
const char* const kFlightLogHeader = "seed,t,x,y,z,qw,qx,qy,qz,rpm1,rpm2,rpm3,rpm4,x_ref,y_ref,z_ref\n";
// What every flight CSV rotorlab wrote starts with (earlier ones had no attitude or rotors),
// so --log may replace one.
const char* const kFlightLogStart = "seed,t,x,y,z,";

std::string flights_csv(const FlightSummary& summary) {
  std::ostringstream out;
  out << kFlightLogHeader;
  char line[320];
  for (size_t k = 0; k < summary.flights.size(); ++k)
    for (const TrackingSample& s : summary.flights[k].samples) {
      std::snprintf(line, sizeof line, "%zu,%.2f,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.6f,%.1f,%.1f,%.1f,%.1f,%.5f,%.5f,%.5f\n",
                    k + 1, s.time_s, s.position.x(), s.position.y(), s.position.z(), s.orientation[0],
                    s.orientation[1], s.orientation[2], s.orientation[3], s.rpm[0], s.rpm[1], s.rpm[2], s.rpm[3],
                    s.reference.x(), s.reference.y(), s.reference.z());
      out << line;
    }
  return out.str();
}

void run_single(const TrackOptions& o) {
  if (o.controller.empty()) throw CommandError("--controller is required (or --table / --plot)");
  if (!o.out.empty()) check_replaceable(o.out, "--log", "flight CSV", kFlightLogStart);
  Pilot pilot = parse_pilot(o.controller, o.gains);
  if (!o.model.empty()) pilot.model = model_option(o.model);
  const auto trajectory = parse_trajectory(o);
  const FlightSummary s = fly(pilot, *trajectory, o.clip, o.conditions, o.seeds);
  if (!o.out.empty()) write_file_atomically(o.out, flights_csv(s));
  if (o.json) {
    nlohmann::json j = {{"controller", o.controller}, {"trajectory", o.trajectory}, {"seeds", o.seeds},
                        {"crashes", s.crashes}};
    j["rmse_m"] = std::isfinite(s.rmse_m) ? nlohmann::json(s.rmse_m) : nlohmann::json(nullptr);
    j["rmse_xy_m"] = std::isfinite(s.rmse_xy_m) ? nlohmann::json(s.rmse_xy_m) : nlohmann::json(nullptr);
    std::cout << j.dump() << "\n";
    return;
  }
  std::printf("%s on %s, %d seed%s: RMSE %.3f m, xy-RMSE %.3f m", o.controller.c_str(), o.trajectory.c_str(), o.seeds,
              o.seeds > 1 ? "s" : "", s.rmse_m, s.rmse_xy_m);
  if (s.crashes) {
    std::printf(" (%d crashed, first at t = %.2f s)", s.crashes, [&] {
      for (const auto& f : s.flights)
        if (f.crashed) return f.crash_time_s;
      return 0.0;
    }());
  }
  std::printf("\n");
}

void run_comparison_command(const TrackOptions& o) {
  if (!o.controller.empty()) throw CommandError("--table and --plot fly every controller; leave out --controller");
  std::vector<Pilot> pilots;
  for (const char* name : kClassicalControllers) pilots.push_back(classical_pilot(name));
  for (const std::string& dir : o.policies) pilots.push_back(policy_pilot(dir));
  if (!o.model.empty())
    for (Pilot& p : pilots) p.model = model_option(o.model);
  for (double t : o.periods)
    if (!(t > 0) || !std::isfinite(t)) throw CommandError("--periods must be positive seconds");
  if (!o.plot.empty()) comparison_plot_files(o.periods, o.plot);  // refuse a user's file before flying
  const Comparison c = run_comparison(std::move(pilots), o.periods, o.cycles, o.seeds, o.clip, o.conditions);
  if (o.table) std::cout << comparison_markdown(c);
  if (!o.plot.empty())
    for (const std::string& file : write_comparison_plots(c, o.plot)) std::cerr << "wrote " << file << "\n";
}

}  // namespace

void add_track_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("track", "Fly a trajectory with the policy or a classical controller; --table compares them");
  static TrackOptions o;
  cmd->add_option("--controller", o.controller, "policy:DIR | pid | geometric | nonlinear | indi");
  cmd->add_option("--trajectory", o.trajectory, "lissajous:T | hover | waypoints:FILE | steps:FILE (lines \"t x y z\")")
      ->capture_default_str();
  cmd->add_option("--model", o.model,
                  "Airframe every controller flies: a preset or a model JSON file (default: a policy's own, the "
                  "classical controllers crazyflie)");
  cmd->add_option("--gains", o.gains, "Gains JSON for a classical controller (see --print-gains)");
  cmd->add_flag("--print-gains", o.print_gains, "Print the default gains of --controller as JSON and exit");
  cmd->add_option("--seeds", o.seeds, "Flights per controller (noise seeds 1..N)")->check(whole_number(1, kMaxFlights))->capture_default_str();
  cmd->add_option("--cycles", o.cycles, "Figure-eight cycles")->check(whole_number(1, 1000))->capture_default_str();
  cmd->add_option("--hover-seconds", o.hover_s, "Duration of --trajectory hover")->check(number_in(0.01, kMaxFlightSeconds))->capture_default_str();
  cmd->add_option("--hold-seconds", o.hold_s, "How long steps: holds its last setpoint")->check(number_in(0, kMaxFlightSeconds))->capture_default_str();
  cmd->add_option("--settle", o.conditions.settle_s, "Seconds of hover at the first point before the clock starts")
      ->check(number_in(0, kMaxFlightSeconds))->capture_default_str();
  cmd->add_option("--crash-distance", o.conditions.crash_distance_m, "Distance from the reference that counts as a crash, m")
      ->check(number_in(1e-3, std::numeric_limits<double>::max()))->capture_default_str();
  cmd->add_flag("--disturbances", o.conditions.disturbances, "Sample the MDP's per-flight disturbance force and torque");
  cmd->add_option_function<double>(
         "--initial-tilt",
         [](double degrees) {
           const double half = degrees * M_PI / 360;
           o.conditions.initial_orientation = {std::cos(half), std::sin(half), 0, 0};
         },
         "Start rolled by this many degrees (a recovery test)")
      ->check(number_in(-180, 180));
  cmd->add_option_function<double>("--position-clip", [](double x) { o.clip.position_m = x; },
                                   "Policy position offset clip per axis, m (default: the training box)")
      ->check(number_in(1e-3, 1e3));
  cmd->add_option_function<double>("--velocity-clip", [](double x) { o.clip.velocity_m_s = x; },
                                   "Policy velocity offset clip per axis, m/s (default 2)")
      ->check(number_in(1e-3, 1e3));
  cmd->add_option("--log,--out", o.out,
                  "Flight log CSV: seed, t, position, attitude (qw qx qy qz), rotor speeds (rpm1-4), setpoint");
  cmd->add_flag("--json", o.json, "Print one JSON object");
  cmd->add_flag("--table", o.table, "Fly every controller on the figure eight at each period and print the table");
  cmd->add_option("--policy", o.policies, "Trained run directories for --table / --plot")->expected(1, -1);
  cmd->add_option("--periods", o.periods, "Figure-eight periods for --table / --plot, s")->delimiter(',')->capture_default_str();
  cmd->add_option("--plot", o.plot, "Directory for SVG figures of the comparison's flown paths");
  cmd->callback([] {
    if (o.print_gains) {
      if (!is_classical_controller(o.controller)) throw CommandError("--print-gains needs --controller pid|geometric|nonlinear|indi");
      std::cout << default_gains(o.controller).dump(2) << "\n";
      return;
    }
    if (o.table || !o.plot.empty())
      run_comparison_command(o);
    else
      run_single(o);
  });
}

}  // namespace rotorlab::cli
