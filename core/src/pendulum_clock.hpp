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
  PendulumClock(double length, double gravity, double amplitude)
      : k_(std::sin(0.5 * std::min(std::abs(amplitude), 0.999 * std::numbers::pi))),
        K_(std::comp_ellint_1(k_)),
        w_(std::sqrt(gravity / length)) {}

  // The angle at time t in [0, half period] (clamped there): Jacobi amplitude phi = am(u, k) by
  // Newton on F(phi, k) = u, the angle 2 asin(k sn).
  double angle(double t) const {
    constexpr double kPi = std::numbers::pi;
    const double uu = std::clamp(t * w_ - K_, -K_, K_);  // elliptic argument, 0 at the bottom
    if (k_ < 1e-12) return 0.0;
    double phi = uu * (kPi / 2) / K_;
    for (int i = 0; i < 50; ++i) {
      const double f = std::ellint_1(k_, phi) - uu;
      const double sn = std::sin(phi);
      const double step = f * std::sqrt(1.0 - k_ * k_ * sn * sn);
      phi = std::clamp(phi - step, -kPi / 2, kPi / 2);
      if (std::abs(step) < 1e-15) break;
    }
    return 2.0 * std::asin(std::clamp(k_ * std::sin(phi), -1.0, 1.0));
  }

 private:
  double k_ = 0.0, K_ = std::numbers::pi / 2, w_ = 1.0;
};

}  // namespace brachiate::detail
