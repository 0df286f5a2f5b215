// The per-robot ETA planner (spec section 4): one robot's knowledge, neighbour table, local MILP
// and exchange state, in caller-owned fixed memory (`static Planner<DefaultConfig> planner;`).
//
// One planning period, driven by the caller (a simulator steps all robots phase by phase; a
// robot's firmware calls the phases in order, polling the radio in between):
//   begin_period(round, self, box, tau)   own state; marks the square inscribed in the sensing
//                                         disc as explored
//   observe_target / observe_obstacle     what the robot's own sensors see now
//   share()                               State + Observation frames
//   receive()                             drains the radio: neighbours' states, observations
//   plan()                                local MILP over self + k closest linked neighbours
//   then `rounds` times: exchange(); receive(); update();
//   next_position()                       the position to move to (always verified reachable)
// Messages per period are bounded by constants (independent of team size): 1 State, at most
// ceil(items / items-per-frame) Observation frames for the robot's own sensing, 1 Intention,
// ceil(k / directives-per-frame) Directive frames and 1 Assignment frame per exchange round.
#pragma once
#include <cstdint>

#include "eta/milp/solver.hpp"
#include "eta/model/evaluator.hpp"
#include "eta/model/explored.hpp"
#include "eta/model/frontier.hpp"
#include "eta/model/heuristic.hpp"
#include "eta/port/radio.hpp"
#include "eta/wire/codec.hpp"

namespace eta::planner {

using model::Point;
using model::Rect;

enum class Mode : std::uint8_t {
  Intentions = 0,            ///< send own plan; re-solve alone with neighbours at their intentions
  Directives,                ///< send each neighbour its position; take the best-scored directive
  IntentionsDirectives,      ///< both; score directives with neighbours at their intentions
  IntentionsDirectivesTargets,  ///< also claims: a claimed target counts for what remains of it
  kCount
};
const char* to_string(Mode m) noexcept;

/// Which explored rectangles the local MILP sees (PlannerSettings::local_explored of them).
enum class ExploredView : std::uint8_t {
  /// The stored rectangles closest to self (the 16-rectangle store of model/explored.hpp: once
  /// full, new squares no larger than the smallest stored one are dropped).
  Closest = 0,
  /// The largest rectangles of explored ground within self's reach this period, from the
  /// explored grid (never full; needs Config's Grid > 0, else init() says NotSupported), largest
  /// first. exploring_settings() uses it (docs/simulator.md, "Exploration settings").
  Reach,
  kCount
};

/// What E, the lowest term of the local MILP, rewards.
enum class Exploration : std::uint8_t {
  /// The paper's: each explored rectangle of the local MILP (local_explored of them, as
  /// explored_view picks them) that a robot ends outside of. The default.
  Rectangles = 0,
  /// New ground: what a robot's end position would newly sense, valued by how long ago the team
  /// sensed it (the explored grid's ages), each robot's best ground claimed in id order and the
  /// ground other peers announced left out (model/frontier.hpp). Needs Config's Grid > 0 (such
  /// as NewGroundConfig), else init() says NotSupported. new_ground_settings() uses it.
  NewGround,
  kCount
};
const char* to_string(Exploration e) noexcept;

/// Whose target claims a robot counts in target assignment's update (Mode::IntentionsDirectivesTargets).
enum class Claims : std::uint8_t {
  /// The paper's: the claims of the k neighbours of the local problem with lower ids; a target
  /// counts for a robot only when it needs one robot more, and a robot re-solves alone whenever
  /// a lower-id neighbour claims anything. The default.
  Neighbours = 0,
  /// Every peer heard this period: the claims of each lower-id peer, neighbour or not, cut the
  /// requirement (a claim is broadcast; a robot just outside the k closest still stands on its
  /// target); a target counts for a robot whose position completes it with the higher-id
  /// claimants that keep their claim (in id order, as many as remain: a robot joins a target
  /// that needs two and that another holds); a robot re-solves alone only when such a claim cut
  /// a target of its world. new_ground_settings() uses it.
  Heard,
  kCount
};
const char* to_string(Claims c) noexcept;

/// Where update() (Mode::IntentionsDirectives and target assignment) places a neighbour when it
/// scores its candidates.
enum class Occupancy : std::uint8_t {
  /// The paper's: at its intention only.
  Intentions = 0,
  /// At its intention, and a neighbour that moves also still holds where it is now: a candidate
  /// whose sensing square overlaps a moving neighbour's there loses one apart pair (A) per such
  /// neighbour. Every robot updates at once: scored against the intentions alone, the spots the
  /// neighbours leave look free to all of them, and a team that starts together goes back there
  /// together (measured: five robots on one corner). new_ground_settings() uses it.
  Present,
  kCount
};
const char* to_string(Occupancy o) noexcept;

/// The most PlannerTuning::search_restarts.
inline constexpr std::uint8_t kMaxSearchRestarts = 32;
/// PlannerTuning::search_restart_calls: every heuristic call of a solve may restart.
inline constexpr std::uint8_t kEveryCall = 255;

/// The solver settings every local solve starts from: milp::Settings with 20 nodes, 200,000
/// pivots, the heuristic every 5 nodes, incumbent improvement on, the dives' and the
/// improvement's pivots at most 10% of the tree's; no opt-in stage (docs/solver.md measures the stages).
constexpr milp::Settings<Scalar> local_solver_settings() noexcept {
  milp::Settings<Scalar> s;
  s.max_nodes = 20;
  s.max_iterations = 200000;
  s.heuristic_period = 5;
  s.improve_incumbent = true;
  s.heuristic_pivot_percent = 10;
  return s;
}

/// How the local MILPs are solved: the solver's settings, forwarded whole, and the position
/// search that is its heuristic. The defaults are the measured ones; a mission changes
/// PlannerSettings and PlanningBudget, not these.
struct PlannerTuning {
  /// Forwarded to every local solve, where the planner sets initial_solution, heuristic and
  /// heuristic_ctx (the position search), and lowers max_iterations and time_limit_us to what
  /// the PlanningBudget leaves. max_nodes is at most the workspace's node pool; an opt-in stage
  /// (probing, node_propagation, pump_rounds, reliability) needs extensions =
  /// milp::extended_search<Scalar>(), which links its code into the image.
  milp::Settings<Scalar> solver = local_solver_settings();
  /// Scorings the position search (model/position_search.hpp) may spend per heuristic call
  /// (0: the LP's positions are completed as they are).
  std::uint32_t search_evaluations = 500;
  /// Restarts of the position search (model::restart_positions) at each of the first
  /// search_restart_calls heuristic calls of a solve whose positions score below the node's LP
  /// bound, each up to search_evaluations scorings, with Staged descents (0..kMaxSearchRestarts;
  /// 0: one Sweep descent per call).
  std::uint8_t search_restarts = 8;
  /// How many heuristic calls of a solve (the first ones) may restart; kEveryCall: all of them.
  std::uint8_t search_restart_calls = 2;
  /// A restart's descent ends after this many scorings without a kept move (0: only at
  /// search_evaluations). Restarts that improve keep improving; most of a capped descent that
  /// does not is spent after its last kept move.
  std::uint32_t search_stall = 0;
};

/// A bound on the planner's work in one period: every local solve of plan() and of each
/// round's update() together. Where a bound is reached, the solves that follow keep their
/// start point (where the robots are, or their intentions) and the answer is still checked
/// reachable. 0 everywhere: unbounded (each solve only has PlannerTuning::solver's limits).
struct PlanningBudget {
  /// Simplex pivots and bound flips [count] per period (0: no bound). Deterministic.
  std::uint32_t pivots = 0;
  /// Position-search scorings [count] per period (0: no bound). Deterministic.
  std::uint32_t scorings = 0;
  /// Port clock time [us] from begin_period() that the solves may use (0: no deadline); checked
  /// before each node LP. Not deterministic: what the robot does depends on its clock.
  std::uint32_t time_us = 0;
  constexpr bool bounded() const noexcept { return pivots != 0 || scorings != 0 || time_us != 0; }
};

/// What a robot's mission sets: the protocol, the local problem, its authentication and its
/// budget. PlannerTuning holds the rest.
struct PlannerSettings {
  Mode mode = Mode::IntentionsDirectivesTargets;
  std::uint8_t rounds = 1;               ///< exchange rounds per period (>= 1)
  std::uint8_t neighbours = kMaxNeighbours;  ///< k: neighbours in the local MILP (1..ETA_MAX_NEIGHBOURS)
  Claims claims = Claims::Neighbours;        ///< whose claims target assignment counts
  Occupancy occupancy = Occupancy::Intentions;  ///< where update() scores the neighbours
  model::Weights weights{};              ///< all zero: lexicographic
  std::uint8_t max_hops = 2;  ///< C in the local MILP: pairs linked directly or through one robot
                              ///< (0: any path). Neighbours all link to self, so 2 sees the star.
  std::uint8_t local_targets = 4;   ///< at most this many targets (closest to self first) in the MILP (<= ETA_MAX_TARGETS)
  std::uint8_t local_explored = 2;  ///< Exploration::Rectangles: at most this many explored rectangles in the MILP
                                    ///< (<= ETA_MAX_EXPLORED; see explored_view); each costs up to 5
                                    ///< binaries per robot. new_ground_settings() has 0.
  ExploredView explored_view = ExploredView::Closest;
  /// The MILP's rectangles are grown by this percentage of self's sensing-square half-width: at
  /// 100 a robot is outside one only when the square it will mark there does not overlap it; at 0
  /// a robot just on the boundary is outside (and the least-travel optimum stops there).
  std::uint8_t explored_margin_percent = 0;
  /// World::explorers of the local MILP: whose E counts (0: every local robot, 1: self only).
  std::uint8_t local_explorers = 0;
  Exploration exploration = Exploration::Rectangles;
  model::FrontierSettings frontiers{};  ///< how Exploration::NewGround chooses its frontiers
  /// Frame authentication (eta/wire/auth.hpp): every frame sent carries a SipHash-2-4 tag under
  /// `key`, and a frame without a right tag is dropped (Drop::Auth) before anything in it is
  /// used. Needs ETA_WIRE_AUTH and ETA_MTU >= wire::kMinMtuAuth. Off: tags are neither written
  /// nor checked (an authenticated frame is read as a plain one).
  bool authenticate = false;
  wire::AuthKey key{};  ///< the team's key: provisioned, never sent
  PlanningBudget budget{};
  PlannerTuning tuning{};
};

/// What the planner's full stores did, per store, since init() (docs/reliability.md). A busy
/// world fills them; none of this is an error, and nothing halts.
struct OverflowCounts {
  std::uint32_t targets_replaced = 0;    ///< a known target evicted for an arriving one: the stalest (not
                                         ///< seen this round), else the farthest from self when the new one is nearer
  std::uint32_t targets_dropped = 0;     ///< an arriving target not kept: every known one is of this round and nearer
  std::uint32_t obstacles_replaced = 0;  ///< the farthest known obstacle evicted for a nearer arriving one
  std::uint32_t obstacles_dropped = 0;   ///< an arriving obstacle not kept: every known one is nearer
  std::uint32_t explored_dropped = 0;    ///< reported explored rectangles the store dropped (model::add_explored;
                                         ///< the explored grid, where there is one, still marks them)
  std::uint32_t peers_replaced = 0;      ///< a peer evicted for an unknown sender: the stalest, else the farthest
                                         ///< (never a neighbour of this period) when the new one is nearer
  std::uint32_t peers_dropped = 0;       ///< frames whose sender found no peer slot (also counted as Drop::Overflow)
  std::uint32_t sensing_unshared = 0;    ///< own observations of a period beyond what share() holds
                                         ///< (kMaxTargets targets, kMaxObstacles obstacles): learned, not sent
  static constexpr std::size_t kFields = 8;
  /// Calls f(name, counter) for every counter, in declaration order: the one list that sums,
  /// serialisation and reports go through.
  template <typename Self, typename F>
  static void each(Self& o, F&& f) noexcept {
    f("targets_replaced", o.targets_replaced);
    f("targets_dropped", o.targets_dropped);
    f("obstacles_replaced", o.obstacles_replaced);
    f("obstacles_dropped", o.obstacles_dropped);
    f("explored_dropped", o.explored_dropped);
    f("peers_replaced", o.peers_replaced);
    f("peers_dropped", o.peers_dropped);
    f("sensing_unshared", o.sensing_unshared);
  }
  std::uint32_t total() const noexcept {
    std::uint32_t n = 0;
    each(*this, [&n](const char*, std::uint32_t v) { n += v; });
    return n;
  }
  OverflowCounts& operator+=(const OverflowCounts& b) noexcept {
    std::uint32_t* mine[kFields] = {};
    std::size_t k = 0;
    each(*this, [&](const char*, std::uint32_t& v) { mine[k++] = &v; });
    k = 0;
    each(b, [&](const char*, std::uint32_t v) { *mine[k++] += v; });
    return *this;
  }
};

/// Counters since init(); nothing here is reset by a period.
struct Telemetry {
  std::uint32_t frames_sent = 0;
  std::uint32_t bytes_sent = 0;
  std::uint32_t send_errors = 0;         ///< the port refused a frame
  std::uint32_t frames_received = 0;     ///< frames accepted
  std::uint32_t dropped[static_cast<std::size_t>(wire::Drop::kCount)] = {};  ///< by reason
  std::uint32_t solves = 0;  ///< local solves (plan()'s and update()'s re-solves), shrink retries as one
  std::uint32_t status[static_cast<std::size_t>(milp::MilpStatus::kCount)] = {};  ///< local solves by outcome
  std::uint32_t nodes_total = 0, nodes_max = 0;  ///< per branch-and-bound run (a shrink retry is a run)
  std::uint32_t pivots_total = 0, pivots_max = 0;
  std::uint32_t shrinks = 0;     ///< items left out of a local MILP so that it fits the capacity
  std::uint32_t factorizations = 0;         ///< basis factorizations in all solves
  std::uint32_t forced_factorizations = 0;  ///< of those, forced by the solver's stability check
  std::uint32_t factor_peak = 0;            ///< peak factor pool use of any solve [entries]
  std::uint32_t fallbacks = 0;   ///< planned positions refused by the exact reachability check
  OverflowCounts overflow;        ///< what the full stores did (targets, obstacles, explored, peers)
};

/// What plan() / update() decided, for tests and metrics.
struct PlanInfo {
  milp::MilpStatus status = milp::MilpStatus::InvalidInput;  ///< of the last local solve (plan()'s or update()'s)
  std::uint8_t local_robots = 0;   ///< robots in the local MILP (self included)
  std::uint8_t local_targets = 0;
  model::FormulationStats stats;
  model::Weights weights;          ///< the weights of the last local MILP's objective
  std::uint32_t nodes = 0, pivots = 0;      ///< of the last local solve
  Scalar objective = 0, bound = 0;          ///< of the last local solve (MILP objective, its bound)
  std::uint32_t period_pivots = 0;          ///< pivots of every local solve of this period (PlanningBudget::pivots)
  std::uint32_t period_scorings = 0;        ///< position-search scorings of this period (PlanningBudget::scorings)
  model::WorldStatus world = model::WorldStatus::Ok;  ///< why the local world was refused (InvalidInput)
  std::uint16_t chosen_from = 0xFFFF;  ///< id whose candidate update() took (own id: own plan / re-solve)
  bool resolved_alone = false;         ///< update() took the re-solve candidate
};

/// What a peer has said in the current period (every accepted frame is of the current round).
struct HeardThisPeriod {
  bool state = false, intention = false, directive = false, claims = false;
};

/// A robot this planner has heard.
struct Peer {
  std::uint16_t id = 0;
  bool used = false;
  wire::ReplayWindow replay;
  std::uint16_t state_round = 0;  ///< the last round a State came (the stalest peer is replaced first)
  HeardThisPeriod heard;           ///< cleared by begin_period()
  model::Robot<Scalar> state;   ///< as reported (id, position, speed, ranges)
  Point<Scalar> intention;
  Point<Scalar> directive;      ///< the position this peer's solution gave us
  wire::ScoreTag directive_score;
  std::uint8_t claims[kMaxTargets] = {};
  std::uint8_t claim_count = 0;
};

struct KnownTarget {
  model::Target<Scalar> target;
  std::uint16_t round = 0;  ///< planning round it was last observed in
};

/// Capacity-erased storage the planner algorithms work on. `paths` and `start` may share memory
/// (the planner uses the start point only inside a solve, the path search only outside one).
struct PlannerMemory {
  milp::ProblemView<Scalar> problem;
  milp::WorkspaceView<Scalar> workspace;
  model::PathWorkspace<Scalar>* paths;
  model::StartView<Scalar> start;  ///< the solver's start incumbent and heuristic
  model::GridView<Scalar> grid{nullptr, nullptr, 0};  ///< the explored grid (n 0: none; ExploredView::Reach needs one)
};

/// What solve_local_world() did besides its result.
struct LocalSolve {
  Status built = Status::Ok;  ///< build_formulation()'s status: the MILP was solved only when Ok
  model::Formulation formulation{};
  std::uint32_t scorings = 0;  ///< position-search scorings the solve spent
};
/// The local solve of plan() and update() on world w (self at 0): its MILP formulated into
/// mem.problem (settings.weights, max_hops), solved with the start incumbent where w's robots are
/// and the position search of settings.tuning as the heuristic (into mem.start), within
/// `solver`'s limits (its start point and heuristic are set here) and at most scoring_budget
/// scorings. For tools that solve a planner's local_world() again, e.g. with another tuning
/// (eta_local_vs_cbc --compare-*).
/// @return the solver's result (x in mem.workspace); InvalidInput without an incumbent when
/// nothing was solved (out.built: the MILP does not fit mem.problem, or w is invalid).
milp::Result<Scalar> solve_local_world(const model::WorldView<Scalar>& w, const PlannerSettings& settings,
                                       milp::Settings<Scalar>& solver, std::uint32_t scoring_budget, PlannerMemory& mem,
                                       LocalSolve& out) noexcept;

class PlannerCore {
 public:
  constexpr explicit PlannerCore(const PlannerMemory& mem) noexcept : mem_(mem) {}
  /// @retval InvalidArgument for a null ops table or settings out of range (rounds 0, mode,
  /// neighbours, tuning.solver invalid or max_nodes 0, tuning.search_restarts, local_targets over
  /// ETA_MAX_TARGETS, local_explored over ETA_MAX_EXPLORED; an opt-in solver stage without
  /// tuning.solver.extensions).
  Status init(port::Radio radio, const PlannerSettings& settings) noexcept;
  /// Starts period `round` at the robot's current state. @retval InvalidArgument: NaN, ranges <= 0,
  /// outside the box, bad tau (the previous state is kept).
  Status begin_period(std::uint16_t round, const model::Robot<Scalar>& self, const Rect<Scalar>& box, Scalar tau) noexcept;
  /// What the robot's own sensors see now (after begin_period()): learned, and shared by share().
  /// @retval Full the knowledge store was full and kept the others (OverflowCounts says which
  /// way); @retval InvalidArgument before begin_period(), NaN, required 0 / an empty rectangle.
  Status observe_target(const model::Target<Scalar>& t) noexcept;
  Status observe_obstacle(const Rect<Scalar>& r) noexcept;
  /// Explored area known otherwise (e.g. the mission's initial explored region); not shared.
  Status observe_explored(const Rect<Scalar>& r) noexcept;
  Status share() noexcept;
  /// Drains the radio. @return frames accepted.
  std::uint32_t receive() noexcept;
  Status plan() noexcept;
  Status exchange() noexcept;
  Status update() noexcept;
  Point<Scalar> next_position() const noexcept { return plan_; }

  const Telemetry& telemetry() const noexcept { return tel_; }
  const PlanInfo& info() const noexcept { return info_; }
  const PlannerSettings& settings() const noexcept { return settings_; }
  Span<const KnownTarget> targets() const noexcept { return targets_.span(); }
  Span<const Rect<Scalar>> obstacles() const noexcept { return obstacles_.span(); }
  /// Explored rectangles kept (at most kMaxExplored; ExploredView::Closest reads them).
  Span<const Rect<Scalar>> explored() const noexcept { return explored_.span(); }
  /// Explored ground as the grid of the planner's memory (never full; ExploredView::Reach reads
  /// it; n 0 without one). Read-only: for grid_explored_cells(), grid_explored_at().
  model::GridView<Scalar> explored_grid() const noexcept { return mem_.grid; }
  /// The neighbours of this period (after receive()): ids, closest first.
  Span<const std::uint16_t> neighbours() const noexcept { return Span<const std::uint16_t>(nbr_ids_, nbr_count_); }
  /// Targets the current plan covers (ids), as claimed in Assignment frames.
  Span<const std::uint8_t> claims() const noexcept { return Span<const std::uint8_t>(my_claims_, my_claim_count_); }
  /// The world of the last local solve (self at index 0; after any shrink), for tools that
  /// solve it again (solve_local_world()).
  const model::World<Scalar, kMaxLocalRobots>& local_world() const noexcept { return local_; }

 private:
  /// The peer slot of `id`; with `create`, a new one for an unknown id (a free slot, else the
  /// stalest peer, else, when `at` gives the sender's reported position, the farthest peer that
  /// is no neighbour of this period and farther than `at`). nullptr: no slot (counted by the caller).
  Peer* peer(std::uint16_t id, bool create, const Point<Scalar>* at = nullptr) noexcept;
  /// Knowledge from own sensing or a neighbour's report: a target by id, an obstacle merged with
  /// a near copy (their union). Full stores follow OverflowCounts' policies: targets keep the
  /// fresh and the near ones, obstacles the near ones.
  Status learn_target(const model::Target<Scalar>& t) noexcept;
  Status learn_obstacle(const Rect<Scalar>& r) noexcept;
  void select_neighbours(bool with_intentions) noexcept;
  /// Local world: self at index 0, then the selected neighbours; `fixed` puts neighbours at
  /// their intentions (or reported positions) with speed 0; `claims` applies target assignment.
  /// `frontiers`: at most this many new-ground frontiers (Exploration::NewGround), self's first.
  /// @return a lower-id claim lowered or left out one of out's targets (add_local_targets()).
  bool build_local(model::World<Scalar, kMaxLocalRobots>& out, bool fixed, bool claims, std::size_t robots, std::size_t targets,
                   std::size_t explored, std::size_t frontiers = kAllFrontiers) noexcept;
  static constexpr std::size_t kAllFrontiers = model::kFrontiersPerRobot * kMaxLocalRobots;
  // build_local()'s parts, in this order.
  /// Self, then up to robots - 1 selected neighbours (those whose report is consistent).
  void add_local_robots(model::World<Scalar, kMaxLocalRobots>& out, bool fixed, std::size_t robots) noexcept;
  /// Up to `targets` fresh targets, closest first (with claims: less what the higher-priority
  /// neighbours claim, with Claims::Heard every higher-priority peer heard this period).
  /// @return such a claim lowered or left out a target.
  bool add_local_targets(model::World<Scalar, kMaxLocalRobots>& out, bool claims, std::size_t targets) noexcept;
  /// Claims of target `id` by the peers heard this period: `lower`, those with ids up to self's
  /// (Claims::Neighbours: of the selected neighbours only), else those with ids from self's on.
  std::uint32_t claims_on(std::uint8_t id, bool lower) const noexcept;
  /// Every known obstacle, a neighbour's copy trimmed back to a robot just inside it.
  void add_local_obstacles(model::World<Scalar, kMaxLocalRobots>& out) noexcept;
  /// Exploration::NewGround: up to `most` of the local robots' frontiers (self's first), the
  /// peers outside `out` claiming the ground at their intentions.
  void add_local_frontiers(model::World<Scalar, kMaxLocalRobots>& out, std::size_t most) noexcept;
  /// Up to `explored` rectangles (ExploredView), grown by the margin.
  void add_local_explored(model::World<Scalar, kMaxLocalRobots>& out, std::size_t explored) noexcept;
  /// Builds and solves local_; shrinks the view until it fits. Fills sol_ (one point per robot:
  /// where each is now unless the status has a solution). Counts the outcome (Telemetry::solves,
  /// status) and keeps it in info_.status.
  milp::MilpStatus solve_local(bool fixed, bool claims) noexcept;
  milp::MilpStatus build_and_solve_local(bool fixed, bool claims) noexcept;
  /// settings_.tuning.solver with the budget left in this period applied, and without a start
  /// point or heuristic (the planner sets its own).
  milp::Settings<Scalar> budgeted_solver_settings() noexcept;
  void count_solve(const milp::Result<Scalar>& r) noexcept;
  std::int64_t score(const Point<Scalar>& me, bool claims) noexcept;
  /// Claims::Heard: self sensing t (of the scoring world, its requirement less the lower-id
  /// claims) completes it, with the higher-id claimants that keep their claim.
  bool completes(const model::Target<Scalar>& t) const noexcept;
  /// update() in Mode::Intentions: a re-solve for self alone, the neighbours at their intentions.
  Status resolve_against_intentions() noexcept;
  /// The targets this robot claimed that are still in the scoring world (a claim binds): into
  /// kept (kMaxTargets ids). @return how many.
  std::size_t binding_claims(std::uint8_t* kept) const noexcept;
  /// `at` is within sensing range of each of the nkept targets in kept (of the scoring world).
  bool senses_all(const Point<Scalar>& at, const std::uint8_t* kept, std::size_t nkept) const noexcept;
  /// `at` is a plan given up earlier in this period.
  bool abandoned(const Point<Scalar>& at) const noexcept;
  bool reachable_for_me(const Point<Scalar>& p, const model::World<Scalar, kMaxLocalRobots>& world) noexcept;
  wire::FrameWriter writer() noexcept;  ///< into tx_, authenticated when the settings say so
  bool send(wire::FrameWriter& w) noexcept;
  void compute_claims(const model::World<Scalar, kMaxLocalRobots>& world) noexcept;
  wire::Header header(wire::MsgType t) noexcept;
  void handle(const std::uint8_t* buf, std::size_t len) noexcept;
  /// What a valid, fresh, not replayed message from p says: into the peer table and knowledge.
  void apply(Peer& p, const wire::Message& m) noexcept;

  PlannerMemory mem_;
  port::Radio radio_{nullptr, nullptr};
  PlannerSettings settings_{};
  Telemetry tel_{};
  PlanInfo info_{};
  model::Robot<Scalar> self_{};
  Rect<Scalar> box_{};
  Scalar tau_ = 0;
  std::uint16_t round_ = 0;
  std::uint16_t seq_ = 0;
  bool started_ = false;
  std::uint64_t period_start_us_ = 0;  ///< port clock at begin_period() (when budget.time_us is set)
  FixedVector<KnownTarget, kMaxTargets> targets_;
  FixedVector<Rect<Scalar>, kMaxObstacles> obstacles_;
  FixedVector<Rect<Scalar>, kMaxExplored> explored_;
  /// An explored rectangle from outside into the grid and the store. @return false when the
  /// store dropped it (counted as OverflowCounts::explored_dropped).
  bool remember_explored(const Rect<Scalar>& r) noexcept;
  // This period's own sensing, shared by share().
  FixedVector<model::Target<Scalar>, kMaxTargets> seen_targets_;
  FixedVector<Rect<Scalar>, kMaxObstacles> seen_obstacles_;
  Rect<Scalar> my_square_{};
  Peer peers_[kMaxRobots];
  std::uint16_t nbr_ids_[kMaxNeighbours] = {};
  std::uint8_t nbr_idx_[kMaxNeighbours] = {};  ///< index in peers_ of each neighbour
  std::uint8_t nbr_count_ = 0;
  model::World<Scalar, kMaxLocalRobots> local_;    ///< the local MILP's world (solve_local())
  model::World<Scalar, kMaxLocalRobots> scoring_;  ///< update()'s: neighbours at their intentions
  Point<Scalar> sol_[kMaxLocalRobots] = {};  ///< the last local solution, per local robot
  model::Score own_score_{};            ///< of the local solution (all local robots)
  Point<Scalar> directives_[kMaxNeighbours] = {};
  std::uint16_t directive_to_[kMaxNeighbours] = {};
  std::uint8_t directive_count_ = 0;
  Point<Scalar> plan_{};
  std::uint8_t my_claims_[kMaxTargets] = {};
  std::uint8_t my_claim_count_ = 0;
  std::uint8_t updates_ = 0;  ///< update() calls this period (its exchange round)
  /// Plans this robot held earlier this period and gave up in update(): not taken again (a
  /// neighbour's directive from plan() time would lead it back to a plan the exchange left).
  static constexpr std::size_t kMaxAbandoned = 8;
  Point<Scalar> abandoned_[kMaxAbandoned] = {};
  std::uint8_t abandoned_count_ = 0;
  std::uint8_t tx_[kMtu] = {};
  std::uint8_t rx_[wire::kMaxFrameBytes] = {};  ///< any frame up to the largest MTU the format allows
};

/// A planner's capacity: the local MILP's rows, columns, nonzeros and branch-and-bound node pool,
/// the explored grid's cells per side (Grid 0: none, Exploration::NewGround and ExploredView::Reach
/// unsupported; N: N * N * 5 / 8 bytes of bits and ages, cells of box / N), and the local problem that capacity is sized for (settings_for<Config>()):
/// k neighbours, targets and explored rectangles. A local problem that does not fit anyway is
/// shrunk (Telemetry::shrinks), never refused.
template <std::size_t Rows, std::size_t Cols, std::size_t Nnz, std::size_t Nodes, std::size_t Grid = 0,
          std::size_t Neighbours = kMaxNeighbours, std::size_t LocalTargets = 4, std::size_t LocalExplored = 2>
struct Config {
  static constexpr std::size_t kRows = Rows, kCols = Cols, kNnz = Nnz, kNodes = Nodes, kGrid = Grid;
  static constexpr std::size_t kNeighbours = Neighbours, kLocalTargets = LocalTargets, kLocalExplored = LocalExplored;
  static_assert(Neighbours >= 1 && Neighbours <= kMaxNeighbours, "k: 1..ETA_MAX_NEIGHBOURS");
  static_assert(LocalTargets <= kMaxTargets && LocalExplored <= kMaxExplored, "local caps within the stores");
};
/// The capacity ladder (docs/capacity.md measures each rung: RAM, flash, stack, instructions and
/// what the team covers with it).
/// The default: the capacities of config.hpp, self + 4 neighbours, 4 targets, 2 explored rectangles.
using DefaultConfig = Config<kMilpMaxRows, kMilpMaxCols, kMilpMaxNnz, kMilpMaxNodes>;
/// Self + 3 neighbours, 3 targets, 2 explored rectangles.
using MediumConfig = Config<320, 160, 1088, 60, 0, (kMaxNeighbours < 3 ? kMaxNeighbours : 3), 3, 2>;
/// Self + 2 neighbours, 2 targets, 1 explored rectangle: with float, fits a 64 KiB-SRAM part beside
/// its application.
using SmallConfig = Config<160, 80, 544, 24, 0, (kMaxNeighbours < 2 ? kMaxNeighbours : 2), 2, 1>;
/// DefaultConfig with the 64 x 64 explored grid (2,560 B of bits and ages) that exploring_settings() reads.
using ExploringConfig = Config<kMilpMaxRows, kMilpMaxCols, kMilpMaxNnz, kMilpMaxNodes, 64>;
/// Cells per side of NewGroundConfig's explored grid (640 B of bits and ages).
inline constexpr std::size_t kNewGroundGrid = 32;
/// Columns of NewGroundConfig's local MILP. Without explored rectangles (4-5 binaries per local
/// robot and rectangle) and with at most two frontier indicators per robot, its local MILPs need
/// up to about 200 columns (generated scenarios, docs/model.md, "Local problem sizes"), against
/// up to 240 for the paper's E.
inline constexpr std::size_t kNewGroundCols = kMilpMaxCols < 224 ? kMilpMaxCols : 224;
/// DefaultConfig with the 32 x 32 grid of ages that new_ground_settings() reads, sized for it (no
/// explored rectangles, kNewGroundCols columns).
using NewGroundConfig = Config<kMilpMaxRows, kNewGroundCols, kMilpMaxNnz, kMilpMaxNodes, kNewGroundGrid, kMaxNeighbours, 4, 0>;

/// `base` with the local problem Cfg is sized for (neighbours, local_targets, local_explored).
template <typename Cfg>
constexpr PlannerSettings settings_for(PlannerSettings base = PlannerSettings{}) noexcept {
  base.neighbours = static_cast<std::uint8_t>(Cfg::kNeighbours);
  base.local_targets = static_cast<std::uint8_t>(Cfg::kLocalTargets);
  base.local_explored = static_cast<std::uint8_t>(Cfg::kLocalExplored);
  return base;
}

/// `base` with E rewarding new ground (Exploration::NewGround; a Config with Grid > 0 such as
/// NewGroundConfig) instead of explored rectangles (local_explored 0), the claims of every peer
/// heard (Claims::Heard), a moving neighbour scored where it is now as well (Occupancy::Present),
/// and without the solver's
/// incumbent improvement (tuning.solver.improve_incumbent): its dives never gave a new-ground
/// solve its answer (the position search did), and they took a sixth of the work (docs/simulator.md,
/// "Exploration settings"). CGO in the simulator then uses the same E.
constexpr PlannerSettings new_ground_settings(PlannerSettings base = PlannerSettings{}) noexcept {
  base.exploration = Exploration::NewGround;
  base.claims = Claims::Heard;
  base.occupancy = Occupancy::Present;
  base.local_explored = 0;
  base.tuning.solver.improve_incumbent = false;
  return base;
}

/// `base` with the paper's E over the grid's rectangles: the local MILP's explored rectangles
/// are the largest explored ground within self's reach (the grid: ExploringConfig has 64 cells a
/// side), grown by the sensing square, E of every local robot (docs/simulator.md, "Exploration settings").
constexpr PlannerSettings exploring_settings(PlannerSettings base = PlannerSettings{}) noexcept {
  base.exploration = Exploration::Rectangles;
  base.local_explored = base.local_explored > 0 ? base.local_explored : std::uint8_t{2};
  base.explored_view = ExploredView::Reach;
  base.explored_margin_percent = 100;
  base.local_explorers = 0;
  return base;
}

namespace internal {
template <typename Cfg>
struct PlannerStorage {  ///< a base, so that it is constructed before PlannerCore takes views of it
  milp::Problem<Scalar, Cfg::kRows, Cfg::kCols, Cfg::kNnz> problem;
  milp::Workspace<Scalar, Cfg::kRows, Cfg::kCols, Cfg::kNnz, Cfg::kNodes> workspace;
  /// Two scratch areas that are never live together share memory: the solver's start point and
  /// heuristic (only inside a solve) and the exact path search (only between solves).
  union Scratch {
    model::PathWorkspace<Scalar> paths;
    model::StartWorkspace<Scalar, Cfg::kCols, Cfg::kNnz, kMaxLocalRobots> start;
  } scratch{};
  model::ExploredGrid<Scalar, Cfg::kGrid> grid;
};
}  // namespace internal

/// A planner with its own storage. Large: give it static storage.
template <typename Cfg>
class Planner : private internal::PlannerStorage<Cfg>, public PlannerCore {
  using Storage = internal::PlannerStorage<Cfg>;

 public:
  /// Not constexpr on purpose: a constant-initialised planner holds pointers into itself, so the
  /// compiler puts the whole object (97 KB with DefaultConfig) into .data, i.e. into flash as well
  /// as RAM. As it is, a static planner is zero-initialised in .bss and this constructor wires the
  /// views at start-up (ctest eta.m4.static_planner_is_bss keeps the image's .data small).
  Planner() noexcept
      : Storage(), PlannerCore(PlannerMemory{this->problem.view(), this->workspace.view(), &this->scratch.paths,
                                 this->scratch.start.view(), this->grid.view()}) {}
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;
};

}  // namespace eta::planner
