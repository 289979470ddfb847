// Shared set-up of the physics tests: a passenger car (DESIGN.md §9) on a plane, stepped at a fixed rate.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "clearway/physics/car.hpp"
#include "clearway/physics/physics_system.hpp"

namespace cw::physics::test {

inline std::shared_ptr<const CarModel> model_of(const VehicleParams& p) {
  Result<std::shared_ptr<const CarModel>> m = build_car_model(p);
  EXPECT_TRUE(m) << m.message();
  return std::move(*m);
}

inline bool finite(const RigidCar& c) {
  return state_is_finite(c.state);
}

// Steps one car `seconds` long at outer step `dt`, calling `each(t)` after every step; stops early (and
// fails the test) the moment any state is NaN or infinite: the guard reports, it never hides.
template <class F>
bool run(RigidCar& car, const CarControls& controls, const Ground& ground, double seconds, double dt,
         F&& each, const PhysicsSettings& settings = {}) {
  CarRef ref{&car, &controls};
  const long steps = std::lround(seconds / dt);
  for (long k = 1; k <= steps; ++k) {
    step_cars(std::span<const CarRef>(&ref, 1), ground, {}, settings, dt);
    if (!finite(car)) {
      ADD_FAILURE() << "non-finite state at t = " << k * dt << " s";
      return false;
    }
    if (!each(k * dt)) break;
  }
  return true;
}

}  // namespace cw::physics::test
