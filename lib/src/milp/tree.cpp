// The search tree: the fixed node pool (LIFO free list, no initialisation pass), best-bound
// selection, bounds along a node's path, node LPs, branching a node into its children, and
// reduced-cost tightening of the root bounds from the incumbent.
#include "search.hpp"

namespace eta::milp::detail {

template <typename T>
void BranchAndBound<T>::tighten_from_root() noexcept {
  // Reduced-cost tightening: moving a column nonbasic at the root by t costs at least d_j * t.
  const T slack = cutoff() - root_z_;
  if (!(slack >= T(0)) || !finite(slack)) return;
  for (Index j = 0; j < n_; ++j) {
    if (!p_.is_integer(j)) continue;
    const T dj = w_.root_d[j];
    if (dj > s_.dual_tol && finite(w_.root_lb[j])) {
      const T ub = w_.root_lb[j] + floor_of(slack / dj + s_.int_tol);
      if (ub < w_.root_ub[j]) w_.root_ub[j] = ub;
    } else if (dj < -s_.dual_tol && finite(w_.root_ub[j])) {
      const T lb = w_.root_ub[j] - floor_of(slack / -dj + s_.int_tol);
      if (lb > w_.root_lb[j]) w_.root_lb[j] = lb;
    }
  }
}

template <typename T>
std::int32_t BranchAndBound<T>::alloc_node() noexcept {
  // Released slots first (LIFO), then untouched ones: the pool needs no initialisation pass.
  std::int32_t i;
  if (free_head_ >= 0) {
    i = free_head_;
    free_head_ = w_.nodes[i].parent;
  } else if (used_ < w_.max_nodes) {
    i = static_cast<std::int32_t>(used_++);
  } else {
    return -1;
  }
  w_.nodes[i] = Node<T>{};
  w_.nodes[i].state = NodeState::Open;
  ++open_;
  if (open_ > res_.max_open_nodes) res_.max_open_nodes = open_;
  return i;
}

template <typename T>
void BranchAndBound<T>::release(std::int32_t i) noexcept {
  // A finished node is freed; a parent whose last child went is freed too (iteratively).
  if (w_.nodes[i].state == NodeState::Open) --open_;
  while (i >= 0) {
    const std::int32_t parent = w_.nodes[i].parent;
    w_.nodes[i].state = NodeState::Free;
    w_.nodes[i].parent = free_head_;
    free_head_ = i;
    if (parent < 0) break;
    Node<T>& up = w_.nodes[parent];
    if (--up.live_children != 0) break;
    i = parent;
  }
}

template <typename T>
void BranchAndBound<T>::apply_bounds(std::int32_t i) noexcept {
  for (Index j = 0; j < n_; ++j) {
    w_.lb[j] = w_.root_lb[j];
    w_.ub[j] = w_.root_ub[j];
  }
  for (std::int32_t k = i; k >= 0; k = w_.nodes[k].parent) {
    const Node<T>& nd = w_.nodes[k];
    if (nd.var == kNoIndex) continue;
    if (nd.up != 0) {
      if (nd.value > w_.lb[nd.var]) w_.lb[nd.var] = nd.value;
    } else {
      if (nd.value < w_.ub[nd.var]) w_.ub[nd.var] = nd.value;
    }
  }
}

template <typename T>
LpStatus BranchAndBound<T>::solve_node_lp() noexcept {
  for (Index j = 0; j < n_; ++j) {
    if (w_.lb[j] > w_.ub[j]) return LpStatus::Infeasible;
  }
  lp_.sync_nonbasic();
  LpStatus st = lp_.solve_dual(cutoff());
  if (st == LpStatus::NeedPrimal || st == LpStatus::Numerical) {
    lp_.set_slack_basis();
    st = lp_.solve_primal();
    if (st == LpStatus::Optimal && prunable(lp_.objective())) st = LpStatus::Cutoff;
  }
  return st;
}

template <typename T>
T BranchAndBound<T>::best_open_bound() const noexcept {
  T b = infinity<T>();
  for (std::uint32_t i = 0; i < used_; ++i) {
    if (w_.nodes[i].state == NodeState::Open && w_.nodes[i].bound < b) b = w_.nodes[i].bound;
  }
  return b;
}

template <typename T>
std::int32_t BranchAndBound<T>::select_open() noexcept {
  std::int32_t best = -1;
  for (std::uint32_t u = 0; u < used_; ++u) {
    const auto i = static_cast<std::int32_t>(u);
    if (w_.nodes[i].state != NodeState::Open) continue;
    if (prunable(w_.nodes[i].bound)) {
      if (user_gap_prune(w_.nodes[i].bound)) gap_pruned_ = true;
      release(i);
      continue;
    }
    // Best bound; on equal bounds the deepest node (nearer to an integer point).
    if (best < 0 || w_.nodes[i].bound < w_.nodes[best].bound ||
        (w_.nodes[i].bound == w_.nodes[best].bound && w_.nodes[i].depth > w_.nodes[best].depth)) {
      best = i;
    }
  }
  return best;
}

template <typename T>
std::int32_t BranchAndBound<T>::branch_on(std::int32_t current, const Branch<T>& br) noexcept {
  const int children = (br.open[0] ? 1 : 0) + (br.open[1] ? 1 : 0);
  if (children == 0) {
    release(current);
    return -1;
  }
  std::int32_t child[2] = {-1, -1};
  for (std::uint32_t dir = 0; dir < 2; ++dir) {
    if (!br.open[dir]) continue;
    child[dir] = alloc_node();
    if (child[dir] < 0) {
      if (dir == 1 && child[0] >= 0) release(child[0]);
      return -2;
    }
  }
  const T v = br.value;
  const T frac = v - floor_of(v);
  Node<T>& nref = w_.nodes[current];
  nref.state = NodeState::Branched;
  nref.live_children = static_cast<std::uint16_t>(children);
  --open_;
  const auto depth = static_cast<std::uint16_t>(nref.depth + 1u);
  for (std::uint32_t dir = 0; dir < 2; ++dir) {
    if (child[dir] < 0) continue;
    Node<T>& c = w_.nodes[child[dir]];
    c.parent = current;
    c.var = br.var;
    c.up = static_cast<std::uint8_t>(dir);
    c.value = dir == 0 ? floor_of(v) : floor_of(v) + T(1);
    c.frac = br.measured ? T(0) : (dir == 0 ? frac : T(1) - frac);  // 0: no pseudocost update
    c.bound = br.bound[dir];
    c.depth = depth;
  }
  if (child[0] < 0) return child[1];
  if (child[1] < 0) return child[0];
  return frac >= T(0.5) ? child[1] : child[0];  // plunge towards the nearer integer
}

template void BranchAndBound<float>::tighten_from_root() noexcept;
template std::int32_t BranchAndBound<float>::alloc_node() noexcept;
template void BranchAndBound<float>::release(std::int32_t) noexcept;
template void BranchAndBound<float>::apply_bounds(std::int32_t) noexcept;
template LpStatus BranchAndBound<float>::solve_node_lp() noexcept;
template float BranchAndBound<float>::best_open_bound() const noexcept;
template std::int32_t BranchAndBound<float>::select_open() noexcept;
template std::int32_t BranchAndBound<float>::branch_on(std::int32_t, const Branch<float>&) noexcept;
template void BranchAndBound<double>::tighten_from_root() noexcept;
template std::int32_t BranchAndBound<double>::alloc_node() noexcept;
template void BranchAndBound<double>::release(std::int32_t) noexcept;
template void BranchAndBound<double>::apply_bounds(std::int32_t) noexcept;
template LpStatus BranchAndBound<double>::solve_node_lp() noexcept;
template double BranchAndBound<double>::best_open_bound() const noexcept;
template std::int32_t BranchAndBound<double>::select_open() noexcept;
template std::int32_t BranchAndBound<double>::branch_on(std::int32_t, const Branch<double>&) noexcept;

}  // namespace eta::milp::detail
