#include "eta/sim/cbc_bridge.hpp"

#include <chrono>
#include <vector>

#ifdef ETA_HAVE_CBC
#include <Cbc_C_Interface.h>
#endif

namespace eta::sim {

#ifdef ETA_HAVE_CBC
bool cbc_available() { return true; }

CbcOutcome solve_with_cbc(const eta::milp::ProblemView<double>& p, double time_limit_s) {
  const int n = p.cols(), m = p.rows();
  std::vector<int> start(static_cast<std::size_t>(n) + 1, 0), index(p.nnz());
  std::vector<double> value(p.nnz()), lb(static_cast<std::size_t>(n)), ub(static_cast<std::size_t>(n)),
      obj(static_cast<std::size_t>(n)), rlo(static_cast<std::size_t>(m)), rhi(static_cast<std::size_t>(m));
  for (std::uint32_t k = 0; k < p.nnz(); ++k) ++start[p.entry_col(k) + 1u];
  for (int j = 0; j < n; ++j) start[static_cast<std::size_t>(j) + 1] += start[static_cast<std::size_t>(j)];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (eta::milp::Index i = 0; i < m; ++i) {
    for (std::uint32_t k = p.row_begin(i); k < p.row_end(i); ++k) {
      const auto slot = static_cast<std::size_t>(fill[p.entry_col(k)]++);
      index[slot] = i;
      value[slot] = p.entry_value(k);
    }
    rlo[i] = p.row_lo(i);
    rhi[i] = p.row_hi(i);
  }
  for (eta::milp::Index j = 0; j < n; ++j) {
    lb[j] = p.col_lb(j);
    ub[j] = p.col_ub(j);
    obj[j] = p.cost(j);
  }
  Cbc_Model* model = Cbc_newModel();
  Cbc_loadProblem(model, n, m, start.data(), index.data(), value.data(), lb.data(), ub.data(), obj.data(),
                  rlo.data(), rhi.data());
  for (eta::milp::Index j = 0; j < n; ++j) {
    if (p.is_integer(j)) Cbc_setInteger(model, j);
  }
  Cbc_setObjSense(model, p.sense() == eta::milp::Sense::Maximize ? -1.0 : 1.0);
  Cbc_setLogLevel(model, 0);
  Cbc_setMaximumSeconds(model, time_limit_s);
  Cbc_setParameter(model, "threads", "1");
  // CBC 2.10.8's integer preprocessing returns non-optimal "optimal" answers and false
  // infeasibility on some of these instances (found by the cross-check, confirmed with the cbc
  // command line on the exported MPS): it stays off.
  Cbc_setParameter(model, "preprocess", "off");
  const auto t0 = std::chrono::steady_clock::now();
  Cbc_solve(model);
  const auto t1 = std::chrono::steady_clock::now();
  CbcOutcome out;
  out.ran = true;
  out.seconds = std::chrono::duration<double>(t1 - t0).count();
  out.optimal = Cbc_isProvenOptimal(model) != 0;
  out.infeasible = Cbc_isProvenInfeasible(model) != 0;
  out.objective = Cbc_getObjValue(model) + p.objective_offset();
  Cbc_deleteModel(model);
  return out;
}
#else
bool cbc_available() { return false; }
CbcOutcome solve_with_cbc(const eta::milp::ProblemView<double>&, double) { return CbcOutcome{}; }
#endif

}  // namespace eta::sim
