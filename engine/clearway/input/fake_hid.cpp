#include "clearway/input/fake_hid.hpp"

#include <algorithm>
#include <stdexcept>

namespace cw::input {

namespace {

class FakeHidDevice final : public HidDevice {
 public:
  FakeHidDevice(std::shared_ptr<FakeHidBackend::Device> device, int generation)
      : device_(std::move(device)), generation_(generation) {}

  int read(std::span<std::uint8_t> buffer, int /*timeout_ms*/) override {
    if (!alive()) return fail("device disconnected");
    if (device_->reports.empty()) return 0;
    const auto report = std::move(device_->reports.front());
    device_->reports.pop_front();
    const std::size_t n = std::min(report.size(), buffer.size());
    std::copy_n(report.begin(), n, buffer.begin());
    return static_cast<int>(n);
  }

  int write(std::span<const std::uint8_t> data) override {
    if (!alive()) return fail("device disconnected");
    device_->written.emplace_back(data.begin(), data.end());
    return static_cast<int>(data.size());
  }

  std::string error() const override { return error_; }

 private:
  bool alive() const { return device_->plugged && device_->generation == generation_; }
  int fail(const char* why) {
    error_ = why;
    return -1;
  }

  std::shared_ptr<FakeHidBackend::Device> device_;
  int generation_;
  std::string error_;
};

}  // namespace

FakeHidBackend::Device* FakeHidBackend::find(const std::string& path) {
  for (auto& d : devices_)
    if (d->info.path == path) return d.get();
  return nullptr;
}

const FakeHidBackend::Device* FakeHidBackend::find(const std::string& path) const {
  for (const auto& d : devices_)
    if (d->info.path == path) return d.get();
  return nullptr;
}

void FakeHidBackend::plug(const HidDeviceInfo& info) {
  if (Device* d = find(info.path)) {
    d->info = info;
    replug(info.path);
    return;
  }
  auto d = std::make_shared<Device>();
  d->info = info;
  devices_.push_back(std::move(d));
}

void FakeHidBackend::unplug(const std::string& path) {
  if (Device* d = find(path)) {
    d->plugged = false;
    d->reports.clear();
  }
}

void FakeHidBackend::replug(const std::string& path) {
  if (Device* d = find(path)) {
    d->plugged = true;
    ++d->generation;
  }
}

void FakeHidBackend::push_report(const std::string& path, Bytes report) {
  Device* d = find(path);
  if (d == nullptr) throw std::invalid_argument("FakeHidBackend::push_report: no device " + path);
  d->reports.push_back(std::move(report));
}

const std::vector<FakeHidBackend::Bytes>& FakeHidBackend::written(const std::string& path) const {
  const Device* d = find(path);
  if (d == nullptr) throw std::invalid_argument("FakeHidBackend::written: no device " + path);
  return d->written;
}

void FakeHidBackend::clear_written(const std::string& path) {
  if (Device* d = find(path)) d->written.clear();
}

void FakeHidBackend::fail_next_open(const std::string& path, std::string message) {
  if (Device* d = find(path)) d->open_error = std::move(message);
}

int FakeHidBackend::open_count(const std::string& path) const {
  const Device* d = find(path);
  return d == nullptr ? 0 : d->opens;
}

std::vector<HidDeviceInfo> FakeHidBackend::enumerate() {
  ++enumerate_count_;
  std::vector<HidDeviceInfo> out;
  for (const auto& d : devices_)
    if (d->plugged) out.push_back(d->info);
  return out;
}

Result<std::unique_ptr<HidDevice>> FakeHidBackend::open(const HidDeviceInfo& info) {
  for (auto& d : devices_) {
    if (d->info.path != info.path) continue;
    if (!d->plugged) break;
    if (!d->open_error.empty()) {
      Status failure(Errc::unavailable, std::move(d->open_error));
      d->open_error.clear();
      return failure;
    }
    ++d->opens;
    return std::make_unique<FakeHidDevice>(d, d->generation);
  }
  return Status(Errc::unavailable, info.path + ": no such device");
}

}  // namespace cw::input
