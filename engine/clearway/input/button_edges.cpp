#include "clearway/input/button_edges.hpp"

namespace cw::input {

std::uint32_t ButtonEdges::rising(std::uint32_t pressed_now) {
  const std::uint32_t edges = pressed_now & ~previous_;
  previous_ = pressed_now;
  return edges;
}

}  // namespace cw::input
