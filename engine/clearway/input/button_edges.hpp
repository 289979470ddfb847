// Rising-edge detection for action buttons (gear up, reset, pause, camera), shared by every device.
#pragma once

#include <cstdint>

namespace cw::input {

// Remembers the previous frame's pressed state of up to 32 buttons. rising() returns the buttons that are
// down now and were up in the previous call.
class ButtonEdges {
 public:
  std::uint32_t rising(std::uint32_t pressed_now);
  void reset() { previous_ = 0; }

 private:
  std::uint32_t previous_ = 0;
};

}  // namespace cw::input
