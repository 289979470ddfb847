// A HID backend for tests: devices that replay recorded input reports and record what is written to them,
// and that can be unplugged and plugged back in.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "clearway/input/hid_backend.hpp"

namespace cw::input {

class FakeHidBackend final : public HidBackend {
 public:
  using Bytes = std::vector<std::uint8_t>;

  // Adds a plugged-in device. Reports queued with push_report are returned by read() in order; once the
  // queue is empty, read() returns 0 (no new report) until more are pushed.
  void plug(const HidDeviceInfo& info);
  void unplug(const std::string& path);  // open handles fail from now on; enumerate() no longer lists it
  void replug(const std::string& path);  // listed again; old handles stay dead, a new open() works
  void push_report(const std::string& path, Bytes report);
  // Every report written to the device, across all its handles, in order.
  const std::vector<Bytes>& written(const std::string& path) const;
  void clear_written(const std::string& path);
  void fail_next_open(const std::string& path, std::string message);  // e.g. permission denied
  int open_count(const std::string& path) const;
  int enumerate_count() const { return enumerate_count_; }

  std::vector<HidDeviceInfo> enumerate() override;
  Result<std::unique_ptr<HidDevice>> open(const HidDeviceInfo& info) override;

  struct Device {
    HidDeviceInfo info;
    bool plugged = true;
    int generation = 0;  // bumped on every replug; a handle of an older generation is dead
    int opens = 0;
    std::string open_error;
    std::deque<Bytes> reports;
    std::vector<Bytes> written;
  };

 private:
  Device* find(const std::string& path);
  const Device* find(const std::string& path) const;
  std::vector<std::shared_ptr<Device>> devices_;
  int enumerate_count_ = 0;
};

}  // namespace cw::input
