// The HID layer between the wheels and the operating system: enumerate, open, read with a timeout, write.
//
// Two implementations: hidapi (make_hidapi_backend, Linux hidraw) for the game, and FakeHidBackend
// (fake_hid.hpp) that replays recorded reports for tests. A device that is unplugged fails its reads and
// writes (-1); a replugged one is a new device to open.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "clearway/platform/status.hpp"

namespace cw::input {

struct HidDeviceInfo {
  std::string path;  // OS path (/dev/hidrawN), unique while plugged
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::uint16_t release_number = 0;  // bcdDevice: tells the classic Logitech wheels apart in compat mode
  std::string product;               // the USB product string, may be empty
};

class HidDevice {
 public:
  virtual ~HidDevice() = default;
  // One input report into `buffer`: returns its length, 0 when none arrived within timeout_ms (0 = do not
  // wait), -1 on error (device gone). Numbered reports start with their id; unnumbered ones do not.
  virtual int read(std::span<std::uint8_t> buffer, int timeout_ms) = 0;
  // One output report; data[0] is the report id (0x00 for unnumbered reports). Returns bytes written or -1.
  virtual int write(std::span<const std::uint8_t> data) = 0;
  virtual std::string error() const = 0;  // why the last call failed
};

class HidBackend {
 public:
  virtual ~HidBackend() = default;
  // Devices of the wheel vendors (Logitech, Thrustmaster) that are plugged in now.
  virtual std::vector<HidDeviceInfo> enumerate() = 0;
  // Errc::unavailable, with a message naming the path, when the device cannot be opened (permissions: see
  // the udev note in hidapi).
  virtual Result<std::unique_ptr<HidDevice>> open(const HidDeviceInfo& info) = 0;
};

// hidapi over Linux hidraw. Opening a wheel needs read/write access to its /dev/hidraw node (a udev rule
// such as: KERNEL=="hidraw*", ATTRS{idVendor}=="046d", MODE="0666").
std::unique_ptr<HidBackend> make_hidapi_backend();

}  // namespace cw::input
