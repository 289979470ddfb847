// One car's dynamics: forces from suspensions, tyres, drivetrain, brakes and air, and the integrator.
//
// Integrator: semi-implicit (symplectic) Euler on the 6-DOF body, v ← v + h F/m, ω ← ω + h I⁻¹(τ − ω × Iω),
// then x ← x + h v and q ← q + h/2 ω q (normalised), with sub-steps h ≤ max_substep (default 1/480 s) inside
// each fixed step. Symplectic Euler keeps the energy of the spring/body oscillations bounded (no drift on the
// frictionless incline), costs one force evaluation per sub-step, and is stable while ω_n h < 2 for the
// stiffest mode: the wheel spin against the tyre carcass, ω_n = r √(k_carcass / I_wheel) ≈ 230 rad/s, which
// is what the sub-steps are for (at 1/120 s without them ω_n h ≈ 1.9, too close).
//
// The tyres carry transient slip (Pacejka 2006, §7.2, single contact point): σ dκ'/dt + |Vx| κ' = −Vsx and
// σ dα'/dt + |Vx| α' = −Vy, σ = (∂F/∂slip)/k_carcass, integrated exactly over a sub-step with frozen
// coefficients (exponential), so they are stable at any speed. At standstill the slips integrate the contact
// patch's displacement: the tyre becomes a spring (k_carcass) and a damper (carcass_damping, faded out from
// 1 to 3 m/s), which is what lets a car rest on a slope with no creep. Brakes, handbrake and rolling
// resistance are friction torques that can stop a wheel but never reverse it (exact stiction).
#pragma once

#include <memory>
#include <string>

#include "clearway/physics/components.hpp"
#include "clearway/physics/ground.hpp"
#include "clearway/platform/status.hpp"
#include "clearway/scene/components.hpp"

namespace cw::physics {

// The longest sub-step (s) the physics takes by default. The stiffest shipped mode, the wheel spin against
// the tyre carcass at ω_n ≈ 230 rad/s, has ω_n h ≈ 0.5 there.
inline constexpr double kDefaultMaxSubstep = 1.0 / 480.0;

// Validates `params` and derives the model; bad_value when the params are invalid, including springs and
// dampers too stiff for the mass they move to be integrated stably at kDefaultMaxSubstep (the message
// names the field, ω·h and the bound).
Result<std::shared_ptr<const CarModel>> build_car_model(const VehicleParams& params);

// The linear bicycle model of a car (Rajamani 2012, §3.2; Gillespie 1992, ch. 6): the wheelbase L (m, the
// mean front and the mean rear axle distance from the centre of mass, a + b) and the understeer gradient
// K = (m/L)(b/C_f − a/C_r) (rad per m/s² of lateral acceleration), C_f and C_r the axles' cornering
// stiffnesses B C μ Fz summed over their tyres at the static loads. In a steady turn δ = L/R + K a_y.
struct LinearBicycle {
  double wheelbase = 0, understeer = 0;
};
LinearBicycle linear_bicycle(const CarModel& m);

// A car at rest with its model origin at `origin` (world, m), heading `yaw` (rad about +y; 0 faces +z),
// not yet touching anything: call place_on_ground() to sit it on a surface.
RigidCar make_car(std::shared_ptr<const CarModel> model, const glm::dvec3& origin = glm::dvec3(0.0),
                  double yaw = 0.0);

// Puts the car at rest on `ground` below (x, z) of `origin` with heading `yaw`, tilted to the surface
// normal, springs at their static length. False (car unchanged) when no surface lies within 100 m below.
bool place_on_ground(RigidCar& car, const Ground& ground, const glm::dvec3& origin, double yaw);

// Sets the car rolling straight ahead at `speed` (m/s) with its wheels turning to match.
void set_speed(RigidCar& car, double speed);

// One sub-step of `h` seconds (h ≤ max_substep for stability; step_cars does the sub-stepping).
void step_car(RigidCar& car, const CarControls& controls, const Ground& ground, double h);

// The integrators step_cars can use (PhysicsSettings::integrator).
enum class Integrator {
  semi_implicit_euler,  // step_car: the default, one force evaluation per sub-step
  rk4,                  // step_car_rk4: the reference, four force evaluations per sub-step
};
const char* integrator_name(Integrator i);  // "euler", "rk4"

// One sub-step of `h` seconds by the classic fourth-order Runge–Kutta method on the same equations as
// step_car, written as an ODE: body (x, q, v, ω), wheel spins and transient slips (σ dκ'/dt = −Vsx − |Vx|
// κ'). The slips' stiff decay a = |Vx|/σ (up to 10⁴ s⁻¹ on a locked wheel, σ → 2 mm) is taken exactly by the
// exponential form of RK4 (ETDRK4, Cox & Matthews 2002: the same four stages, with e^{−a h} weights; it
// is classic RK4 as a → 0), and the step halves itself while a changes by more than 1/h within it (a
// wheel crossing its force peak). Per step, as in step_car: the steering rate limit (inside the step the
// angle ramps at the rate until it meets the target), the gearbox and the ABS state. Friction torques stop
// a wheel but never reverse it: a wheel whose spin changes sign in a step is stopped, and a stopped wheel
// stays stopped while friction holds it.
void step_car_rk4(RigidCar& car, const CarControls& controls, const Ground& ground, double h);

// The model origin's pose (what the renderer draws): position = centre of mass − R · centre_of_mass.
scene::Transform car_transform(const RigidCar& car);
glm::dvec3 model_origin(const RigidCar& car);
// Speed along the body's forward axis (m/s).
double forward_speed(const RigidCar& car);
// Kinetic (body, wheels and the engine's flywheel) plus gravitational (relative to y = 0) plus spring
// energy (J): the suspension springs and their bump stops.
double mechanical_energy(const RigidCar& car);

}  // namespace cw::physics
