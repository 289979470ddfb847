// Image-space error between a frame and its reference (DESIGN.md §5), as pure functions over RGBA8 images
// (width × height, 4 bytes a pixel, any row order as long as both images share it), so that each metric
// can be checked on synthetic pairs with a known answer.
//
//   count_pixel_differences  pixels whose colour differs by more than `tolerance` (of 255) in any of
//                            R, G and B: what a driver could notice. The pixel_error is this over the
//                            pixel count.
//   mean_abs_colour_error    the mean over pixels and over R, G, B of |a − b|, in 8-bit levels (0–255).
//   ssim                     the mean structural similarity of two luminance images (Wang, Bovik,
//                            Sheikh & Simoncelli, "Image quality assessment: from error visibility to
//                            structural similarity", IEEE TIP 13(4), 2004): an 11×11 circular-symmetric
//                            Gaussian window with σ = 1.5 px, normalised to sum 1; K1 = 0.01, K2 = 0.03,
//                            dynamic range L = 255; the index map is taken only where the window lies
//                            wholly inside the image (the paper's ssim_index.m, "valid" filtering), and
//                            its mean is returned. 1 for identical images.
//   luminance                Y = 0.299 R + 0.587 G + 0.114 B (ITU-R BT.601, as the paper's rgb2gray), in
//                            8-bit levels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace cw::visibility {

inline constexpr int kSsimWindow = 11;       // px, the Gaussian window's side
inline constexpr double kSsimSigma = 1.5;    // px
inline constexpr double kSsimK1 = 0.01;      // C1 = (K1 L)²
inline constexpr double kSsimK2 = 0.03;      // C2 = (K2 L)²
inline constexpr double kSsimRange = 255.0;  // L, the dynamic range of 8-bit levels

// Pixels of `a` and `b` (same size, RGBA8) whose colour differs by more than `tolerance` levels in any
// colour channel. Alpha is ignored.
std::size_t count_pixel_differences(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b,
                                    int tolerance);

// The mean absolute difference over every pixel's R, G and B, in levels (0–255). 0 for empty images.
double mean_abs_colour_error(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b);

// BT.601 luminance of an RGBA8 image into `out` (one float a pixel, in levels).
void luminance(std::span<const std::uint8_t> rgba, std::vector<float>& out);

// Working memory of ssim() and ssim_rgba(): pass the same one every frame and they allocate nothing
// once it has grown to the image size.
struct SsimScratch {
  std::vector<float> x, y;    // luminance of the two images (ssim_rgba)
  std::vector<double> rows;   // the horizontal pass's last 11 rows
};

// Mean SSIM of two width × height luminance images (levels). Images smaller than the window in either
// direction have no valid window: the result is then NaN.
double ssim(std::span<const float> x, std::span<const float> y, int width, int height, SsimScratch& scratch);
double ssim(std::span<const float> x, std::span<const float> y, int width, int height);

// Mean SSIM on the luminance of two RGBA8 images. Bit-identical images give exactly 1 without filtering.
double ssim_rgba(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b, int width, int height,
                 SsimScratch& scratch);
double ssim_rgba(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b, int width, int height);

}  // namespace cw::visibility
