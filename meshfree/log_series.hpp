#pragma once
// Natural logarithm for the EFG kernel (soft_kernel.cpp), inline so that the
// two logarithms per quadrature point (ln J of the shear term, ln Jbar of the
// projected bulk term) overlap with the table sweeps instead of costing a
// libm call each (they were a fifth of the kernel's time).
//
// Method: x = 2^e m with m in [1/sqrt 2, sqrt 2) read from the bits, then
// ln m = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...), s = (m - 1) / (m + 1),
// |s| <= 3 - 2 sqrt 2 = 0.1716, summed to the s^21 term (the first dropped
// term is below 1e-18 of the sum); ln 2 = ln2_hi + ln2_lo with ln2_hi's low
// 21 bits zero, so e ln2_hi is exact. Error: a few ulp (unit test against
// std::log). Valid for normal positive finite x; the kernel checks its
// arguments (J > 0 and below 1e100) before calling it.
#include <bit>
#include <cstdint>

namespace sg::mf {

// Split x > 0 into the biased exponent (as a double, no int-to-double
// conversion) and the mantissa m1 in [1, 2). Overloads for a double and for
// a GCC vector of doubles (the kernel's lanes): the bit operations are exact,
// so the vector form gives each lane the scalar form's bits.
inline void split_exponent(double x, double& e_biased, double& m1) {
  const std::uint64_t b = std::bit_cast<std::uint64_t>(x);
  e_biased = std::bit_cast<double>((b >> 52) | 0x4330000000000000ULL) - 4503599627370496.0;
  m1 = std::bit_cast<double>((b & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL);
}

template <class V>
  requires(sizeof(V) > sizeof(double))
inline void split_exponent(V x, V& e_biased, V& m1) {
  typedef std::uint64_t U __attribute__((vector_size(sizeof(V))));
  const U b = std::bit_cast<U>(x);
  e_biased = std::bit_cast<V>((b >> 52) | 0x4330000000000000ULL) - 4503599627370496.0;
  m1 = std::bit_cast<V>((b & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL);
}

// T: double, or a GCC vector of doubles.
template <class T>
inline T log_series(T x) {
  T e_biased, m1;
  split_exponent(x, e_biased, m1);
  const auto high = m1 > 1.4142135623730951;
  const T m = high ? 0.5 * m1 : m1;
  const T e = e_biased - (high ? T{} + 1022.0 : T{} + 1023.0);
  const T s = (m - 1) / (m + 1), z = s * s;
  T t = T{} + 1.0 / 21;
  t = t * z + 1.0 / 19;
  t = t * z + 1.0 / 17;
  t = t * z + 1.0 / 15;
  t = t * z + 1.0 / 13;
  t = t * z + 1.0 / 11;
  t = t * z + 1.0 / 9;
  t = t * z + 1.0 / 7;
  t = t * z + 1.0 / 5;
  t = t * z + 1.0 / 3;
  const T r = 2 * s + 2 * s * (z * t);
  constexpr double ln2_hi = 6.93147180369123816490e-01;  // 0x3FE62E42FEE00000
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  return e * ln2_hi + (e * ln2_lo + r);
}

}  // namespace sg::mf
