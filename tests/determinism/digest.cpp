// eta_digest / eta_mcu_digest: the same computations on the host and on the emulated Cortex-M4,
// printed bit for bit, so that `make test` can check that both give identical results
// (Standards: same inputs, bit-identical results on host and target). Float, default capacity.
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "eta/detail/hash.hpp"
#include "eta/config.hpp"
#include "eta/milp/solver.hpp"
#include "eta/model/evaluator.hpp"
#include "eta/model/geometry.hpp"
#include "eta/sim/random_milp.hpp"

namespace {
eta::milp::Problem<float, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz> g_problem;
eta::milp::Workspace<float, eta::kMilpMaxRows, eta::kMilpMaxCols, eta::kMilpMaxNnz, eta::kMilpMaxNodes> g_workspace;
eta::model::PathWorkspace<float> g_paths;
eta::model::World<float> g_world;

std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

using Fnv = eta::detail::Fnv1a32;  // over 32-bit words (word_le)
}  // namespace

int main() {
  Fnv all;
  for (int seed = 1; seed <= 200; ++seed) {
    auto p = g_problem.view();
    if (eta::sim::random_milp(static_cast<std::uint64_t>(seed), eta::sim::RandomMilpShape{}, p) != eta::Status::Ok) {
      return 1;
    }
    const auto r = eta::milp::solve(p, g_workspace.view(), eta::milp::Settings<float>{});
    Fnv x;
    if (r.has_incumbent()) {
      for (eta::milp::Index j = 0; j < p.cols(); ++j) x.word_le(bits(r.x[j]));
    }
    std::printf("milp %d %s nodes %lu pivots %lu objective %08lx bound %08lx x %08lx\n", seed,
                eta::milp::to_string(r.status), static_cast<unsigned long>(r.nodes),
                static_cast<unsigned long>(r.iterations), static_cast<unsigned long>(bits(r.objective)),
                static_cast<unsigned long>(bits(r.best_bound)), static_cast<unsigned long>(x.value));
    all.word_le(x.value);
  }
  // Geometry and the evaluator on seeded random worlds.
  eta::sim::SplitMix64 rng{2007};
  for (int trial = 0; trial < 100; ++trial) {
    g_world = eta::model::World<float>{};
    g_world.box = eta::model::Rect<float>{{0, 0}, {12, 12}};
    g_world.tau = 4;
    const int k = rng.range(0, 4);
    for (int o = 0; o < k; ++o) {
      const float x0 = static_cast<float>(rng.range(0, 100)) / 10.0f, y0 = static_cast<float>(rng.range(0, 100)) / 10.0f;
      (void)g_world.obstacles.push_back(eta::model::Rect<float>{
          {x0, y0}, {x0 + static_cast<float>(rng.range(5, 20)) / 10.0f, y0 + static_cast<float>(rng.range(5, 20)) / 10.0f}});
    }
    for (int i = 0; i < 4; ++i) {
      const eta::model::Robot<float> robot{static_cast<std::uint8_t>(i),
                                           {static_cast<float>(rng.range(0, 120)) / 10.0f,
                                            static_cast<float>(rng.range(0, 120)) / 10.0f},
                                           1.5f, static_cast<float>(rng.range(10, 20)) / 10.0f, 4.0f};
      (void)g_world.robots.push_back(robot);
    }
    for (int t = 0; t < 3; ++t) {
      (void)g_world.targets.push_back(eta::model::Target<float>{
          static_cast<std::uint8_t>(t),
          {static_cast<float>(rng.range(0, 120)) / 10.0f, static_cast<float>(rng.range(0, 120)) / 10.0f},
          static_cast<std::uint8_t>(rng.range(1, 2))});
    }
    const auto w = eta::model::view(g_world);
    const float d = eta::model::rectilinear_distance(g_world.robots[0].pos, g_world.robots[1].pos, g_world.box,
                                                     w.obstacles, g_paths);
    eta::model::Point<float> at[4];
    for (int i = 0; i < 4; ++i) at[i] = g_world.robots[static_cast<std::size_t>(i)].pos;
    const auto s = eta::model::evaluate(w, eta::Span<const eta::model::Point<float>>(at, 4),
                                        eta::model::lexicographic_weights(4, 0));
    std::printf("world %d %s distance %08lx score %ld %ld\n", trial, eta::model::to_string(eta::model::validate(w)),
                static_cast<unsigned long>(bits(d)), static_cast<long>(s.weighted / 1000000),
                static_cast<long>(s.weighted % 1000000));
    all.word_le(bits(d));
  }
  std::printf("digest %08lx\n", static_cast<unsigned long>(all.value));
  return 0;
}
