// Host-only bridge to CBC (coinor-libcbc-dev) through its C API: solves an eta Problem in the
// same process, for cross-checks and benchmarks. cbc_available() is false when eta was built
// without CBC; solve_with_cbc then reports ran = false.
#pragma once
#include "eta/milp/model.hpp"

namespace eta::sim {

struct CbcOutcome {
  bool ran = false;         ///< CBC was available and ran
  bool optimal = false;     ///< proven optimal
  bool infeasible = false;  ///< proven infeasible
  double objective = 0;     ///< in the problem's sense, offset included
  double seconds = 0;       ///< wall time of Cbc_solve (load excluded)
  bool crashed = false;     ///< CBC ended its process (an assertion of CLP's, a signal): no answer
};

bool cbc_available();
CbcOutcome solve_with_cbc(const eta::milp::ProblemView<double>& p, double time_limit_s = 60.0);

}  // namespace eta::sim
