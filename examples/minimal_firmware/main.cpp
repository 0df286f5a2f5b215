// A minimal firmware main: one static planner running a planning period on the null port, every
// phase's result checked; exit code 0 when the period produced a plan. FirmwareConfig is the
// capacity rung (docs/capacity.md: DefaultConfig, MediumConfig or SmallConfig); eta's MCU builds
// link one image per rung (ETA_FIRMWARE_CONFIG).
// Built three ways by eta's ctest (against the installed package on the host, through
// add_subdirectory, cross-compiled for cortex-m4f against an installed cross build), and it is
// eta's own production image on the MCU targets (nosys, NDEBUG, no heap: its size, stack use and
// the absence of any allocator are checked at build time).
#include "eta/planner/planner.hpp"
#include "eta/port/null_port.hpp"

#ifndef ETA_FIRMWARE_CONFIG
#define ETA_FIRMWARE_CONFIG DefaultConfig
#endif

namespace {
using FirmwareConfig = eta::planner::ETA_FIRMWARE_CONFIG;
eta::planner::Planner<FirmwareConfig> g_planner;  // the firmware's planner, static
volatile eta::Scalar g_sink;
}  // namespace

int main() {
  using eta::Scalar;
  // One planning period of the default planner, as firmware runs it (null radio: alone).
  const eta::port::Radio radio = eta::port::null_radio();
  const eta::model::Rect<Scalar> box{{0, 0}, {12, 12}};
  const eta::model::Robot<Scalar> self{0, {1, 3}, 2, Scalar(1.5), 4};
  if (g_planner.init(radio, eta::planner::settings_for<FirmwareConfig>()) != eta::Status::Ok) return 2;
  if (g_planner.begin_period(1, self, box, 4) != eta::Status::Ok) return 3;
  // A distinct exit code per failure. The null port refuses every frame, so share() and
  // exchange() say Full, as on a radio that refused a frame: a lost frame, not a failure.
  auto sent = [](eta::Status st) { return st == eta::Status::Ok || st == eta::Status::Full; };
  if (g_planner.observe_target(eta::model::Target<Scalar>{0, {1, 7}, 1}) != eta::Status::Ok) return 4;
  if (g_planner.observe_obstacle(eta::model::Rect<Scalar>{{0, 4}, {5, 6}}) != eta::Status::Ok) return 5;
  if (!sent(g_planner.share())) return 6;
  (void)g_planner.receive();  // frames accepted (none: the null port is alone)
  if (g_planner.plan() != eta::Status::Ok) return 7;
  if (!sent(g_planner.exchange())) return 8;
  (void)g_planner.receive();
  if (g_planner.update() != eta::Status::Ok) return 9;
  g_sink = g_planner.next_position().x;
  return eta::milp::has_solution(g_planner.info().status) ? 0 : 10;  // 0: the period produced a plan
}
