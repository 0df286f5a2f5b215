#include <doctest/doctest.h>

#include <cmath>
#include <algorithm>
#include <initializer_list>
#include <limits>

#include "../../support/milp_fixture.hpp"
#include "eta/model/geometry.hpp"

using eta::model::Point;
using eta::model::Rect;

namespace {
template <typename T>
eta::model::PathWorkspace<T>& workspace() {
  static eta::model::PathWorkspace<T> ws;
  return ws;
}

template <typename T>
T dist(Point<T> a, Point<T> b, const Rect<T>& box, std::initializer_list<Rect<T>> obs) {
  return eta::model::rectilinear_distance(a, b, box, eta::Span<const Rect<T>>(obs.begin(), obs.size()), workspace<T>());
}

/// Independent oracle on integer instances: BFS over unit lattice steps, where a step is free
/// iff at least one of the two unit cells beside it is free (inside the box, outside obstacles).
int lattice_bfs(int w, int h, const int (*cells)[16], int ax, int ay, int bx, int by) {
  static int d[17][17];
  static int queue[17 * 17][2];
  for (auto& row : d)
    for (int& v : row) v = -1;
  auto cell_free = [&](int cx, int cy) { return cx >= 0 && cy >= 0 && cx < w && cy < h && cells[cx][cy] == 0; };
  int head = 0, tail = 0;
  d[ax][ay] = 0;
  queue[tail][0] = ax;
  queue[tail++][1] = ay;
  while (head < tail) {
    const int x = queue[head][0], y = queue[head++][1];
    if (x == bx && y == by) return d[x][y];
    const int step[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& s : step) {
      const int nx = x + s[0], ny = y + s[1];
      if (nx < 0 || ny < 0 || nx > w || ny > h || d[nx][ny] >= 0) continue;
      bool free;
      if (s[1] == 0) {  // horizontal step along y between x and nx: cells (min x, y-1) and (min x, y)
        const int cx = x < nx ? x : nx;
        free = cell_free(cx, y - 1) || cell_free(cx, y);
      } else {
        const int cy = y < ny ? y : ny;
        free = cell_free(x - 1, cy) || cell_free(x, cy);
      }
      if (!free) continue;
      d[nx][ny] = d[x][y] + 1;
      queue[tail][0] = nx;
      queue[tail++][1] = ny;
    }
  }
  return -1;
}
}  // namespace

TEST_SUITE("model") {
  TEST_CASE_TEMPLATE("rectilinear distance: hand-checked cases", T, float, double) {
    const Rect<T> box{{0, 0}, {12, 12}};
    const T inf = std::numeric_limits<T>::infinity();
    CHECK(dist<T>({0, 0}, {3, 4}, box, {}) == T(7));
    // A wall [0,4]-[5,6] from the left side: going from (1,3) to (1,7) must pass x = 5.
    CHECK(dist<T>({1, 3}, {1, 7}, box, {Rect<T>{{0, 4}, {5, 6}}}) == T(4 + 4 + 4));
    // Along the obstacle's side is allowed.
    CHECK(dist<T>({5, 3}, {5, 7}, box, {Rect<T>{{0, 4}, {5, 6}}}) == T(4));
    // Zero-width corridor between an obstacle and the wall: blocked.
    CHECK(dist<T>({0, 3}, {0, 7}, box, {Rect<T>{{0, 4}, {5, 6}}}) == T(4 + 10));
    // Zero-width corridor between two touching obstacles: blocked; the way round is longer.
    const Rect<T> left{{2, 2}, {5, 10}}, right{{5, 2}, {8, 10}};
    CHECK(dist<T>({5, 1}, {5, 11}, box, {left, right}) == T(10 + 6));
    // Sealed off: a ring of four obstacles around (6, 6).
    const Rect<T> ring[] = {{{4, 4}, {8, 5}}, {{4, 7}, {8, 8}}, {{4, 5}, {5, 7}}, {{7, 5}, {8, 7}}};
    CHECK(eta::model::rectilinear_distance(Point<T>{6, 6}, Point<T>{0, 0}, box,
                                           eta::Span<const Rect<T>>(ring, 4), workspace<T>()) == inf);
    // Bad end points.
    CHECK(dist<T>({-1, 0}, {3, 4}, box, {}) == inf);
    CHECK(dist<T>({1, 5}, {3, 4}, box, {Rect<T>{{0, 4}, {5, 6}}}) == inf);
    CHECK(dist<T>({std::numeric_limits<T>::quiet_NaN(), 0}, {3, 4}, box, {}) == inf);
    CHECK(eta::model::reachable<T>({1, 3}, {1, 7}, T(12), box,
                                   eta::Span<const Rect<T>>(ring, 0), workspace<T>()));
  }

  TEST_CASE("rectilinear distance agrees with a lattice BFS on 400 random integer instances") {
    eta::sim::SplitMix64 rng{77};
    int reachable = 0, unreachable = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const int w = rng.range(4, 12), h = rng.range(4, 12);
      const Rect<double> box{{0, 0}, {static_cast<double>(w), static_cast<double>(h)}};
      Rect<double> obs[5];
      int cells[16][16] = {};
      const int k = rng.range(0, 5);
      for (int o = 0; o < k; ++o) {
        const int x0 = rng.range(0, w - 1), y0 = rng.range(0, h - 1);
        const int x1 = rng.range(x0 + 1, std::min(w, x0 + 5)), y1 = rng.range(y0 + 1, std::min(h, y0 + 5));
        obs[o] = Rect<double>{{static_cast<double>(x0), static_cast<double>(y0)},
                              {static_cast<double>(x1), static_cast<double>(y1)}};
        for (int cx = x0; cx < x1; ++cx)
          for (int cy = y0; cy < y1; ++cy) cells[cx][cy] = 1;
      }
      const auto inside = [&](int x, int y) {
        for (int o = 0; o < k; ++o) {
          if (obs[o].interior_contains(Point<double>{static_cast<double>(x), static_cast<double>(y)})) return true;
        }
        return false;
      };
      int ax, ay, bx, by;
      do {
        ax = rng.range(0, w);
        ay = rng.range(0, h);
      } while (inside(ax, ay));
      do {
        bx = rng.range(0, w);
        by = rng.range(0, h);
      } while (inside(bx, by));
      const int expect = lattice_bfs(w, h, cells, ax, ay, bx, by);
      const double got = eta::model::rectilinear_distance(
          Point<double>{static_cast<double>(ax), static_cast<double>(ay)},
          Point<double>{static_cast<double>(bx), static_cast<double>(by)}, box,
          eta::Span<const Rect<double>>(obs, static_cast<std::size_t>(k)), workspace<double>());
      CAPTURE(trial);
      if (expect < 0) {
        ++unreachable;
        CHECK(std::isinf(got));
      } else {
        ++reachable;
        CHECK(got == static_cast<double>(expect));
      }
    }
    CHECK(reachable > 300);
    CHECK(unreachable > 0);
  }
}
