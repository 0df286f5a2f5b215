// The ETA methods: every robot's planner on the simulated medium, period by period.
#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

#include "eta/model/explored.hpp"
#include "eta/model/geometry.hpp"
#include "sim_internal.hpp"

namespace eta::sim::internal {
namespace {

/// One ETA run: every robot's planner on the simulated medium, period by period (start(), then
/// per step: begin_step(), share, plan, the exchange rounds, move_and_score(); finish()).
/// Robot: planner::PlannerCore in this process (sharing one Memory), or RemoteRobot (made by
/// `remote`; Memory then goes unused).
template <typename Memory, typename Robot = planner::PlannerCore>
class EtaRun {
  static constexpr bool kLocal = std::is_same_v<Robot, planner::PlannerCore>;

 public:
  EtaRun(const Scenario& s, Method m, const SimOptions& o, MethodResult& out, const RemoteFactory* remote = nullptr)
      : s_(s), method_(m), o_(o), out_(out), tr_(s), n_(s.robots.size()), mem_(kLocal ? std::make_unique<Memory>() : nullptr),
        medium_(n_, o.seed, o.loss, s.box, attack_of(o)), ps_(planner_settings(s, m, o)), name_(method_name(m)),
        down_(n_, false), remote_(remote) {}

  std::string run() {
    std::string e = start();
    for (int step = 1; step <= o_.steps && e.empty(); ++step) {
      const StepMark mark = begin_guarded_step(o_, step, out_);
      rec_ = StepRecord{};
      rec_.step = step;
      e = begin_step();
      if (e.empty()) share_phase();
      if (e.empty()) e = plan_phase();
      if (e.empty()) exchange_rounds();
      if (e.empty()) move_and_score();
      if (e.empty() && tr_.paths_overfull) {
        e = kPathsOverfull;
        out_.steps.pop_back();  // its robots held: not a step of the plan
      }
      if (e.empty() && stop_after_step(out_, mark)) break;
    }
    if (!e.empty()) {
      if (out_.steps.empty()) return e;
      out_.partial = true;  // what was run stays: the tool writes it, marked partial
      out_.stop_reason = e;
    }
    finish();
    return recording_ && !out_.partial ? write_recording(tape_, s_, method_, o_) : "";  // no recording of a partial run
  }

 private:
  /// The planners (one memory, used one call at a time), and the recording tap.
  std::string start() {
    for (std::size_t i = 0; i < n_; ++i) {
      if constexpr (kLocal) {
        planner::PlannerMemory m = mem_->view();
        grids_.push_back(std::make_unique<model::ExploredGrid<Scalar, kSimGrid>>());
        m.grid = grids_.back()->view();  // a robot's explored grid is its own (knowledge, not scratch)
        m.grid.n = grid_cells(ps_);
        robots_.push_back(std::make_unique<planner::PlannerCore>(m));
      } else {
        robots_.push_back((*remote_)(i));
      }
      if (robots_.back()->init(medium_.radio(i), ps_) != Status::Ok) return "planner init failed";
    }
    recording_ = !o_.record_file.empty();
    if (recording_) {
      tape_.current.assign(n_, 0);
      medium_.tap = [this](std::size_t robot, const std::uint8_t* fr, std::size_t len) {
        auto& c = tape_.calls[tape_.current[robot]];
        (tape_.phase == 0 ? c.share : c.exchange).emplace_back(fr, fr + len);
      };
    }
    return "";
  }

  static Attack attack_of(const SimOptions& o) {
    Attack a = o.attack;
    a.authenticated = o.authenticate;
    return a;
  }

  /// Drains robot i's radio; attacker frames waiting first are read alone and what the planner
  /// accepted of them is counted.
  void receive(std::size_t i) {
    if (medium_.attack_waiting(i)) out_.attack_accepted += robots_[i]->receive();
    (void)robots_[i]->receive();  // frames accepted (counted in the telemetry)
  }

  bool has_fault(std::size_t i, Fault::Kind k, int step) const {
    for (const Fault& f : o_.faults) {
      if (f.robot == s_.robots[i].id && f.kind == k && (k == Fault::Skew || (k == Fault::Restart ? step == f.step : step >= f.step))) {
        return true;
      }
    }
    return false;
  }

  /// Faults of this step, then each robot senses and begins its planning period.
  std::string begin_step() {
    const int step = rec_.step;
    rec_.before = tr_.pos;
    medium_.set_step(step);
    for (std::size_t i = 0; i < n_; ++i) {
      down_[i] = has_fault(i, Fault::Crash, step);
      medium_.mute(i, has_fault(i, Fault::Silent, step) || down_[i]);
      if (has_fault(i, Fault::Restart, step)) {
        add_telemetry(robots_[i]->telemetry());
        if (robots_[i]->init(medium_.radio(i), ps_) != Status::Ok) return "restart failed";
      }
    }
    known_.assign(s_.targets.size(), false);
    tape_.phase = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const auto& r = s_.robots[i];
      if (recording_) {
        tape_.current[i] = tape_.calls.size();
        tape_.calls.push_back(Recording::Call{i, step, tr_.pos[i].x, tr_.pos[i].y, {}, {}, {}});
      }
      auto record_obs = [this, i](ObservationKind kind, int id, int req, double x0, double y0, double x1, double y1) {
        if (recording_) tape_.calls[tape_.current[i]].obs.push_back(Recording::Obs{kind, id, req, x0, y0, x1, y1});
      };
      medium_.place(i, r.id, tr_.pos[i], r.comm);
      if (down_[i]) continue;  // crashed: no sensing, no planning, no radio
      const auto round = static_cast<std::uint16_t>(step + (has_fault(i, Fault::Skew, step) ? 1 : 0));
      const std::string e =
          begin_robot_period(tr_, i, step, round, *robots_[i], known_, recording_ ? ObservationHook(record_obs) : nullptr);
      if (!e.empty()) return e;
    }
    for (std::size_t k = 0; k < s_.targets.size(); ++k) rec_.known += known_[k] ? 1 : 0;
    spent_.assign(n_, 0.0);
    return o_.cgo_reference ? cgo_reference() : "";
  }

  /// SimOptions::cgo_reference: CGO on this period's world (its solves and warnings kept apart).
  std::string cgo_reference() {
    if (!cgo_mem_) cgo_mem_ = std::make_unique<CgoMemory>();
    std::vector<Point2d> plan;
    StepRecord scratch;
    MethodResult aside;
    std::size_t groups = 0;
    SimOptions quiet = o_;
    quiet.export_dir.clear();  // the reference's MILPs are not the run's
    const std::string e = cgo_plan(s_, tr_, rec_.step, quiet, *cgo_mem_, plan, scratch, aside, groups);
    if (!e.empty()) return e;
    std::int64_t objective = 0;
    int connected = 0;
    if (team_objective(tr_, rec_.step, known_, plan, &objective, &connected)) rec_.cgo_objective = objective;
    return "";
  }

  /// Every phase's result is checked: one that is not Ok is a warning line (a refused frame, a
  /// local world refused, a problem that did not fit even cut down).
  void phase(std::size_t i, const char* what, Status st) {
    if (st != Status::Ok) {
      out_.warnings.push_back(name_ + " step " + std::to_string(rec_.step) + " robot " + std::to_string(s_.robots[i].id) + " " +
                              what + ": " + to_string(st));
    }
  }

  /// After plan() (round 0) or update() (round r): the solve it ran, if it ran one, as a row of
  /// out.solves; one without an answer is counted and warned about.
  void record_solve(std::size_t i, int round, std::uint32_t solves_before, std::uint32_t failed_before, double us) {
    const planner::Telemetry& t = robots_[i]->telemetry();
    if (t.solves == solves_before) return;
    const auto& info = robots_[i]->info();
    GroupSolve gs;
    gs.step = rec_.step;
    gs.group = s_.robots[i].id;
    gs.round = round;
    gs.robots = info.local_robots;
    gs.status = info.status;
    gs.nodes = info.nodes;
    gs.pivots = info.pivots;
    gs.objective = static_cast<double>(info.objective);
    gs.bound = static_cast<double>(info.bound);
    gs.gap = std::fabs(gs.objective - gs.bound);  // inf (JSON null) without an incumbent
    gs.alpha = info.weights.alpha;
    gs.rows = info.stats.rows;
    gs.cols = info.stats.cols;
    gs.binaries = info.stats.binaries;
    gs.binaries_naive = info.stats.binaries_naive;
    gs.time_us = us;
    gs.robot_ids.push_back(s_.robots[i].id);
    gs.period_scorings = info.period_scorings;
    if constexpr (kLocal) {
      if (round == 0 && o_.compare_tuning) gs.compare = solve_again(i);
    }
    out_.solves.push_back(gs);
    const std::uint32_t failed = solves_without_answer(t) - failed_before;
    if (failed > 0) {
      rec_.unsolved += static_cast<int>(failed);
      out_.warnings.push_back(name_ + " step " + std::to_string(rec_.step) + " robot " + std::to_string(s_.robots[i].id) +
                              (round == 0 ? " plan" : " update round " + std::to_string(round)) + ": " + std::to_string(failed) +
                              " solve(s) without an answer (last: " + milp::to_string(info.status) +
                              (info.status == milp::MilpStatus::InvalidInput ? std::string(", world ") + model::to_string(info.world) : "") +
                              (round == 0 ? "): it stays where it is" : "): it keeps its plan"));
    }
  }

  /// SimOptions::compare_tuning: robot i's last local world solved with the changed tuning.
  GroupSolve::Compare solve_again(std::size_t i) {
    if (!compare_mem_) compare_mem_ = std::make_unique<Memory>();
    const planner::PlannerSettings& ps = robots_[i]->settings();
    planner::PlannerSettings variant = ps;
    o_.compare_tuning(variant.tuning);
    planner::PlannerMemory m = compare_mem_->view();
    planner::LocalSolve ls;
    GroupSolve::Compare c;
    milp::Settings<Scalar> solver = variant.tuning.solver;
    const milp::Result<Scalar> r =
        planner::solve_local_world(model::view(robots_[i]->local_world()), variant, solver, model::kNoScoringLimit, m, ls);
    if (ls.built != Status::Ok) return c;
    c.solved = true;
    c.status = r.status;
    c.objective = static_cast<double>(r.objective);
    c.nodes = r.nodes;
    c.pivots = r.iterations;
    c.scorings = ls.scorings;
    return c;
  }

  /// A planner call whose solves are recorded and whose time counts for the robot.
  template <typename Call>
  void timed(std::size_t i, int round, const char* what, Call call) {
    const std::uint32_t solves0 = robots_[i]->telemetry().solves, failed0 = solves_without_answer(robots_[i]->telemetry());
    const double t0 = now_us();
    phase(i, what, call());
    const double t1 = now_us();
    spent_[i] += t1 - t0;
    record_solve(i, round, solves0, failed0, t1 - t0);
  }

  void share_phase() {
    for (std::size_t i = 0; i < n_; ++i) {
      if (!down_[i]) phase(i, "share", robots_[i]->share());
    }
    medium_.advance();
  }

  std::string plan_phase() {
    for (std::size_t i = 0; i < n_; ++i) {
      if (down_[i]) continue;
      receive(i);
      timed(i, 0, "plan", [&] { return robots_[i]->plan(); });
      if constexpr (kLocal) {
        const std::string e = export_problem(
            o_.export_dir, "step" + std::to_string(rec_.step) + "_" + name_ + "_robot" + std::to_string(s_.robots[i].id), mem_->problem.view());
        if (!e.empty()) return e;
      }
    }
    return "";
  }

  /// The team's objective of where every robot plans to go now (crashed robots: where they are).
  void record_round_objective() {
    std::vector<Point2d> at(n_);
    for (std::size_t i = 0; i < n_; ++i) at[i] = down_[i] ? tr_.pos[i] : to_double(robots_[i]->next_position());
    std::int64_t objective = 0;
    int connected = 0;
    if (team_objective(tr_, rec_.step, known_, at, &objective, &connected)) rec_.round_objective.push_back(objective);
  }

  void exchange_rounds() {
    tape_.phase = 1;
    record_round_objective();
    for (int rnd = 0; rnd < o_.rounds; ++rnd) {
      for (std::size_t i = 0; i < n_; ++i) {
        if (!down_[i]) phase(i, "exchange", robots_[i]->exchange());
      }
      medium_.advance();
      for (std::size_t i = 0; i < n_; ++i) {
        if (down_[i]) continue;
        receive(i);
        timed(i, rnd + 1, "update", [&] { return robots_[i]->update(); });
      }
      record_round_objective();
    }
  }

  /// Claims, every robot's move along its true path, the invariants and the step's metrics.
  void move_and_score() {
    std::map<int, int> claimers;
    for (std::size_t i = 0; i < n_; ++i) {
      if (down_[i]) continue;
      for (std::uint8_t id : robots_[i]->claims()) ++claimers[id];
    }
    rec_.conflicts = claim_conflicts(s_, claimers);
    for (std::size_t i = 0; i < n_; ++i) {
      if (recording_) {
        tape_.calls[tape_.current[i]].out_x = static_cast<float>(robots_[i]->next_position().x);
        tape_.calls[tape_.current[i]].out_y = static_cast<float>(robots_[i]->next_position().y);
      }
      const Point2d plan = down_[i] ? tr_.pos[i] : to_double(robots_[i]->next_position());
      if (!tr_.move(i, plan)) ++rec_.blocked;
      rec_.violations += tr_.violations(i, rec_.before[i]);
      tr_.mark_explored(i);
      rec_.plan_us.push_back(spent_[i]);
      out_.plan_us.push_back(spent_[i]);
    }
    rec_.after = tr_.pos;
    score_step(tr_, rec_.step, known_, rec_);
    out_.violations += rec_.violations;
    out_.conflicts += rec_.conflicts;
    out_.blocked += rec_.blocked;
    if (o_.progress) {
      o_.progress(name_ + " step " + std::to_string(rec_.step) + "/" + std::to_string(o_.steps) + ": covered " +
                  std::to_string(rec_.covered) + "/" + std::to_string(rec_.known) + ", plan median " +
                  std::to_string(static_cast<long long>(median(rec_.plan_us) / 1000)) + " ms");
    }
    out_.steps.push_back(std::move(rec_));
  }

  /// A planner's counters into the method's totals (at the end, and before a restart clears them).
  void add_telemetry(const planner::Telemetry& t) {
    for (std::size_t d = 0; d < static_cast<std::size_t>(wire::Drop::kCount); ++d) out_.frames_dropped[d] += t.dropped[d];
    out_.shrinks += t.shrinks;
    out_.factorizations += t.factorizations;
    out_.forced_factorizations += t.forced_factorizations;
    out_.factor_peak = std::max<std::uint64_t>(out_.factor_peak, t.factor_peak);
    out_.overflow += t.overflow;
  }

  /// Link statistics and every planner's telemetry; the trace hash.
  void finish() {
    out_.link_total = medium_.total();
    out_.links = medium_.links();
    const auto periods = static_cast<double>(n_ * std::max<std::size_t>(1, out_.steps.size()));  // the steps run
    out_.frames_per_robot_period = static_cast<double>(medium_.frames_sent()) / periods;
    out_.bytes_per_robot_period = static_cast<double>(medium_.bytes_sent()) / periods;
    out_.max_frame_bytes = medium_.max_frame();
    for (const auto& r : robots_) {
      const planner::Telemetry& t = r->telemetry();
      out_.robot_frames_sent.push_back(t.frames_sent);
      out_.robot_frames_received.push_back(t.frames_received);
      add_telemetry(t);
    }
    out_.attack_injected = medium_.frames_injected();
    out_.trace_hash = trace_hash(out_, medium_.hash());
  }

  const Scenario& s_;
  const Method method_;
  const SimOptions& o_;
  MethodResult& out_;
  Truth tr_;
  const std::size_t n_;
  std::unique_ptr<Memory> mem_;
  std::unique_ptr<Memory> compare_mem_;  ///< SimOptions::compare_tuning's solves
  std::vector<std::unique_ptr<model::ExploredGrid<Scalar, kSimGrid>>> grids_;  ///< one per robot (ExploredView::Reach)
  std::vector<std::unique_ptr<Robot>> robots_;
  Medium medium_;
  const planner::PlannerSettings ps_;
  const std::string name_;
  Recording tape_;
  bool recording_ = false;
  std::vector<bool> down_;   ///< crashed this step
  StepRecord rec_;           ///< the step being run
  std::vector<bool> known_;  ///< targets some robot senses this step
  std::vector<double> spent_;  ///< each robot's planning time this step [us]
  const RemoteFactory* remote_;
  std::unique_ptr<CgoMemory> cgo_mem_;  ///< cgo_reference only
};

}  // namespace

std::string run_eta(const Scenario& s, Method m, const SimOptions& o, MethodResult& out) {
  switch (o.capacity) {
    case Capacity::Medium: return EtaRun<MemoryFor<planner::MediumConfig>>(s, m, o, out).run();
    case Capacity::Small: return EtaRun<MemoryFor<planner::SmallConfig>>(s, m, o, out).run();
    default:
      // The new-ground preset plans in NewGroundConfig's MILP memory, as on the MCU.
      if (o.preset == Preset::NewGround) return EtaRun<MemoryFor<planner::NewGroundConfig>>(s, m, o, out).run();
      return EtaRun<RobotMemory>(s, m, o, out).run();
  }
}

std::string run_eta_remote(const Scenario& s, Method m, const SimOptions& o, const RemoteFactory& make, MethodResult& out) {
  try {
    return EtaRun<RobotMemory, RemoteRobot>(s, m, o, out, &make).run();
  } catch (const RemoteFault& f) {
    return f.what();
  }
}

}  // namespace eta::sim::internal
