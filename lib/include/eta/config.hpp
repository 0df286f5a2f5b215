// eta compile-time configuration: every capacity of the library is fixed here.
// Override a default only through PUBLIC compile definitions on eta_core (CMake cache
// variables ETA_CONFIG_DEFINES), so that every translation unit sees the same values.
#pragma once
#include <cstddef>
#include <cstdint>

#ifndef ETA_MAX_ROBOTS            // robots in one problem (a CGO group or a whole team)
#define ETA_MAX_ROBOTS 16
#endif
#ifndef ETA_MAX_NEIGHBOURS        // k: neighbours in one local problem
#define ETA_MAX_NEIGHBOURS 4
#endif
#ifndef ETA_MAX_TARGETS           // known targets
#define ETA_MAX_TARGETS 16
#endif
#ifndef ETA_MAX_OBSTACLES         // known rectangular obstacles
#define ETA_MAX_OBSTACLES 16
#endif
#ifndef ETA_MAX_EXPLORED          // explored rectangles kept in memory
#define ETA_MAX_EXPLORED 16
#endif
// The local MILP of self + 4 neighbours, 4 targets, 2 explored rectangles and every known
// obstacle: the paper's scenario needs up to 434 rows, 210 columns, 1,382 nonzeros; generated
// scenarios of the same density up to about 500 / 230 / 1,600 (docs/model.md, "Local problem sizes").
#ifndef ETA_MILP_MAX_ROWS         // rows of the local MILP
#define ETA_MILP_MAX_ROWS 512
#endif
#ifndef ETA_MILP_MAX_COLS         // columns of the local MILP
#define ETA_MILP_MAX_COLS 240
#endif
#ifndef ETA_MILP_MAX_NNZ          // nonzeros of the local MILP's constraint matrix
#define ETA_MILP_MAX_NNZ 1664
#endif
#ifndef ETA_MILP_MAX_NODES        // branch-and-bound node pool
#define ETA_MILP_MAX_NODES 64
#endif
#ifndef ETA_MTU                   // radio frame payload [bytes] (nRF24L01+: 32)
#define ETA_MTU 32
#endif
#ifndef ETA_POLYGON_SIDES         // sides of the polygon inscribed in a range disc
#define ETA_POLYGON_SIDES 8
#endif
#ifndef ETA_SCALAR_DOUBLE         // 0: Scalar is float (MCU default), 1: double
#define ETA_SCALAR_DOUBLE 0
#endif
#ifndef ETA_CHECK_BOUNDS          // 1: container indices are checked (handler + safe return)
#define ETA_CHECK_BOUNDS 1
#endif
#ifndef ETA_WIRE_AUTH             // 1: frame authentication (SipHash-2-4 tags) is built in
#define ETA_WIRE_AUTH 1
#endif

namespace eta {

#if ETA_SCALAR_DOUBLE
using Scalar = double;
#else
using Scalar = float;
#endif

inline constexpr std::size_t kMaxRobots = ETA_MAX_ROBOTS;
inline constexpr std::size_t kMaxNeighbours = ETA_MAX_NEIGHBOURS;
inline constexpr std::size_t kMaxLocalRobots = kMaxNeighbours + 1;
inline constexpr std::size_t kMaxTargets = ETA_MAX_TARGETS;
inline constexpr std::size_t kMaxObstacles = ETA_MAX_OBSTACLES;
inline constexpr std::size_t kMaxExplored = ETA_MAX_EXPLORED;
inline constexpr std::size_t kMilpMaxRows = ETA_MILP_MAX_ROWS;
inline constexpr std::size_t kMilpMaxCols = ETA_MILP_MAX_COLS;
inline constexpr std::size_t kMilpMaxNnz = ETA_MILP_MAX_NNZ;
inline constexpr std::size_t kMilpMaxNodes = ETA_MILP_MAX_NODES;
inline constexpr std::size_t kMtu = ETA_MTU;
inline constexpr std::size_t kPolygonSides = ETA_POLYGON_SIDES;
inline constexpr bool kCheckBounds = ETA_CHECK_BOUNDS != 0;
inline constexpr bool kWireAuth = ETA_WIRE_AUTH != 0;

static_assert(kMaxRobots >= 2 && kMaxRobots <= 255, "robot ids are 8-bit on the wire");
static_assert(kMaxNeighbours >= 1 && kMaxNeighbours < kMaxRobots, "k must be below the robot count");
static_assert(kMaxTargets >= 1 && kMaxTargets <= 255, "target ids are 8-bit on the wire");
static_assert(kMaxObstacles <= 255 && kMaxExplored >= 1 && kMaxExplored <= 255, "8-bit counts");
static_assert(kMilpMaxRows >= 1 && kMilpMaxRows <= 32767, "MILP row indices are 16-bit");
// The solver's own limits (milp::Workspace): an index of 0xFFFF means "none".
static_assert(kMilpMaxCols >= 1 && kMilpMaxCols + kMilpMaxRows < 65535, "MILP column and row indices are 16-bit");
static_assert(kMilpMaxNnz >= kMilpMaxCols && kMilpMaxNnz <= 65535, "at least one nonzero per column; 16-bit nonzero indices");
static_assert(kMilpMaxNodes >= 2, "branching needs room for two children");
// ETA_MTU's range (the smallest frame that carries every message) is checked in wire/codec.hpp.
static_assert(kPolygonSides >= 4 && kPolygonSides <= 64, "inscribed polygon: 4..64 sides");

}  // namespace eta
