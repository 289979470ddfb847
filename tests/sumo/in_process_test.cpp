// SUMO in this process through libsumo (the module clearway_libsumo): the same drive as over TraCI from a
// server, SUMO's own errors, a missing module named, and the pitch of SUMO's cars on a graded road
// against the road's grade, both ways.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "clearway/road/network.hpp"
#include "clearway/scene/components.hpp"
#include "clearway/sumo/sumo_traffic.hpp"
#include "sumo/sumo_fixture.hpp"

namespace cw {
namespace {

using sumo::SumoOptions;
using test::car_at;
using test::Drive;
using test::kDt;
using test::kLaneWidth;
using test::kRoadX0;
using test::kRoadY0;

const std::string kMixedFlows =
    "<vType id=\"rnd\" vClass=\"passenger\" speedFactor=\"normc(1,0.2,0.5,1.5)\"/>"
    "<flow id=\"e\" route=\"east\" type=\"rnd\" begin=\"0\" end=\"600\" probability=\"0.3\" "
    "departLane=\"random\" departSpeed=\"random\"/>"
    "<flow id=\"w\" route=\"west\" type=\"truck\" begin=\"0\" end=\"600\" vehsPerHour=\"900\" "
    "departLane=\"random\"/>";

// SUMO is one simulation whichever way it is reached: in process, the same seed and the same ego give
// the drive a server gives, to the bit (on a flat road, where SUMO's slope and the chord's are both 0).
// Another seed differs (the positive control).
TEST(SumoInProcess, GivesTheDriveAServerGives) {
  const auto dir = test::test_dir("same_as_server");
  const std::string cfg = test::make_straight_sumo(dir, 2, kMixedFlows);
  const std::uint64_t server = test::drive_hash(cfg, false, 5, 20), here = test::drive_hash(cfg, true, 5, 20);
  EXPECT_EQ(here, server);
  EXPECT_NE(test::drive_hash(cfg, true, 6, 20), here);
  // A seed past SUMO's int range reaches SUMO as the same value both ways.
  EXPECT_EQ(test::drive_hash(cfg, true, 3000000000u, 20), test::drive_hash(cfg, false, 3000000000u, 20));
  std::filesystem::remove_all(dir);
}

TEST(SumoInProcess, DescribesItself) {
  const auto dir = test::test_dir("describe");
  SumoOptions o;
  o.config = test::make_straight_sumo(dir, 1, "");
  o.in_process = true;
  Drive d;
  std::string error;
  ASSERT_TRUE(d.start(o, car_at(kRoadX0 + 100.0, kRoadY0 - 0.5 * kLaneWidth, 0.0), error)) << error;
  EXPECT_EQ(d.sumo->server(), nullptr);  // no sumo process
  EXPECT_NE(d.sumo->describe().find("in this process"), std::string::npos) << d.sumo->describe();
  EXPECT_DOUBLE_EQ(d.sumo->step_length(), 0.1);
  d.sumo.reset();
  std::filesystem::remove_all(dir);
}

// A configuration SUMO refuses: SUMO's own message, with the file named; the process goes on, and the
// next load works.
TEST(SumoInProcess, SumosErrorsArePassedOn) {
  const auto dir = test::test_dir("bad_in_process");
  SumoOptions o;
  o.in_process = true;
  o.config = test::make_straight_sumo(
      dir, 1, "<flow id=\"e\" route=\"nowhere\" begin=\"0\" end=\"9\" number=\"3\"/>");
  auto refused = sumo::SumoTraffic::create(o);
  EXPECT_FALSE(refused);
  EXPECT_NE(refused.message().find("in this process"), std::string::npos) << refused.message();
  EXPECT_NE(refused.message().find("straight.sumocfg"), std::string::npos) << refused.message();
  EXPECT_NE(refused.message().find("nowhere"), std::string::npos) << refused.message();  // SUMO's message
  o.config = test::make_straight_sumo(dir, 1, "");
  auto good = sumo::SumoTraffic::create(o);
  EXPECT_TRUE(good) << good.message();
  good->reset();
  // Options that need a server.
  o.num_clients = 2;
  refused = sumo::SumoTraffic::create(o);
  EXPECT_FALSE(refused);
  EXPECT_EQ(refused.code(), Errc::bad_value);
  EXPECT_NE(refused.message().find("--traffic sumo"), std::string::npos) << refused.message();
  std::filesystem::remove_all(dir);
}

TEST(SumoInProcess, AMissingModuleIsNamed) {
  const auto dir = test::test_dir("no_module");
  SumoOptions o;
  o.in_process = true;
  o.config = test::make_straight_sumo(dir, 1, "");
  ASSERT_EQ(setenv("CLEARWAY_LIBSUMO_MODULE", "/nonexistent/libclearway_libsumo.so", 1), 0);
  const auto missing = sumo::SumoTraffic::create(o);
  EXPECT_FALSE(missing);
  EXPECT_EQ(missing.code(), Errc::unavailable);
  const std::string& why = missing.message();
  EXPECT_NE(why.find("/nonexistent/libclearway_libsumo.so"), std::string::npos) << why;
  EXPECT_NE(why.find("--traffic sumo"), std::string::npos) << why;  // what to do instead
  ASSERT_EQ(unsetenv("CLEARWAY_LIBSUMO_MODULE"), 0);
  auto good = sumo::SumoTraffic::create(o);  // the failed try left no connection open
  EXPECT_TRUE(good) << good.message();
  good->reset();
  std::filesystem::remove_all(dir);
}

// Pitch. On a road climbing `grade` along +x, every car going east climbs at atan(grade) and every car
// going west descends at it. Over TraCI that is SUMO's slope in every answer; in process it is SUMO's
// slope when a car first appears, then the slope of the chord between its last two positions. Reference:
// the road's elevation profile z = grade·s (OpenDRIVE <elevation b>), which netconvert carries into the
// lanes' z. The flat road is the control: 0 there, so a pitch that ignored z, or had the sign of the
// direction wrong, would fail one of the two.
void expect_pitch_follows_the_grade(bool in_process, double grade) {
  const auto dir = test::test_dir(in_process ? "grade_in_process" : "grade");
  SumoOptions o;
  o.in_process = in_process;
  o.config = test::make_straight_sumo(
      dir, 1,
      "<flow id=\"e\" route=\"east\" type=\"car\" begin=\"0\" end=\"600\" vehsPerHour=\"1800\"/>"
      "<flow id=\"w\" route=\"west\" type=\"car\" begin=\"0\" end=\"600\" vehsPerHour=\"1800\"/>",
      grade);
  Drive d;
  std::string error;
  ASSERT_TRUE(d.start(o, car_at(kRoadX0 + 500.0, kRoadY0 - 30.0, 0.0), error)) << error;  // beside the road
  const double want_deg = std::atan(grade) * 180.0 / std::numbers::pi;
  std::size_t east = 0, west = 0;
  for (int step = 0; step < 120 * 40; ++step) {
    d.sumo->step(d.world, kDt);
    ASSERT_FALSE(d.sumo->failed()) << d.sumo->failure();
    if (step % 12 != 0) continue;
    for (const sumo::VehicleSample& v : d.sumo->last().vehicles) {
      const bool eastbound = std::abs(v.angle_deg - 90.0) < 1.0;
      const double x = v.x - d.sumo->offset().x;  // its front bumper, inertial
      if (x < kRoadX0 + 20.0 || x > kRoadX0 + test::kRoadLength - 20.0) continue;  // not at the road's ends
      EXPECT_NEAR(v.slope_deg, eastbound ? want_deg : -want_deg, 0.05) << v.id << " at x " << x;
      ++(eastbound ? east : west);
    }
  }
  EXPECT_GT(east, 100u);
  EXPECT_GT(west, 100u);
  d.sumo.reset();
  std::filesystem::remove_all(dir);
}

TEST(SumoInProcess, PitchFollowsTheGrade) {
  expect_pitch_follows_the_grade(true, 0.05);
}

TEST(SumoInProcess, PitchIsLevelOnAFlatRoad) {
  expect_pitch_follows_the_grade(true, 0.0);
}

TEST(SumoTraffic, PitchFollowsTheGrade) {
  expect_pitch_follows_the_grade(false, 0.05);
}

}  // namespace
}  // namespace cw
