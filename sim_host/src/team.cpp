#include "eta/sim/team.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "eta/sim/simulator.hpp"
#include "eta/sim/truth.hpp"
#include "eta/wire/codec.hpp"

namespace eta::sim {

// ---- PhaseRadio ----

void PhaseRadio::begin_period(std::uint16_t round, double x, double y, double comm) {
  round_ = round;
  x_ = x;
  y_ = y;
  comm_ = comm;
  positions_.clear();
}

void PhaseRadio::poll() {
  std::uint8_t buf[256];
  for (;;) {
    port::RxMeta meta{};
    const std::int32_t n = inner_.ops->recv(inner_.ctx, buf, sizeof buf, &meta);
    if (n == 0) return;
    if (n < 0) {
      ++stats_.port_errors;
      if (n == port::error_code(Status::NoBufs)) continue;  // that datagram is gone; read on
      return;
    }
    ++stats_.received;
    const std::uint64_t number = arrived_[meta.sender]++;
    if (held_.size() >= kMaxHeld) {
      ++stats_.overflow;
      continue;
    }
    held_.push_back(Held{meta.sender, meta.rx_time_us, number, std::vector<std::uint8_t>(buf, buf + n)});
  }
}

void PhaseRadio::release(std::uint64_t boundary_us) {
  poll();
  // This phase's frames: received before the boundary (a frame that arrived later belongs to
  // the next phase, however soon this robot got round to reading it).
  std::vector<Held> now, later;
  for (Held& h : held_) (h.rx_us < boundary_us ? now : later).push_back(std::move(h));
  held_ = std::move(later);
  hand_over(now);
}

bool PhaseRadio::release_counts(const Counts& sent, const std::vector<Position>& exact) {
  poll();
  for (const auto& [id, n] : sent) {
    const auto it = arrived_.find(id);
    if (id != self_ && n > 0 && (it == arrived_.end() || it->second < n)) return false;
  }
  std::vector<Held> now, later;
  for (Held& h : held_) {
    const auto it = sent.find(h.sender);
    (it != sent.end() && h.n < it->second ? now : later).push_back(std::move(h));
  }
  held_ = std::move(later);
  exact_ = exact;
  hand_over(now);
  return true;
}

std::string link_models_supported(const LossModel& m) {
  if (m.distance > 0) return "distance:P needs the robots' true distance (the simulator's medium only)";
  if (m.partition_from >= 0) return "partition:A-B needs the robots' true positions (the simulator's medium only)";
  if (m.delay > 0) return "delay:P needs the medium's phase clock (the simulator's medium only)";
  return "";
}

void PhaseRadio::hand_over(std::vector<Held>& now) {
  // This phase's States first: they place their senders for the range gate.
  for (const Held& h : now) {
    wire::FrameView f;
    wire::StateMsg st;
    if (wire::parse_frame(h.bytes.data(), h.bytes.size(), f) != wire::Drop::None) continue;
    if (f.header.type != wire::MsgType::State || f.header.round != round_) continue;
    if (wire::decode_state(f, st) != wire::Drop::None) continue;
    positions_.push_back(Position{h.sender, static_cast<double>(st.pos.x), static_cast<double>(st.pos.y),
                                  static_cast<double>(st.comm)});
  }
  std::stable_sort(now.begin(), now.end(), [](const Held& a, const Held& b) {
    return a.sender != b.sender ? a.sender < b.sender : a.n < b.n;
  });
  ready_.erase(ready_.begin(), ready_.begin() + static_cast<std::ptrdiff_t>(next_));
  next_ = 0;
  for (Held& h : now) {
    if (gate_) {
      const std::vector<Position>& where = exact_.empty() ? positions_ : exact_;
      const auto it = std::find_if(where.begin(), where.end(), [&h](const Position& p) { return p.id == h.sender; });
      if (it == where.end()) {
        ++stats_.no_state;
        continue;
      }
      const double dx = it->x - x_, dy = it->y - y_, range = std::min(comm_, it->comm);
      if (dx * dx + dy * dy > range * range) {
        ++stats_.out_of_range;
        continue;
      }
    }
    // In range: the link models, as the medium applies them to this link's frame number n.
    const LinkFate fate = link_fate(links_, seed_, h.sender, self_, h.n, h.bytes.size(), false, 0, burst_bad_[h.sender]);
    if (fate.lost) {
      ++stats_.lost;
      continue;
    }
    if (fate.corrupt_bit >= 0) {
      const auto bit = static_cast<std::size_t>(fate.corrupt_bit);
      h.bytes[bit / 8] = static_cast<std::uint8_t>(h.bytes[bit / 8] ^ (1u << (bit % 8)));
      ++stats_.corrupted;
    }
    if (fate.twice) {
      ++stats_.duplicated;
      ready_.push_back(h);
    }
    ready_.push_back(std::move(h));
  }
}

const port::RadioOps& PhaseRadio::ops() {
  static const port::RadioOps table{
      nullptr,
      [](void* ctx, std::uint16_t dest, const std::uint8_t* f, std::size_t len) {
        auto* r = static_cast<PhaseRadio*>(ctx);
        r->stats_.max_sent = std::max(r->stats_.max_sent, len);
        ++r->stats_.sent;
        return r->inner_.ops->send(r->inner_.ctx, dest, f, len);
      },
      [](void* ctx, std::uint8_t* buf, std::size_t cap, port::RxMeta* meta) -> std::int32_t {
        auto* r = static_cast<PhaseRadio*>(ctx);
        if (r->next_ >= r->ready_.size()) return 0;
        const Held& h = r->ready_[r->next_++];
        if (h.bytes.size() > cap) return port::error_code(Status::NoBufs);
        std::memcpy(buf, h.bytes.data(), h.bytes.size());
        ++r->stats_.delivered;
        if (meta != nullptr) *meta = port::RxMeta{h.sender, 0, r->inner_.ops->now_us(r->inner_.ctx)};
        return static_cast<std::int32_t>(h.bytes.size());
      },
      [](void* ctx) {
        auto* r = static_cast<PhaseRadio*>(ctx);
        return r->inner_.ops->now_us(r->inner_.ctx);
      },
      [](void* ctx) {
        auto* r = static_cast<PhaseRadio*>(ctx);
        return r->inner_.ops->caps(r->inner_.ctx);
      }};
  return table;
}

// ---- node logs ----
// Format (text, one record per line, fields separated by single spaces):
//   eta_node_log 1 id ID method M steps S rounds R
//   step N before X Y after X Y blocked B violations V plan_us U late L frames F unsolved Z status S sensed K i.. claims C id..
//   telemetry frames_sent F bytes_sent B max_frame M dropped D.. (one per wire::Drop reason) out_of_range O no_state N port_errors E overflow V
//   end
// X, Y are hexadecimal floating-point literals (%a): exact.

namespace {

std::string hex(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

void list(std::ostringstream& os, const char* name, const std::vector<int>& v) {
  os << ' ' << name << ' ' << v.size();
  for (int x : v) os << ' ' << x;
}

class Fields {
 public:
  explicit Fields(const std::string& line) {
    std::istringstream is(line);
    std::string t;
    while (is >> t) tok_.push_back(t);
  }
  bool done() const { return at_ >= tok_.size(); }
  bool word(const char* w) { return at_ < tok_.size() && tok_[at_++] == w; }
  bool token(std::string& out) {
    if (at_ >= tok_.size()) return false;
    out = tok_[at_++];
    return true;
  }
  bool number(double& out) {
    if (at_ >= tok_.size()) return false;
    const std::string& t = tok_[at_++];
    char* end = nullptr;
    out = std::strtod(t.c_str(), &end);
    return !t.empty() && *end == '\0' && std::isfinite(out);
  }
  template <typename I>
  bool integer(I& out, long long lo, long long hi) {
    if (at_ >= tok_.size()) return false;
    const std::string& t = tok_[at_++];
    char* end = nullptr;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (t.empty() || *end != '\0' || v < lo || v > hi) return false;
    out = static_cast<I>(v);
    return true;
  }
  bool named(const char* w, double& out) { return word(w) && number(out); }
  template <typename I>
  bool named(const char* w, I& out, long long lo, long long hi) {
    return word(w) && integer(out, lo, hi);
  }
  bool named_list(const char* w, std::vector<int>& out) {
    std::size_t n = 0;
    if (!named(w, n, 0, 4096)) return false;
    out.resize(n);
    for (int& x : out) {
      if (!integer(x, -1, 65535)) return false;
    }
    return true;
  }

 private:
  std::vector<std::string> tok_;
  std::size_t at_ = 0;
};

constexpr long long kBig = 1LL << 53;

}  // namespace

std::string format_node_header(std::uint16_t id, const std::string& method, int steps, int rounds) {
  std::ostringstream os;
  os << "eta_node_log 1 id " << id << " method " << method << " steps " << steps << " rounds " << rounds << "\n";
  return os.str();
}

std::string format_node_step(const NodeStep& s) {
  std::ostringstream os;
  os << "step " << s.step << " before " << hex(s.before.x) << ' ' << hex(s.before.y) << " after " << hex(s.after.x) << ' '
     << hex(s.after.y) << " blocked " << (s.blocked ? 1 : 0) << " violations " << s.violations << " plan_us " << hex(s.plan_us)
     << " late " << s.deadline_misses << " frames " << s.frames_in << " unsolved " << s.unsolved << " status "
     << (s.last_status.empty() ? "-" : s.last_status);
  list(os, "sensed", s.sensed);
  list(os, "claims", s.claims);
  os << "\n";
  return os.str();
}

std::string format_node_footer(const NodeLog& t) {
  std::ostringstream os;
  os << "telemetry frames_sent " << t.frames_sent << " bytes_sent " << t.bytes_sent << " max_frame " << t.max_frame << " dropped";
  for (std::uint64_t d : t.dropped) os << ' ' << d;
  os << " out_of_range " << t.out_of_range << " no_state " << t.no_state << " port_errors " << t.port_errors << " overflow " << t.overflow
     << "\nend\n";
  return os.str();
}

std::string parse_node_log(const std::string& text, NodeLog& out) {
  out = NodeLog{};
  std::istringstream is(text);
  std::string line;
  int n = 0;
  bool header = false;
  while (std::getline(is, line)) {
    ++n;
    const std::string where = "line " + std::to_string(n) + ": ";
    if (out.complete) return where + "text after 'end'";
    Fields f(line);
    if (!header) {
      int version = 0, steps = 0, rounds = 0;
      if (!(f.word("eta_node_log") && f.integer(version, 1, 1) && f.named("id", out.id, 0, 65534) && f.word("method") &&
            f.token(out.method) && f.named("steps", steps, 1, 100000) && f.named("rounds", rounds, 1, 255) && f.done())) {
        return where + "expected 'eta_node_log 1 id ID method M steps S rounds R'";
      }
      header = true;
      continue;
    }
    if (line.rfind("step ", 0) == 0) {
      NodeStep s;
      int blocked = 0;
      const bool ok = f.named("step", s.step, 1, 100000) && f.word("before") && f.number(s.before.x) && f.number(s.before.y) &&
                      f.word("after") && f.number(s.after.x) && f.number(s.after.y) && f.named("blocked", blocked, 0, 1) &&
                      f.named("violations", s.violations, 0, 1000) && f.named("plan_us", s.plan_us) &&
                      f.named("late", s.deadline_misses, 0, 1000) && f.named("frames", s.frames_in, 0, kBig) &&
                      f.named("unsolved", s.unsolved, 0, 1000) && f.word("status") && f.token(s.last_status) &&
                      f.named_list("sensed", s.sensed) && f.named_list("claims", s.claims) && f.done();
      if (!ok) return where + "malformed step record";
      if (s.step != static_cast<int>(out.steps.size()) + 1) return where + "steps out of order";
      s.blocked = blocked != 0;
      out.steps.push_back(std::move(s));
    } else if (line.rfind("telemetry ", 0) == 0) {
      bool ok = f.word("telemetry") && f.named("frames_sent", out.frames_sent, 0, kBig) &&
                f.named("bytes_sent", out.bytes_sent, 0, kBig) && f.named("max_frame", out.max_frame, 0, 255) && f.word("dropped");
      for (std::uint64_t& d : out.dropped) ok = ok && f.integer(d, 0, kBig);
      ok = ok && f.named("out_of_range", out.out_of_range, 0, kBig) && f.named("no_state", out.no_state, 0, kBig) &&
           f.named("port_errors", out.port_errors, 0, kBig) && f.named("overflow", out.overflow, 0, kBig) && f.done();
      if (!ok) return where + "malformed telemetry record";
    } else if (line == "end") {
      out.complete = true;
    } else {
      return where + "unknown record";
    }
  }
  if (!header) return "empty log";
  return "";
}

// ---- the team's result ----

std::string assemble_team(const Scenario& s, Method m, const SimOptions& o, const std::vector<NodeLog>& logs,
                          MethodResult& out) {
  out = MethodResult{};
  out.method = m;
  const std::size_t n = s.robots.size();
  std::vector<const NodeLog*> of(n, nullptr);
  for (const NodeLog& l : logs) {
    std::size_t i = 0;
    while (i < n && s.robots[i].id != l.id) ++i;
    if (i == n) return "a log of robot " + std::to_string(l.id) + ", which the scenario does not have";
    if (of[i] != nullptr) return "two logs of robot " + std::to_string(l.id);
    if (static_cast<int>(l.steps.size()) < o.steps) {
      return "robot " + std::to_string(l.id) + " logged " + std::to_string(l.steps.size()) + " of " + std::to_string(o.steps) + " periods";
    }
    of[i] = &l;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (of[i] == nullptr) return "no log of robot " + std::to_string(s.robots[i].id);
  }
  Truth tr(s);
  std::uint64_t frames = 0, bytes = 0;
  for (std::size_t i = 0; i < n; ++i) {
    frames += of[i]->frames_sent;
    out.robot_frames_sent.push_back(of[i]->frames_sent);
    std::uint64_t received = 0;
    for (const NodeStep& ns : of[i]->steps) received += ns.frames_in;
    out.robot_frames_received.push_back(received);
    bytes += of[i]->bytes_sent;
    out.max_frame_bytes = std::max<std::size_t>(out.max_frame_bytes, of[i]->max_frame);
    for (std::size_t d = 0; d < static_cast<std::size_t>(wire::Drop::kCount); ++d) out.frames_dropped[d] += of[i]->dropped[d];
  }
  for (int step = 1; step <= o.steps; ++step) {
    StepRecord rec;
    rec.step = step;
    std::vector<bool> known(s.targets.size(), false);
    std::map<int, int> claimers;
    for (std::size_t i = 0; i < n; ++i) {
      const NodeStep& ns = of[i]->steps[static_cast<std::size_t>(step - 1)];
      tr.pos[i] = ns.before;
      tr.sense_obstacles(i);  // what it sensed at the start of the step, as in the simulator
      rec.before.push_back(ns.before);
      rec.after.push_back(ns.after);
      for (int k : ns.sensed) {
        if (k < 0 || static_cast<std::size_t>(k) >= known.size()) return "robot " + std::to_string(s.robots[i].id) + ": bad target index";
        known[static_cast<std::size_t>(k)] = true;
      }
      for (int id : ns.claims) ++claimers[id];
      rec.blocked += ns.blocked ? 1 : 0;
      rec.unsolved += ns.unsolved;
      for (std::size_t k = 0; k < static_cast<std::size_t>(milp::MilpStatus::kCount); ++k) {
        if (ns.last_status == milp::to_string(static_cast<milp::MilpStatus>(k))) {  // what the node logged
          GroupSolve g;
          g.step = step;
          g.group = s.robots[i].id;
          g.robots = 0;  // not logged (nor nodes, objective, bound: the gap is unknown)
          g.gap = std::numeric_limits<double>::infinity();
          g.status = static_cast<milp::MilpStatus>(k);
          g.time_us = ns.plan_us;
          g.robot_ids.push_back(s.robots[i].id);
          out.solves.push_back(g);
        }
      }
      if (ns.unsolved > 0) {
        out.warnings.push_back(method_name(m) + std::string(" step ") + std::to_string(step) + " robot " +
                               std::to_string(s.robots[i].id) + ": " + std::to_string(ns.unsolved) +
                               " solve(s) without an answer (last: " + ns.last_status +
                               "): plan() keeps it where it is, a re-solve keeps its plan");
      }
      rec.violations += ns.violations;
      rec.plan_us.push_back(ns.plan_us);
      out.plan_us.push_back(ns.plan_us);
      out.link_total.delivered += ns.frames_in;
    }
    rec.conflicts = claim_conflicts(s, claimers);
    for (std::size_t k = 0; k < known.size(); ++k) rec.known += known[k] ? 1 : 0;
    for (std::size_t i = 0; i < n; ++i) {
      tr.pos[i] = rec.after[i];
      tr.mark_explored(i);
    }
    score_step(tr, step, known, rec);
    out.violations += rec.violations;
    out.conflicts += rec.conflicts;
    out.blocked += rec.blocked;
    out.steps.push_back(std::move(rec));
  }
  out.link_total.sent = out.link_total.delivered;
  out.frames_per_robot_period = static_cast<double>(frames) / static_cast<double>(n * static_cast<std::size_t>(o.steps));
  out.bytes_per_robot_period = static_cast<double>(bytes) / static_cast<double>(n * static_cast<std::size_t>(o.steps));
  out.trace_hash = trace_hash(out, 0);
  return "";
}

std::string compare_allocation(const Scenario& s, const MethodResult& a, const MethodResult& b) {
  std::ostringstream os;
  int differences = 0;
  if (a.steps.size() != b.steps.size()) return "different step counts";
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    const StepRecord& x = a.steps[k];
    const StepRecord& y = b.steps[k];
    if (x.covered != y.covered || x.known != y.known) {
      os << "step " << x.step << ": covered/known " << x.covered << "/" << x.known << " vs " << y.covered << "/" << y.known << "\n";
      ++differences;
    }
    for (std::size_t i = 0; i < x.after.size() && i < y.after.size(); ++i) {
      if (std::memcmp(&x.after[i], &y.after[i], sizeof(Point2d)) != 0 && differences < 20) {
        os << "step " << x.step << " robot " << s.robots[i].id << ": (" << x.after[i].x << ", " << x.after[i].y << ") vs ("
           << y.after[i].x << ", " << y.after[i].y << ")\n";
        ++differences;
      }
    }
  }
  return os.str();
}

}  // namespace eta::sim
