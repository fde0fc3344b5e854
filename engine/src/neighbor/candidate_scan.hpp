#pragma once
// The cell-list build's inner loop: the candidates of one stencil range, those closer
// than the cutoff kept. Private to cell_list.cpp.
//
// Most of a build is this loop (two thirds of the row gathering in the phase-separated
// paper box), and its scalar form costs ~35 instructions a candidate for a branch-free
// append. Where the compiler targets AVX-512 (VL for the 8-lane integer masks), eight
// candidates are tested at once and the kept ones packed with a compress; elsewhere the
// scalar loop. Both compute each distance with the same two products and one sum
// (-ffp-contract=off), so they keep the same entries in the same order: the list, and
// with it the trajectory, does not depend on the instruction set.
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define SHAKER_VECTOR_CANDIDATE_SCAN 1
#else
#define SHAKER_VECTOR_CANDIDATE_SCAN 0
#endif

namespace shaker::detail {

// Disk `self`'s search: its position with the range's shift applied (qx, qy), the
// candidates' coordinates and ids in sorted order, and the ids it leaves out: itself and
// those in [lo, self), whose own rows hold the pair (lo == self: itself only).
struct CandidateScan {
  const double* xs;
  const double* ys;
  const std::uint32_t* id;
  double cutoff2;
  std::uint32_t self, lo;

  static constexpr bool vectorized = SHAKER_VECTOR_CANDIDATE_SCAN;
  // Entries past the last kept one that scan() may write over (the vector stores write
  // whole lanes): the row and distance buffers need this much room beyond the candidates.
  static constexpr std::size_t slack = vectorized ? 8 : 0;

  // Writes candidate k, at squared distance d2, at into[kept] (and d2 at
  // dist2[kept - dist2_origin] with Counted); returns kept, one more if it is kept.
  template <bool Counted>
  std::size_t take(std::uint32_t k, double d2, std::uint32_t* __restrict into, double* __restrict dist2,
                   std::size_t dist2_origin, std::size_t kept) const {
    const std::uint32_t j = id[k];
    into[kept] = j;
    if constexpr (Counted) dist2[kept - dist2_origin] = d2;
    return kept + ((d2 < cutoff2) & (j - lo > self - lo));  // j outside [lo, self]: one unsigned compare
  }

  // Appends the kept candidates of sorted positions [begin, end) to into[kept...] and,
  // with Counted, their squared distances to dist2[kept - dist2_origin...]; returns the
  // new kept.
  template <bool Counted>
  std::size_t scan(std::uint32_t begin, std::uint32_t end, double qx, double qy, std::uint32_t* __restrict into,
                   double* __restrict dist2, std::size_t dist2_origin, std::size_t kept) const {
#if SHAKER_VECTOR_CANDIDATE_SCAN
    const std::uint32_t span = self - lo;  // j is kept if j - lo > span, as in take()
    const __m512d vqx = _mm512_set1_pd(qx), vqy = _mm512_set1_pd(qy), vcut2 = _mm512_set1_pd(cutoff2);
    const __m256i vlo = _mm256_set1_epi32(static_cast<int>(lo)), vspan = _mm256_set1_epi32(static_cast<int>(span));
    for (std::uint32_t k = begin; k < end; k += 8) {
      const std::uint32_t left = end - k;
      const __mmask8 lanes = left >= 8 ? __mmask8(0xFF) : __mmask8((1u << left) - 1);
      const __m512d dx = _mm512_sub_pd(vqx, _mm512_maskz_loadu_pd(lanes, xs + k));
      const __m512d dy = _mm512_sub_pd(vqy, _mm512_maskz_loadu_pd(lanes, ys + k));
      const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
      const __m256i j = _mm256_maskz_loadu_epi32(lanes, id + k);
      const __mmask8 keep = _mm512_mask_cmp_pd_mask(lanes, d2, vcut2, _CMP_LT_OQ) &
                            _mm256_cmpgt_epu32_mask(_mm256_sub_epi32(j, vlo), vspan);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(into + kept), _mm256_maskz_compress_epi32(keep, j));
      if constexpr (Counted) _mm512_storeu_pd(dist2 + (kept - dist2_origin), _mm512_maskz_compress_pd(keep, d2));
      kept += static_cast<std::size_t>(__builtin_popcount(keep));
    }
#else
    for (std::uint32_t k = begin; k < end; ++k) {
      const double dx = qx - xs[k], dy = qy - ys[k];
      kept = take<Counted>(k, dx * dx + dy * dy, into, dist2, dist2_origin, kept);
    }
#endif
    return kept;
  }
};

}  // namespace shaker::detail
