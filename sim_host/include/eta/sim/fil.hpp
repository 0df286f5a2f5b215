// Firmware in the loop: a team of robot firmware images (port/stm32f405/fil_robot.cpp), one
// qemu-system-arm (netduinoplus2, -icount shift=0) per robot, each on an emulated serial line
// (a Unix socket) to this process, which is their radio medium and their world: the simulator's
// own Medium (range, every loss model, the seed) and ground truth, in the simulator's order of
// calls (sim/simulator.hpp, RemoteRobot). Time is lock step and virtual: a phase starts when
// the medium says so (eta/port/sitl.hpp) and ends when the image answers, so a run gives the
// same bits on a loaded machine as eta_sim --profile mcu.
//
// Faults. An image that hard-faults, overruns its watchdog (instructions, virtual time), sends
// bytes that are no packet, stops (its QEMU exits) or does not answer within the wall-clock
// timeout (a last resort for a host too slow or a watchdog that did not fire) stops the run: the
// error names the robot and what happened, and every QEMU process is stopped before run_fil
// returns (SIGTERM, then SIGKILL).
#pragma once
#include <csignal>
#include <cstdint>
#include <string>
#include <vector>

#include "eta/port/serial_link.hpp"
#include "eta/port/sitl.hpp"
#include "eta/sim/run.hpp"

namespace eta::sim {

struct FilOptions {
  std::string image;                   ///< the robot firmware (eta_fil_robot)
  std::string qemu = "qemu-system-arm";
  std::string machine = "netduinoplus2";
  std::string log_dir;                 ///< each image's QEMU output (robot<ID>.log); "" = none kept
  double timeout_s = 120;              ///< wall clock per request (last resort)
  std::uint32_t watchdog_minstr = 1000;  ///< the image's budget per phase [million instructions]
  struct Inject {
    std::uint16_t robot = 0;
    port::sitl::Inject kind = port::sitl::Inject::None;
    std::uint16_t step = 1;
  };
  std::vector<Inject> inject;          ///< misbehaviours to provoke (the fault tests)
  const volatile std::sig_atomic_t* stop = nullptr;  ///< set (e.g. by SIGINT): the run ends with "interrupted"
};
/// Parses "hardfault:ID@STEP", "hang:ID@STEP" or "garbage:ID@STEP". @return empty, else the error.
std::string parse_fil_inject(const std::string& spec, FilOptions::Inject& out);

struct FilRobotReport {
  std::uint16_t id = 0;
  std::vector<std::uint64_t> call_instructions;  ///< per plan() / update() onboard [instructions]
  std::vector<std::uint64_t> period_instructions;  ///< per period: its plan() and update()s
  std::uint32_t planner_bytes = 0, stack_used = 0, stack_bytes = 0;
  std::uint32_t text = 0, data = 0, bss = 0;  ///< the image's sections [bytes]
  port::SerialLink::Stats link{};      ///< the image's side of its line (from End)
};
struct FilReport {
  std::vector<FilRobotReport> robots;  ///< scenario order
  int qemu_started = 0;
  int qemu_left = 0;                   ///< still running after the run (0: every one stopped)
  double wall_s = 0;
};

/// Runs an ETA method with every robot planning in its own firmware image. @return empty on
/// success, else the error (a fault names the robot); rep is filled either way.
std::string run_fil(const Scenario& s, Method m, const SimOptions& o, const FilOptions& f, MethodResult& out,
                    FilReport& rep);

}  // namespace eta::sim
