#include "clearway/visibility/image_error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "clearway/platform/assert.hpp"

namespace cw::visibility {

std::size_t count_pixel_differences(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b,
                                    int tolerance) {
  CW_ASSERT(a.size() == b.size(), "images of different sizes");
  const std::size_t n = std::min(a.size(), b.size()) / 4;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = &a[i * 4];
    const std::uint8_t* q = &b[i * 4];
    const int d = std::max({std::abs(p[0] - q[0]), std::abs(p[1] - q[1]), std::abs(p[2] - q[2])});
    count += d > tolerance;
  }
  return count;
}

double mean_abs_colour_error(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  CW_ASSERT(a.size() == b.size(), "images of different sizes");
  const std::size_t n = std::min(a.size(), b.size()) / 4;
  if (n == 0) return 0.0;
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = &a[i * 4];
    const std::uint8_t* q = &b[i * 4];
    sum += static_cast<std::uint64_t>(std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]));
  }
  return static_cast<double>(sum) / (3.0 * static_cast<double>(n));
}

void luminance(std::span<const std::uint8_t> rgba, std::vector<float>& out) {
  const std::size_t n = rgba.size() / 4;
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = &rgba[i * 4];
    out[i] = 0.299f * static_cast<float>(p[0]) + 0.587f * static_cast<float>(p[1]) +
             0.114f * static_cast<float>(p[2]);
  }
}

namespace {

// The 1-D factor of the 11×11 Gaussian window: the 2-D window exp(−(u² + v²)/2σ²) normalised to sum 1
// is the outer product of this normalised 1-D kernel with itself, so the filter is separable.
std::array<double, kSsimWindow> gaussian_kernel() {
  std::array<double, kSsimWindow> g{};
  double sum = 0.0;
  const int r = kSsimWindow / 2;
  for (int k = -r; k <= r; ++k) {
    g[static_cast<std::size_t>(k + r)] = std::exp(-(k * k) / (2.0 * kSsimSigma * kSsimSigma));
    sum += g[static_cast<std::size_t>(k + r)];
  }
  for (double& v : g) v /= sum;
  return g;
}

}  // namespace

double ssim(std::span<const float> x, std::span<const float> y, int width, int height, SsimScratch& scratch) {
  CW_ASSERT(x.size() == y.size(), "images of different sizes");
  if (width < kSsimWindow || height < kSsimWindow || width <= 0 || height <= 0 ||
      x.size() < static_cast<std::size_t>(width) * static_cast<std::size_t>(height) || y.size() < x.size())
    return std::numeric_limits<double>::quiet_NaN();
  static const std::array<double, kSsimWindow> g = gaussian_kernel();
  const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  const std::size_t ow = w - kSsimWindow + 1, oh = h - kSsimWindow + 1;  // the valid region
  // The horizontal pass gives, for a row, the windowed sums of x, y, x², y² and xy at each valid column;
  // the vertical pass of output row r reads rows r .. r + 10. Only those 11 rows are kept, in a ring
  // (row i in slot i mod 11): 5 · 11 · ow doubles instead of 5 · h · ow.
  constexpr int kMaps = 5;
  constexpr auto kRing = static_cast<std::size_t>(kSsimWindow);
  scratch.rows.resize(kMaps * kRing * ow);
  double* const rows = scratch.rows.data();
  const double c1 = (kSsimK1 * kSsimRange) * (kSsimK1 * kSsimRange);
  const double c2 = (kSsimK2 * kSsimRange) * (kSsimK2 * kSsimRange);
  double total = 0.0;
  for (std::size_t i = 0; i < h; ++i) {
    const float* xr = &x[i * w];
    const float* yr = &y[i * w];
    double* out = &rows[(i % kRing) * ow * kMaps];
    for (std::size_t c = 0; c < ow; ++c) {
      double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
      for (int k = 0; k < kSsimWindow; ++k) {
        const double gk = g[static_cast<std::size_t>(k)];
        const double a = xr[c + static_cast<std::size_t>(k)], b = yr[c + static_cast<std::size_t>(k)];
        sx += gk * a;
        sy += gk * b;
        sxx += gk * a * a;
        syy += gk * b * b;
        sxy += gk * a * b;
      }
      double* o = &out[c * kMaps];
      o[0] = sx;
      o[1] = sy;
      o[2] = sxx;
      o[3] = syy;
      o[4] = sxy;
    }
    if (i + 1 < kRing) continue;
    // Vertical pass of output row r = i − 10 and the index:
    // SSIM = (2 μx μy + C1)(2 σxy + C2) / ((μx² + μy² + C1)(σx² + σy² + C2)).
    const std::size_t r = i + 1 - kRing;
    for (std::size_t c = 0; c < ow; ++c) {
      double m[kMaps] = {0, 0, 0, 0, 0};
      for (int k = 0; k < kSsimWindow; ++k) {
        const double gk = g[static_cast<std::size_t>(k)];
        const double* v = &rows[(((r + static_cast<std::size_t>(k)) % kRing) * ow + c) * kMaps];
        for (int j = 0; j < kMaps; ++j) m[j] += gk * v[j];
      }
      const double mx = m[0], my = m[1];
      const double vx = m[2] - mx * mx, vy = m[3] - my * my, cxy = m[4] - mx * my;
      total += ((2.0 * mx * my + c1) * (2.0 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
    }
  }
  return total / static_cast<double>(ow * oh);
}

double ssim(std::span<const float> x, std::span<const float> y, int width, int height) {
  SsimScratch scratch;
  return ssim(x, y, width, height, scratch);
}

double ssim_rgba(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b, int width, int height,
                 SsimScratch& scratch) {
  CW_ASSERT(a.size() == b.size(), "images of different sizes");
  if (a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size()) == 0 && width >= kSsimWindow &&
      height >= kSsimWindow)
    return 1.0;  // identical: every window's index is exactly 1
  luminance(a, scratch.x);
  luminance(b, scratch.y);
  return ssim(scratch.x, scratch.y, width, height, scratch);
}

double ssim_rgba(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b, int width, int height) {
  SsimScratch scratch;
  return ssim_rgba(a, b, width, height, scratch);
}

}  // namespace cw::visibility
