#include "clearway/physics/bench.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <ostream>

#include "clearway/physics/manoeuvres.hpp"

namespace cw::physics {
namespace {

constexpr double kRefDt = 1.0 / 4000;
constexpr double kDefaultDt = 1.0 / 120;   // the ECS fixed step's default
constexpr double kTimingTolerance = 0.05;  // relative run-time noise allowed in the Pareto test

struct Step {
  double dt;
  const char* name;
};
constexpr Step kSteps[] = {{1.0 / 1000, "1/1000"}, {1.0 / 480, "1/480"}, {1.0 / 240, "1/240"},
                           {1.0 / 120, "1/120"},   {1.0 / 60, "1/60"},   {1.0 / 30, "1/30"}};

struct Variant {
  Integrator integrator;
  bool substeps;  // true: the default h ≤ max_substep; false: one sub-step of dt
  const char* label;
};
constexpr Variant kVariants[] = {
    {Integrator::semi_implicit_euler, true, "semi-implicit Euler, sub-steps h <= 1/480 s"},
    {Integrator::semi_implicit_euler, false, "semi-implicit Euler, no sub-steps"},
    {Integrator::rk4, true, "RK4, sub-steps h <= 1/480 s"},
    {Integrator::rk4, false, "RK4, no sub-steps"},
};
constexpr Manoeuvre kManoeuvres[] = {Manoeuvre::double_lane_change, Manoeuvre::braking_in_turn};

struct Result {
  int variant = 0;
  int step = 0;
  int substeps = 1;
  double ms_per_sim_s[2] = {0, 0};
  double us_per_step[2] = {0, 0};
  TrajectoryError error[2];
  double cone_clearance = 0;
  bool diverged = false;
  double time = 0, err = 0;  // combined: mean ms per simulated s, worst max position error
  double time_iqr = 0;       // interquartile range of `time` over the repeats, relative to it
  double h = 0;              // s, the sub-step: dt / substeps
  bool pareto = false, is_default = false;
};

// The q-quantile (0 ≤ q ≤ 1) of v, linear between order statistics; median: q = 0.5.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double x = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(x);
  return i + 1 < v.size() ? v[i] + (x - static_cast<double>(i)) * (v[i + 1] - v[i]) : v[i];
}
double median(std::vector<double> v) {
  return quantile(std::move(v), 0.5);
}

PhysicsSettings settings_for(const Variant& v, double dt) {
  PhysicsSettings s;
  s.integrator = v.integrator;
  if (!v.substeps) s.max_substep = dt;
  return s;
}

// `v` with `digits`: fixed decimals ('f'), scientific ('e') or shortest round-trip-ish ('g').
std::string fmt(char style, int digits, double v) {
  std::ostringstream o;
  if (style == 'f') o << std::fixed;
  if (style == 'e') o << std::scientific;
  o << std::setprecision(digits) << v;
  return o.str();
}

// B dominates A: no slower beyond timing noise, no less accurate, and better in one of the two.
bool dominates(const Result& b, const Result& a) {
  const bool no_slower = b.time <= a.time * (1 + kTimingTolerance);
  const bool no_worse = b.err <= a.err;
  const bool better = b.time < a.time * (1 - kTimingTolerance) || b.err < a.err * (1 - 0.01);
  return no_slower && no_worse && better;
}

// One 120 Hz frame of 200 cars at the default settings (collisions on, cars 10 m by 30 m apart): median ms.
double two_hundred_cars_ms(const std::shared_ptr<const CarModel>& model, int frames) {
  const PlaneGround ground;
  std::vector<RigidCar> cars;
  std::vector<CarControls> controls(200);
  cars.reserve(200);
  for (int i = 0; i < 200; ++i) {
    cars.push_back(make_car(model));
    place_on_ground(cars.back(), ground, {10.0 * (i % 20), 0, 30.0 * (i / 20)}, 0);
    set_speed(cars.back(), 20);
    controls[static_cast<std::size_t>(i)].throttle = 0.3;
  }
  std::vector<CarRef> refs;
  for (int i = 0; i < 200; ++i)
    refs.push_back({&cars[static_cast<std::size_t>(i)], &controls[static_cast<std::size_t>(i)]});
  const PhysicsSettings s;
  std::vector<double> times;
  for (int f = 0; f < frames + 12; ++f) {
    for (int i = 0; i < 200; ++i)
      controls[static_cast<std::size_t>(i)].steer = 0.1 * std::sin(0.05 * f + 0.3 * i);
    const auto t0 = std::chrono::steady_clock::now();
    step_cars(refs, ground, {}, s, kDefaultDt);
    const auto t1 = std::chrono::steady_clock::now();
    if (f >= 12) times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return median(times);
}


bool write_plot(const std::string& dir, const std::vector<Result>& results, std::ostream& out) {
  namespace fs = std::filesystem;
  const std::string dat = (fs::path(dir) / "physics_pareto.dat").string();
  const std::string gp = (fs::path(dir) / "physics_pareto.gp").string();
  const std::string png = (fs::path(dir) / "physics_pareto.png").string();
  std::ofstream d(dat);
  if (!d) return false;
  std::vector<std::string> clauses;
  int index = 0;
  const char* styles[] = {"pt 7 ps 1.4 lc rgb '#1f77b4'", "pt 5 ps 1.2 lc rgb '#2ca02c'",
                          "pt 9 ps 1.5 lc rgb '#ff7f0e'", "pt 11 ps 1.5 lc rgb '#9467bd'"};
  auto block = [&](const std::vector<const Result*>& rs) {
    for (const Result* r : rs)
      d << r->time << ' ' << std::max(r->err, 1e-9) << " \"" << kSteps[r->step].name << "\"\n";
    d << "\n\n";
    return index++;
  };
  for (int v = 0; v < 4; ++v) {
    std::vector<const Result*> rs;
    for (const Result& r : results)
      if (r.variant == v && !r.diverged) rs.push_back(&r);
    if (rs.empty()) continue;
    const int i = block(rs);
    clauses.push_back("'" + dat + "' index " + std::to_string(i) + " using 1:2 with points " + styles[v] +
                      " title '" + kVariants[v].label + "'");
    clauses.push_back("'" + dat + "' index " + std::to_string(i) +
                      " using 1:2:3 with labels offset char 1.6,char 0.6 font ',8' notitle");
  }
  std::vector<const Result*> front;
  for (const Result& r : results)
    if (r.pareto) front.push_back(&r);
  std::sort(front.begin(), front.end(), [](const Result* a, const Result* b) { return a->time < b->time; });
  if (!front.empty()) {
    const int i = block(front);
    clauses.push_back("'" + dat + "' index " + std::to_string(i) +
                      " using 1:2 with steps lw 2 dt 2 lc rgb 'black' title 'Pareto front'");
    clauses.push_back("'" + dat + "' index " + std::to_string(i) +
                      " using 1:2 with points pt 6 ps 2.2 lw 1.5 lc rgb 'black' notitle");
  }
  for (const Result& r : results)
    if (r.is_default && !r.diverged) {
      const int i = block({&r});
      clauses.push_back(
          "'" + dat + "' index " + std::to_string(i) +
          " using 1:2 with points pt 3 ps 4 lw 2.5 lc rgb 'red' title 'default: Euler, 1/120 s, "
          "4 sub-steps" +
          (r.pareto ? " (on the front)" : " (NOT on the front)") + "'");
    }
  d.close();
  std::ofstream g(gp);
  if (!g) return false;
  g << "set terminal pngcairo size 1200,800 enhanced font 'Sans,11'\n"
    << "set output '" << png << "'\n"
    << "set logscale xy\n"
    << "set grid xtics ytics mxtics mytics\n"
    << "set format y '10^{%L}'\n"
    << "set title 'Clearway physics: error against run time (ISO 3888-1 double lane change and braking in a "
       "turn, "
       "80 km/h)'\n"
    << "set xlabel 'run time per simulated second (ms, one core; mean of the two manoeuvres)'\n"
    << "set ylabel 'max position error against RK4 at 1/4000 s (m; worse of the two manoeuvres)'\n"
    << "set key outside bottom center horizontal maxrows 3\n"
    << "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) g << (i ? ", \\\n     " : "") << clauses[i];
  g << "\n";
  g.close();
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    out << "note: gnuplot not found; skipped " << png << " (the script is " << gp << ")\n";
    return true;
  }
  const std::string cmd = "gnuplot '" + gp + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    out << "note: gnuplot failed on " << gp << "; no PNG\n";
    return true;
  }
  out << "wrote " << png << "\n";
  return true;
}

}  // namespace

int run_bench(const BenchOptions& options, std::ostream& out) {
  const std::string& dir = options.out_dir;
  const bool quick = options.quick;
  int repeats = options.repeats;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string csv_path = (std::filesystem::path(dir) / "physics.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) {
    out << "bench physics: cannot write " << csv_path << "\n";
    return 1;
  }
  if (repeats == 0) repeats = quick ? 1 : 5;
  const auto model = manoeuvre_car_model();

  // The driver, once per manoeuvre, and the reference runs.
  PhysicsSettings ref_settings;
  ref_settings.integrator = Integrator::rk4;
  ControlTrack tracks[2];
  ManoeuvreRun refs[2];
  for (int m = 0; m < 2; ++m) {
    tracks[m] = drive_manoeuvre(kManoeuvres[m], model, ref_settings, kRefDt);
    refs[m] = replay_manoeuvre(kManoeuvres[m], model, tracks[m], ref_settings, kRefDt);
  }
  out << "physics: passenger_car() on a plane; inputs recorded once (closed loop) and replayed by every "
         "run;\n"
         "  error against RK4 at 1/4000 s (centre of mass every 0.1 s); time: median of "
      << repeats << " interleaved repeat(s), one thread\n"
      << "  reference: double lane change " << fmt('f', 1, tracks[0].duration) << " s, end speed "
      << fmt('f', 2, refs[0].final_speed) << " m/s, least cone clearance "
      << fmt('f', 3, refs[0].cone_clearance) << " m; braking in a turn " << fmt('f', 1, tracks[1].duration)
      << " s, end speed " << fmt('f', 2, refs[1].final_speed) << " m/s\n";

  // Errors first (untimed runs), then the timings: each repeat times every run once, in turn, so that a
  // slow spell of the machine (another process, a frequency change) falls on all runs alike rather than
  // on the few timed back to back while it lasted.
  std::vector<Result> results;
  for (int v = 0; v < 4; ++v) {
    for (int k = 0; k < 6; ++k) {
      Result r;
      r.variant = v;
      r.step = k;
      const double dt = kSteps[k].dt;
      const PhysicsSettings s = settings_for(kVariants[v], dt);
      r.substeps = static_cast<int>(std::ceil(dt / s.max_substep - 1e-9));
      r.h = dt / r.substeps;
      r.is_default = kVariants[v].integrator == Integrator::semi_implicit_euler && kVariants[v].substeps &&
                     std::abs(dt - kDefaultDt) < 1e-12;
      for (int m = 0; m < 2; ++m) {
        const ManoeuvreRun run = replay_manoeuvre(kManoeuvres[m], model, tracks[m], s, dt);
        r.error[m] = trajectory_error(run, refs[m]);
        if (m == 0) r.cone_clearance = run.cone_clearance;
        r.diverged = r.diverged || r.error[m].diverged;
      }
      r.err = std::max(r.error[0].max_position, r.error[1].max_position);
      results.push_back(r);
    }
  }
  // times[run][m]: s per outer step, one entry per repeat.
  std::vector<std::array<std::vector<double>, 2>> times(results.size());
  for (int rep = 0; rep < repeats; ++rep) {
    for (std::size_t i = 0; i < results.size(); ++i) {
      const Result& r = results[i];
      const double dt = kSteps[r.step].dt;
      const PhysicsSettings s = settings_for(kVariants[r.variant], dt);
      for (int m = 0; m < 2; ++m) {
        const auto t0 = std::chrono::steady_clock::now();
        const ManoeuvreRun timed = replay_manoeuvre(kManoeuvres[m], model, tracks[m], s, dt, false);
        const auto t1 = std::chrono::steady_clock::now();
        times[i][static_cast<std::size_t>(m)].push_back(std::chrono::duration<double>(t1 - t0).count() /
                                                        std::max(1L, timed.steps));
      }
    }
  }
  for (std::size_t i = 0; i < results.size(); ++i) {
    Result& r = results[i];
    const double dt = kSteps[r.step].dt;
    std::vector<double> combined;  // ms per simulated s, per repeat
    for (int rep = 0; rep < repeats; ++rep)
      combined.push_back(
          0.5 * (times[i][0][static_cast<std::size_t>(rep)] + times[i][1][static_cast<std::size_t>(rep)]) /
          dt * 1e3);
    for (int m = 0; m < 2; ++m) {
      const double per_step = median(times[i][static_cast<std::size_t>(m)]);  // s per outer step
      r.us_per_step[m] = per_step * 1e6;
      r.ms_per_sim_s[m] = per_step / dt * 1e3;
    }
    r.time = 0.5 * (r.ms_per_sim_s[0] + r.ms_per_sim_s[1]);
    r.time_iqr = (quantile(combined, 0.75) - quantile(combined, 0.25)) / std::max(1e-12, median(combined));
  }
  for (Result& a : results) {
    if (a.diverged) continue;
    a.pareto = true;
    for (const Result& b : results)
      if (&a != &b && !b.diverged && dominates(b, a)) a.pareto = false;
  }

  out << "\n integrator  sub-steps  dt      | ms/sim-s | iqr % | us/step |  DLC max err   rms    v_end | BIT "
         "max err   rms    v_end | cones m | Pareto\n";
  out << "-------------------------------+----------+-------+---------+--------------------------------+-----"
         "-"
         "--------------------------+---------+-------\n";
  csv << "integrator,substeps_option,substeps,dt_s,step,manoeuvre,ms_per_sim_s,us_per_step,max_pos_err_m,"
         "rms_pos_err_m,final_speed_err_mps,cone_clearance_m,diverged,pareto,default,ms_per_sim_s_iqr_rel,"
         "substep_s\n";
  for (const Result& r : results) {
    const Variant& v = kVariants[r.variant];
    char line[512];
    std::snprintf(line, sizeof line, "%s %-6s %-4s x%-3d  %-7s | %8.3f | %5.1f | %7.2f |",
                  r.is_default ? "*" : " ", integrator_name(v.integrator), v.substeps ? "sub" : "none",
                  r.substeps, kSteps[r.step].name, r.time, 100 * r.time_iqr,
                  0.5 * (r.us_per_step[0] + r.us_per_step[1]));
    out << line;
    for (int m = 0; m < 2; ++m) {
      const TrajectoryError& e = r.error[m];
      if (e.diverged) {
        std::snprintf(line, sizeof line, " %-30s |", m == 0 ? "  diverged" : "  diverged");
      } else {
        std::snprintf(line, sizeof line, " %12.3e %9.2e %7.4f |", e.max_position, e.rms_position,
                      e.final_speed);
      }
      out << line;
    }
    std::snprintf(line, sizeof line, " %7.3f | %s%s\n", r.cone_clearance,
                  r.diverged ? "-"
                  : r.pareto ? "yes"
                             : "no",
                  r.is_default ? "  <- default" : "");
    out << line;
    for (int m = 0; m <= 2; ++m) {
      csv << integrator_name(v.integrator) << ',' << (v.substeps ? "max_1/480" : "none") << ',' << r.substeps
          << ',' << fmt('g', 9, kSteps[r.step].dt) << ',' << kSteps[r.step].name << ','
          << (m < 2 ? manoeuvre_name(kManoeuvres[m]) : "combined") << ',';
      if (m < 2) {
        const TrajectoryError& e = r.error[m];
        csv << fmt('g', 6, r.ms_per_sim_s[m]) << ',' << fmt('g', 6, r.us_per_step[m]) << ',';
        if (e.diverged)
          csv << ",,,";
        else
          csv << fmt('g', 6, e.max_position) << ',' << fmt('g', 6, e.rms_position) << ','
              << fmt('g', 6, e.final_speed) << ',';
        csv << (m == 0 ? fmt('g', 6, r.cone_clearance) : std::string()) << ',' << (e.diverged ? 1 : 0);
      } else {
        csv << fmt('g', 6, r.time) << ',' << fmt('g', 6, 0.5 * (r.us_per_step[0] + r.us_per_step[1])) << ',';
        if (r.diverged)
          csv << ",,,";
        else
          csv << fmt('g', 6, r.err) << ','
              << fmt('g', 6,
                     std::sqrt(0.5 * (r.error[0].rms_position * r.error[0].rms_position +
                                      r.error[1].rms_position * r.error[1].rms_position)))
              << ',' << fmt('g', 6, std::max(r.error[0].final_speed, r.error[1].final_speed)) << ',';
        csv << ',' << (r.diverged ? 1 : 0);
      }
      csv << ',' << (r.pareto ? 1 : 0) << ',' << (r.is_default ? 1 : 0) << ',' << fmt('g', 4, r.time_iqr)
          << ',' << fmt('g', 9, r.h) << '\n';
    }
  }
  std::vector<double> iqrs;
  for (const Result& r : results) iqrs.push_back(r.time_iqr);
  out << "  ms/sim-s: CPU ms per simulated second (mean of the two manoeuvres' medians over " << repeats
      << " repeats);\n"
         "  iqr %: interquartile range of the run time over the repeats (median over runs "
      << fmt('f', 1, 100 * median(iqrs)) << "%, largest " << fmt('f', 1, 100 * quantile(iqrs, 1.0))
      << "%); us/step: per outer step;\n"
         "  max/rms err: m, centre of mass; v_end: |final speed error| m/s; cones: least clearance of a body "
         "corner\n"
         "  in the ISO 3888-1 lanes (m, < 0: a cone hit); Pareto over (ms/sim-s, worse max err), "
      << fmt('f', 0, kTimingTolerance * 100) << "% timing noise allowed\n";

  // The verdict on the default.
  for (const Result& r : results) {
    if (!r.is_default) continue;
    if (r.diverged) {
      out << "default (euler, 1/120 s, 4 sub-steps): DIVERGED\n";
    } else if (r.pareto) {
      out << "default (euler, 1/120 s, 4 sub-steps): ON the Pareto front (" << fmt('f', 3, r.time)
          << " ms/sim-s, " << fmt('e', 3, r.err) << " m)\n";
    } else {
      out << "default (euler, 1/120 s, 4 sub-steps): NOT on the Pareto front (" << fmt('f', 3, r.time)
          << " ms/sim-s, " << fmt('e', 3, r.err) << " m); dominated by:\n";
      for (const Result& b : results)
        if (!b.diverged && dominates(b, r))
          out << "    " << integrator_name(kVariants[b.variant].integrator) << ' '
              << (kVariants[b.variant].substeps ? "sub" : "none") << ' ' << kSteps[b.step].name << ": "
              << fmt('f', 3, b.time) << " ms/sim-s, " << fmt('e', 3, b.err) << " m\n";
    }
    // Runs that integrate with the same sub-step h (the same force evaluations per simulated second):
    // they differ from the default only in how often the controls are read (once per outer step).
    out << "  same integrator and sub-step h = 1/" << fmt('f', 0, 1 / r.h) << " s as the default:\n";
    for (const Result& b : results) {
      if (&b == &r || b.diverged || kVariants[b.variant].integrator != kVariants[r.variant].integrator ||
          std::abs(b.h - r.h) > 1e-12)
        continue;
      out << "    " << (kVariants[b.variant].substeps ? "sub " : "none") << ' ' << kSteps[b.step].name << " x"
          << b.substeps << ": time " << (b.time >= r.time ? "+" : "")
          << fmt('f', 1, 100 * (b.time / r.time - 1)) << "% (iqr " << fmt('f', 1, 100 * b.time_iqr) << "% vs "
          << fmt('f', 1, 100 * r.time_iqr) << "%), error " << (b.err >= r.err ? "+" : "")
          << fmt('f', 1, 100 * (b.err / r.err - 1)) << "%"
          << (dominates(b, r) ? "  DOMINATES the default" : "") << "\n";
    }
  }

  // The targets.
  double player_us = 0;
  for (const Result& r : results)
    if (r.is_default) player_us = r.us_per_step[0];
  const double cars_ms = two_hundred_cars_ms(model, quick ? 30 : 240);
  out << "\ntargets (this machine, one thread):\n"
      << "  one player vehicle step (euler, 1/120 s, 4 sub-steps, double lane change): "
      << fmt('f', 2, player_us) << " us (target <= 20 us): " << (player_us <= 20 ? "met" : "MISSED") << "\n"
      << "  200 cars at 120 Hz (collisions on): " << fmt('f', 3, cars_ms)
      << " ms per simulated frame (target <= 4 ms): " << (cars_ms <= 4 ? "met" : "MISSED") << "\n";
  const std::string targets_path = (std::filesystem::path(dir) / "physics_targets.csv").string();
  std::ofstream targets(targets_path);
  if (!targets) {
    out << "bench physics: cannot write " << targets_path << "\n";
    return 1;
  }
  targets << "target,measured,limit,unit,met\n"
          << "player_vehicle_step," << fmt('g', 6, player_us) << ",20,us," << (player_us <= 20 ? 1 : 0)
          << "\n"
          << "200_cars_frame_120hz," << fmt('g', 6, cars_ms) << ",4,ms," << (cars_ms <= 4 ? 1 : 0) << "\n";
  out << "wrote " << csv_path << ", " << targets_path << "\n";
  if (!write_plot(dir, results, out)) {
    out << "bench physics: cannot write the plot files in " << dir << "\n";
    return 1;
  }
  return 0;
}

}  // namespace cw::physics
