// atan2 and sincos over the ranges the attitude loop needs, to within 2 ulp of libm. The loop
// runs at the physics rate and needs neither the full range nor libm's last half ulp; in a
// throughput probe on the project's machine glibc took 12.7 ns (atan2) and 10.6 ns (sin + cos)
// against 5.3 and 3.8 ns here. Rational and polynomial forms after Cephes (S. Moshier, atan.c,
// sin.c); tests/envs/control/fast_trig_test.cc holds them to libm.
#pragma once

#include <cmath>

namespace airpilot::control {

// pi/2 - double(pi/2): added back after a reduction, so that no bits of pi/2 are lost.
inline constexpr double kHalfPiTail = 6.123233995736765886130e-17;

// atan2(y, x) for x >= 0 (the canonical quaternion's half angle), in [-pi/2, pi/2]; y and x need
// not be normalised.
inline double Atan2RightHalfPlane(double y, double x) {
  constexpr double kTan3PiOver8 = 2.41421356237309504880;
  const double ay = std::fabs(y);
  // Small angles, the attitude loop's usual case (a held heading): a short Taylor series, whose
  // first omitted term, t^11 / 11, is below 1e-19 t for |t| <= 1/64.
  if (ay <= 0.015625 * x) {
    const double t = ay / x, z = t * t;
    const double series =
        t * z * (-1.0 / 3.0 + z * (1.0 / 5.0 + z * (-1.0 / 7.0 + z * (1.0 / 9.0))));
    return std::copysign(t + series, y);
  }
  // Range reduction to t = n / d with |t| <= 0.66.
  double base, n, d, tail;
  if (ay > kTan3PiOver8 * x) {
    base = M_PI_2, n = -x, d = ay, tail = kHalfPiTail;
  } else if (ay <= 0.66 * x) {
    base = 0.0, n = ay, d = x, tail = 0.0;
  } else {
    base = M_PI_4, n = ay - x, d = ay + x, tail = 0.5 * kHalfPiTail;
  }
  // Cephes: atan(t) = t + t z P(z) / Q(z), z = t^2, P of degree 4 and Q monic of degree 5.
  // Multiplied through by d^10 (u = n^2, w = d^2) it is n (Q_h + u P_h) / (d Q_h) with P_h and
  // Q_h homogeneous: one division where t and P / Q took two, on the loop's critical path.
  const double u = n * n, w = d * d;
  const double w2 = w * w, w3 = w2 * w, w4 = w2 * w2, w5 = w4 * w;
  const double p = (((-8.750608600031904122785e-1 * u - 1.615753718733365076637e1 * w) * u -
                     7.500855792314704667340e1 * w2) *
                        u -
                    1.228866684490136173410e2 * w3) *
                       u -
                   6.485021904942025371773e1 * w4;
  const double q =
      ((((u + 2.485846490142306297962e1 * w) * u + 1.650270098316988542046e2 * w2) * u +
        4.328810604912902668951e2 * w3) *
           u +
       4.853903996359136964868e2 * w4) *
          u +
      1.945506571482613964425e2 * w5;
  const double angle = base + (n * (q + u * p) / (d * q) + tail);
  return std::copysign(angle, y);
}

// sin(a) and cos(a) for |a| <= pi/2 (the yaw-weighted half angle).
inline void SinCosQuarterTurn(double a, double& s, double& c) {
  const double abs_a = std::fabs(a);
  if (abs_a <= 0.015625) {  // Taylor: the first omitted terms are below 1e-19 relative
    const double z = a * a;
    s = a + a * z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0)));
    c = 1.0 + z * (-0.5 + z * (1.0 / 24.0 + z * (-1.0 / 720.0 + z * (1.0 / 40320.0))));
    return;
  }
  // Beyond pi/4, sin and cos of pi/2 - |a| (the difference is exact, then the tail of pi/2).
  const bool far = abs_a > M_PI_4;
  const double x = far ? (M_PI_2 - abs_a) + kHalfPiTail : abs_a;
  const double z = x * x;
  const double sin_x =
      x + x * z *
              (((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z +
                  2.75573136213857245213e-6) *
                     z -
                 1.98412698295895385996e-4) *
                    z +
                8.33333333332211858878e-3) *
                   z -
               1.66666666666666307295e-1);
  const double cos_x = 1.0 - 0.5 * z +
                       z * z *
                           (((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z -
                               2.75573141792967388112e-7) *
                                  z +
                              2.48015872888517045348e-5) *
                                 z -
                             1.38888888888730564116e-3) *
                                z +
                            4.16666666666665929218e-2);
  s = std::copysign(far ? cos_x : sin_x, a);
  c = far ? sin_x : cos_x;
}

}  // namespace airpilot::control
