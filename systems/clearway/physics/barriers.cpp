#include "clearway/physics/barriers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cw::physics {

Aabb bounds_of(const Obb& b) {
  glm::dvec3 e(0.0);
  for (int k = 0; k < 3; ++k) e += b.half[k] * glm::abs(b.axes[k]);
  return {b.centre - e, b.centre + e};
}

BarrierSet::BarrierSet(std::vector<Barrier> barriers, double cell_size) : barriers_(std::move(barriers)) {
  if (!(cell_size > 0) || !std::isfinite(cell_size))
    throw std::invalid_argument("physics: BarrierSet needs a positive cell size");
  inv_cell_ = 1.0 / cell_size;
  bounds_.reserve(barriers_.size());
  cells_.reserve(barriers_.size());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> entries;
  for (std::size_t i = 0; i < barriers_.size(); ++i) {
    const Aabb a = bounds_of(barriers_[i].box);
    bounds_.push_back(a);
    const CellRange c{cell_of(a.lo.x), cell_of(a.lo.z), cell_of(a.hi.x), cell_of(a.hi.z)};
    cells_.push_back(c);
    for (std::int32_t x = c.x0; x <= c.x1; ++x)
      for (std::int32_t z = c.z0; z <= c.z1; ++z)
        entries.emplace_back(key(x, z), static_cast<std::uint32_t>(i));
  }
  std::sort(entries.begin(), entries.end());
  items_.reserve(entries.size());
  for (std::size_t j = 0; j < entries.size(); ++j) {
    if (j == 0 || entries[j].first != entries[j - 1].first) {
      keys_.push_back(entries[j].first);
      start_.push_back(static_cast<std::uint32_t>(j));
    }
    items_.push_back(entries[j].second);
  }
  start_.push_back(static_cast<std::uint32_t>(items_.size()));
}

std::int32_t BarrierSet::cell_of(double v) const {
  const double c = std::floor(v * inv_cell_);
  if (std::isnan(c)) return 0;
  // Clamped so that a stray coordinate cannot overflow; cells this far out are never occupied.
  return static_cast<std::int32_t>(std::clamp(c, -1.0e9, 1.0e9));
}

std::size_t BarrierSet::find(std::int32_t x, std::int32_t z) const {
  const std::uint64_t k = key(x, z);
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
  return it != keys_.end() && *it == k ? static_cast<std::size_t>(it - keys_.begin()) : keys_.size();
}

void BarrierSet::query(const glm::dvec3& centre, double radius, std::vector<std::uint32_t>& out) const {
  out.clear();
  for_each_near(centre, radius, [&](std::uint32_t i) { out.push_back(i); });
}

}  // namespace cw::physics
