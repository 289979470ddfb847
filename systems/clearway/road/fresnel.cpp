#include "clearway/road/fresnel.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace cw::road {

Fresnel fresnel(double x) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  constexpr double kFpMin = std::numeric_limits<double>::min() / std::numeric_limits<double>::epsilon();
  constexpr int kMaxIter = 200;
  constexpr double kSeriesLimit = 1.5;  // NR §6.8: the series loses no digits below this
  const double ax = std::abs(x);
  Fresnel r;
  if (ax < std::sqrt(kFpMin)) {
    r.c = ax;
    r.s = 0.0;
  } else if (ax <= kSeriesLimit) {
    // A&S 7.3.11/7.3.13: C = Σ (−1)ⁿ (π/2)²ⁿ x⁴ⁿ⁺¹ / ((2n)! (4n+1)), S = Σ (−1)ⁿ (π/2)²ⁿ⁺¹ x⁴ⁿ⁺³ / ((2n+1)!
    // (4n+3)). One running term (π x²/2)ᵏ x / k! feeds C on even k and S on odd k.
    const double fact = 0.5 * std::numbers::pi * ax * ax;
    double sum_c = ax, sum_s = 0.0, term = ax;
    double sign_c = 1.0, sign_s = 1.0;
    for (int k = 1; k < kMaxIter; ++k) {
      term *= fact / k;
      const double contrib = term / (2 * k + 1);
      if (k % 2 == 1) {
        sum_s += sign_s * contrib;
        sign_s = -sign_s;
      } else {
        sign_c = -sign_c;
        sum_c += sign_c * contrib;
      }
      if (term < kEps * std::max(std::abs(sum_c), std::abs(sum_s)) * 1e-2) break;
    }
    r.c = sum_c;
    r.s = sum_s;
  } else {
    // Continued fraction for erfc, Lentz's method (NR §5.2, §6.8).
    const double pix2 = std::numbers::pi * ax * ax;
    std::complex<double> b(1.0, -pix2);
    std::complex<double> cc(1.0 / kFpMin, 0.0);
    std::complex<double> d = 1.0 / b;
    std::complex<double> h = d;
    int n = -1;
    for (int k = 2; k < kMaxIter; ++k) {
      n += 2;
      const double a = -static_cast<double>(n) * (n + 1);
      b += 4.0;
      d = 1.0 / (a * d + b);
      cc = b + a / cc;
      const std::complex<double> del = cc * d;
      h *= del;
      if (std::abs(del.real() - 1.0) + std::abs(del.imag()) < kEps) break;
    }
    h *= std::complex<double>(ax, -ax);
    const std::complex<double> cs =
        std::complex<double>(0.5, 0.5) *
        (1.0 - std::complex<double>(std::cos(0.5 * pix2), std::sin(0.5 * pix2)) * h);
    r.c = cs.real();
    r.s = cs.imag();
  }
  if (x < 0) {
    r.c = -r.c;
    r.s = -r.s;
  }
  return r;
}

}  // namespace cw::road
