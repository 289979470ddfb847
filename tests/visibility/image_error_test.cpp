// Positive controls of the image metrics (systems/clearway/visibility/image_error.hpp, DESIGN.md §5): synthetic
// image pairs whose answer is known by construction or worked out by hand from the definitions, so a
// metric that miscounts, ignores a channel, uses the wrong window or constants, or always reports
// "no error", fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "clearway/visibility/image_error.hpp"

using namespace cw::visibility;

namespace {

std::vector<std::uint8_t> random_image(int w, int h, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(20, 235);  // room to add and subtract 20 without clipping
  std::vector<std::uint8_t> img(static_cast<std::size_t>(w * h * 4));
  for (std::size_t i = 0; i < img.size(); ++i) img[i] = static_cast<std::uint8_t>(i % 4 == 3 ? 255 : level(rng));
  return img;
}

// The SSIM constants from the paper: C1 = (0.01·255)², C2 = (0.03·255)².
constexpr double kC1 = 6.5025, kC2 = 58.5225;

}  // namespace

TEST(PixelError, counts_exactly_the_pixels_changed_beyond_the_tolerance) {
  constexpr int kW = 64, kH = 48;
  const std::vector<std::uint8_t> ref = random_image(kW, kH, 1);
  std::vector<std::uint8_t> frame = ref;
  std::mt19937 rng(2);
  std::vector<int> order(kW * kH);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  // 137 pixels change by 9 levels in one channel (R, G or B in turn): each counts. 200 others change by
  // exactly 8 in every channel, and 50 only in alpha: none of them counts.
  for (int k = 0; k < 137; ++k) frame[static_cast<std::size_t>(order[k]) * 4 + k % 3] += 9;
  for (int k = 137; k < 337; ++k)
    for (int c = 0; c < 3; ++c) frame[static_cast<std::size_t>(order[k]) * 4 + c] -= 8;
  for (int k = 337; k < 387; ++k) frame[static_cast<std::size_t>(order[k]) * 4 + 3] = 0;
  EXPECT_EQ(count_pixel_differences(frame, ref, 8), 137u);
  EXPECT_EQ(count_pixel_differences(ref, frame, 8), 137u) << "symmetric";
  EXPECT_EQ(count_pixel_differences(frame, ref, 7), 337u) << "a tolerance of 7 also counts the 8s";
  EXPECT_EQ(count_pixel_differences(ref, ref, 0), 0u);
}

TEST(MeanAbsColourError, is_the_mean_over_pixels_and_colour_channels) {
  constexpr int kW = 10, kH = 10;
  const std::vector<std::uint8_t> ref = random_image(kW, kH, 3);
  std::vector<std::uint8_t> frame = ref;
  frame[0] += 20;        // pixel 0, R: 20 levels
  frame[4 * 7 + 2] -= 9;  // pixel 7, B: 9 levels
  frame[4 * 9 + 3] = 0;   // alpha does not count
  // (20 + 9) / (100 pixels × 3 channels)
  EXPECT_DOUBLE_EQ(mean_abs_colour_error(frame, ref), 29.0 / 300.0);
  EXPECT_DOUBLE_EQ(mean_abs_colour_error(ref, ref), 0.0);
}

TEST(Luminance, uses_the_bt601_weights) {
  const std::vector<std::uint8_t> px = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 10, 20, 30, 0};
  std::vector<float> y;
  luminance(px, y);
  ASSERT_EQ(y.size(), 4u);
  EXPECT_NEAR(y[0], 0.299 * 255, 1e-4);
  EXPECT_NEAR(y[1], 0.587 * 255, 1e-4);
  EXPECT_NEAR(y[2], 0.114 * 255, 1e-4);
  EXPECT_NEAR(y[3], 0.299 * 10 + 0.587 * 20 + 0.114 * 30, 1e-4);
}

TEST(Ssim, is_one_for_identical_images_through_the_filter_too) {
  constexpr int kW = 40, kH = 30;
  const std::vector<std::uint8_t> img = random_image(kW, kH, 4);
  EXPECT_EQ(ssim_rgba(img, img, kW, kH), 1.0);
  std::vector<float> y;
  luminance(img, y);
  EXPECT_DOUBLE_EQ(ssim(y, y, kW, kH), 1.0) << "the filtered path, not only the shortcut";
}

TEST(Ssim, of_two_flat_images_is_the_luminance_term_alone) {
  // σx = σy = σxy = 0, so SSIM = (2ab + C1) / (a² + b² + C1) in every window.
  constexpr int kW = 23, kH = 17;
  const std::vector<float> x(kW * kH, 100.0f), y(kW * kH, 110.0f);
  EXPECT_NEAR(ssim(x, y, kW, kH), (2 * 100.0 * 110.0 + kC1) / (100.0 * 100.0 + 110.0 * 110.0 + kC1), 1e-12);
  // 22006.5025 / 22106.5025, worked out by hand:
  EXPECT_NEAR(ssim(x, y, kW, kH), 0.995476, 1e-6);
}

TEST(Ssim, of_a_halved_contrast_matches_the_hand_computed_index) {
  // One 11×11 window. x = 100 + 50·sign(u) and y = 100 + 25·sign(u), u the column from the centre:
  // the pattern is odd about the centre column, so both weighted means are exactly 100 and the
  // luminance term is 1. Only the centre column (1-D weight g0) has sign 0, so with the window summing
  // to 1: σx² = 2500 (1 − g0), σy² = 625 (1 − g0), σxy = 1250 (1 − g0), and
  // SSIM = (2 σxy + C2) / (σx² + σy² + C2).
  constexpr int kN = 11;
  std::vector<float> x(kN * kN), y(kN * kN);
  for (int v = 0; v < kN; ++v) {
    for (int u = 0; u < kN; ++u) {
      const int s = (u > 5) - (u < 5);
      x[static_cast<std::size_t>(v * kN + u)] = static_cast<float>(100 + 50 * s);
      y[static_cast<std::size_t>(v * kN + u)] = static_cast<float>(100 + 25 * s);
    }
  }
  double sum = 0.0;
  for (int k = -5; k <= 5; ++k) sum += std::exp(-k * k / (2.0 * 1.5 * 1.5));
  const double g0 = 1.0 / sum;  // = 0.266012..., the Gaussian's centre weight
  EXPECT_NEAR(g0, 0.266012, 1e-6);
  const double expected = (2 * 1250 * (1 - g0) + kC2) / ((2500 + 625) * (1 - g0) + kC2);
  EXPECT_NEAR(ssim(x, y, kN, kN), expected, 1e-9);
  EXPECT_NEAR(expected, 0.804976, 1e-6);  // 1893.4932 / 2352.2359, by hand
}

TEST(Ssim, falls_with_the_size_of_a_change_and_needs_a_whole_window) {
  constexpr int kW = 64, kH = 48;
  const std::vector<std::uint8_t> ref = random_image(kW, kH, 5);
  double last = 1.0;
  for (int n : {1, 10, 100}) {  // n pixels made black
    std::vector<std::uint8_t> frame = ref;
    for (int k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) frame[static_cast<std::size_t>(k * 29 % (kW * kH)) * 4 + c] = 0;
    const double s = ssim_rgba(frame, ref, kW, kH);
    EXPECT_LT(s, last) << n << " pixels changed";
    last = s;
  }
  const std::vector<float> small(10 * 40, 1.0f);
  EXPECT_TRUE(std::isnan(ssim(small, small, 10, 40))) << "10 px is narrower than the 11 px window";
}
