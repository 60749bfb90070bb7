// The AVX2 row kernel: four entries of a row at a time, lane for lane the scalar kernel's
// arithmetic (disc_row_scalar.cpp); for builds whose target has AVX2 but not AVX-512.
#include <cstdint>

#include "core/contact/disc_row_kernels.hpp"
#include "core/contact/pair_forces.hpp"

#ifdef __AVX2__
#include <immintrin.h>
#endif

namespace geospar::core {

#ifdef __AVX2__

bool avx2_rows_available() { return true; }

namespace {

constexpr std::size_t lanes = 4;

// Lanes [0, n) of four: all bits set in each.
inline __m256i first_lanes(std::size_t n) {
  const __m256i lane = _mm256_setr_epi64x(0, 1, 2, 3);
  return _mm256_cmpgt_epi64(_mm256_set1_epi64x(static_cast<long long>(n)), lane);
}

}  // namespace

void disc_row_avx2(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double), "a Vec2 is two packed doubles");
  static_assert(sizeof(ContactHistory) == 2 * sizeof(double) && sizeof(PairDashpots) == 2 * sizeof(double),
                "histories and dashpots are read two doubles apart");
  const double* x = discs.x.front().data();
  const double* v = discs.v.front().data();
  const double* w = discs.omega.data();
  const double* r = discs.radius.data();
  const ContactParams& p = table(rows.partner_material[i], discs.material[i]);
  const __m256d kn = _mm256_set1_pd(p.kn);
  const __m256d ks_dt = _mm256_set1_pd(p.ks * dt);
  const __m256d tan_friction = _mm256_set1_pd(p.tan_friction);
  const __m256d zero = _mm256_setzero_pd();
  const __m256d half = _mm256_set1_pd(0.5);
  const __m256d sign_bit = _mm256_set1_pd(-0.0);
  const __m256i low_byte = _mm256_set1_epi64x(0xFF);
  const __m256i intact_word = _mm256_set1_epi64x(static_cast<long long>(BondState::intact));
  const __m256d sx = _mm256_set1_pd(discs.x[i].x()), sy = _mm256_set1_pd(discs.x[i].y());
  const __m256d svx = _mm256_set1_pd(discs.v[i].x()), svy = _mm256_set1_pd(discs.v[i].y());
  const __m256d sw = _mm256_set1_pd(discs.omega[i]), sr = _mm256_set1_pd(discs.radius[i]);
  Vec2 force = Vec2::Zero();
  double torque = 0.0;
  const auto first = static_cast<std::size_t>(rows.begin[i]);
  const auto last = static_cast<std::size_t>(rows.begin[i + 1]);
  for (std::size_t e0 = first; e0 < last; e0 += lanes) {
    const std::size_t n = last - e0 < lanes ? last - e0 : lanes;
    const __m256d live = _mm256_castsi256_pd(first_lanes(n));
    const __m128i live32 = _mm_cmpgt_epi32(_mm_set1_epi32(static_cast<int>(n)), _mm_setr_epi32(0, 1, 2, 3));
    const __m128i j = _mm_maskload_epi32(rows.partner.data() + e0, live32);
    const __m128i j2 = _mm_slli_epi32(j, 1);
    const __m256d xj = _mm256_mask_i32gather_pd(zero, x, j2, live, 8);
    const __m256d yj = _mm256_mask_i32gather_pd(zero, x + 1, j2, live, 8);
    const __m256d vxj = _mm256_mask_i32gather_pd(zero, v, j2, live, 8);
    const __m256d vyj = _mm256_mask_i32gather_pd(zero, v + 1, j2, live, 8);
    const __m256d wj = _mm256_mask_i32gather_pd(zero, w, j, live, 8);
    const __m256d rj = _mm256_mask_i32gather_pd(zero, r, j, live, 8);
    // Histories and dashpots, two doubles each: entries (0, 1) and (2, 3) loaded as two
    // vectors, their first and second doubles split out in lane order.
    double* history = &rows.history[e0].shear;
    const double* dashpots = &rows.dashpots[e0].normal;
    const __m256i live_lo = _mm256_setr_epi64x(n > 0 ? -1 : 0, n > 0 ? -1 : 0, n > 1 ? -1 : 0, n > 1 ? -1 : 0);
    const __m256i live_hi = _mm256_setr_epi64x(n > 2 ? -1 : 0, n > 2 ? -1 : 0, n > 3 ? -1 : 0, n > 3 ? -1 : 0);
    const __m256d history_lo = _mm256_maskload_pd(history, live_lo);
    const __m256d history_hi = _mm256_maskload_pd(history + 4, live_hi);
    // unpack gives lanes (0, 2, 1, 3); the permutation puts them back in order.
    __m256d shear = _mm256_permute4x64_pd(_mm256_unpacklo_pd(history_lo, history_hi), 0xD8);
    const __m256i bond_words =
        _mm256_castpd_si256(_mm256_permute4x64_pd(_mm256_unpackhi_pd(history_lo, history_hi), 0xD8));
    const __m256d bonded = _mm256_and_pd(
        _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(bond_words, low_byte), intact_word)), live);
    const __m256d dashpots_lo = _mm256_maskload_pd(dashpots, live_lo);
    const __m256d dashpots_hi = _mm256_maskload_pd(dashpots + 4, live_hi);
    const __m256d cn = _mm256_permute4x64_pd(_mm256_unpacklo_pd(dashpots_lo, dashpots_hi), 0xD8);
    const __m256d ct = _mm256_permute4x64_pd(_mm256_unpackhi_pd(dashpots_lo, dashpots_hi), 0xD8);
    // disc_pair_contact with the partner as a and this disc as b, operation for operation.
    const __m256d gap_x = _mm256_sub_pd(sx, xj);
    const __m256d gap_y = _mm256_sub_pd(sy, yj);
    const __m256d rsum = _mm256_add_pd(rj, sr);
    const __m256d dist2 = _mm256_add_pd(_mm256_mul_pd(gap_x, gap_x), _mm256_mul_pd(gap_y, gap_y));
    const __m256d apart = _mm256_cmp_pd(dist2, _mm256_mul_pd(rsum, rsum), _CMP_GE_OQ);
    const __m256d dist = _mm256_sqrt_pd(dist2);
    const __m256d inverse_dist = _mm256_div_pd(_mm256_set1_pd(1.0), dist);
    const __m256d nx = _mm256_mul_pd(gap_x, inverse_dist);
    const __m256d ny = _mm256_mul_pd(gap_y, inverse_dist);
    const __m256d tx = _mm256_xor_pd(ny, sign_bit);
    const __m256d ty = nx;
    const __m256d overlap = _mm256_sub_pd(rsum, dist);
    const __m256d arm_a = _mm256_sub_pd(rj, _mm256_mul_pd(half, overlap));
    const __m256d arm_b = _mm256_sub_pd(sr, _mm256_mul_pd(half, overlap));
    const __m256d dvx = _mm256_sub_pd(svx, vxj);
    const __m256d dvy = _mm256_sub_pd(svy, vyj);
    const __m256d vn = _mm256_add_pd(_mm256_mul_pd(dvx, nx), _mm256_mul_pd(dvy, ny));
    const __m256d vt = _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(dvx, tx), _mm256_mul_pd(dvy, ty)),
                                     _mm256_add_pd(_mm256_mul_pd(wj, arm_a), _mm256_mul_pd(sw, arm_b)));
    // linear_contact without a bond.
    const __m256d fn = _mm256_sub_pd(_mm256_mul_pd(kn, overlap), _mm256_mul_pd(cn, vn));
    shear = _mm256_sub_pd(shear, _mm256_mul_pd(ks_dt, vt));
    __m256d ft = _mm256_sub_pd(shear, _mm256_mul_pd(ct, vt));
    const __m256d limit = _mm256_mul_pd(tan_friction, _mm256_max_pd(fn, zero));
    const __m256d slip = _mm256_cmp_pd(_mm256_andnot_pd(sign_bit, ft), limit, _CMP_GT_OQ);
    ft = _mm256_blendv_pd(ft, _mm256_or_pd(limit, _mm256_and_pd(ft, sign_bit)), slip);
    shear = _mm256_blendv_pd(shear, _mm256_add_pd(ft, _mm256_mul_pd(ct, vt)), slip);
    const __m256d contributes = _mm256_andnot_pd(apart, live);
    const __m256d touching = _mm256_and_pd(_mm256_cmp_pd(overlap, zero, _CMP_GT_OQ), contributes);
    const __m256d fx = _mm256_and_pd(contributes, _mm256_add_pd(_mm256_mul_pd(fn, nx), _mm256_mul_pd(ft, tx)));
    const __m256d fy = _mm256_and_pd(contributes, _mm256_add_pd(_mm256_mul_pd(fn, ny), _mm256_mul_pd(ft, ty)));
    const __m256d tb = _mm256_and_pd(contributes, _mm256_mul_pd(_mm256_xor_pd(arm_b, sign_bit), ft));
    // A pair apart, or touching no more, forgets its history (a broken bond stays broken
    // while it touches). Written back but for the bonded lanes.
    shear = _mm256_and_pd(touching, shear);
    const __m256d bond_kept = _mm256_and_pd(touching, _mm256_castsi256_pd(bond_words));
    const __m256d shear_p = _mm256_permute4x64_pd(shear, 0xD8);  // lanes (0, 2, 1, 3)
    const __m256d bond_p = _mm256_permute4x64_pd(bond_kept, 0xD8);
    const __m256d plain = _mm256_andnot_pd(bonded, live);
    const __m256d plain_p = _mm256_permute4x64_pd(plain, 0xD8);
    _mm256_maskstore_pd(history, _mm256_castpd_si256(_mm256_unpacklo_pd(plain_p, plain_p)),
                        _mm256_unpacklo_pd(shear_p, bond_p));
    _mm256_maskstore_pd(history + 4, _mm256_castpd_si256(_mm256_unpackhi_pd(plain_p, plain_p)),
                        _mm256_unpackhi_pd(shear_p, bond_p));
    const int bonded_lanes = _mm256_movemask_pd(bonded);
    const int touching_lanes = _mm256_movemask_pd(touching);
    for (std::size_t l = 0; l < n; ++l)
      if (!(bonded_lanes >> l & 1)) rows.touching[e0 + l] = static_cast<std::uint8_t>(touching_lanes >> l & 1);
    alignas(32) double lane_fx[lanes], lane_fy[lanes], lane_t[lanes];
    _mm256_store_pd(lane_fx, fx);
    _mm256_store_pd(lane_fy, fy);
    _mm256_store_pd(lane_t, tb);
    finish_row_block(discs, p, dt, rows, i, {e0, n, static_cast<unsigned>(bonded_lanes), lane_fx, lane_fy, lane_t},
                     force, torque);
  }
  rows.force[i] = force;
  rows.torque[i] = torque;
}

#else

bool avx2_rows_available() { return false; }

void disc_row_avx2(const DiscStore& discs, const ContactTable& table, double dt, DiscRows& rows, std::size_t i) {
  disc_row_scalar(discs, table, dt, rows, i);
}

#endif

}  // namespace geospar::core
