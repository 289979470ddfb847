// Input reports of every supported wheel, parsed from byte arrays laid out as the wheels send them
// (layouts in logitech_classic.hpp and thrustmaster_t300rs.hpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "clearway/input/logitech_classic.hpp"
#include "clearway/input/thrustmaster_t300rs.hpp"
#include "clearway/input/wheel_model.hpp"

using namespace cw::input;
using Bytes = std::vector<std::uint8_t>;

namespace {

WheelState parse(WheelModel m, const Bytes& b) {
  WheelState s;
  EXPECT_TRUE(parse_wheel_report(m, b, s));
  return s;
}

// G29: hat nibble | buttons from bit 4 ; b4..b5 wheel u16 LE ; b6 throttle, b7 brake, b8 clutch (0xff rest).
Bytes g29(std::uint16_t wheel, std::uint8_t thr, std::uint8_t brk, std::uint8_t clu, std::uint8_t b0 = 0x08,
          std::uint8_t b1 = 0, std::uint8_t b2 = 0) {
  return {b0,
          b1,
          b2,
          0x00,
          static_cast<std::uint8_t>(wheel & 0xff),
          static_cast<std::uint8_t>(wheel >> 8),
          thr,
          brk,
          clu,
          0x00,
          0x00,
          0x00};
}

// G25/G27: wheel 14-bit = b4 << 6 | b3 >> 2 ; b5 throttle, b6 brake, b7 clutch; 11 bytes.
Bytes g27(std::uint16_t wheel14, std::uint8_t thr, std::uint8_t brk, std::uint8_t clu, std::uint8_t b0 = 0x08,
          std::uint8_t b3_low_bits = 0) {
  return {b0,
          0,
          0,
          static_cast<std::uint8_t>(((wheel14 & 0x3f) << 2) | (b3_low_bits & 0x03)),
          static_cast<std::uint8_t>(wheel14 >> 6),
          thr,
          brk,
          clu,
          0,
          0,
          0};
}

// DFGT: wheel 14-bit = b4 | (b5 & 0x3f) << 8 ; b6 throttle, b7 brake; 8 bytes.
Bytes dfgt(std::uint16_t wheel14, std::uint8_t thr, std::uint8_t brk, std::uint8_t b0 = 0x08,
           std::uint8_t b5_high_bits = 0) {
  return {b0,
          0,
          0,
          0,
          static_cast<std::uint8_t>(wheel14 & 0xff),
          static_cast<std::uint8_t>(((wheel14 >> 8) & 0x3f) | (b5_high_bits & 0xc0)),
          thr,
          brk};
}

// T300RS: id 07 ; wheel u16 ; brake u16 ; throttle u16 ; clutch u16 (0..1023) ; 2 unused ; buttons ; hat.
Bytes t300(std::uint16_t wheel, std::uint16_t brk, std::uint16_t thr, std::uint16_t clu,
           std::uint16_t buttons = 0, std::uint8_t hat = 0x0f) {
  const auto lo = [](std::uint16_t v) { return static_cast<std::uint8_t>(v & 0xff); };
  const auto hi = [](std::uint16_t v) { return static_cast<std::uint8_t>(v >> 8); };
  return {0x07,    lo(wheel), hi(wheel), lo(brk),     hi(brk),     lo(thr), hi(thr), lo(clu),
          hi(clu), 0,         0,         lo(buttons), hi(buttons), 0,       hat};
}

}  // namespace

TEST(WheelIdentity, Native_ids_map_to_their_models) {
  EXPECT_EQ(identify_wheel(0x046d, 0xc24f, 0)->model, WheelModel::logitech_g29);
  EXPECT_EQ(identify_wheel(0x046d, 0xc29b, 0)->model, WheelModel::logitech_g27);
  EXPECT_EQ(identify_wheel(0x046d, 0xc299, 0)->model, WheelModel::logitech_g25);
  EXPECT_EQ(identify_wheel(0x046d, 0xc29a, 0)->model, WheelModel::logitech_dfgt);
  EXPECT_EQ(identify_wheel(0x044f, 0xb66e, 0)->model, WheelModel::thrustmaster_t300rs);
  EXPECT_FALSE(identify_wheel(0x046d, 0xc24f, 0)->compatibility_mode);
  EXPECT_FALSE(identify_wheel(0x046d, 0xc262, 0).has_value());  // G920: HID++, not this protocol
  EXPECT_FALSE(identify_wheel(0x1234, 0xc24f, 0).has_value());
}

TEST(WheelIdentity, Compatibility_mode_is_told_apart_by_release_number) {
  const auto g29 = identify_wheel(0x046d, 0xc294, 0x1350);
  ASSERT_TRUE(g29.has_value());
  EXPECT_EQ(g29->model, WheelModel::logitech_g29);
  EXPECT_TRUE(g29->compatibility_mode);
  EXPECT_EQ(identify_wheel(0x046d, 0xc294, 0x1230)->model, WheelModel::logitech_g27);
  EXPECT_EQ(identify_wheel(0x046d, 0xc294, 0x1300)->model, WheelModel::logitech_dfgt);
  EXPECT_EQ(identify_wheel(0x046d, 0xc294, 0x1200)->model, WheelModel::logitech_g25);
  EXPECT_FALSE(identify_wheel(0x046d, 0xc294, 0x2100).has_value());  // a real Driving Force EX
}

TEST(G29Report, Centre_full_left_full_right) {
  EXPECT_NEAR(parse(WheelModel::logitech_g29, g29(0x8000, 0xff, 0xff, 0xff)).steer, 0.0f, 1e-4f);
  EXPECT_FLOAT_EQ(parse(WheelModel::logitech_g29, g29(0x0000, 0xff, 0xff, 0xff)).steer, -1.0f);
  EXPECT_FLOAT_EQ(parse(WheelModel::logitech_g29, g29(0xffff, 0xff, 0xff, 0xff)).steer, 1.0f);
  EXPECT_EQ(parse(WheelModel::logitech_g29, g29(0x1234, 0xff, 0xff, 0xff)).raw_steer, 0x1234);
}

TEST(G29Report, Pedals_read_ff_released_and_00_floored) {
  const WheelState rest = parse(WheelModel::logitech_g29, g29(0x8000, 0xff, 0xff, 0xff));
  EXPECT_FLOAT_EQ(rest.throttle, 0.0f);
  EXPECT_FLOAT_EQ(rest.brake, 0.0f);
  EXPECT_FLOAT_EQ(rest.clutch, 0.0f);
  const WheelState s = parse(WheelModel::logitech_g29, g29(0x8000, 0x00, 0x80, 0xff));
  EXPECT_FLOAT_EQ(s.throttle, 1.0f);
  EXPECT_NEAR(s.brake, 127.0f / 255.0f, 1e-6f);
  EXPECT_FLOAT_EQ(s.clutch, 0.0f);
}

TEST(G29Report, Hat_and_buttons) {
  // b0 = 0x52: hat 2 (right), button 0 (bit 4) and button 2 (bit 6); b1 bit 0 = button 4 (right paddle).
  const WheelState s = parse(WheelModel::logitech_g29, g29(0x8000, 0xff, 0xff, 0xff, 0x52, 0x01));
  EXPECT_EQ(s.hat, 2);
  EXPECT_EQ(s.buttons, (1u << 0) | (1u << 2) | (1u << 4));
  EXPECT_EQ(parse(WheelModel::logitech_g29, g29(0x8000, 0xff, 0xff, 0xff, 0x08)).hat, -1);
  // b3 bit 4 is bit 28 of the report: button 24, the last of 25.
  Bytes last = g29(0x8000, 0xff, 0xff, 0xff);
  last[3] = 0x10;
  EXPECT_EQ(parse(WheelModel::logitech_g29, last).buttons, 1u << 24);
}

TEST(G27Report, Wheel_is_14_bits_across_bytes_3_and_4) {
  EXPECT_NEAR(parse(WheelModel::logitech_g27, g27(8192, 0xff, 0xff, 0xff)).steer, 0.0f, 1e-4f);
  EXPECT_FLOAT_EQ(parse(WheelModel::logitech_g27, g27(0, 0xff, 0xff, 0xff)).steer, -1.0f);
  EXPECT_FLOAT_EQ(parse(WheelModel::logitech_g27, g27(16383, 0xff, 0xff, 0xff)).steer, 1.0f);
  // The low two bits of byte 3 are buttons, not wheel.
  const WheelState s = parse(WheelModel::logitech_g27, g27(12345, 0xff, 0xff, 0xff, 0x08, 0x03));
  EXPECT_EQ(s.raw_steer, 12345);
  EXPECT_EQ(s.buttons, (1u << 20) | (1u << 21));  // bits 24, 25 of the report
}

TEST(G27Report, Pedals_in_bytes_5_6_7) {
  const WheelState s = parse(WheelModel::logitech_g27, g27(8192, 0x00, 0xff, 0x00));
  EXPECT_FLOAT_EQ(s.throttle, 1.0f);
  EXPECT_FLOAT_EQ(s.brake, 0.0f);
  EXPECT_FLOAT_EQ(s.clutch, 1.0f);
}

TEST(G25Report, Same_layout_as_the_G27_with_19_buttons) {
  const WheelState s = parse(WheelModel::logitech_g25, g27(0, 0xff, 0x00, 0xff, 0xf6, 0x03));
  EXPECT_FLOAT_EQ(s.steer, -1.0f);
  EXPECT_FLOAT_EQ(s.brake, 1.0f);
  EXPECT_EQ(s.hat, 6);
  EXPECT_EQ(s.buttons, 0xfu);  // bits 24, 25 are beyond the G25's 19 buttons
}

TEST(DfgtReport, Wheel_14_bits_two_pedals_no_clutch) {
  EXPECT_NEAR(parse(WheelModel::logitech_dfgt, dfgt(8192, 0xff, 0xff)).steer, 0.0f, 1e-4f);
  EXPECT_FLOAT_EQ(parse(WheelModel::logitech_dfgt, dfgt(0, 0xff, 0xff)).steer, -1.0f);
  // The top two bits of byte 5 are vendor bits and must not leak into the wheel.
  const WheelState s = parse(WheelModel::logitech_dfgt, dfgt(16383, 0x00, 0x40, 0x14, 0xc0));
  EXPECT_FLOAT_EQ(s.steer, 1.0f);
  EXPECT_EQ(s.raw_steer, 16383);
  EXPECT_FLOAT_EQ(s.throttle, 1.0f);
  EXPECT_NEAR(s.brake, 191.0f / 255.0f, 1e-6f);
  EXPECT_FLOAT_EQ(s.clutch, 0.0f);
  EXPECT_EQ(s.hat, 4);
  EXPECT_EQ(s.buttons, 1u);
}

TEST(T300rsReport, Centre_full_left_full_right_and_pedals) {
  const WheelState c = parse(WheelModel::thrustmaster_t300rs, t300(0x8000, 1023, 1023, 1023));
  EXPECT_NEAR(c.steer, 0.0f, 1e-4f);
  EXPECT_FLOAT_EQ(c.throttle, 0.0f);
  EXPECT_FLOAT_EQ(c.brake, 0.0f);
  EXPECT_FLOAT_EQ(c.clutch, 0.0f);
  EXPECT_EQ(c.hat, -1);
  EXPECT_FLOAT_EQ(parse(WheelModel::thrustmaster_t300rs, t300(0, 1023, 1023, 1023)).steer, -1.0f);
  EXPECT_FLOAT_EQ(parse(WheelModel::thrustmaster_t300rs, t300(0xffff, 1023, 1023, 1023)).steer, 1.0f);
  const WheelState p = parse(WheelModel::thrustmaster_t300rs, t300(0x8000, 0, 512, 1023, 0x1003, 0x00));
  EXPECT_FLOAT_EQ(p.brake, 1.0f);
  EXPECT_NEAR(p.throttle, 511.0f / 1023.0f, 1e-6f);
  EXPECT_FLOAT_EQ(p.clutch, 0.0f);
  EXPECT_EQ(p.buttons, 0x1003u);
  EXPECT_EQ(p.hat, 0);
}

TEST(WheelReport, Wrong_size_or_id_is_refused_and_leaves_state_alone) {
  WheelState s;
  s.steer = 0.5f;
  EXPECT_FALSE(parse_wheel_report(WheelModel::logitech_g29, Bytes(11, 0), s));
  EXPECT_FALSE(parse_wheel_report(WheelModel::logitech_g27, Bytes(10, 0), s));
  EXPECT_FALSE(parse_wheel_report(WheelModel::logitech_dfgt, Bytes(7, 0), s));
  Bytes bad_id = t300(0, 0, 0, 0);
  bad_id[0] = 0x02;
  EXPECT_FALSE(parse_wheel_report(WheelModel::thrustmaster_t300rs, bad_id, s));
  EXPECT_FALSE(parse_wheel_report(WheelModel::thrustmaster_t300rs, Bytes{0x07, 0, 0}, s));
  EXPECT_FLOAT_EQ(s.steer, 0.5f);
}
