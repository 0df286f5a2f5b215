#include "eta/sim/milp_io.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace eta::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream is(line);
  std::string tok;
  while (is >> tok) out.push_back(tok);
  return out;
}

// Fixed MPS fields: columns 2-3, 5-12, 15-22, 25-36, 40-47, 50-61 (1-based).
std::vector<std::string> split_fixed(const std::string& line) {
  static const int kStart[] = {1, 4, 14, 24, 39, 49};
  static const int kLen[] = {2, 8, 8, 12, 8, 12};
  std::vector<std::string> out;
  for (int f = 0; f < 6; ++f) {
    if (static_cast<std::size_t>(kStart[f]) >= line.size()) break;
    std::string s = line.substr(static_cast<std::size_t>(kStart[f]), static_cast<std::size_t>(kLen[f]));
    const auto b = s.find_first_not_of(' ');
    const auto e = s.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? std::string() : s.substr(b, e - b + 1));
  }
  while (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

bool parse_number(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*v);
}

enum class Section { None, Name, Rows, Cols, Rhs, Ranges, Bounds, End };

/// The state of one read_mps(): the model so far and what its sections refer back to.
struct Reader {
  HostMilp& m;
  std::unordered_map<std::string, std::int64_t> row_index;  // -1: objective, -2: other free rows
  std::unordered_map<std::string, std::uint32_t> col_index;
  std::vector<char> row_type;
  std::vector<double> rhs;
  std::vector<double> range;  // NaN: no RANGES entry
  std::vector<std::vector<std::pair<std::uint32_t, double>>> col_entries;  // per column (row, value)
  std::string objective;
  bool in_integer = false;
  Section sec = Section::None;
  bool saw_rows = false, saw_columns = false;
  int line_no = 0;
  std::string err(const std::string& what) const { return "line " + std::to_string(line_no) + ": " + what; }
};

/// A section header line (tokens t); OBJSENSE may take its value from the next line of is.
std::string section_line(Reader& rd, const std::vector<std::string>& t, std::istream& is) {
  const std::string& s = t[0];
  if (s == "NAME") {
    rd.sec = Section::Name;
    rd.m.name = t.size() > 1 ? t[1] : "";
  } else if (s == "ROWS") {
    rd.sec = Section::Rows;
    rd.saw_rows = true;
  } else if (s == "COLUMNS") {
    rd.sec = Section::Cols;
    rd.saw_columns = true;
  } else if (s == "RHS") {
    rd.sec = Section::Rhs;
  } else if (s == "RANGES") {
    rd.sec = Section::Ranges;
  } else if (s == "BOUNDS") {
    rd.sec = Section::Bounds;
  } else if (s == "OBJSENSE") {
    rd.sec = Section::Name;
    if (t.size() > 1) {
      rd.m.maximize = t[1] == "MAX" || t[1] == "MAXIMIZE";
    } else {
      std::string next;
      if (std::getline(is, next)) {
        ++rd.line_no;
        const auto u = split(next);
        rd.m.maximize = !u.empty() && (u[0] == "MAX" || u[0] == "MAXIMIZE");
      }
    }
  } else if (s == "ENDATA") {
    rd.sec = Section::End;
  } else {
    return rd.err("unknown section '" + s + "'");
  }
  return {};
}

std::string rows_line(Reader& rd, const std::vector<std::string>& t) {
  HostMilp& m = rd.m;
  if (t.size() != 2) return rd.err("ROWS needs a type and a name");
  const std::string& type = t[0];
  if (type != "N" && type != "E" && type != "L" && type != "G") return rd.err("unknown row type '" + type + "'");
  if (rd.row_index.count(t[1]) != 0) return rd.err("duplicate row '" + t[1] + "'");
  if (type == "N") {
    if (rd.objective.empty()) {
      rd.objective = t[1];
      rd.row_index[t[1]] = -1;
    } else {
      rd.row_index[t[1]] = -2;
    }
    return {};
  }
  rd.row_index[t[1]] = static_cast<std::int64_t>(m.rows.size());
  HostMilp::Row r;
  r.name = t[1];
  m.rows.push_back(r);
  rd.row_type.push_back(type[0]);
  rd.rhs.push_back(0.0);
  rd.range.push_back(std::numeric_limits<double>::quiet_NaN());
  return {};
}

std::string columns_line(Reader& rd, const std::vector<std::string>& t) {
  HostMilp& m = rd.m;
  if (t.size() >= 3 && t[1] == "'MARKER'") {
    if (t[2] == "'INTORG'") rd.in_integer = true;
    else if (t[2] == "'INTEND'") rd.in_integer = false;
    else return rd.err("unknown marker " + t[2]);
    return {};
  }
  if (t.size() != 3 && t.size() != 5) return rd.err("COLUMNS line needs a column and 1 or 2 (row, value) pairs");
  std::pair<std::int64_t, double> pairs[2];
  const std::size_t npairs = (t.size() - 1) / 2;
  for (std::size_t k = 0; k < npairs; ++k) {
    if (!parse_number(t[2 * k + 2], &pairs[k].second)) return rd.err("bad number '" + t[2 * k + 2] + "'");
    const auto r = rd.row_index.find(t[2 * k + 1]);
    if (r == rd.row_index.end()) return rd.err("unknown row '" + t[2 * k + 1] + "'");
    pairs[k].first = r->second;
  }
  auto it = rd.col_index.find(t[0]);
  std::uint32_t j;
  if (it == rd.col_index.end()) {
    j = static_cast<std::uint32_t>(m.cols.size());
    rd.col_index[t[0]] = j;
    HostMilp::Col c;
    c.name = t[0];
    c.integer = rd.in_integer;
    m.cols.push_back(c);
    rd.col_entries.emplace_back();
  } else {
    j = it->second;
    if (j + 1 != m.cols.size()) return rd.err("column '" + t[0] + "' is not contiguous");
  }
  for (std::size_t k = 0; k < npairs; ++k) {
    if (pairs[k].first == -1) m.cols[j].cost += pairs[k].second;
    else if (pairs[k].first >= 0) rd.col_entries[j].emplace_back(static_cast<std::uint32_t>(pairs[k].first), pairs[k].second);
  }
  return {};
}

std::string rhs_or_ranges_line(Reader& rd, std::vector<std::string> t) {
  if (t.size() == 2 || t.size() == 4) t.insert(t.begin(), "");  // the set name is optional
  if (t.size() != 3 && t.size() != 5) return rd.err("RHS/RANGES line needs (row, value) pairs");
  for (std::size_t k = 1; k + 1 < t.size(); k += 2) {
    double v;
    if (!parse_number(t[k + 1], &v)) return rd.err("bad number '" + t[k + 1] + "'");
    const auto r = rd.row_index.find(t[k]);
    if (r == rd.row_index.end()) return rd.err("unknown row '" + t[k] + "'");
    if (r->second == -1) {
      if (rd.sec == Section::Rhs) rd.m.objective_offset = -v;
      continue;
    }
    if (r->second < 0) continue;
    const auto i = static_cast<std::size_t>(r->second);
    (rd.sec == Section::Rhs ? rd.rhs : rd.range)[i] = v;
  }
  return {};
}

std::string bounds_line(Reader& rd, std::vector<std::string> t) {
  // type [set] column [value]; FR, MI, PL and BV need no value.
  const bool no_value = t[0] == "FR" || t[0] == "MI" || t[0] == "PL" || t[0] == "BV";
  if (t.size() == (no_value ? 2u : 3u)) t.insert(t.begin() + 1, "");
  if (no_value && t.size() == 3) t.push_back("0");
  if (t.size() != 4) return rd.err("BOUNDS line needs a type, a column and a value");
  const std::string& type = t[0];
  const auto c = rd.col_index.find(t[2]);
  if (c == rd.col_index.end()) return rd.err("unknown column '" + t[2] + "'");
  HostMilp::Col& col = rd.m.cols[c->second];
  double v = 0;
  const bool needs_value = type == "UP" || type == "LO" || type == "FX" || type == "LI" || type == "UI";
  if (needs_value && !parse_number(t[3], &v)) return rd.err("bad bound value '" + t[3] + "'");
  if (type == "UP" || type == "UI") {
    col.ub = v;
    if (v < 0 && col.lb == 0) col.lb = -kInf;
    if (type == "UI") col.integer = true;
  } else if (type == "LO" || type == "LI") {
    col.lb = v;
    if (type == "LI") col.integer = true;
  } else if (type == "FX") {
    col.lb = col.ub = v;
  } else if (type == "FR") {
    col.lb = -kInf;
    col.ub = kInf;
  } else if (type == "MI") {
    col.lb = -kInf;
  } else if (type == "PL") {
    col.ub = kInf;
  } else if (type == "BV") {
    col.lb = 0;
    col.ub = 1;
    col.integer = true;
  } else {
    return rd.err("unsupported bound type '" + type + "'");
  }
  return {};
}

/// One data line's tokens, by the current section.
std::string data_line(Reader& rd, const std::vector<std::string>& t) {
  if (t.empty()) return rd.err("empty data line");  // "   1" read as fixed MPS: columns 2-3 blank, no field 2
  switch (rd.sec) {
    case Section::Rows: return rows_line(rd, t);
    case Section::Cols: return columns_line(rd, t);
    case Section::Rhs:
    case Section::Ranges: return rhs_or_ranges_line(rd, t);
    case Section::Bounds: return bounds_line(rd, t);
    case Section::Name: return {};
    default: return rd.err("data outside a section");
  }
}

/// Row bounds from type, RHS and RANGES; the column-wise entries into the rows.
std::string finish_model(Reader& rd) {
  HostMilp& m = rd.m;
  for (std::size_t i = 0; i < m.rows.size(); ++i) {
    HostMilp::Row& r = m.rows[i];
    const double range = rd.range[i];
    const bool ranged = !std::isnan(range);
    const double b = rd.rhs[i];
    switch (rd.row_type[i]) {
      case 'E':
        r.lo = ranged && range < 0 ? b + range : b;
        r.hi = ranged && range > 0 ? b + range : b;
        break;
      case 'L':
        r.hi = b;
        r.lo = ranged ? b - std::fabs(range) : -kInf;
        break;
      default:  // 'G'
        r.lo = b;
        r.hi = ranged ? b + std::fabs(range) : kInf;
        break;
    }
  }
  for (std::size_t j = 0; j < m.cols.size(); ++j) {
    if (!(m.cols[j].lb <= m.cols[j].ub)) return "column '" + m.cols[j].name + "': lower bound above upper bound";
    for (const auto& e : rd.col_entries[j]) m.rows[e.first].entries.emplace_back(static_cast<std::uint32_t>(j), e.second);
  }
  return {};
}

}  // namespace

std::string read_mps(const std::string& text, HostMilp& out) {
  HostMilp m;
  Reader rd{m, {}, {}, {}, {}, {}, {}, {}, false, Section::None, false, false, 0};
  std::istringstream is(text);
  std::string raw;
  while (std::getline(is, raw)) {
    ++rd.line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (raw.empty() || raw[0] == '*') continue;
    if (raw.find_first_not_of(" \t") == std::string::npos) continue;
    if (split(raw).empty()) continue;  // only other white space (\v, \f): a blank line
    if (raw[0] != ' ' && raw[0] != '\t') {
      const std::string e = section_line(rd, split(raw), is);
      if (!e.empty()) return e;
      if (rd.sec == Section::End) break;
      continue;
    }
    // A data line is read as free MPS first, then (names with blanks) as fixed MPS.
    std::string e = data_line(rd, split(raw));
    if (!e.empty()) {
      std::vector<std::string> f = split_fixed(raw);
      if (rd.sec != Section::Rows && rd.sec != Section::Bounds && !f.empty() && f[0].empty()) f.erase(f.begin());
      if (data_line(rd, f).empty()) e.clear();
    }
    if (!e.empty()) return e;
  }
  if (!rd.saw_rows || !rd.saw_columns) return "line " + std::to_string(rd.line_no) + ": missing ROWS or COLUMNS section";
  if (rd.sec != Section::End) return "line " + std::to_string(rd.line_no) + ": missing ENDATA";
  const std::string e = finish_model(rd);
  if (!e.empty()) return e;
  out = std::move(m);
  return {};
}

std::string read_mps_file(const std::string& path, HostMilp& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return path + ": cannot open";
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string e = read_mps(ss.str(), out);
  if (e.empty()) return e;
  return path + ":" + (e.rfind("line ", 0) == 0 ? e.substr(5) : e);
}

template <typename T>
eta::Status load(const HostMilp& m, eta::milp::ProblemView<T>& p) {
  p.clear();
  p.set_sense(m.maximize ? eta::milp::Sense::Maximize : eta::milp::Sense::Minimize);
  p.set_objective_offset(static_cast<T>(m.objective_offset));
  for (const auto& c : m.cols) {
    (void)p.add_col(static_cast<T>(c.lb), static_cast<T>(c.ub), static_cast<T>(c.cost),
                    c.integer ? eta::milp::ColType::Integer : eta::milp::ColType::Continuous);
  }
  std::vector<eta::milp::Entry<T>> buf;
  for (const auto& r : m.rows) {
    buf.clear();
    for (const auto& e : r.entries) {
      if (e.first >= 0xFFFF) return eta::Status::CapacityExceeded;
      buf.push_back({static_cast<eta::milp::Index>(e.first), static_cast<T>(e.second)});
    }
    (void)p.add_row(eta::Span<const eta::milp::Entry<T>>(buf.data(), buf.size()), static_cast<T>(r.lo),
                    static_cast<T>(r.hi));
  }
  return p.build_status();
}

namespace {
std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
template <typename T>
std::string col_name(const HostMilp* names, std::uint32_t j) {
  if (names != nullptr && j < names->cols.size()) return names->cols[j].name;
  return "C" + std::to_string(j);
}
template <typename T>
std::string row_name(const HostMilp* names, std::uint32_t i) {
  if (names != nullptr && i < names->rows.size()) return names->rows[i].name;
  return "R" + std::to_string(i);
}
}  // namespace

namespace {
/// A name padded to the fixed-MPS field width (8) and its separator: fixed-format readers (CBC's
/// CoinMpsIO decides by the columns) and free-format readers both accept the result.
std::string fld(const std::string& s) { return s.size() >= 8 ? s + "  " : s + std::string(10 - s.size(), ' '); }
}  // namespace

template <typename T>
void write_mps(const eta::milp::ProblemView<T>& p, std::ostream& os, const HostMilp* names) {
  const double inf = kInf;
  os << "NAME " << (names != nullptr && !names->name.empty() ? names->name : std::string("ETA")) << "\n";
  if (p.sense() == eta::milp::Sense::Maximize) os << "OBJSENSE\n    MAX\n";
  os << "ROWS\n N  OBJ\n";
  for (eta::milp::Index i = 0; i < p.rows(); ++i) {
    const double lo = static_cast<double>(p.row_lo(i)), hi = static_cast<double>(p.row_hi(i));
    const char* type = lo == hi ? "E" : (lo == -inf ? (hi == inf ? "N" : "L") : "G");
    os << " " << type << "  " << row_name<T>(names, i) << "\n";
  }
  // Column-wise entries.
  std::vector<std::vector<std::pair<std::uint32_t, double>>> cols(p.cols());
  for (eta::milp::Index i = 0; i < p.rows(); ++i) {
    for (std::uint32_t k = p.row_begin(i); k < p.row_end(i); ++k) {
      cols[p.entry_col(k)].emplace_back(i, static_cast<double>(p.entry_value(k)));
    }
  }
  os << "COLUMNS\n";
  bool in_int = false;
  int marker = 0;
  for (eta::milp::Index j = 0; j < p.cols(); ++j) {
    const bool integer = p.is_integer(j);
    if (integer != in_int) {
      os << "    MARKER" << marker++ << " 'MARKER' " << (integer ? "'INTORG'" : "'INTEND'") << "\n";
      in_int = integer;
    }
    const std::string cn = col_name<T>(names, j);
    os << "    " << fld(cn) << fld("OBJ") << num(static_cast<double>(p.cost(j))) << "\n";
    for (const auto& e : cols[j]) os << "    " << fld(cn) << fld(row_name<T>(names, e.first)) << num(e.second) << "\n";
  }
  if (in_int) os << "    MARKER" << marker++ << " 'MARKER' 'INTEND'\n";
  os << "RHS\n";
  if (p.objective_offset() != T(0)) os << "    " << fld("RHS") << fld("OBJ") << num(-static_cast<double>(p.objective_offset())) << "\n";
  for (eta::milp::Index i = 0; i < p.rows(); ++i) {
    const double lo = static_cast<double>(p.row_lo(i)), hi = static_cast<double>(p.row_hi(i));
    const double rhs = lo == hi ? lo : (lo == -inf ? hi : lo);
    if (std::isfinite(rhs) && rhs != 0) os << "    " << fld("RHS") << fld(row_name<T>(names, i)) << num(rhs) << "\n";
  }
  os << "RANGES\n";
  for (eta::milp::Index i = 0; i < p.rows(); ++i) {
    const double lo = static_cast<double>(p.row_lo(i)), hi = static_cast<double>(p.row_hi(i));
    if (lo != hi && lo != -inf && hi != inf) os << "    " << fld("RNG") << fld(row_name<T>(names, i)) << num(hi - lo) << "\n";
  }
  os << "BOUNDS\n";
  for (eta::milp::Index j = 0; j < p.cols(); ++j) {
    const double lb = static_cast<double>(p.col_lb(j)), ub = static_cast<double>(p.col_ub(j));
    const std::string cn = col_name<T>(names, j);
    const std::string b = fld("BND") + fld(cn);
    if (lb == ub) {
      os << " FX " << b << num(lb) << "\n";
      continue;
    }
    if (lb == -inf && ub == inf) {
      os << " FR " << b << "\n";
      continue;
    }
    if (lb == -inf) os << " MI " << b << "\n";
    else if (lb != 0 || p.is_integer(j)) os << " LO " << b << num(lb) << "\n";
    if (ub != inf) os << " UP " << b << num(ub) << "\n";
    else if (p.is_integer(j)) os << " PL " << b << "\n";
  }
  os << "ENDATA\n";
}

template <typename T>
void write_lp(const eta::milp::ProblemView<T>& p, std::ostream& os, const HostMilp* names) {
  const double inf = kInf;
  auto term = [&](double v, const std::string& name, bool first) {
    std::string s;
    if (v < 0) s = first ? "- " : " - ";
    else s = first ? "" : " + ";
    return s + num(std::fabs(v)) + " " + name;
  };
  os << (p.sense() == eta::milp::Sense::Maximize ? "Maximize\n" : "Minimize\n") << " obj:";
  bool first = true;
  for (eta::milp::Index j = 0; j < p.cols(); ++j) {
    if (p.cost(j) == T(0)) continue;
    os << (first ? " " : "") << term(static_cast<double>(p.cost(j)), col_name<T>(names, j), first);
    first = false;
  }
  if (p.objective_offset() != T(0) || first) {
    // LP format has no constant: a fixed column carries the offset.
    os << (first ? " " : " + ") << num(static_cast<double>(p.objective_offset())) << " eta_one";
  }
  os << "\nSubject To\n";
  for (eta::milp::Index i = 0; i < p.rows(); ++i) {
    const double lo = static_cast<double>(p.row_lo(i)), hi = static_cast<double>(p.row_hi(i));
    std::string lhs;
    bool f = true;
    for (std::uint32_t k = p.row_begin(i); k < p.row_end(i); ++k) {
      lhs += term(static_cast<double>(p.entry_value(k)), col_name<T>(names, p.entry_col(k)), f);
      f = false;
    }
    if (f) lhs = "0 eta_one";
    const std::string rn = row_name<T>(names, i);
    if (lo == hi) {
      os << " " << rn << ": " << lhs << " = " << num(lo) << "\n";
    } else {
      if (lo != -inf) os << " " << rn << (hi != inf ? "_lo" : "") << ": " << lhs << " >= " << num(lo) << "\n";
      if (hi != inf) os << " " << rn << (lo != -inf ? "_hi" : "") << ": " << lhs << " <= " << num(hi) << "\n";
    }
  }
  os << "Bounds\n";
  for (eta::milp::Index j = 0; j < p.cols(); ++j) {
    const double lb = static_cast<double>(p.col_lb(j)), ub = static_cast<double>(p.col_ub(j));
    const std::string cn = col_name<T>(names, j);
    if (lb == -inf && ub == inf) os << " " << cn << " free\n";
    else if (lb == ub) os << " " << cn << " = " << num(lb) << "\n";
    else os << " " << (lb == -inf ? std::string("-inf") : num(lb)) << " <= " << cn << " <= "
            << (ub == inf ? std::string("+inf") : num(ub)) << "\n";
  }
  os << " eta_one = 1\n";
  bool any_int = false;
  for (eta::milp::Index j = 0; j < p.cols(); ++j) any_int = any_int || p.is_integer(j);
  if (any_int) {
    os << "General\n";
    for (eta::milp::Index j = 0; j < p.cols(); ++j) {
      if (p.is_integer(j)) os << " " << col_name<T>(names, j) << "\n";
    }
  }
  os << "End\n";
}

template eta::Status load(const HostMilp&, eta::milp::ProblemView<float>&);
template eta::Status load(const HostMilp&, eta::milp::ProblemView<double>&);
template void write_mps(const eta::milp::ProblemView<float>&, std::ostream&, const HostMilp*);
template void write_mps(const eta::milp::ProblemView<double>&, std::ostream&, const HostMilp*);
template void write_lp(const eta::milp::ProblemView<float>&, std::ostream&, const HostMilp*);
template void write_lp(const eta::milp::ProblemView<double>&, std::ostream&, const HostMilp*);

}  // namespace eta::sim
