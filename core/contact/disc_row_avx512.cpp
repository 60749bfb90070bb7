// The AVX-512 row kernel: eight entries of a row at a time, lane for lane the scalar
// kernel's arithmetic (disc_row_scalar.cpp).
#include <cstdint>

#include "core/contact/disc_row_kernels.hpp"
#include "core/contact/pair_forces.hpp"

#ifdef __AVX512F__
#include <immintrin.h>
// GCC 12's AVX-512 intrinsics start their results from _mm512_undefined_pd(), which its
// own -Wuninitialized reports inside the header (a known false positive).
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace geospar::core {

#ifdef __AVX512F__

bool avx512_rows_available() { return true; }

namespace {

constexpr std::size_t lanes = 8;

// The lanes of a mask spread to the two doubles of each pair: lanes 0–3 (lo), 4–7 (hi).
inline unsigned spread_lo(unsigned lanes_mask) {
  unsigned out = 0;
  for (unsigned l = 0; l < 4; ++l) out |= (lanes_mask >> l & 1u) * (3u << (2 * l));
  return out;
}
inline unsigned spread_hi(unsigned lanes_mask) { return spread_lo(lanes_mask >> 4); }

}  // namespace

void disc_row_avx512(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double), "a Vec2 is two packed doubles");
  static_assert(sizeof(ContactHistory) == 2 * sizeof(double) && sizeof(PairDashpots) == 2 * sizeof(double),
                "histories and dashpots are read two doubles apart");
  const double* x = discs.x.front().data();
  const double* v = discs.v.front().data();
  const double* w = discs.omega.data();
  const double* r = discs.radius.data();
  const ContactParams& p = table(rows.partner_material[i], discs.material[i]);
  const __m512d kn = _mm512_set1_pd(p.kn);
  const __m512d ks_dt = _mm512_set1_pd(p.ks * dt);
  const __m512d tan_friction = _mm512_set1_pd(p.tan_friction);
  const __m512d zero = _mm512_setzero_pd();
  const __m512d half = _mm512_set1_pd(0.5);
  const __m512d sign_bit = _mm512_set1_pd(-0.0);
  const __m512d sx = _mm512_set1_pd(discs.x[i].x()), sy = _mm512_set1_pd(discs.x[i].y());
  const __m512d svx = _mm512_set1_pd(discs.v[i].x()), svy = _mm512_set1_pd(discs.v[i].y());
  const __m512d sw = _mm512_set1_pd(discs.omega[i]), sr = _mm512_set1_pd(discs.radius[i]);
  const __m512i first_doubles = _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14);  // of two vectors of pairs
  const __m512i second_doubles = _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15);
  const __m512i interleave_lo = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11);  // lanes 0–3 of two vectors, paired
  const __m512i interleave_hi = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
  const __m512i low_byte = _mm512_set1_epi64(0xFF);
  const __m512i intact_word = _mm512_set1_epi64(static_cast<long long>(BondState::intact));
  Vec2 force = Vec2::Zero();
  double torque = 0.0;
  const auto first = static_cast<std::size_t>(rows.begin[i]);
  const auto last = static_cast<std::size_t>(rows.begin[i + 1]);
  for (std::size_t e0 = first; e0 < last; e0 += lanes) {
    const std::size_t n = last - e0 < lanes ? last - e0 : lanes;
    const auto live = static_cast<__mmask8>((1u << n) - 1u);
    const __m256i j = _mm256_maskz_loadu_epi32(live, rows.partner.data() + e0);
    const __m256i j2 = _mm256_slli_epi32(j, 1);
    const __m512d xj = _mm512_mask_i32gather_pd(zero, live, j2, x, 8);
    const __m512d yj = _mm512_mask_i32gather_pd(zero, live, j2, x + 1, 8);
    const __m512d vxj = _mm512_mask_i32gather_pd(zero, live, j2, v, 8);
    const __m512d vyj = _mm512_mask_i32gather_pd(zero, live, j2, v + 1, 8);
    const __m512d wj = _mm512_mask_i32gather_pd(zero, live, j, w, 8);
    const __m512d rj = _mm512_mask_i32gather_pd(zero, live, j, r, 8);
    // The entries' histories and dashpots, two doubles each: loaded as two vectors and
    // split into their first and second doubles. A history's second double holds its
    // bond state in its low byte; lanes with an intact bond take the scalar law below.
    double* history = &rows.history[e0].shear;
    const double* dashpots = &rows.dashpots[e0].normal;
    const auto live_lo = static_cast<__mmask8>(n >= 4 ? 0xFF : (1u << (2 * n)) - 1u);
    const auto live_hi = static_cast<__mmask8>(n <= 4 ? 0 : n >= 8 ? 0xFF : (1u << (2 * (n - 4))) - 1u);
    const __m512d history_lo = _mm512_maskz_loadu_pd(live_lo, history);
    const __m512d history_hi = _mm512_maskz_loadu_pd(live_hi, history + 8);
    __m512d shear = _mm512_permutex2var_pd(history_lo, first_doubles, history_hi);
    const __m512i bond_words = _mm512_castpd_si512(_mm512_permutex2var_pd(history_lo, second_doubles, history_hi));
    const __mmask8 bonded =
        static_cast<__mmask8>(_mm512_cmpeq_epi64_mask(_mm512_and_si512(bond_words, low_byte), intact_word) & live);
    const __m512d dashpots_lo = _mm512_maskz_loadu_pd(live_lo, dashpots);
    const __m512d dashpots_hi = _mm512_maskz_loadu_pd(live_hi, dashpots + 8);
    const __m512d cn = _mm512_permutex2var_pd(dashpots_lo, first_doubles, dashpots_hi);
    const __m512d ct = _mm512_permutex2var_pd(dashpots_lo, second_doubles, dashpots_hi);
    // disc_pair_contact with the partner as a and this disc as b, operation for operation.
    const __m512d gap_x = _mm512_sub_pd(sx, xj);
    const __m512d gap_y = _mm512_sub_pd(sy, yj);
    const __m512d rsum = _mm512_add_pd(rj, sr);
    const __m512d dist2 = _mm512_add_pd(_mm512_mul_pd(gap_x, gap_x), _mm512_mul_pd(gap_y, gap_y));
    const __mmask8 apart = _mm512_cmp_pd_mask(dist2, _mm512_mul_pd(rsum, rsum), _CMP_GE_OQ);
    const __m512d dist = _mm512_sqrt_pd(dist2);
    const __m512d inverse_dist = _mm512_div_pd(_mm512_set1_pd(1.0), dist);
    const __m512d nx = _mm512_mul_pd(gap_x, inverse_dist);
    const __m512d ny = _mm512_mul_pd(gap_y, inverse_dist);
    const __m512d tx = _mm512_xor_pd(ny, sign_bit);
    const __m512d ty = nx;
    const __m512d overlap = _mm512_sub_pd(rsum, dist);
    const __m512d arm_a = _mm512_sub_pd(rj, _mm512_mul_pd(half, overlap));
    const __m512d arm_b = _mm512_sub_pd(sr, _mm512_mul_pd(half, overlap));
    const __m512d dvx = _mm512_sub_pd(svx, vxj);
    const __m512d dvy = _mm512_sub_pd(svy, vyj);
    const __m512d vn = _mm512_add_pd(_mm512_mul_pd(dvx, nx), _mm512_mul_pd(dvy, ny));
    const __m512d vt = _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(dvx, tx), _mm512_mul_pd(dvy, ty)),
                                     _mm512_add_pd(_mm512_mul_pd(wj, arm_a), _mm512_mul_pd(sw, arm_b)));
    // linear_contact without a bond.
    const __m512d fn = _mm512_sub_pd(_mm512_mul_pd(kn, overlap), _mm512_mul_pd(cn, vn));
    shear = _mm512_sub_pd(shear, _mm512_mul_pd(ks_dt, vt));
    __m512d ft = _mm512_sub_pd(shear, _mm512_mul_pd(ct, vt));
    const __m512d limit = _mm512_mul_pd(tan_friction, _mm512_max_pd(fn, zero));
    const __mmask8 slip = _mm512_cmp_pd_mask(_mm512_andnot_pd(sign_bit, ft), limit, _CMP_GT_OQ);
    ft = _mm512_mask_or_pd(ft, slip, limit, _mm512_and_pd(ft, sign_bit));
    shear = _mm512_mask_add_pd(shear, slip, ft, _mm512_mul_pd(ct, vt));
    const __mmask8 touching = static_cast<__mmask8>(_mm512_cmp_pd_mask(overlap, zero, _CMP_GT_OQ) & ~apart & live);
    const __mmask8 contributes = static_cast<__mmask8>(live & ~apart);
    const __m512d fx = _mm512_maskz_add_pd(contributes, _mm512_mul_pd(fn, nx), _mm512_mul_pd(ft, tx));
    const __m512d fy = _mm512_maskz_add_pd(contributes, _mm512_mul_pd(fn, ny), _mm512_mul_pd(ft, ty));
    const __m512d tb = _mm512_maskz_mul_pd(contributes, _mm512_xor_pd(arm_b, sign_bit), ft);
    // A pair apart, or touching no more, forgets its history.
    shear = _mm512_maskz_mov_pd(touching, shear);
    // Written back, but for the bonded lanes: the shear, the bond word (kept while
    // touching, none otherwise: a broken bond stays broken while it touches) and the flag.
    const auto plain = static_cast<__mmask8>(live & ~bonded);
    const __m512d bond_kept = _mm512_castsi512_pd(_mm512_maskz_mov_epi64(touching, bond_words));
    const __m512d out_lo = _mm512_permutex2var_pd(shear, interleave_lo, bond_kept);
    const __m512d out_hi = _mm512_permutex2var_pd(shear, interleave_hi, bond_kept);
    _mm512_mask_storeu_pd(history, static_cast<__mmask8>(spread_lo(plain)), out_lo);
    _mm512_mask_storeu_pd(history + 8, static_cast<__mmask8>(spread_hi(plain)), out_hi);
    _mm_mask_storeu_epi8(rows.touching.data() + e0, plain, _mm_maskz_set1_epi8(touching, 1));
    alignas(64) double lane_fx[lanes], lane_fy[lanes], lane_t[lanes];
    _mm512_store_pd(lane_fx, fx);
    _mm512_store_pd(lane_fy, fy);
    _mm512_store_pd(lane_t, tb);
    finish_row_block(discs, p, dt, rows, i, {e0, n, bonded, lane_fx, lane_fy, lane_t}, force, torque);
  }
  rows.force[i] = force;
  rows.torque[i] = torque;
}

#else

bool avx512_rows_available() { return false; }

void disc_row_avx512(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i) {
  disc_row_scalar(discs, table, dt, rows, i);
}

#endif

}  // namespace geospar::core
