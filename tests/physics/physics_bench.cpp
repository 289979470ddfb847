// Run time against error, so a user can pick the step (make bench BENCH=physics).
//
// For each outer step dt (1/1000 … 1/30 s), with the default sub-stepping (h ≤ 1/480 s) and without it
// (one sub-step of dt), it reports the time per car-step and the errors of three manoeuvres against their
// closed forms (accuracy_test.cpp names the formulas): locked-wheel braking from 100 km/h (distance error,
// %), a 60 s coast-down (worst speed error, %) and the steady circle at R = 50 m (yaw-rate error, %).
// A run that turns non-finite or diverges reports error = 100.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <glm/geometric.hpp>

#include "clearway/physics/car.hpp"
#include "clearway/physics/guardrails.hpp"
#include "clearway/physics/physics_system.hpp"
#include "clearway/road/locator.hpp"
#include "clearway/road/query.hpp"
#include "clearway/road/xodr.hpp"

namespace {
using namespace cw::physics;

std::shared_ptr<const CarModel> model(bool losses) {
  VehicleParams p = passenger_car();
  if (!losses) {
    p.drag_area = 0;
    for (WheelParams& w : p.wheels) w.tyre.rolling_resistance = 0;
  }
  p.brakes.max_torque = 12000;
  cw::Result<std::shared_ptr<const CarModel>> m = build_car_model(p);
  if (!m) std::fprintf(stderr, "%s\n", m.message().c_str());
  return std::move(*m);
}

bool finite(const RigidCar& c) {
  return std::isfinite(glm::dot(c.state.velocity, c.state.position));
}

double braking_error(double dt, const PhysicsSettings& s) {
  const auto m = model(false);
  RigidCar car = make_car(m);
  const PlaneGround ground;
  place_on_ground(car, ground, {0, 0, 0}, 0);
  const double v0 = 100 / 3.6;
  set_speed(car, v0);
  CarControls c;
  c.gear = 0;
  c.brake = 1;
  CarRef ref{&car, &c};
  const double z0 = car.state.position.z;
  for (int k = 0; k < static_cast<int>(20 / dt) && forward_speed(car) > 1e-3; ++k) {
    step_cars(std::span<const CarRef>(&ref, 1), ground, {}, s, dt);
    if (!finite(car)) return 100;
  }
  const MagicFormula& mf = m->params.wheels[0].tyre.lon;
  const double mu = std::sin(mf.C * std::atan(mf.B - mf.E * (mf.B - std::atan(mf.B))));
  const double d = v0 * v0 / (2 * mu * kGravity);
  return std::min(100.0, 100 * std::abs(car.state.position.z - z0 - d) / d);
}

double coast_error(double dt, const PhysicsSettings& s) {
  const auto m = model(true);
  const VehicleParams& p = m->params;
  RigidCar car = make_car(m);
  const PlaneGround ground;
  place_on_ground(car, ground, {0, 0, 0}, 0);
  const double v0 = 30;
  set_speed(car, v0);
  double wi = 0;
  for (const WheelParams& w : p.wheels) wi += w.tyre.inertia / (w.tyre.radius * w.tyre.radius);
  const double A = p.wheels[0].tyre.rolling_resistance * p.mass * kGravity / (p.mass + wi);
  const double B = 0.5 * p.air_density * p.drag_area / (p.mass + wi);
  CarControls c;
  c.gear = 0;
  CarRef ref{&car, &c};
  double worst = 0;
  const long n = std::lround(60 / dt);
  for (long k = 1; k <= n; ++k) {
    step_cars(std::span<const CarRef>(&ref, 1), ground, {}, s, dt);
    if (!finite(car)) return 100;
    const double v =
        std::sqrt(A / B) * std::tan(std::atan(v0 * std::sqrt(B / A)) - std::sqrt(A * B) * k * dt);
    worst = std::max(worst, std::abs(glm::length(car.state.velocity) - v) / v);
  }
  return std::min(100.0, 100 * worst);
}

double circle_error(double dt, const PhysicsSettings& s) {
  const auto m = model(false);
  const VehicleParams& p = m->params;
  const LinearBicycle bike = linear_bicycle(*m);
  const double L = bike.wheelbase, K = bike.understeer;
  const double R = 50, V = std::sqrt(R), delta = L / R + K * V * V / R;
  RigidCar car = make_car(m);
  const PlaneGround ground;
  place_on_ground(car, ground, {0, 0, 0}, 0);
  set_speed(car, V);
  CarControls c;
  c.gear = 0;
  c.steer = delta / p.steering.max_wheel_angle;
  CarRef ref{&car, &c};
  for (long k = 0; k < std::lround(15 / dt); ++k) {
    step_cars(std::span<const CarRef>(&ref, 1), ground, {}, s, dt);
    if (!finite(car)) return 100;
  }
  const double v = glm::length(car.state.velocity);
  const double r = v * delta / (L + K * v * v);
  return std::min(100.0, 100 * std::abs(car.state.angular_velocity.y / r - 1));
}

const double kSteps[] = {1.0 / 1000, 1.0 / 480, 1.0 / 240, 1.0 / 120, 1.0 / 60, 1.0 / 30};

// One car driving a slalom: time per outer step; errors as counters. range(0): step index; range(1): 1 =
// default sub-steps, 0 = one sub-step per step.
void BM_car_step(benchmark::State& state) {
  const double dt = kSteps[state.range(0)];
  PhysicsSettings s;
  if (state.range(1) == 0) s.max_substep = dt;
  const auto m = model(true);
  RigidCar car = make_car(m);
  const PlaneGround ground;
  place_on_ground(car, ground, {0, 0, 0}, 0);
  set_speed(car, 25);
  CarControls c;
  c.throttle = 0.3;
  CarRef ref{&car, &c};
  double t = 0;
  for (auto _ : state) {
    c.steer = 0.2 * std::sin(t);
    step_cars(std::span<const CarRef>(&ref, 1), ground, {}, s, dt);
    t += dt;
    if (t > 20) {
      place_on_ground(car, ground, {0, 0, 0}, 0);
      set_speed(car, 25);
      t = 0;
    }
  }
  state.counters["dt_Hz"] = 1 / dt;
  state.counters["substeps"] = std::ceil(dt / s.max_substep - 1e-9);
  // Simulated seconds per CPU second, inverted: CPU seconds per simulated second.
  state.counters["cpu_s_per_sim_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * dt,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["braking_err_pct"] = braking_error(dt, s);
  state.counters["coast_err_pct"] = coast_error(dt, s);
  state.counters["circle_err_pct"] = circle_error(dt, s);
}
BENCHMARK(BM_car_step)->ArgsProduct({{0, 1, 2, 3, 4, 5}, {1, 0}})->Unit(benchmark::kMicrosecond);

// 200 cars spread over a plane (10 m apart, so the broad phase rejects every pair) at 1/120 s: the time of
// one simulated frame.
void BM_200_cars_frame(benchmark::State& state) {
  const auto m = model(true);
  const PlaneGround ground;
  std::vector<RigidCar> cars;
  std::vector<CarControls> controls(200);
  for (int i = 0; i < 200; ++i) {
    cars.push_back(make_car(m));
    place_on_ground(cars.back(), ground, {10.0 * (i % 20), 0, 30.0 * (i / 20)}, 0);
    set_speed(cars.back(), 20);
    controls[static_cast<std::size_t>(i)].throttle = 0.3;
  }
  std::vector<CarRef> refs;
  for (int i = 0; i < 200; ++i)
    refs.push_back({&cars[static_cast<std::size_t>(i)], &controls[static_cast<std::size_t>(i)]});
  const PhysicsSettings s;
  for (auto _ : state) step_cars(refs, ground, {}, s, 1.0 / 120);
}
BENCHMARK(BM_200_cars_frame)->Unit(benchmark::kMillisecond);

// 200 cars on a shipped scene's road among its guardrail barriers at 1/120 s: the time of one simulated
// frame (road surface under the tyres, car–car and car–barrier contacts). Cars start every ~40 m in the
// outermost lanes, each turned 3° towards the rail, so that many are scraping along a rail; every 240
// frames (2 s) they are put back (untimed). Args: scene (0 highway, 1 hills), broad-phase cell size (m;
// 1e7 puts every box in one cell, i.e. a test of every box by its bounds: the cost without the grid; 0:
// no barriers at all).
void BM_200_cars_frame_among_guardrails(benchmark::State& state) {
  const char* file = state.range(0) == 0 ? "highway.xodr" : "hills.xodr";
  cw::road::RoadNetwork net;
  if (cw::Status st = cw::road::load_xodr(std::string(CW_ASSETS_DIR) + "/roads/" + file, net); !st) {
    state.SkipWithError(st.message().c_str());
    return;
  }
  const cw::road::RoadLocator locator(net, 2.0, 3.0);
  const RoadGround ground(net, locator, nullptr);
  const BarrierSet barriers = state.range(1) > 0
                                  ? BarrierSet(guardrail_barriers(net), static_cast<double>(state.range(1)))
                                  : BarrierSet();
  const auto m = model(true);
  std::vector<RigidCar> start;
  for (const cw::road::Road& r : net.roads) {
    if (r.junction >= 0) continue;
    for (double s = 20; s < r.length - 20 && start.size() < 200; s += 40) {
      const std::size_t si = cw::road::section_at(r, s);
      const cw::road::LaneSection& sec = r.sections[si];
      const bool right = start.size() % 2 == 0;
      const std::vector<cw::road::Lane>& lanes = right ? sec.right : sec.left;
      int id = 0;
      for (const cw::road::Lane& l : lanes)
        if (l.type == cw::road::LaneType::driving) id = l.id;
      double ti = 0, to = 0;
      if (id == 0 || !cw::road::lane_edges(r, si, id, s, ti, to)) continue;
      const cw::road::Pose q = cw::road::pose_at(r, s, 0.5 * (ti + to));
      const double heading = (right ? q.heading : q.heading + std::numbers::pi) - 0.05;
      RigidCar car = make_car(m);
      if (!place_on_ground(car, ground, cw::road::to_engine(q.position), heading + 1.5707963267948966))
        continue;
      set_speed(car, 25);
      start.push_back(car);
    }
  }
  if (start.size() < 200) {
    state.SkipWithError("fewer than 200 places for cars");
    return;
  }
  std::vector<RigidCar> cars = start;
  std::vector<CarControls> controls(cars.size());
  for (CarControls& c : controls) c.throttle = 0.3;
  std::vector<CarRef> refs;
  for (std::size_t i = 0; i < cars.size(); ++i) refs.push_back({&cars[i], &controls[i]});
  const PhysicsSettings s;
  long frame = 0;
  for (auto _ : state) {
    if (++frame % 240 == 0) {
      state.PauseTiming();
      cars = start;
      state.ResumeTiming();
    }
    step_cars(refs, ground, barriers, s, 1.0 / 120);
  }
  state.counters["barriers"] = static_cast<double>(barriers.size());
  state.counters["cells"] = static_cast<double>(barriers.cell_count());
}
BENCHMARK(BM_200_cars_frame_among_guardrails)
    ->ArgsProduct({{0, 1}, {0, 8, 10000000}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
