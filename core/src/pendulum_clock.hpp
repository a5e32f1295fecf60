#pragma once
// The key-based swing's clock (internal): the angle of a pendulum released from rest at
// -amplitude, as a function of time. Everything that depends on the amplitude alone (the modulus
// k, the quarter period K(k), the rate sqrt(g/L)) is computed once, when the swing is planned; a
// swing samples its clock thousands of times (every frame, the physics solver's reference, the
// free hand's speed check), and K was recomputed at every one.

#include <algorithm>
#include <cmath>
#include <numbers>

namespace brachiate::detail {

class PendulumClock {
 public:
  PendulumClock() = default;
  PendulumClock(double length, double gravity, double amplitude) {
    const double half = 0.5 * std::min(std::abs(amplitude), 0.999 * std::numbers::pi);
    k_ = std::sin(half);
    K_ = std::comp_ellint_1(k_);
    w_ = std::sqrt(gravity / length);
#ifndef BRACHIATE_PENDULUM_NEWTON
    // The nome q = exp(-pi K' / K) of the Fourier series of am (DLMF 22.16.9), its terms
    // 2 q^n / (n (1 + q^2n)) down to 1e-18 (under a hundredth of the last bit of pi / 2). The
    // complementary modulus is cos(half), exact near k = 1 where sqrt(1 - k^2) is not.
    if (k_ >= 1e-12) {
      const double q = std::exp(-std::numbers::pi * std::comp_ellint_1(std::cos(half)) / K_);
      double qn = q;
      for (int n = 1; n <= kTerms && qn > 1e-18; ++n, qn *= q) {
        coef_[n - 1] = 2.0 * qn / (n * (1.0 + qn * qn));
        terms_ = n;
      }
      if (qn > 1e-18) terms_ = -1;  // too near a full turn for the series: Newton
    }
#endif
  }

  // The angle at time t in [0, half period] (clamped there): 2 asin(k sn(u, k)), with the
  // Jacobi amplitude am(u, k) from its Fourier series in u (a handful of terms for any swing a
  // gibbon makes: q is 0.03 at an amplitude of 90 degrees), or by Newton on F(phi, k) = u.
  double angle(double t) const {
    constexpr double kPi = std::numbers::pi;
    const double uu = std::clamp(t * w_ - K_, -K_, K_);  // elliptic argument, 0 at the bottom
    if (k_ < 1e-12) return 0.0;
    double phi;
    if (terms_ < 0) {
      phi = newton_am(uu);
    } else if (uu >= K_) {
      phi = kPi / 2;
    } else if (uu <= -K_) {
      phi = -kPi / 2;
    } else {
      // am = zeta + sum coef_n sin(2 n zeta), zeta = pi u / 2K, summed by Clenshaw's recurrence.
      const double zeta = uu * (kPi / 2) / K_;
      const double x = 2.0 * zeta, c2 = 2.0 * std::cos(x);
      double b1 = 0.0, b2 = 0.0;
      for (int n = terms_; n >= 1; --n) {
        const double b0 = coef_[n - 1] + c2 * b1 - b2;
        b2 = b1;
        b1 = b0;
      }
      phi = std::clamp(zeta + b1 * std::sin(x), -kPi / 2, kPi / 2);
    }
    return 2.0 * std::asin(std::clamp(k_ * std::sin(phi), -1.0, 1.0));
  }

 private:
  static constexpr int kTerms = 48;

  double newton_am(double uu) const {
    constexpr double kPi = std::numbers::pi;
    double phi = uu * (kPi / 2) / K_;
    for (int i = 0; i < 50; ++i) {
      const double f = std::ellint_1(k_, phi) - uu;
      const double sn = std::sin(phi);
      const double step = f * std::sqrt(1.0 - k_ * k_ * sn * sn);
      phi = std::clamp(phi - step, -kPi / 2, kPi / 2);
      if (std::abs(step) < 1e-15) break;
    }
    return phi;
  }

  double k_ = 0.0, K_ = std::numbers::pi / 2, w_ = 1.0;
#ifdef BRACHIATE_PENDULUM_NEWTON
  int terms_ = -1;
#else
  int terms_ = 0;
#endif
  double coef_[kTerms] = {};
};

}  // namespace brachiate::detail
