#pragma once
// Branch-free double-precision sine and cosine for the sea kernels, written so that GCC can
// vectorise a loop around it (no calls, no tables, integer work only on the bit pattern).
//
// Reduction: q = round(x * 2/pi) with the 1.5*2^52 trick (exact for |x| < 2^50), then
//   r = ((x - q*P1) - q*P2) - q*P3   (Cody-Waite, pi/2 = P1+P2+P3, P1 and P2 with short
//   mantissas so q*P1, q*P2 are exact for |q| < 2^28), r in [-pi/4, pi/4].
// Polynomials: Cephes sin.c minimax coefficients on [-pi/4, pi/4] (error < 1 ulp there).
// Quadrant: sin x = (+-) sin r or (+-) cos r selected by q mod 4 with integer masks.
// Why by hand: std::sin/cos are library calls that stop vectorisation; SLEEF/xsimd are not in
// the image and this is 30 lines. Accuracy is tested against std::sin (sea_test.cpp).

#include <cstdint>
#include <cstring>

namespace wavecue::physics::detail {

inline std::uint64_t bits_of(double d) noexcept {
  std::uint64_t i;
  std::memcpy(&i, &d, sizeof i);
  return i;
}
inline double double_of(std::uint64_t i) noexcept {
  double d;
  std::memcpy(&d, &i, sizeof d);
  return d;
}

inline void fast_sincos(double x, double& s_out, double& c_out) noexcept {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52
  // pi/2 split (Cephes DP1..DP3 for pi/4, doubled: exact).
  constexpr double P1 = 1.57079625129699707031e0;
  constexpr double P2 = 7.54978941586159635336e-8;
  constexpr double P3 = 5.39030285815811905290e-15;
  const double qs = x * kTwoOverPi + kShift;     // round to nearest in the low mantissa bits
  const std::uint64_t qi = bits_of(qs);           // low bits = q (two's complement mod 2^51)
  const double q = qs - kShift;
  const double r = ((x - q * P1) - q * P2) - q * P3;
  const double z = r * r;
  const double sr =
      r + r * z *
              ((((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z +
                   2.75573136213857245213e-6) * z - 1.98412698295895385996e-4) * z +
                 8.33333333332211858878e-3) * z) - 1.66666666666666307295e-1);
  const double cr =
      1.0 - 0.5 * z +
      z * z *
          (((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z -
              2.75573141792967388112e-7) * z + 2.48015872888517045348e-5) * z -
            1.38888888888730564116e-3) * z + 4.16666666666665929218e-2);
  // q mod 4: 0: (s, c) = (sr, cr); 1: (cr, -sr); 2: (-sr, -cr); 3: (-cr, sr).
  const std::uint64_t swap = std::uint64_t{0} - (qi & 1);                   // all ones when odd
  const std::uint64_t sbits = bits_of(sr), cbits = bits_of(cr);
  std::uint64_t s = (sbits & ~swap) | (cbits & swap);
  std::uint64_t c = (cbits & ~swap) | (sbits & swap);
  const std::uint64_t sign_s = (qi & 2u) << 62;            // bit 1 of q -> sign bit
  const std::uint64_t sign_c = ((qi + 1u) & 2u) << 62;
  s ^= sign_s;
  c ^= sign_c;
  s_out = double_of(s);
  c_out = double_of(c);
}

}  // namespace wavecue::physics::detail
