// hidapi (hidraw) implementation of the HID backend. Not exercised by unit tests: it needs real devices.
#include <hidapi.h>

#include <cwchar>

#include "clearway/input/hid_backend.hpp"
#include "clearway/input/wheel_model.hpp"

namespace cw::input {

namespace {

std::string narrow(const wchar_t* w) {
  if (w == nullptr) return {};
  std::string out;
  for (; *w != L'\0'; ++w) out.push_back(*w < 0x80 ? static_cast<char>(*w) : '?');
  return out;
}

class HidapiDevice final : public HidDevice {
 public:
  explicit HidapiDevice(hid_device* dev) : dev_(dev) {}
  ~HidapiDevice() override { hid_close(dev_); }
  HidapiDevice(const HidapiDevice&) = delete;
  HidapiDevice& operator=(const HidapiDevice&) = delete;

  int read(std::span<std::uint8_t> buffer, int timeout_ms) override {
    return hid_read_timeout(dev_, buffer.data(), buffer.size(), timeout_ms);
  }
  int write(std::span<const std::uint8_t> data) override { return hid_write(dev_, data.data(), data.size()); }
  std::string error() const override { return narrow(hid_error(dev_)); }

 private:
  hid_device* dev_;
};

class HidapiBackend final : public HidBackend {
 public:
  HidapiBackend() : ok_(hid_init() == 0) {}
  ~HidapiBackend() override {
    if (ok_) hid_exit();
  }
  HidapiBackend(const HidapiBackend&) = delete;
  HidapiBackend& operator=(const HidapiBackend&) = delete;

  std::vector<HidDeviceInfo> enumerate() override {
    std::vector<HidDeviceInfo> out;
    if (!ok_) return out;
    for (std::uint16_t vendor : {kVendorLogitech, kVendorThrustmaster}) {
      hid_device_info* list = hid_enumerate(vendor, 0);
      for (hid_device_info* d = list; d != nullptr; d = d->next) {
        HidDeviceInfo info;
        info.path = d->path != nullptr ? d->path : "";
        info.vendor_id = d->vendor_id;
        info.product_id = d->product_id;
        info.release_number = d->release_number;
        info.product = narrow(d->product_string);
        out.push_back(std::move(info));
      }
      hid_free_enumeration(list);
    }
    return out;
  }

  Result<std::unique_ptr<HidDevice>> open(const HidDeviceInfo& info) override {
    hid_device* dev = ok_ ? hid_open_path(info.path.c_str()) : nullptr;
    if (dev == nullptr) {
      std::string error = info.path;
      error.append(": cannot open (");
      error.append(ok_ ? narrow(hid_error(nullptr)) : "hid_init failed");
      error.append("); check read/write permission on the hidraw node");
      return Status(Errc::unavailable, std::move(error));
    }
    return std::make_unique<HidapiDevice>(dev);
  }

 private:
  bool ok_;
};

}  // namespace

std::unique_ptr<HidBackend> make_hidapi_backend() {
  return std::make_unique<HidapiBackend>();
}

}  // namespace cw::input
