#pragma once

// Eight double lanes, and eight 32-bit index lanes, behind one small set of operations (after
// SWIFT's vector.h), so that the gravity and neighbour kernels are written once. Two
// implementations of the same operations:
//   simd::avx512    AVX-512 intrinsics (F and VL); exists where the compiler targets them
//   simd::portable  loops over the lanes in plain C++, for any machine
// simd::Double8 and simd::Index8 are the avx512 ones where they exist, unless
// SPHLAB_SIMD_PORTABLE is defined: then the portable ones, so that the code every other machine
// runs is built and tested here as well. The two give the same bits for every operation except
// the inverse square roots, which AVX-512 starts from the hardware's 14-bit estimate and the
// portable form takes from std::sqrt and a division (each within the bound its comment states).
//
// A lane mask is a plain byte, bit l for lane l (what AVX-512's __mmask8 is). Masked loads leave
// the lanes outside the mask zero and do not read their memory; masked stores do not write it.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define SPHLAB_SIMD_HAVE_AVX512 1
#endif

namespace sphlab::simd {

using Mask = std::uint8_t;
inline constexpr Mask all_lanes = 0xff;

// The first min(n, 8) lanes.
constexpr Mask first_lanes(std::size_t n) noexcept {
  return n >= 8 ? all_lanes : Mask((1u << n) - 1);
}
// k without lane `lane`; k itself when lane >= 8 (so an index difference that wrapped round
// below zero leaves it whole).
constexpr Mask without_lane(Mask k, std::size_t lane) noexcept {
  return lane < 8 ? Mask(k & ~(1u << lane)) : k;
}
inline int lane_count(Mask k) noexcept {
  return __builtin_popcount(k);
}

namespace portable {

struct Index8;

struct alignas(64) Double8 {
  double lane[8];

  static Double8 broadcast(double x) noexcept {
    Double8 r;
    for (int l = 0; l < 8; ++l) r.lane[l] = x;
    return r;
  }
  static Double8 zero() noexcept { return broadcast(0.0); }
  static Double8 load(const double* p) noexcept {
    Double8 r;
    for (int l = 0; l < 8; ++l) r.lane[l] = p[l];
    return r;
  }
  static Double8 load(Mask k, const double* p) noexcept {
    if (k == all_lanes) return load(p);
    Double8 r;
    for (int l = 0; l < 8; ++l) r.lane[l] = (k >> l) & 1 ? p[l] : 0.0;
    return r;
  }
  void store(double* p) const noexcept {
    for (int l = 0; l < 8; ++l) p[l] = lane[l];
  }
  void store(Mask k, double* p) const noexcept {
    if (k == all_lanes) return store(p);
    for (int l = 0; l < 8; ++l)
      if ((k >> l) & 1) p[l] = lane[l];
  }
  // The lanes of k, in order, to p[0], p[1], ...: lane_count(k) values written.
  void compress_store(Mask k, double* p) const noexcept {
    for (int l = 0; l < 8; ++l)
      if ((k >> l) & 1) *p++ = lane[l];
  }
  // base[index lane l] in the lanes of k (indices counted in doubles), zero elsewhere.
  static Double8 gather(Mask k, const double* base, const Index8& index) noexcept;
};

template <class F>
inline Double8 per_lane(const Double8& a, const Double8& b, F f) noexcept {
  Double8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = f(a.lane[l], b.lane[l]);
  return r;
}
template <class F>
inline Mask compare(const Double8& a, const Double8& b, Mask within, F f) noexcept {
  unsigned k = 0;
  for (int l = 0; l < 8; ++l) k |= unsigned(f(a.lane[l], b.lane[l])) << l;
  return Mask(k & within);
}

// Fused where the hardware fuses (as AVX-512 always does), so the two implementations round
// alike there; a multiply and an add elsewhere rather than a slow software fma.
inline double fused(double a, double b, double c) noexcept {
#if defined(FP_FAST_FMA)
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

inline Double8 operator+(const Double8& a, const Double8& b) noexcept {
  return per_lane(a, b, [](double x, double y) { return x + y; });
}
inline Double8 operator-(const Double8& a, const Double8& b) noexcept {
  return per_lane(a, b, [](double x, double y) { return x - y; });
}
inline Double8 operator*(const Double8& a, const Double8& b) noexcept {
  return per_lane(a, b, [](double x, double y) { return x * y; });
}
inline Double8 operator/(const Double8& a, const Double8& b) noexcept {
  return per_lane(a, b, [](double x, double y) { return x / y; });
}
// Correctly rounded, as vsqrtpd is.
inline Double8 sqrt(const Double8& a) noexcept {
  Double8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = std::sqrt(a.lane[l]);
  return r;
}
// Like vmaxpd: b unless a > b (so b where either is NaN).
inline Double8 max(const Double8& a, const Double8& b) noexcept {
  return per_lane(a, b, [](double x, double y) { return x > y ? x : y; });
}
// a b + c
inline Double8 fma(const Double8& a, const Double8& b, const Double8& c) noexcept {
  Double8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = fused(a.lane[l], b.lane[l], c.lane[l]);
  return r;
}
// c - a b
inline Double8 fnma(const Double8& a, const Double8& b, const Double8& c) noexcept {
  Double8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = fused(-a.lane[l], b.lane[l], c.lane[l]);
  return r;
}
// a b - c
inline Double8 fms(const Double8& a, const Double8& b, const Double8& c) noexcept {
  Double8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = fused(a.lane[l], b.lane[l], -c.lane[l]);
  return r;
}
// a b + c in the lanes of k, c elsewhere.
inline Double8 masked_fma(Mask k, const Double8& a, const Double8& b, const Double8& c) noexcept {
  Double8 r;
  for (int l = 0; l < 8; ++l)
    r.lane[l] = (k >> l) & 1 ? fused(a.lane[l], b.lane[l], c.lane[l]) : c.lane[l];
  return r;
}
// if_set in the lanes of k, otherwise elsewhere.
inline Double8 select(Mask k, const Double8& if_set, const Double8& otherwise) noexcept {
  Double8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = (k >> l) & 1 ? if_set.lane[l] : otherwise.lane[l];
  return r;
}
inline Double8 zero_unless(Mask k, const Double8& a) noexcept {
  return select(k, a, Double8::zero());
}

// The lanes of `within` where the comparison holds.
inline Mask less(const Double8& a, const Double8& b, Mask within = all_lanes) noexcept {
  return compare(a, b, within, [](double x, double y) { return x < y; });
}
inline Mask less_equal(const Double8& a, const Double8& b, Mask within = all_lanes) noexcept {
  return compare(a, b, within, [](double x, double y) { return x <= y; });
}
inline Mask greater(const Double8& a, const Double8& b, Mask within = all_lanes) noexcept {
  return compare(a, b, within, [](double x, double y) { return x > y; });
}

// 1 / sqrt(r2), correctly rounded square root and division: within 2 ulp, which meets both
// the full form's and the 6e-13 form's bounds.
inline double inverse_sqrt(double r2) noexcept {
  return 1.0 / std::sqrt(r2);
}
inline Double8 inverse_sqrt(const Double8& r2) noexcept {
  Double8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = inverse_sqrt(r2.lane[l]);
  return r;
}
inline Double8 inverse_sqrt_6e13(const Double8& r2) noexcept {
  return inverse_sqrt(r2);
}

// The sum of the lanes, in lane order.
inline double reduce_add(const Double8& a) noexcept {
  double s = a.lane[0];
  for (int l = 1; l < 8; ++l) s += a.lane[l];
  return s;
}
// The sums of four vectors' lanes, in the order of the AVX-512 form's shuffles: the halves
// added, then neighbouring lanes, then the two pairs.
inline std::array<double, 4> reduce_add4(const Double8& a, const Double8& b, const Double8& c,
                                         const Double8& d) noexcept {
  const auto sum = [](const Double8& v) {
    return ((v.lane[0] + v.lane[4]) + (v.lane[1] + v.lane[5])) +
           ((v.lane[2] + v.lane[6]) + (v.lane[3] + v.lane[7]));
  };
  return {sum(a), sum(b), sum(c), sum(d)};
}

struct alignas(32) Index8 {
  std::uint32_t lane[8];

  static Index8 broadcast(std::uint32_t v) noexcept {
    Index8 r;
    for (int l = 0; l < 8; ++l) r.lane[l] = v;
    return r;
  }
  // first, first + 1, ..., first + 7
  static Index8 sequence(std::uint32_t first) noexcept {
    Index8 r;
    for (int l = 0; l < 8; ++l) r.lane[l] = first + std::uint32_t(l);
    return r;
  }
  // p[l] in the lanes of k, zero elsewhere (memory outside k is not read).
  static Index8 load(Mask k, const std::uint32_t* p) noexcept {
    Index8 r;
    for (int l = 0; l < 8; ++l) r.lane[l] = (k >> l) & 1 ? p[l] : 0u;
    return r;
  }
  void store(std::uint32_t* p) const noexcept {
    for (int l = 0; l < 8; ++l) p[l] = lane[l];
  }
};
// Each lane times f (modulo 2^32), e.g. an element index to a double offset in an array of Vec3.
inline Index8 times(const Index8& a, std::uint32_t f) noexcept {
  Index8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = a.lane[l] * f;
  return r;
}
inline Index8 plus(const Index8& a, std::uint32_t offset) noexcept {
  Index8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = a.lane[l] + offset;
  return r;
}
inline Double8 Double8::gather(Mask k, const double* base, const Index8& index) noexcept {
  Double8 r;
  for (int l = 0; l < 8; ++l) r.lane[l] = (k >> l) & 1 ? base[index.lane[l]] : 0.0;
  return r;
}
// The lanes of k moved to the front, in order; zeros behind them.
inline Index8 compress(Mask k, const Index8& a) noexcept {
  Index8 r = Index8::broadcast(0);
  int n = 0;
  for (int l = 0; l < 8; ++l)
    if ((k >> l) & 1) r.lane[n++] = a.lane[l];
  return r;
}
inline Mask not_equal(const Index8& a, const Index8& b) noexcept {
  unsigned k = 0;
  for (int l = 0; l < 8; ++l) k |= unsigned(a.lane[l] != b.lane[l]) << l;
  return Mask(k);
}

}  // namespace portable

#if defined(SPHLAB_SIMD_HAVE_AVX512)
namespace avx512 {

struct Index8;

struct Double8 {
  __m512d v;

  static Double8 broadcast(double x) noexcept { return {_mm512_set1_pd(x)}; }
  static Double8 zero() noexcept { return {_mm512_setzero_pd()}; }
  static Double8 load(const double* p) noexcept { return {_mm512_loadu_pd(p)}; }
  static Double8 load(Mask k, const double* p) noexcept { return {_mm512_maskz_loadu_pd(k, p)}; }
  void store(double* p) const noexcept { _mm512_storeu_pd(p, v); }
  void store(Mask k, double* p) const noexcept { _mm512_mask_storeu_pd(p, k, v); }
  void compress_store(Mask k, double* p) const noexcept { _mm512_mask_compressstoreu_pd(p, k, v); }
  static Double8 gather(Mask k, const double* base, const Index8& index) noexcept;
};

inline Double8 operator+(const Double8& a, const Double8& b) noexcept {
  return {_mm512_add_pd(a.v, b.v)};
}
inline Double8 operator-(const Double8& a, const Double8& b) noexcept {
  return {_mm512_sub_pd(a.v, b.v)};
}
inline Double8 operator*(const Double8& a, const Double8& b) noexcept {
  return {_mm512_mul_pd(a.v, b.v)};
}
inline Double8 operator/(const Double8& a, const Double8& b) noexcept {
  return {_mm512_div_pd(a.v, b.v)};
}
// (The masked form with every lane: GCC 12 warns about the unmasked one.)
inline Double8 sqrt(const Double8& a) noexcept {
  return {_mm512_maskz_sqrt_pd(all_lanes, a.v)};
}
// (The masked form with every lane: GCC 12 warns about the unmasked one.)
inline Double8 max(const Double8& a, const Double8& b) noexcept {
  return {_mm512_maskz_max_pd(all_lanes, a.v, b.v)};
}
inline Double8 fma(const Double8& a, const Double8& b, const Double8& c) noexcept {
  return {_mm512_fmadd_pd(a.v, b.v, c.v)};
}
inline Double8 fnma(const Double8& a, const Double8& b, const Double8& c) noexcept {
  return {_mm512_fnmadd_pd(a.v, b.v, c.v)};
}
inline Double8 fms(const Double8& a, const Double8& b, const Double8& c) noexcept {
  return {_mm512_fmsub_pd(a.v, b.v, c.v)};
}
inline Double8 masked_fma(Mask k, const Double8& a, const Double8& b, const Double8& c) noexcept {
  return {_mm512_mask3_fmadd_pd(a.v, b.v, c.v, k)};
}
inline Double8 select(Mask k, const Double8& if_set, const Double8& otherwise) noexcept {
  return {_mm512_mask_blend_pd(k, otherwise.v, if_set.v)};
}
inline Double8 zero_unless(Mask k, const Double8& a) noexcept {
  return {_mm512_maskz_mov_pd(k, a.v)};
}

inline Mask less(const Double8& a, const Double8& b, Mask within = all_lanes) noexcept {
  return _mm512_mask_cmp_pd_mask(within, a.v, b.v, _CMP_LT_OQ);
}
inline Mask less_equal(const Double8& a, const Double8& b, Mask within = all_lanes) noexcept {
  return _mm512_mask_cmp_pd_mask(within, a.v, b.v, _CMP_LE_OQ);
}
inline Mask greater(const Double8& a, const Double8& b, Mask within = all_lanes) noexcept {
  return _mm512_mask_cmp_pd_mask(within, a.v, b.v, _CMP_GT_OQ);
}

// 1 / sqrt(r2) from the hardware's 14-bit estimate and two Newton steps,
// y <- y (3/2 - r2 y^2 / 2), to full double precision (a few units in the last place): a
// fraction of the latency of a square root and a division, which the tree walks wait on.
inline double inverse_sqrt(double r2) noexcept {
  const __m128d v = _mm_set_sd(r2);
  double y = _mm_cvtsd_f64(_mm_maskz_rsqrt14_sd(1, v, v));
  const double h = 0.5 * r2;
  y *= 1.5 - h * y * y;
  return y * (1.5 - h * y * y);
}
inline Double8 inverse_sqrt(const Double8& r2) noexcept {
  const __m512d h = _mm512_mul_pd(_mm512_set1_pd(0.5), r2.v), three_halves = _mm512_set1_pd(1.5);
  __m512d y = _mm512_maskz_rsqrt14_pd(all_lanes, r2.v);
  y = _mm512_mul_pd(y, _mm512_fnmadd_pd(h, _mm512_mul_pd(y, y), three_halves));
  return {_mm512_mul_pd(y, _mm512_fnmadd_pd(h, _mm512_mul_pd(y, y), three_halves))};
}
// 1 / sqrt(r2) to a relative 6e-13 in five operations instead of seven: the 14-bit estimate y0
// and one third-order step, y = y0 (1 + e/2 + 3e^2/8) with e = 1 - r2 y0^2 (|e| < 1.3e-4, so
// the first omitted term, 5e^3/16, is below 6e-13). For sums whose own errors are far larger
// (the FMM's near field, Barnes-Hut's cell terms); the reference sums keep the full form.
inline Double8 inverse_sqrt_6e13(const Double8& r2) noexcept {
  const __m512d y = _mm512_maskz_rsqrt14_pd(all_lanes, r2.v);
  const __m512d e = _mm512_fnmadd_pd(r2.v, _mm512_mul_pd(y, y), _mm512_set1_pd(1.0));
  const __m512d series = _mm512_fmadd_pd(e, _mm512_set1_pd(0.375), _mm512_set1_pd(0.5));
  return {_mm512_fmadd_pd(_mm512_mul_pd(y, e), series, y)};
}

inline double reduce_add(const Double8& a) noexcept {
  alignas(64) double lane[8];
  _mm512_store_pd(lane, a.v);
  double s = lane[0];
  for (int l = 1; l < 8; ++l) s += lane[l];
  return s;
}
// Halves added, then neighbouring lanes, then pairs: a few shuffles for all four instead of
// four spills and 28 scalar additions. (The masked extracts: GCC 12 warns about the unmasked.)
inline std::array<double, 4> reduce_add4(const Double8& a, const Double8& b, const Double8& c,
                                         const Double8& d) noexcept {
  const auto halves = [](const Double8& x) {
    return _mm256_add_pd(_mm512_maskz_extractf64x4_pd(0xf, x.v, 0),
                         _mm512_maskz_extractf64x4_pd(0xf, x.v, 1));
  };
  const __m256d ab = _mm256_hadd_pd(halves(a), halves(b));  // a0+a1, b0+b1, a2+a3, b2+b3
  const __m256d cd = _mm256_hadd_pd(halves(c), halves(d));
  alignas(32) std::array<double, 4> sums;
  _mm256_store_pd(sums.data(), _mm256_add_pd(_mm256_permute2f128_pd(ab, cd, 0x20),
                                             _mm256_permute2f128_pd(ab, cd, 0x31)));
  return sums;
}

struct Index8 {
  __m256i v;

  static Index8 broadcast(std::uint32_t x) noexcept {
    return {_mm256_set1_epi32(static_cast<int>(x))};
  }
  static Index8 sequence(std::uint32_t first) noexcept {
    return {_mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(first)),
                             _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7))};
  }
  static Index8 load(Mask k, const std::uint32_t* p) noexcept {
    return {_mm256_maskz_loadu_epi32(k, p)};
  }
  void store(std::uint32_t* p) const noexcept {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v);
  }
};
inline Index8 times(const Index8& a, std::uint32_t f) noexcept {
  return {_mm256_mullo_epi32(a.v, _mm256_set1_epi32(static_cast<int>(f)))};
}
inline Index8 plus(const Index8& a, std::uint32_t offset) noexcept {
  return {_mm256_add_epi32(a.v, _mm256_set1_epi32(static_cast<int>(offset)))};
}
// The indices are unsigned and below 2^31 (particle counts are), so the instruction's signed
// 32-bit offsets read them as they are.
inline Double8 Double8::gather(Mask k, const double* base, const Index8& index) noexcept {
  return {_mm512_mask_i32gather_pd(_mm512_setzero_pd(), k, index.v, base, 8)};
}
// Compressed in a register (and then stored whole), not to memory: the compress-to-memory form
// is microcoded on AMD's cores.
inline Index8 compress(Mask k, const Index8& a) noexcept {
  return {_mm256_maskz_compress_epi32(k, a.v)};
}
inline Mask not_equal(const Index8& a, const Index8& b) noexcept {
  return _mm256_cmpneq_epi32_mask(a.v, b.v);
}

}  // namespace avx512
#endif

#if defined(SPHLAB_SIMD_HAVE_AVX512) && !defined(SPHLAB_SIMD_PORTABLE)
#define SPHLAB_SIMD_LANES_AVX512 1  // for code with a form of its own for each
namespace lanes = avx512;
inline constexpr const char* lanes_name = "avx512";
#else
namespace lanes = portable;
inline constexpr const char* lanes_name = "portable";
#endif
using lanes::Double8;
using lanes::Index8;
using lanes::inverse_sqrt;

}  // namespace sphlab::simd
