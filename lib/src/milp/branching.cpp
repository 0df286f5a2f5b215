// Pseudocost branching: the fractional integer columns of a node's LP point scored by their
// pseudocosts (most-fractional until both directions have observations); the unreliable ones
// listed for strong branching (strong_branching.cpp) when Settings::reliability asks.
#include "search.hpp"

namespace eta::milp::detail {

template <typename T>
std::uint32_t BranchAndBound<T>::scan_branching(T z, Branch<T>* best, Candidate<T>* cand,
                                                std::uint32_t* ncand) const noexcept {
  // Mean pseudocost per direction, for columns never branched on yet.
  T mean[2] = {T(0), T(0)};
  std::uint32_t known[2] = {0, 0};
  for (Index j = 0; j < n_; ++j) {
    for (std::uint32_t dir = 0; dir < 2; ++dir) {
      const std::uint8_t cnt = w_.pc_count[2u * j + dir];
      if (cnt == 0) continue;
      mean[dir] += w_.pc_sum[2u * j + dir] / static_cast<T>(cnt);
      ++known[dir];
    }
  }
  const bool use_pc = known[0] > 0 && known[1] > 0;
  for (std::uint32_t dir = 0; dir < 2; ++dir) {
    if (known[dir] > 0) mean[dir] /= static_cast<T>(known[dir]);
  }
  const std::uint32_t max_cand = s_.strong_candidates < kMaxStrongCandidates ? s_.strong_candidates
                                                                             : kMaxStrongCandidates;
  *ncand = 0;
  std::uint32_t fractional = 0;
  Index fallback = kNoIndex;
  T fallback_value = T(0), fallback_score = T(-1);
  for (Index j = 0; j < n_; ++j) {
    if (!p_.is_integer(j)) continue;
    const T v = w_.x[j];
    const T f = v - floor_of(v);
    if (f <= s_.int_tol || f >= T(1) - s_.int_tol) continue;
    ++fractional;
    const std::uint8_t cd = w_.pc_count[2u * j];
    const std::uint8_t cu = w_.pc_count[2u * j + 1];
    T score;
    if (use_pc) {
      const T pd = cd > 0 ? w_.pc_sum[2u * j] / static_cast<T>(cd) : mean[0];
      const T pu = cu > 0 ? w_.pc_sum[2u * j + 1] / static_cast<T>(cu) : mean[1];
      score = max_of(pd * f, T(kMinGain)) * max_of(pu * (T(1) - f), T(kMinGain));
    } else {
      score = f < T(0.5) ? f : T(1) - f;
    }
    const bool reliable = s_.reliability == 0 || max_cand == 0 ||
                          (cd >= s_.reliability && cu >= s_.reliability);
    if (reliable) {
      if (score > best->score) {
        best->var = j;
        best->value = v;
        best->score = score;
      }
      continue;
    }
    if (score > fallback_score) {
      fallback = j;
      fallback_value = v;
      fallback_score = score;
    }
    if (cand == nullptr) {
      if (*ncand < max_cand) ++*ncand;
      continue;
    }
    // Unreliable: kept in the list if among the max_cand best estimates (insertion, stable).
    std::uint32_t at = *ncand;
    while (at > 0 && cand[at - 1].estimate < score) --at;
    if (at >= max_cand) continue;
    const std::uint32_t last = *ncand < max_cand ? *ncand : max_cand - 1;
    for (std::uint32_t k = last; k > at; --k) cand[k] = cand[k - 1];
    cand[at] = Candidate<T>{j, v, score};
    if (*ncand < max_cand) ++*ncand;
  }
  if (best->var == kNoIndex && fallback != kNoIndex) {
    best->var = fallback;
    best->value = fallback_value;
  }
  best->bound[0] = best->bound[1] = z;
  return fractional;
}

template <typename T>
bool BranchAndBound<T>::lp_point_integral() const noexcept {
  for (Index j = 0; j < n_; ++j) {
    if (!p_.is_integer(j)) continue;
    const T f = w_.x[j] - floor_of(w_.x[j]);
    if (f > s_.int_tol && f < T(1) - s_.int_tol) return false;
  }
  return true;
}

template std::uint32_t BranchAndBound<float>::scan_branching(float, Branch<float>*, Candidate<float>*, std::uint32_t*) const noexcept;
template bool BranchAndBound<float>::lp_point_integral() const noexcept;
template std::uint32_t BranchAndBound<double>::scan_branching(double, Branch<double>*, Candidate<double>*, std::uint32_t*) const noexcept;
template bool BranchAndBound<double>::lp_point_integral() const noexcept;

}  // namespace eta::milp::detail
