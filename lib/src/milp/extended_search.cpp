// The opt-in stages' table: naming extended_search<T>() is what links domain.cpp, pump.cpp and
// strong_branching.cpp into a program.
#include "search.hpp"

namespace eta::milp {

template <typename T>
const SearchExtensions<T>* extended_search() noexcept {
  static constexpr SearchExtensions<T> kStages{&detail::BranchAndBound<T>::probe,
                                               &detail::BranchAndBound<T>::propagate_node,
                                               &detail::BranchAndBound<T>::pump,
                                               &detail::BranchAndBound<T>::strong_branch};
  return &kStages;
}

template const SearchExtensions<float>* extended_search() noexcept;
template const SearchExtensions<double>* extended_search() noexcept;

}  // namespace eta::milp
