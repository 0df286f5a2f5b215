// Host-only MILP file I/O (standard library allowed): an MPS reader (free and fixed format) into
// a named host model, loading that model into eta's fixed-capacity Problem, and MPS / CPLEX-LP
// writers for any eta Problem (so CBC or GLPK can check what eta solves).
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "eta/milp/model.hpp"

namespace eta::sim {

/// A MILP as read from a file, with names; rows hold their nonzeros.
struct HostMilp {
  struct Col {
    std::string name;
    double lb = 0, ub = eta::milp::infinity<double>(), cost = 0;
    bool integer = false;
  };
  struct Row {
    std::string name;
    double lo = -eta::milp::infinity<double>(), hi = eta::milp::infinity<double>();
    std::vector<std::pair<std::uint32_t, double>> entries;  // (column, value)
  };
  std::string name;
  bool maximize = false;
  double objective_offset = 0;
  std::vector<Col> cols;
  std::vector<Row> rows;
};

/// Reads MPS text. @return empty on success, else "line N: what is wrong".
std::string read_mps(const std::string& text, HostMilp& out);
/// Reads an MPS file. @return empty on success, else "FILE:N: what is wrong" (or a read error).
std::string read_mps_file(const std::string& path, HostMilp& out);

/// Copies m into p (cleared first). @return p.build_status() (CapacityExceeded if it does not fit).
template <typename T>
eta::Status load(const HostMilp& m, eta::milp::ProblemView<T>& p);

/// Writes p as free MPS / CPLEX LP. Names: C<j> and R<i> unless `names` supplies them.
template <typename T>
void write_mps(const eta::milp::ProblemView<T>& p, std::ostream& os, const HostMilp* names = nullptr);
template <typename T>
void write_lp(const eta::milp::ProblemView<T>& p, std::ostream& os, const HostMilp* names = nullptr);

}  // namespace eta::sim
