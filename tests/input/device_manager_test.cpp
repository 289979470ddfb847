// The fake HID layer and the device manager: plug, set-up commands, unplug mid-read, fallback to the
// keyboard with a notice, replug, compatibility-mode switching. No hardware.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "clearway/input/device_manager.hpp"
#include "clearway/input/fake_hid.hpp"
#include "clearway/input/logitech_classic.hpp"
#include "clearway/input/thrustmaster_t300rs.hpp"

using namespace cw::input;
using Bytes = std::vector<std::uint8_t>;

namespace {

const char* kG29Path = "/dev/hidraw3";
const char* kT300Path = "/dev/hidraw5";

HidDeviceInfo g29_info() {
  return {kG29Path, kVendorLogitech, kProductG29, 0x1350, "G29 Driving Force Racing Wheel"};
}
HidDeviceInfo t300_info() {
  return {kT300Path, kVendorThrustmaster, kProductT300rsPs3, 0x0100, "T300RS"};
}

Bytes g29_report(std::uint16_t wheel, std::uint8_t throttle_raw, std::uint8_t b0 = 0x08,
                 std::uint8_t b1 = 0) {
  return {b0,
          b1,
          0,
          0,
          static_cast<std::uint8_t>(wheel & 0xff),
          static_cast<std::uint8_t>(wheel >> 8),
          throttle_raw,
          0xff,
          0xff,
          0,
          0,
          0};
}

template <std::size_t N>
Bytes bytes(const std::array<std::uint8_t, N>& a) {
  return Bytes(a.begin(), a.end());
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

TEST(FakeHid, Replays_reports_records_writes_and_dies_on_unplug) {
  FakeHidBackend hid;
  hid.plug(g29_info());
  hid.push_report(kG29Path, {1, 2, 3});
  auto opened = hid.open(g29_info());
  ASSERT_TRUE(opened) << opened.message();
  const std::unique_ptr<HidDevice> dev = std::move(*opened);
  std::uint8_t buf[16];
  EXPECT_EQ(dev->read(buf, 0), 3);
  EXPECT_EQ(buf[2], 3);
  EXPECT_EQ(dev->read(buf, 0), 0);  // no new report
  const std::uint8_t out[] = {0x00, 0xf5};
  EXPECT_EQ(dev->write(out), 2);
  ASSERT_EQ(hid.written(kG29Path).size(), 1u);
  hid.unplug(kG29Path);
  EXPECT_EQ(dev->read(buf, 0), -1);
  EXPECT_EQ(dev->write(out), -1);
  EXPECT_TRUE(hid.enumerate().empty());
  const auto unplugged = hid.open(g29_info());
  EXPECT_FALSE(unplugged);
  EXPECT_EQ(unplugged.code(), cw::Errc::unavailable);
  hid.replug(kG29Path);
  EXPECT_EQ(dev->read(buf, 0), -1) << "a handle from before the unplug stays dead";
  EXPECT_TRUE(hid.open(g29_info()));
}

TEST(DeviceManager, Keyboard_only_without_hid) {
  InputDeviceManager m(nullptr, InputConfig{});
  PolledDevices p;
  p.keys.throttle = true;
  const DriverInput in = m.update(p, 0.0, 0.1f);
  EXPECT_EQ(m.source(), InputSource::keyboard);
  EXPECT_GT(in.throttle, 0.0f);
  EXPECT_TRUE(m.notice(0.0).empty());
}

TEST(DeviceManager, Connects_a_G29_sets_it_up_and_reads_it) {
  FakeHidBackend hid;
  hid.plug(g29_info());
  InputDeviceManager m(&hid, InputConfig{});
  PolledDevices p;
  (void)m.update(p, 0.0, 0.016f);
  ASSERT_EQ(m.source(), InputSource::wheel);
  EXPECT_EQ(m.device_name(), "Logitech G29");
  EXPECT_EQ(m.notice(0.5), "Logitech G29 connected");
  // Set-up: autocentre off, range 900, zero force, in that order.
  const auto& w = hid.written(kG29Path);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0], bytes(logitech_autocentre_off()));
  EXPECT_EQ(w[1], bytes(logitech_set_range(900)));
  EXPECT_EQ(w[2], bytes(logitech_constant_force(0.0f)));

  hid.push_report(kG29Path, g29_report(0x0000, 0xff));
  hid.push_report(kG29Path, g29_report(0xffff, 0x00));  // the newest report wins
  const DriverInput in = m.update(p, 0.016, 0.016f);
  EXPECT_FLOAT_EQ(in.steer, 1.0f);
  EXPECT_FLOAT_EQ(in.throttle, 1.0f);
  EXPECT_EQ(m.wheel()->reports_read(), 2);
}

TEST(DeviceManager, Aligning_torque_becomes_constant_force_sent_only_on_change) {
  FakeHidBackend hid;
  hid.plug(g29_info());
  InputConfig cfg;
  cfg.force_feedback.max_torque_nm = 4.0f;
  InputDeviceManager m(&hid, cfg);
  (void)m.update({}, 0.0, 0.016f);
  hid.clear_written(kG29Path);
  m.send_aligning_torque(-2.0f);   // half force, counter-clockwise
  m.send_aligning_torque(-2.0f);   // unchanged: no traffic
  m.send_aligning_torque(100.0f);  // saturates clockwise
  const auto& w = hid.written(kG29Path);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], (Bytes{0x00, 0x11, 0x08, 0x40, 0x80, 0, 0, 0}));
  EXPECT_EQ(w[1], (Bytes{0x00, 0x11, 0x08, 0xff, 0x80, 0, 0, 0}));
}

TEST(DeviceManager, Unplug_mid_drive_falls_back_to_keyboard_with_a_notice_then_replug_reconnects) {
  FakeHidBackend hid;
  hid.plug(g29_info());
  DeviceManagerOptions opt;
  opt.rescan_interval_s = 1.0;
  opt.notice_duration_s = 5.0;
  InputDeviceManager m(&hid, InputConfig{}, opt);
  PolledDevices p;
  (void)m.update(p, 0.0, 0.016f);
  ASSERT_EQ(m.source(), InputSource::wheel);
  hid.push_report(kG29Path, g29_report(0xc000, 0x00));
  (void)m.update(p, 0.1, 0.016f);

  hid.unplug(kG29Path);          // mid-read: the next poll fails
  m.send_aligning_torque(1.0f);  // a write to the dead device must not crash either
  p.keys.left = true;
  const DriverInput fallback = m.update(p, 0.2, 0.1f);
  EXPECT_EQ(m.source(), InputSource::keyboard);
  EXPECT_EQ(m.wheel(), nullptr);
  EXPECT_LT(fallback.steer, 0.0f) << "the keyboard drives at once";
  EXPECT_EQ(fallback.throttle, 0.0f) << "no stale wheel throttle";
  EXPECT_EQ(m.notice(0.2), "Logitech G29 disconnected \xE2\x80\x94 using keyboard");
  EXPECT_TRUE(m.notice(5.3).empty()) << "the notice expires";

  // Still unplugged: scans find nothing and nothing breaks.
  for (double t = 0.3; t < 3.0; t += 0.1) (void)m.update(p, t, 0.1f);
  EXPECT_EQ(m.source(), InputSource::keyboard);

  hid.replug(kG29Path);
  hid.push_report(kG29Path, g29_report(0x8000, 0xff));
  (void)m.update(p, 3.5, 0.016f);  // a rescan is due by now (one per rescan_interval_s)
  (void)m.update(p, 3.52, 0.016f);
  EXPECT_EQ(m.source(), InputSource::wheel);
  EXPECT_EQ(m.notice(3.6), "Logitech G29 connected");
  EXPECT_EQ(hid.open_count(kG29Path), 2);
  EXPECT_EQ(m.notices().size(), 3u);
}

TEST(DeviceManager, Rescans_at_the_configured_interval_only) {
  FakeHidBackend hid;
  DeviceManagerOptions opt;
  opt.rescan_interval_s = 1.0;
  InputDeviceManager m(&hid, InputConfig{}, opt);
  for (int i = 0; i < 100; ++i) (void)m.update({}, i * 0.02, 0.02f);  // 2 s of frames
  EXPECT_EQ(hid.enumerate_count(), 2);
}

TEST(DeviceManager, Unplug_falls_back_to_a_gamepad_when_one_is_present) {
  FakeHidBackend hid;
  hid.plug(g29_info());
  InputDeviceManager m(&hid, InputConfig{});
  PolledDevices p;
  p.gamepad = GamepadState{};
  p.gamepad_name = "Xbox Controller";
  (void)m.update(p, 0.0, 0.016f);
  EXPECT_EQ(m.source(), InputSource::wheel) << "a wheel beats a gamepad";
  hid.unplug(kG29Path);
  p.gamepad->axes[GamepadState::kLeftX] = -1.0f;
  const DriverInput in = m.update(p, 0.1, 0.016f);
  EXPECT_EQ(m.source(), InputSource::gamepad);
  EXPECT_FLOAT_EQ(in.steer, -1.0f);
  EXPECT_EQ(m.notice(0.1), "Logitech G29 disconnected \xE2\x80\x94 using gamepad");
}

TEST(DeviceManager, Compatibility_mode_G29_is_switched_then_picked_up_natively) {
  FakeHidBackend hid;
  const HidDeviceInfo compat{"/dev/hidraw1", kVendorLogitech, kProductDrivingForceEx, 0x1350,
                             "Driving Force EX"};
  hid.plug(compat);
  InputDeviceManager m(&hid, InputConfig{});
  (void)m.update({}, 0.0, 0.016f);
  EXPECT_EQ(m.source(), InputSource::keyboard);
  const auto& w = hid.written("/dev/hidraw1");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], (Bytes{0x00, 0xf8, 0x0a, 0, 0, 0, 0, 0}));
  EXPECT_EQ(w[1], (Bytes{0x00, 0xf8, 0x09, 0x05, 0x01, 0x01, 0, 0}));
  EXPECT_TRUE(contains(m.notices(), "Logitech G29: switching to native mode"));
  // Still listed in compat mode at the next scan: not switched twice.
  (void)m.update({}, 1.0, 0.016f);
  EXPECT_EQ(hid.written("/dev/hidraw1").size(), 2u);
  // The wheel re-enumerates with its native id.
  hid.unplug("/dev/hidraw1");
  hid.plug(g29_info());
  (void)m.update({}, 2.0, 0.016f);
  EXPECT_EQ(m.source(), InputSource::wheel);
  EXPECT_EQ(m.device_name(), "Logitech G29");
}

TEST(DeviceManager, T300rs_set_up_and_force) {
  FakeHidBackend hid;
  hid.plug(t300_info());
  InputConfig cfg;
  cfg.force_feedback.max_torque_nm = 3.9f;
  InputDeviceManager m(&hid, cfg);
  (void)m.update({}, 0.0, 0.016f);
  ASSERT_EQ(m.source(), InputSource::wheel);
  const auto& w = hid.written(kT300Path);
  ASSERT_EQ(w.size(), 7u);
  EXPECT_EQ(w[0], bytes(t300rs_open()));
  EXPECT_EQ(w[2], bytes(t300rs_autocentre(0)[0]));
  EXPECT_EQ(w[3], bytes(t300rs_autocentre(0)[1]));
  EXPECT_EQ(w[4], bytes(t300rs_set_range(900)));
  EXPECT_EQ(w[5], bytes(t300rs_upload_constant(0)));
  EXPECT_EQ(w[6], bytes(t300rs_play_constant()));
  m.send_aligning_torque(-3.9f);
  ASSERT_EQ(hid.written(kT300Path).size(), 8u);
  EXPECT_EQ(hid.written(kT300Path).back(), bytes(t300rs_modify_constant(-16381)));
}

TEST(DeviceManager, Open_failure_is_reported_once_and_keyboard_keeps_working) {
  FakeHidBackend hid;
  hid.plug(g29_info());
  hid.fail_next_open(kG29Path, "/dev/hidraw3: Permission denied");
  InputDeviceManager m(&hid, InputConfig{});
  PolledDevices p;
  p.keys.brake = true;
  const DriverInput in = m.update(p, 0.0, 0.1f);
  EXPECT_EQ(m.source(), InputSource::keyboard);
  EXPECT_GT(in.brake, 0.0f);
  EXPECT_EQ(m.notice(0.0), "Logitech G29 found but cannot be opened: /dev/hidraw3: Permission denied");
  for (double t = 1.0; t < 5.0; t += 1.0) (void)m.update(p, t, 0.1f);
  EXPECT_EQ(m.notices().size(), 1u) << "not retried while still listed";
}

TEST(DeviceManager, Wheel_buttons_are_edges_and_keyboard_actions_still_work) {
  FakeHidBackend hid;
  hid.plug(g29_info());
  InputDeviceManager m(&hid, InputConfig{});
  PolledDevices p;
  (void)m.update(p, 0.0, 0.016f);
  hid.push_report(kG29Path, g29_report(0x8000, 0xff, 0x08, 0x01));  // button 4: right paddle
  EXPECT_TRUE(m.update(p, 0.016, 0.016f).gear_up);
  EXPECT_FALSE(m.update(p, 0.032, 0.016f).gear_up) << "held, not pressed again";
  p.keys.reset = true;
  EXPECT_TRUE(m.update(p, 0.048, 0.016f).reset);
}

TEST(DeviceManager, H_shifter_gear_select_appears_only_once_a_gear_was_engaged) {
  FakeHidBackend hid;
  hid.plug(g29_info());
  InputDeviceManager m(&hid, InputConfig{});
  (void)m.update({}, 0.0, 0.016f);
  EXPECT_EQ(m.update({}, 0.01, 0.016f).gear_select, kNoGearSelect);
  // Bit 16 of the report = button 12 = shifter gear 1; bit 22 = button 18 = reverse.
  hid.push_report(kG29Path, {0x08, 0x00, 0x01, 0, 0x00, 0x80, 0xff, 0xff, 0xff, 0, 0, 0});
  EXPECT_EQ(m.update({}, 0.02, 0.016f).gear_select, 1);
  hid.push_report(kG29Path, {0x08, 0x00, 0x40, 0, 0x00, 0x80, 0xff, 0xff, 0xff, 0, 0, 0});
  EXPECT_EQ(m.update({}, 0.03, 0.016f).gear_select, -1);
  hid.push_report(kG29Path, g29_report(0x8000, 0xff));
  EXPECT_EQ(m.update({}, 0.04, 0.016f).gear_select, 0);
}

TEST(HidapiBackend, Enumerates_without_hardware_and_refuses_a_bad_path) {
  // The real backend on a machine with no wheel: no crash, an empty (or wheel-only) list, a clear error.
  auto hid = make_hidapi_backend();
  for (const HidDeviceInfo& d : hid->enumerate())
    EXPECT_TRUE(d.vendor_id == kVendorLogitech || d.vendor_id == kVendorThrustmaster);
  HidDeviceInfo missing;
  missing.path = "/dev/hidraw-does-not-exist";
  const auto opened = hid->open(missing);
  EXPECT_FALSE(opened);
  EXPECT_EQ(*opened, nullptr);
  EXPECT_NE(opened.message().find("/dev/hidraw-does-not-exist: cannot open"), std::string::npos)
      << opened.message();
}
