#include "eta/sim/cbc_bridge.hpp"

#include "eta/sim/child_process.hpp"

#include <cerrno>
#include <cstdio>
#include <chrono>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#ifdef ETA_HAVE_CBC
#include <Cbc_C_Interface.h>
#endif

namespace eta::sim {

#ifdef ETA_HAVE_CBC
bool cbc_available() { return true; }

namespace {

CbcOutcome solve_in_process(const eta::milp::ProblemView<double>& p, double time_limit_s) {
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

}  // namespace

// CBC 2.10.8 (Debian) aborts the process on some of these MILPs (CLP's assertion in
// ClpSimplexDual::dualColumn0, seen on local MILPs of the paper run): each solve runs in a child
// process, so such a MILP is reported as crashed instead of ending the caller.
CbcOutcome solve_with_cbc(const eta::milp::ProblemView<double>& p, double time_limit_s) {
  ChildProcess child;
  const std::string e = child.fork_call(
      [&](int result_fd) {
        const CbcOutcome out = solve_in_process(p, time_limit_s);
        const auto* bytes = reinterpret_cast<const char*>(&out);
        std::size_t done = 0;
        while (done < sizeof out) {
          const ssize_t k = ::write(result_fd, bytes + done, sizeof out - done);
          if (k <= 0) break;
          done += static_cast<std::size_t>(k);
        }
        return done == sizeof out ? 0 : 1;
      },
      SpawnOptions{});
  if (!e.empty()) return solve_in_process(p, time_limit_s);
  CbcOutcome out;
  auto* bytes = reinterpret_cast<char*>(&out);
  std::size_t got = 0;
  while (got < sizeof out) {
    const ssize_t k = ::read(child.result_fd(), bytes + got, sizeof out - got);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    got += static_cast<std::size_t>(k);
  }
  child.close_out();
  if (!child.wait(-1) || got != sizeof out || !child.succeeded()) {
    out = CbcOutcome{};
    out.ran = true;
    out.crashed = true;
  }
  return out;
}
#else
bool cbc_available() { return false; }
CbcOutcome solve_with_cbc(const eta::milp::ProblemView<double>&, double) { return CbcOutcome{}; }
#endif

}  // namespace eta::sim
