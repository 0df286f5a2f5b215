// The task-allocation MILP on tiny instances against brute force over a grid of positions.
//  - optimal: the MILP's objective is at least the best grid configuration under the same
//    geometry (its polygons, L-inf apart and 1 cm margins), which the MILP can represent;
//  - sound: the exact evaluator scores the MILP's positions at least as high as it claims;
//  - presolve: fewer binaries than the naive count; every returned position passes the exact
//    reachability check after verify_positions.
#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>

#include "../../support/milp_fixture.hpp"
#include "eta/model/formulation.hpp"
#include "eta/model/linearize.hpp"
#include "eta/model/heuristic.hpp"

using eta::model::Point;
using eta::model::Rect;

namespace {
using World = eta::model::World<double>;
eta::model::PathWorkspace<double> g_paths;
// The largest world random_world() draws (4 robots, 3 targets, an obstacle, an explored
// rectangle, every hop level, 4 frontiers), whatever the bounds decide.
constexpr eta::milp::ProblemSize kLargest = eta::model::formulation_size(4, 3, 1, 1, 0, 4);
constexpr eta::milp::Index kRows = kLargest.rows, kCols = kLargest.cols;
constexpr std::uint32_t kNnz = kLargest.nnz;
eta::milp::Problem<double, kRows, kCols, kNnz> g_problem;
eta::milp::Workspace<double, kRows, kCols, kNnz, 4096> g_workspace;
eta::model::StartWorkspace<double, kCols, kNnz, 4> g_start;  ///< the position-search cases' (one at a time)

World random_world(eta::sim::SplitMix64& rng, int robots) {
  World w;
  w.box = Rect<double>{{0, 0}, {6, 6}};
  w.tau = 2;
  if (rng.range(0, 1) == 1) {
    const double x = rng.range(1, 3), y = rng.range(1, 3);
    (void)w.obstacles.push_back(Rect<double>{{x, y}, {x + rng.range(1, 2), y + rng.range(1, 2)}});
  }
  for (int i = 0; i < robots; ++i) {
    Point<double> pos;
    bool ok;
    do {
      pos = {rng.range(0, 12) / 2.0, rng.range(0, 12) / 2.0};
      ok = true;
      for (const auto& o : w.obstacles) ok = ok && !o.interior_contains(pos);
    } while (!ok);
    (void)w.robots.push_back({static_cast<std::uint8_t>(i), pos, rng.range(1, 2) / 2.0, rng.range(2, 4) / 2.0,
                              rng.range(3, 6) / 2.0});
  }
  const int targets = rng.range(1, 3);
  for (int k = 0; k < targets; ++k) {
    (void)w.targets.push_back({static_cast<std::uint8_t>(k), {rng.range(0, 12) / 2.0, rng.range(0, 12) / 2.0},
                               static_cast<std::uint8_t>(rng.range(1, 2))});
  }
  if (rng.range(0, 1) == 1) {
    const double x = rng.range(0, 4), y = rng.range(0, 4);
    (void)w.explored.push_back(Rect<double>{{x, y}, {x + 2, y + 2}});
  }
  if (rng.range(0, 1) == 1) {  // new ground: up to two disjoint squares per robot (the first two)
    for (int i = 0; i < robots && i < 2; ++i) {
      const double half = rng.range(2, 4) / 8.0;
      for (int q = 0; q < rng.range(0, 2); ++q) {
        const Point<double> c{rng.range(0, 12) / 2.0, rng.range(0, 12) / 2.0};
        bool apart = true;
        for (const auto& f : w.frontiers) {
          apart = apart && (f.robot != i || std::fmax(std::fabs(f.pos.x - c.x), std::fabs(f.pos.y - c.y)) > f.half + half);
        }
        if (apart) (void)w.frontiers.push_back({c, half, static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(rng.range(1, 15))});
      }
    }
  }
  return w;
}

/// The score under the MILP's own geometry (its polygons, L-inf apart and margins: linearize.hpp).
std::int64_t conservative_score(const World& w, const Point<double>* at, const eta::model::Weights& wt) {
  const std::size_t n = w.robots.size();
  std::int64_t covered = 0, connected = 0, apart = 0, outside = 0;
  for (const auto& t : w.targets) {
    int c = 0;
    for (std::size_t i = 0; i < n; ++i) c += eta::model::within_excess(at[i], t.pos, w.robots[i].sensing) <= 0;
    covered += c >= t.required;
  }
  int comp[8];
  for (std::size_t i = 0; i < n; ++i) comp[i] = static_cast<int>(i);
  for (std::size_t pass = 0; pass < n; ++pass) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const double c = std::fmin(w.robots[i].comm, w.robots[j].comm);
        if (i != j && eta::model::within_excess(at[i], at[j], c) <= 0) comp[i] = comp[j] = std::min(comp[i], comp[j]);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      connected += comp[i] == comp[j];
      apart += eta::model::apart_shortfall(at[i], at[j], w.robots[i].sensing + w.robots[j].sensing) <= 0;
    }
    const std::size_t explorers = w.explorers == 0 || w.explorers > n ? n : w.explorers;
    for (const auto& e : w.explored) outside += i < explorers && !(eta::model::outside_depth(at[i], e, false) > 0);  // the MILP's margin
  }
  for (const auto& f : w.frontiers) {
    if (f.robot < n && eta::model::inside_excess(at[f.robot], f.square()) <= 0) outside += f.value;
  }
  return wt.alpha * covered + wt.beta * connected + wt.gamma * apart + wt.delta * outside;
}

/// Grid candidates the MILP admits for robot i: in the box, L1 budget, outside obstacles with
/// the MILP's clearance (a point on an obstacle's side is free space, but not an end point).
int candidates(const World& w, std::size_t i, double step, Point<double>* out) {
  const auto& r = w.robots[i];
  const double b = r.speed * w.tau;
  int n = 0;
  for (double dx = -b; dx <= b + 1e-9; dx += step) {
    for (double dy = -b; dy <= b + 1e-9; dy += step) {
      const Point<double> q{r.pos.x + dx, r.pos.y + dy};
      if (std::fabs(dx) + std::fabs(dy) > b + 1e-9 || !w.box.contains(q)) continue;
      bool ok = true;
      for (const auto& o : w.obstacles) ok = ok && !(eta::model::outside_depth(q, o, true) > 0);
      if (ok) out[n++] = q;
    }
  }
  return n;
}
}  // namespace

TEST_SUITE("model") {
  TEST_CASE("formulation: optimal against grid brute force, sound by the exact evaluator") {
    eta::sim::SplitMix64 rng{2024};
    static Point<double> cand[3][400];
    int solved = 0;
    long presolve_saved = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const int robots = trial % 2 == 0 ? 2 : 3;
      World w = random_world(rng, robots);
      w.explorers = trial % 4 == 1 ? 1 : 0;  // E of robot 0 only (the planner's local problem)
      const auto wv = eta::model::view(w);
      auto p = g_problem.view();
      eta::model::Formulation f;
      const eta::Status st = eta::model::build_formulation(wv, eta::model::Weights{}, p, f);
      CAPTURE(trial);
      REQUIRE(st == eta::Status::Ok);
      CHECK(f.stats.binaries <= f.stats.binaries_naive);
      presolve_saved += f.stats.binaries_naive - f.stats.binaries;
      const auto r = eta::milp::solve(p, g_workspace.view(), eta::milp::Settings<double>{});
      MESSAGE("robots " << robots << " targets " << w.targets.size() << ": rows " << f.stats.rows << " cols "
                        << f.stats.cols << " binaries " << f.stats.binaries << " (naive " << f.stats.binaries_naive
                        << ") nodes " << r.nodes);
      REQUIRE(r.status == eta::milp::MilpStatus::Optimal);
      ++solved;
      Point<double> at[3];
      for (int i = 0; i < robots; ++i) at[i] = {r.x[f.x[i]], r.x[f.y[i]]};
      // Sound: the exact evaluator confirms at least what the MILP claims.
      const auto exact = eta::model::evaluate(wv, eta::Span<const Point<double>>(at, static_cast<std::size_t>(robots)), f.weights);
      CHECK(static_cast<double>(exact.weighted) >= r.objective - 1e-6);
      if (static_cast<double>(exact.weighted) < r.objective - 1e-6) {
        MESSAGE("claimed " << r.objective << " exact T " << exact.covered << " C " << exact.connected << " A " << exact.apart
                << " E " << exact.explore << " weights " << f.weights.alpha << "/" << f.weights.beta << "/" << f.weights.gamma
                << "/" << f.weights.delta << " offset " << p.objective_offset());
        for (int i = 0; i < robots; ++i) MESSAGE("robot " << i << " from " << w.robots[static_cast<std::size_t>(i)].pos.x << "," << w.robots[static_cast<std::size_t>(i)].pos.y << " to " << at[i].x << "," << at[i].y << " s " << w.robots[static_cast<std::size_t>(i)].sensing << " c " << w.robots[static_cast<std::size_t>(i)].comm);
        for (const auto& t : w.targets) MESSAGE("target " << t.pos.x << "," << t.pos.y << " req " << int(t.required));
        for (const auto& e : w.explored) MESSAGE("explored " << e.lo.x << "," << e.lo.y << " " << e.hi.x << "," << e.hi.y);
        for (const auto& o : w.obstacles) MESSAGE("obstacle " << o.lo.x << "," << o.lo.y << " " << o.hi.x << "," << o.hi.y);
        for (eta::milp::Index j = 0; j < p.cols(); ++j) if (p.cost(j) != 0) MESSAGE("col " << j << " cost " << p.cost(j) << " = " << r.x[j]);
      }
      // Optimal: no grid configuration scores more under the MILP's own geometry.
      const double step = robots == 2 ? 0.25 : 0.5;
      int nc[3];
      for (int i = 0; i < robots; ++i) nc[i] = candidates(w, static_cast<std::size_t>(i), step, cand[i]);
      std::int64_t best = -1;
      Point<double> q[3];
      for (int a = 0; a < nc[0]; ++a) {
        q[0] = cand[0][a];
        for (int b = 0; b < nc[1]; ++b) {
          q[1] = cand[1][b];
          if (robots == 2) {
            best = std::max(best, conservative_score(w, q, f.weights));
            continue;
          }
          for (int c = 0; c < nc[2]; ++c) {
            q[2] = cand[2][c];
            best = std::max(best, conservative_score(w, q, f.weights));
          }
        }
      }
      CHECK(r.objective >= static_cast<double>(best) - 1e-6);
      // Every position handed on passes the exact reachability check.
      (void)eta::model::verify_positions(wv, eta::Span<Point<double>>(at, static_cast<std::size_t>(robots)), g_paths);
      for (int i = 0; i < robots; ++i) {
        CHECK(eta::model::reachable(w.robots[static_cast<std::size_t>(i)].pos, at[i],
                                    w.robots[static_cast<std::size_t>(i)].speed * w.tau, w.box, wv.obstacles, g_paths));
      }
    }
    CHECK(solved == 40);
    MESSAGE("binaries removed by presolve over 40 instances: " << presolve_saved);
    CHECK(presolve_saved > 0);
  }

  TEST_CASE("position search: scores as the MILP counts, only improves, stays where robots may end") {
    auto& start = g_start;
    eta::sim::SplitMix64 rng{77};
    int improved = 0, restarts_gained = 0, restart_calls_gained = 0;
    for (int trial = 0; trial < 60; ++trial) {
      const int robots = 2 + trial % 3;
      const World w = random_world(rng, robots);
      const auto wv = eta::model::view(w);
      auto p = g_problem.view();
      eta::model::Formulation f;
      REQUIRE(eta::model::build_formulation(wv, eta::model::Weights{}, p, f, static_cast<std::uint8_t>(trial % 3)) ==
              eta::Status::Ok);
      auto sv = start.view();
      REQUIRE(eta::model::index_columns(p, f, wv, sv));
      // Random end positions inside each robot's columns and L1 budget, outside obstacles.
      Point<double> at[4];
      for (int i = 0; i < robots; ++i) {
        const auto& r = w.robots[static_cast<std::size_t>(i)];
        const double b = r.speed * w.tau;
        Point<double> q = r.pos;
        for (int attempt = 0; attempt < 50; ++attempt) {
          const double dx = (rng.range(0, 2000) / 1000.0 - 1) * b, dy = (rng.range(0, 2000) / 1000.0 - 1) * (b - std::fabs(dx));
          const Point<double> c{std::fmin(p.col_ub(f.x[i]), std::fmax(p.col_lb(f.x[i]), r.pos.x + dx)),
                                std::fmin(p.col_ub(f.y[i]), std::fmax(p.col_lb(f.y[i]), r.pos.y + dy))};
          bool clear = true;
          for (const auto& o : w.obstacles) clear = clear && eta::model::outside_depth(c, o, true) <= 0;
          if (clear) {
            q = c;
            break;
          }
        }
        at[i] = q;
      }
      const auto n = static_cast<std::size_t>(robots);
      CAPTURE(trial);
      // The completion of the positions is a feasible MILP point whose objective is the score.
      const auto milp_objective = [&](const Point<double>* pos) {
        if (!eta::model::start_solution(sv, eta::Span<const Point<double>>(pos, n), sv.x)) return -1e300;
        for (eta::milp::Index r = 0; r < p.rows(); ++r) {
          double act = 0;
          for (std::uint32_t k = p.row_begin(r); k < p.row_end(r); ++k) act += p.entry_value(k) * sv.x[p.entry_col(k)];
          if (act < p.row_lo(r) - 1e-7 || act > p.row_hi(r) + 1e-7) return -2e300;
        }
        double z = p.objective_offset();
        for (eta::milp::Index j = 0; j < p.cols(); ++j) z += p.cost(j) * sv.x[j];
        return z;
      };
      const auto before = eta::model::score_positions(wv, f, eta::Span<const Point<double>>(at, n), sv.relations);
      CHECK(milp_objective(at) == static_cast<double>(before.weighted));
      // The search's early rejection says "weighs less" exactly when the score does: each of its
      // bounds on the terms still to count holds (here and at the descent's end below, where more
      // robots hold their relations and frontiers).
      const auto rejects_as_scored = [&](const Point<double>* pos, std::int64_t weighted) {
        for (const std::int64_t d : {-1000000, -1, 0, 1, 1000000}) {
          const std::int64_t against = weighted + d;
          CHECK(eta::model::weighs_less(wv, f, eta::Span<const Point<double>>(pos, n), sv.relations, against) ==
                (weighted < against));
        }
      };
      rejects_as_scored(at, before.weighted);
      const auto where_robots_may_end = [&](const Point<double>* pos) {
        for (std::size_t i = 0; i < n; ++i) {
          const auto& r = w.robots[i];
          CHECK(std::fabs(pos[i].x - r.pos.x) + std::fabs(pos[i].y - r.pos.y) <= r.speed * w.tau + 1e-9);
          CHECK(pos[i].x >= p.col_lb(f.x[i]));
          CHECK(pos[i].x <= p.col_ub(f.x[i]));
          CHECK(pos[i].y >= p.col_lb(f.y[i]));
          CHECK(pos[i].y <= p.col_ub(f.y[i]));
          for (const auto& o : w.obstacles) CHECK(eta::model::outside_depth(pos[i], o, true) <= 0);
        }
      };
      Point<double> again[4], staged_at[4];
      for (std::size_t i = 0; i < n; ++i) again[i] = staged_at[i] = at[i];
      const auto after = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(at, n), 400, sv.relations);
      CHECK(after.weighted >= before.weighted);
      improved += after.weighted > before.weighted ? 1 : 0;
      CHECK(milp_objective(at) == static_cast<double>(after.weighted));
      rejects_as_scored(at, after.weighted);
      where_robots_may_end(at);
      // Deterministic: the same start gives the same bits.
      const auto twice = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(again, n), 400, sv.relations);
      CHECK(twice.weighted == after.weighted);
      for (std::size_t i = 0; i < n; ++i) CHECK((again[i].x == at[i].x && again[i].y == at[i].y));
      // A descent skips a block of moves that would repeat with nothing kept since (the relation
      // scratch's block memos): without the memos it ends with the same positions, score and
      // scorings, for each descent, for restarts, with budgets that end it within a block, and
      // with a stall (scorings without a kept move) that ends it there.
      {
        auto no_memo = sv.relations;
        no_memo.blocks = nullptr;
        for (const auto descent : {eta::model::Descent::Sweep, eta::model::Descent::Staged}) {
          for (const std::uint32_t budget : {37u, 150u, 400u}) {
            for (const std::uint32_t stall : {0u, 13u, 60u}) {
              CAPTURE(budget);
              CAPTURE(stall);
              Point<double> memo_at[4], plain_at[4];
              for (std::size_t i = 0; i < n; ++i) memo_at[i] = plain_at[i] = again[i];
              std::uint32_t memo_scorings = 0, plain_scorings = 0;
              const auto m = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(memo_at, n), budget,
                                                           sv.relations, descent, &memo_scorings, stall);
              const auto q = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(plain_at, n), budget,
                                                           no_memo, descent, &plain_scorings, stall);
              CHECK(m.weighted == q.weighted);
              CHECK(m.shortfall == q.shortfall);
              CHECK(memo_scorings == plain_scorings);
              for (std::size_t i = 0; i < n; ++i) CHECK((memo_at[i].x == plain_at[i].x && memo_at[i].y == plain_at[i].y));
              std::uint32_t memo_spent = 0, plain_spent = 0;
              const auto mr = eta::model::restart_positions(wv, f, p, eta::Span<Point<double>>(memo_at, n), m, 4,
                                                            budget / 2, static_cast<std::uint32_t>(trial), sv.relations,
                                                            budget, &memo_spent, stall);
              const auto qr = eta::model::restart_positions(wv, f, p, eta::Span<Point<double>>(plain_at, n), q, 4,
                                                            budget / 2, static_cast<std::uint32_t>(trial), no_memo, budget,
                                                            &plain_spent, stall);
              CHECK(mr.weighted == qr.weighted);
              CHECK(mr.shortfall == qr.shortfall);
              CHECK(memo_spent == plain_spent);
              for (std::size_t i = 0; i < n; ++i) CHECK((memo_at[i].x == plain_at[i].x && memo_at[i].y == plain_at[i].y));
            }
          }
        }
      }
      // The stall: from a fixed point of the Staged descent (a point it keeps no move from) a
      // descent with stall S ends after its start and S more scorings (where the full descent
      // takes longer), at the same positions; a stall no shorter than the allowance changes nothing.
      {
        Point<double> optimum[4], from[4];
        for (std::size_t i = 0; i < n; ++i) optimum[i] = again[i];
        auto o = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(optimum, n), 1000000, sv.relations,
                                               eta::model::Descent::Staged);
        std::uint32_t full = 0;
        bool fixed = false;
        for (int round = 0; round < 50 && !fixed; ++round) {
          for (std::size_t i = 0; i < n; ++i) from[i] = optimum[i];
          full = 0;
          const auto next = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(from, n), 1000000,
                                                          sv.relations, eta::model::Descent::Staged, &full);
          fixed = true;
          for (std::size_t i = 0; i < n; ++i) fixed = fixed && from[i].x == optimum[i].x && from[i].y == optimum[i].y;
          for (std::size_t i = 0; i < n; ++i) optimum[i] = from[i];
          o = next;
        }
        REQUIRE(fixed);
        for (const std::uint32_t stall : {1u, 9u, 40u}) {
          CAPTURE(stall);
          std::uint32_t spent = 0;
          for (std::size_t i = 0; i < n; ++i) from[i] = optimum[i];
          const auto st = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(from, n), 1000000, sv.relations,
                                                        eta::model::Descent::Staged, &spent, stall);
          CHECK(st.weighted == o.weighted);
          CHECK(spent == std::min(full, stall + 1));
          for (std::size_t i = 0; i < n; ++i) CHECK((from[i].x == optimum[i].x && from[i].y == optimum[i].y));
        }
        std::uint32_t long_stall = 0, none = 0;
        Point<double> a1[4], a2[4];
        for (std::size_t i = 0; i < n; ++i) a1[i] = a2[i] = at[i];
        const auto s1 = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(a1, n), 300, sv.relations,
                                                      eta::model::Descent::Staged, &long_stall, 300);
        const auto s2 = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(a2, n), 300, sv.relations,
                                                      eta::model::Descent::Staged, &none);
        CHECK(s1.weighted == s2.weighted);
        CHECK(long_stall == none);
        // The largest stall is no stall (its end does not wrap round to an early one).
        std::uint32_t largest = 0;
        Point<double> a3[4];
        for (std::size_t i = 0; i < n; ++i) a3[i] = at[i];
        const auto s3 = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(a3, n), 300, sv.relations,
                                                      eta::model::Descent::Staged, &largest, 0xFFFFFFFFu);
        CHECK(s3.weighted == s2.weighted);
        CHECK(largest == none);
        for (std::size_t i = 0; i < n; ++i) CHECK((a1[i].x == a2[i].x && a1[i].y == a2[i].y));
      }
      // The Staged descent and the restarts after it keep the same contract; restarts never
      // return less than they were given, and repeat bit for bit.
      const auto staged = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(staged_at, n), 200,
                                                        sv.relations, eta::model::Descent::Staged);
      CHECK(staged.weighted >= before.weighted);
      CHECK(milp_objective(staged_at) == static_cast<double>(staged.weighted));
      where_robots_may_end(staged_at);
      Point<double> restarted[4], restarted_again[4];
      for (std::size_t i = 0; i < n; ++i) restarted[i] = restarted_again[i] = staged_at[i];
      const auto r1 = eta::model::restart_positions(wv, f, p, eta::Span<Point<double>>(restarted, n), staged, 3, 150,
                                                    static_cast<std::uint32_t>(trial), sv.relations);
      CHECK(r1.weighted >= staged.weighted);
      restarts_gained += r1.weighted > staged.weighted ? 1 : 0;
      CHECK(milp_objective(restarted) == static_cast<double>(r1.weighted));
      where_robots_may_end(restarted);
      const auto r2 = eta::model::restart_positions(wv, f, p, eta::Span<Point<double>>(restarted_again, n), staged, 3,
                                                    150, static_cast<std::uint32_t>(trial), sv.relations);
      CHECK(r2.weighted == r1.weighted);
      for (std::size_t i = 0; i < n; ++i) CHECK((restarted_again[i].x == restarted[i].x && restarted_again[i].y == restarted[i].y));
      // The heuristic restarts at the first restart_calls calls of a solve only: a later call
      // gives what a solve without restarts gives there, an earlier one no less. The LP point:
      // the random positions, every other column at its upper bound (a bound that leaves room).
      static double lp[kCols];  // the StartWorkspace's columns
      REQUIRE(p.cols() <= kCols);
      for (eta::milp::Index j = 0; j < p.cols(); ++j) lp[j] = p.col_ub(j);
      for (std::size_t i = 0; i < n; ++i) {
        lp[f.x[i]] = at[i].x;
        lp[f.y[i]] = at[i].y;
      }
      const auto calls = [&](std::uint32_t restart_calls) {
        sv.search_evaluations = 150;
        sv.search_restarts = 3;
        sv.restart_calls = restart_calls;
        sv.heuristic_calls = 0;
        struct Objectives {
          double at[3];  // of each call's point (-1e300: none)
          double operator[](std::size_t k) const { return at[k]; }
        } z{};
        for (std::size_t call = 0; call < 3; ++call) {
          const double* x = eta::model::complete_lp_positions<double>(&sv, lp);
          double v = -1e300;
          if (x != nullptr) {
            v = p.objective_offset();
            for (eta::milp::Index j = 0; j < p.cols(); ++j) v += p.cost(j) * x[j];
          }
          z.at[call] = v;
        }
        CHECK(sv.heuristic_calls == 3);
        return z;
      };
      const auto none = calls(0), first = calls(1), every = calls(0xFFFFFFFFu);
      CHECK(first[0] >= none[0]);
      CHECK(first[1] == none[1]);
      CHECK(first[2] == none[2]);
      for (std::size_t call = 0; call < 3; ++call) CHECK(every[call] >= none[call]);
      restart_calls_gained += every[1] > none[1] ? 1 : 0;
      sv.search_restarts = 0;
      sv.restart_calls = 0xFFFFFFFFu;
    }
    MESSAGE("random positions improved by the search: " << improved << " of 60; restarts improved the Staged descent's "
                                                        << restarts_gained << " times; restarts at a later heuristic call "
                                                        << restart_calls_gained << " times");
    CHECK(improved >= 30);
  }

  /// A 3-robot world (rng seed), its formulation in g_problem, and the position search of it from
  /// the robots' positions: refused checks that it says kUnscored and leaves them where they are.
  struct SearchCase {
    World w;
    eta::milp::ProblemView<double> p = g_problem.view();
    eta::model::Formulation f;
    Point<double> at[3];
    explicit SearchCase(std::uint64_t seed) {
      eta::sim::SplitMix64 rng{seed};
      w = random_world(rng, 3);
      w.frontiers.clear();
      REQUIRE(eta::model::build_formulation(eta::model::view(w), eta::model::Weights{}, p, f) == eta::Status::Ok);
    }
    eta::model::PositionScore<double> search(const eta::model::RelationView<double>& rel) {
      for (std::size_t i = 0; i < 3; ++i) at[i] = w.robots[i].pos;
      return eta::model::improve_positions(eta::model::view(w), f, p, eta::Span<Point<double>>(at, 3), 100, rel);
    }
    void check_refused(const eta::model::RelationView<double>& rel) {
      CHECK(search(rel).weighted == INT64_MIN);
      for (std::size_t i = 0; i < 3; ++i) CHECK((at[i].x == w.robots[i].pos.x && at[i].y == w.robots[i].pos.y));
    }
  };

  TEST_CASE("position search: a robot enters its frontier square where a neighbour makes room") {
    // Robot 0's frontier square lies where its sensing square would overlap robot 1's: no move of
    // one robot gains (robot 0 in breaks A, robot 1 away alone changes nothing), a pair move of
    // the two does: robot 0 in, robot 1 pushed just clear of it, still linked.
    static eta::model::RelationWorkspace<double, 4> relations;
    World w;
    w.box = Rect<double>{{0, 0}, {20, 20}};
    w.tau = 1;
    REQUIRE(w.robots.push_back({0, {5, 5}, 2, 1, 10}) == eta::Status::Ok);
    REQUIRE(w.robots.push_back({1, {7.2, 5}, 2, 1, 10}) == eta::Status::Ok);
    REQUIRE(w.frontiers.push_back({{6.5, 5}, 0.3, 0, 10}) == eta::Status::Ok);
    const auto wv = eta::model::view(w);
    auto p = g_problem.view();
    eta::model::Formulation f;
    REQUIRE(eta::model::build_formulation(wv, eta::model::Weights{}, p, f) == eta::Status::Ok);
    const eta::model::Weights& wt = f.weights;
    for (const eta::model::Descent d : {eta::model::Descent::Sweep, eta::model::Descent::Staged}) {
      Point<double> at[2] = {w.robots[0].pos, w.robots[1].pos};
      const auto start = eta::model::score_positions(wv, f, eta::Span<const Point<double>>(at, 2), relations.view());
      CHECK(start.weighted == wt.sum(0, 1, 1, 0));  // linked and apart, outside the square
      const auto s = eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(at, 2), 500, relations.view(), d);
      CAPTURE(static_cast<int>(d));
      CHECK(s.weighted == wt.sum(0, 1, 1, 10));
      CHECK(eta::model::inside_excess(at[0], w.frontiers[0].square()) <= 0);
      CHECK(eta::model::apart_shortfall(at[0], at[1], 2.0) <= 0);
      CHECK(s.weighted == eta::model::score_positions(wv, f, eta::Span<const Point<double>>(at, 2), relations.view()).weighted);
    }
  }

  TEST_CASE("position search: its early rejection holds for any weights >= 0, and is off with a negative weight") {
    auto& start = g_start;
    eta::sim::SplitMix64 rng{91};
    int rejected = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const int robots = 2 + trial % 3;
      const World w = random_world(rng, robots);
      const auto wv = eta::model::view(w);
      const auto n = static_cast<std::size_t>(robots);
      // Other orders than the lexicographic one (E above C, weights of one), and one weight < 0.
      for (const eta::model::Weights weights : {eta::model::Weights{1000000, 1, 1000, 10}, eta::model::Weights{1, 1, 1, 1},
                                                eta::model::Weights{1000, -1, 10, 1}}) {
        auto p = g_problem.view();
        eta::model::Formulation f;
        REQUIRE(eta::model::build_formulation(wv, weights, p, f) == eta::Status::Ok);
        auto sv = start.view();
        REQUIRE(eta::model::index_columns(p, f, wv, sv));
        Point<double> at[4];
        for (std::size_t i = 0; i < n; ++i) at[i] = w.robots[i].pos;
        (void)eta::model::improve_positions(wv, f, p, eta::Span<Point<double>>(at, n), 200, sv.relations);
        const auto s = eta::model::score_positions(wv, f, eta::Span<const Point<double>>(at, n), sv.relations);
        CAPTURE(trial);
        CAPTURE(weights.beta);
        for (const std::int64_t d : {-5000, -1, 0, 1, 5000}) {
          const bool less = eta::model::weighs_less(wv, f, eta::Span<const Point<double>>(at, n), sv.relations, s.weighted + d);
          CHECK(less == (weights.beta >= 0 && d > 0));
          rejected += less ? 1 : 0;
        }
      }
    }
    CHECK(rejected > 0);
  }

  TEST_CASE("position search: a world larger than the relation scratch is refused, positions untouched") {
    static eta::model::RelationWorkspace<double, 2> small;
    SearchCase c(5);
    c.check_refused(small.view());
  }

  TEST_CASE("position search: a relation view without its undo or frontier table is refused, positions untouched") {
    static eta::model::RelationWorkspace<double, 4> relations;
    SearchCase c(7);
    CHECK(c.search(relations.view()).weighted != INT64_MIN);
    auto no_undo = relations.view();
    no_undo.undo = nullptr;
    c.check_refused(no_undo);
    auto no_table = relations.view();
    no_table.frontiers_of = nullptr;
    c.check_refused(no_table);
  }

  TEST_CASE("position search: a robot with more frontiers than kFrontiersPerRobot is refused, positions untouched") {
    // validate() refuses such a world; the search, which may be handed an unvalidated view, must
    // refuse it too (its undo keeps kFrontiersPerRobot frontier relations per robot).
    static eta::model::RelationWorkspace<double, 4> relations;
    SearchCase c(6);
    const auto give_robot_0 = [&c](std::size_t frontiers) {
      c.w.frontiers.clear();
      for (std::size_t k = 0; k < frontiers; ++k) {
        eta::model::Frontier<double> fr;
        fr.pos = Point<double>{c.w.robots[0].pos.x + 0.2 * static_cast<double>(k), c.w.robots[0].pos.y};
        fr.half = 0.05;
        fr.robot = 0;
        fr.value = 3;
        REQUIRE(c.w.frontiers.push_back(fr) == eta::Status::Ok);
      }
    };
    give_robot_0(eta::model::kFrontiersPerRobot);
    CHECK(c.search(relations.view()).weighted != INT64_MIN);
    give_robot_0(eta::model::kFrontiersPerRobot + 1);
    c.check_refused(relations.view());
    CHECK(eta::model::validate(eta::model::view(c.w)) == eta::model::WorldStatus::BadFrontier);
  }

  TEST_CASE("formulation: running out of room anywhere is capacity_exceeded, never a verdict on the world") {
    // Every valid world, built into every smaller budget of rows (then columns, then nonzeros):
    // the builder runs out in each section of the formulation in turn (positions, obstacles,
    // targets, apart, explored, links and reach), and the answer is always CapacityExceeded,
    // never InvalidArgument (which would make the planner refuse instead of shrinking).
    eta::sim::SplitMix64 rng{31};
    int sweeps = 0, with_obstacle = 0;
    for (int trial = 0; trial < 12; ++trial) {
      World w = random_world(rng, 2 + trial % 2);
      if (w.obstacles.empty()) (void)w.obstacles.push_back(Rect<double>{{2.5, 2.5}, {3.5, 3.5}});
      bool clear = true;
      for (const auto& r : w.robots) clear = clear && !w.obstacles[0].interior_contains(r.pos);
      if (!clear) continue;
      const auto wv = eta::model::view(w);
      eta::model::Formulation f;
      auto full = g_problem.view();
      REQUIRE(eta::model::build_formulation(wv, eta::model::Weights{}, full, f) == eta::Status::Ok);
      const auto rows = full.rows(), cols = full.cols();
      const auto nnz = full.nnz();
      ++with_obstacle;
      CAPTURE(trial);
      for (eta::milp::Index r = 0; r < rows; ++r) {
        auto p = g_problem.view(r, kCols, kNnz);
        CHECK(eta::model::build_formulation(wv, eta::model::Weights{}, p, f) == eta::Status::CapacityExceeded);
        ++sweeps;
      }
      for (eta::milp::Index c = 0; c < cols; ++c) {
        auto p = g_problem.view(kRows, c, kNnz);
        CHECK(eta::model::build_formulation(wv, eta::model::Weights{}, p, f) == eta::Status::CapacityExceeded);
      }
      for (std::uint32_t z = 0; z < nnz; z += 7) {
        auto p = g_problem.view(kRows, kCols, z);
        CHECK(eta::model::build_formulation(wv, eta::model::Weights{}, p, f) == eta::Status::CapacityExceeded);
      }
    }
    CHECK(with_obstacle >= 8);
    MESSAGE("row budgets tried: " << sweeps);
  }

  TEST_CASE("formulation_size: reached when every relation is open and never exceeded") {
    // A world whose bounds decide nothing: robots with a 10 m budget in the middle of a 100 m box
    // (every diamond row needed), small obstacles, explored squares and targets among them (every
    // side, facet and direction possible, none certain), links possible between all of them.
    static eta::milp::Problem<double, 2048, 1024, 8192> big;
    for (std::size_t hops : {1u, 2u, 3u, 0u}) {
      World w;
      w.box = Rect<double>{{0, 0}, {100, 100}};
      w.tau = 1;
      for (int i = 0; i < 5; ++i) {
        (void)w.robots.push_back({static_cast<std::uint8_t>(i), {50.0 + i, 50.0 - 0.5 * i}, 10, 1, 3});
      }
      (void)w.obstacles.push_back(Rect<double>{{52.2, 52}, {53, 53}});
      (void)w.obstacles.push_back(Rect<double>{{47, 46}, {48, 47}});
      (void)w.explored.push_back(Rect<double>{{50.2, 53}, {51, 54}});
      (void)w.explored.push_back(Rect<double>{{45, 52}, {46, 53}});
      (void)w.explored.push_back(Rect<double>{{55, 45}, {56, 46}});
      (void)w.targets.push_back({1, {50, 56}, 1});
      (void)w.targets.push_back({2, {44, 50}, 2});
      for (int i = 0; i < 5; ++i) {  // two new-ground squares per robot, each in reach, none certain
        const auto& r = w.robots[static_cast<std::size_t>(i)];
        (void)w.frontiers.push_back({{r.pos.x + 3, r.pos.y}, 0.5, static_cast<std::uint8_t>(i), 4});
        (void)w.frontiers.push_back({{r.pos.x - 3, r.pos.y + 1}, 0.5, static_cast<std::uint8_t>(i), 9});
      }
      REQUIRE(eta::model::validate(eta::model::view(w)) == eta::model::WorldStatus::Ok);
      const eta::milp::ProblemSize bound = eta::model::formulation_size(5, 2, 2, 3, hops, 10);
      auto p = big.view();
      eta::model::Formulation f;
      CAPTURE(hops);
      REQUIRE(eta::model::build_formulation(eta::model::view(w), eta::model::Weights{}, p, f, static_cast<std::uint8_t>(hops)) ==
              eta::Status::Ok);
      CHECK(p.rows() == bound.rows);
      CHECK(p.cols() == bound.cols);
      if (eta::kPolygonSides % 4 == 0) CHECK(p.nnz() == bound.nnz);  // no facet normal on an axis
      CHECK(p.nnz() <= bound.nnz);
      // Exactly that much storage is enough.
      auto exact = big.view(static_cast<eta::milp::Index>(bound.rows), static_cast<eta::milp::Index>(bound.cols),
                            static_cast<std::uint32_t>(bound.nnz));
      CHECK(eta::model::build_formulation(eta::model::view(w), eta::model::Weights{}, exact, f, static_cast<std::uint8_t>(hops)) ==
            eta::Status::Ok);
    }
    // Random worlds (some relations decided by the bounds) stay within it.
    eta::sim::SplitMix64 rng{57};
    for (int trial = 0; trial < 40; ++trial) {
      const World w = random_world(rng, 1 + trial % 4);
      const auto wv = eta::model::view(w);
      const std::size_t hops = static_cast<std::size_t>(trial % 3);
      const eta::milp::ProblemSize bound =
          eta::model::formulation_size(w.robots.size(), w.targets.size(), w.obstacles.size(), w.explored.size(), hops,
                                       w.frontiers.size());
      auto p = big.view(static_cast<eta::milp::Index>(bound.rows), static_cast<eta::milp::Index>(bound.cols),
                        static_cast<std::uint32_t>(bound.nnz));
      eta::model::Formulation f;
      CAPTURE(trial);
      REQUIRE(eta::model::build_formulation(wv, eta::model::Weights{}, p, f, static_cast<std::uint8_t>(hops)) == eta::Status::Ok);
      CHECK(eta::milp::ProblemSize{p.rows(), p.cols(), p.nnz()}.fits_in(bound));
    }
  }

  TEST_CASE("formulation: a robot that cannot move may stand inside an obstacle's clearance") {
    // Found by the quality benchmark (random:12, intentions): a neighbour fixed at its intention
    // (speed 0) 1 cm from an obstacle this robot knows made the whole local world invalid_input.
    World w;
    w.box = Rect<double>{{0, 0}, {10, 10}};
    w.tau = 1;
    (void)w.obstacles.push_back(Rect<double>{{4, 4}, {6, 6}});
    (void)w.robots.push_back({0, {2, 2}, 1, 1, 4});        // self, free to move
    (void)w.robots.push_back({1, {3.99, 5}, 0, 1, 4});     // fixed, 1 cm west of the obstacle
    (void)w.targets.push_back({1, {3, 5}, 1});
    REQUIRE(eta::model::validate(eta::model::view(w)) == eta::model::WorldStatus::Ok);
    eta::model::Formulation f;
    auto p = g_problem.view();
    CHECK(eta::model::build_formulation(eta::model::view(w), eta::model::Weights{}, p, f) == eta::Status::Ok);
    const auto r = eta::milp::solve(p, g_workspace.view(), eta::milp::Settings<double>{});
    CHECK(eta::milp::has_solution(r.status));
    // A robot that can move but never clears the 2 cm clearance is still a verdict on the world.
    w.robots[1].speed = 0.005;
    CHECK(eta::model::build_formulation(eta::model::view(w), eta::model::Weights{}, p, f) == eta::Status::InvalidArgument);
  }

  TEST_CASE("formulation rejects an invalid world and a too-small problem") {
    World w;
    w.box = Rect<double>{{0, 0}, {6, 6}};
    w.tau = 0;  // bad period
    (void)w.robots.push_back({0, {1, 1}, 1, 1, 2});
    auto p = eta::test::MilpFixture<double>::fresh();
    eta::model::Formulation f;
    CHECK(eta::model::build_formulation(eta::model::view(w), eta::model::Weights{}, p, f) == eta::Status::InvalidArgument);
    w.tau = 2;
    static eta::milp::Problem<double, 2, 4, 16> tiny;
    auto small = tiny.view();
    (void)w.robots.push_back({1, {3, 3}, 1, 1, 2});
    (void)w.robots.push_back({2, {5, 5}, 1, 1, 2});
    CHECK(eta::model::build_formulation(eta::model::view(w), eta::model::Weights{}, small, f) ==
          eta::Status::CapacityExceeded);
  }
}
