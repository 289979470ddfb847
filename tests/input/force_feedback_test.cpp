// Force-feedback command bytes, checked byte by byte against the protocols (logitech_classic.hpp,
// thrustmaster_t300rs.hpp), and the torque → force scaling.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "clearway/input/force_feedback.hpp"
#include "clearway/input/logitech_classic.hpp"
#include "clearway/input/thrustmaster_t300rs.hpp"

using namespace cw::input;
using Bytes = std::vector<std::uint8_t>;

namespace {

template <std::size_t N>
Bytes bytes(const std::array<std::uint8_t, N>& a) {
  return Bytes(a.begin(), a.end());
}

Bytes t300_expected(std::initializer_list<std::uint8_t> head) {
  Bytes b(64, 0x00);
  std::size_t i = 0;
  for (auto v : head) b[i++] = v;
  return b;
}

}  // namespace

TEST(LogitechCommands, Autocentre_off_and_range_900) {
  EXPECT_EQ(bytes(logitech_autocentre_off()), (Bytes{0x00, 0xf5, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(bytes(logitech_set_range(900)), (Bytes{0x00, 0xf8, 0x81, 0x84, 0x03, 0, 0, 0}));
  EXPECT_EQ(bytes(logitech_set_range(270)), (Bytes{0x00, 0xf8, 0x81, 0x0e, 0x01, 0, 0, 0}));
  EXPECT_EQ(bytes(logitech_set_range(2000)), bytes(logitech_set_range(900)));  // clamped to the wheel's lock
  EXPECT_EQ(bytes(logitech_set_range(10)), (Bytes{0x00, 0xf8, 0x81, 40, 0x00, 0, 0, 0}));
}

TEST(LogitechCommands, Constant_force_zero_is_0x80_and_scale_is_symmetric) {
  EXPECT_EQ(bytes(logitech_constant_force(0.0f)), (Bytes{0x00, 0x11, 0x08, 0x80, 0x80, 0, 0, 0}));
  EXPECT_EQ(bytes(logitech_constant_force(1.0f)), (Bytes{0x00, 0x11, 0x08, 0xff, 0x80, 0, 0, 0}));
  EXPECT_EQ(bytes(logitech_constant_force(-1.0f)), (Bytes{0x00, 0x11, 0x08, 0x01, 0x80, 0, 0, 0}));
  EXPECT_EQ(logitech_force_byte(0.5f), 0x80 + 64);  // round(63.5) = 64
  EXPECT_EQ(logitech_force_byte(-0.5f), 0x80 - 64);
  EXPECT_EQ(logitech_force_byte(0.25f), 0x80 + 32);  // round(31.75)
}

TEST(LogitechCommands, Constant_force_saturates_and_ignores_nan) {
  EXPECT_EQ(logitech_force_byte(7.0f), 0xff);
  EXPECT_EQ(logitech_force_byte(-7.0f), 0x01);
  EXPECT_EQ(logitech_force_byte(std::numeric_limits<float>::infinity()), 0xff);
  EXPECT_EQ(logitech_force_byte(std::numeric_limits<float>::quiet_NaN()), 0x80);
}

TEST(LogitechCommands, Native_mode_switch_per_model) {
  const auto g29 = logitech_native_mode_switch(WheelModel::logitech_g29);
  ASSERT_EQ(g29.size(), 2u);
  EXPECT_EQ(bytes(g29[0]), (Bytes{0x00, 0xf8, 0x0a, 0, 0, 0, 0, 0}));
  EXPECT_EQ(bytes(g29[1]), (Bytes{0x00, 0xf8, 0x09, 0x05, 0x01, 0x01, 0, 0}));
  const auto g27 = logitech_native_mode_switch(WheelModel::logitech_g27);
  ASSERT_EQ(g27.size(), 2u);
  EXPECT_EQ(bytes(g27[1]), (Bytes{0x00, 0xf8, 0x09, 0x04, 0x01, 0x00, 0, 0}));
  const auto dfgt = logitech_native_mode_switch(WheelModel::logitech_dfgt);
  ASSERT_EQ(dfgt.size(), 2u);
  EXPECT_EQ(bytes(dfgt[1]), (Bytes{0x00, 0xf8, 0x09, 0x03, 0x01, 0x00, 0, 0}));
  const auto g25 = logitech_native_mode_switch(WheelModel::logitech_g25);
  ASSERT_EQ(g25.size(), 1u);
  EXPECT_EQ(bytes(g25[0]), (Bytes{0x00, 0xf8, 0x10, 0, 0, 0, 0, 0}));
  EXPECT_TRUE(logitech_native_mode_switch(WheelModel::thrustmaster_t300rs).empty());
}

TEST(T300rsCommands, Open_gain_autocentre_off_range_900) {
  EXPECT_EQ(bytes(t300rs_open()), t300_expected({0x60, 0x01, 0x05}));
  EXPECT_EQ(bytes(t300rs_gain(0xbf)), t300_expected({0x60, 0x02, 0xbf}));
  const auto centre = t300rs_autocentre(0);
  EXPECT_EQ(bytes(centre[0]), t300_expected({0x60, 0x08, 0x04, 0x01, 0x00}));
  EXPECT_EQ(bytes(centre[1]), t300_expected({0x60, 0x08, 0x03, 0x00, 0x00}));
  EXPECT_EQ(bytes(t300rs_autocentre(0x028f)[1]), t300_expected({0x60, 0x08, 0x03, 0x8f, 0x02}));
  // 900° × 0x3c = 54000 = 0xd2f0, little-endian.
  EXPECT_EQ(bytes(t300rs_set_range(900)), t300_expected({0x60, 0x08, 0x11, 0xf0, 0xd2}));
  // 1080° × 0x3c = 64800 = 0xfd20: the widest; more is clamped.
  EXPECT_EQ(bytes(t300rs_set_range(5000)), t300_expected({0x60, 0x08, 0x11, 0x20, 0xfd}));
}

TEST(T300rsCommands, Constant_effect_upload_play_modify_stop) {
  EXPECT_EQ(bytes(t300rs_upload_constant(-2)),
            t300_expected({0x60, 0x00, 0x01, 0x6a, 0xfe, 0xff, 0,    0,    0,    0,    0,    0,   0,
                           0,    0x00, 0x4f, 0xff, 0xff, 0x00, 0x00, 0x00, 0x00, 0x00, 0xff, 0xff}));
  EXPECT_EQ(bytes(t300rs_play_constant()), t300_expected({0x60, 0x00, 0x01, 0x89, 0x41, 0x00, 0x00}));
  EXPECT_EQ(bytes(t300rs_modify_constant(0x1605)), t300_expected({0x60, 0x00, 0x01, 0x0a, 0x05, 0x16}));
  EXPECT_EQ(bytes(t300rs_stop_constant()), t300_expected({0x60, 0x00, 0x01, 0x89, 0x00}));
}

TEST(T300rsCommands, Force_level_scale_saturation_and_sign) {
  EXPECT_EQ(t300rs_force_level(0.0f), 0);
  EXPECT_EQ(t300rs_force_level(1.0f), 16381);
  EXPECT_EQ(t300rs_force_level(-1.0f), -16381);
  EXPECT_EQ(t300rs_force_level(3.0f), 16381);
  EXPECT_EQ(t300rs_force_level(-3.0f), -16381);
  EXPECT_EQ(t300rs_force_level(0.5f), 8191);  // round(8190.5) away from zero
  EXPECT_EQ(t300rs_force_level(std::numeric_limits<float>::quiet_NaN()), 0);
  // -16381 little-endian in the modify packet: 0xc003.
  EXPECT_EQ(bytes(t300rs_modify_constant(t300rs_force_level(-1.0f))),
            t300_expected({0x60, 0x00, 0x01, 0x0a, 0x03, 0xc0}));
}

TEST(TorqueScaling, Torque_over_max_torque_times_gain_clamped) {
  ForceFeedbackSettings s;
  s.max_torque_nm = 4.0f;
  s.gain = 1.0f;
  EXPECT_FLOAT_EQ(torque_to_force_fraction(0.0f, s), 0.0f);
  EXPECT_FLOAT_EQ(torque_to_force_fraction(2.0f, s), 0.5f);
  EXPECT_FLOAT_EQ(torque_to_force_fraction(-1.0f, s), -0.25f);
  EXPECT_FLOAT_EQ(torque_to_force_fraction(40.0f, s), 1.0f);
  EXPECT_FLOAT_EQ(torque_to_force_fraction(-40.0f, s), -1.0f);
  s.gain = 0.5f;
  EXPECT_FLOAT_EQ(torque_to_force_fraction(2.0f, s), 0.25f);
  s.invert = true;
  EXPECT_FLOAT_EQ(torque_to_force_fraction(2.0f, s), -0.25f);
  s.enabled = false;
  EXPECT_FLOAT_EQ(torque_to_force_fraction(2.0f, s), 0.0f);
  s.enabled = true;
  EXPECT_FLOAT_EQ(torque_to_force_fraction(std::nanf(""), s), 0.0f);
}

TEST(TorqueScaling, Positive_torque_is_clockwise_on_both_protocols) {
  ForceFeedbackSettings s;
  s.max_torque_nm = 6.0f;
  const float f = torque_to_force_fraction(3.0f, s);  // half force, clockwise
  EXPECT_GT(logitech_force_byte(f), 0x80);
  EXPECT_GT(t300rs_force_level(f), 0);
  EXPECT_EQ(bytes(logitech_constant_force(f)), (Bytes{0x00, 0x11, 0x08, 0xc0, 0x80, 0, 0, 0}));
}
