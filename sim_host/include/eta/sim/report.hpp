// Simulator output: the paper's Table II, the timing table, link statistics, JSON, SVG pictures.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "eta/sim/run.hpp"

namespace eta::sim {

struct RunReport {
  const Scenario* scenario = nullptr;
  SimOptions options;
  std::string loss_spec;
  std::vector<MethodResult> methods;
  std::uint64_t trace_hash = 0;  ///< over every method's trace
};

/// The method's name in the tables and the viewer ("CGO", "ETA w/Int.Dir.Tgt", ...).
const char* method_long_name(Method m);
void print_tables(const RunReport& r, std::ostream& os);
/// Every method's warnings (solves without an answer), one "PROGRAM: warning: ..." line each, at
/// most `limit` per method (then how many more). @return the number of warnings.
std::size_t print_warnings(const RunReport& r, const char* program, std::ostream& os, std::size_t limit = 20);
void write_json(const RunReport& r, std::ostream& os);
/// One SVG per step and method (step{N}_{method}.svg) and index.html, the viewer (viewer_html).
/// @return error or empty.
std::string write_svgs(const RunReport& r, const std::string& dir);
/// The run as one self-contained HTML page: every method's panel of the chosen step side by side
/// (slider, keys, play), trails, hover details, Tables I and II, the message table and charts.
std::string viewer_html(const RunReport& r);
/// The picture of one step (exposed for tests).
std::string step_svg(const Scenario& s, const MethodResult& m, std::size_t step_index);

}  // namespace eta::sim
