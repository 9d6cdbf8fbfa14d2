// The command line of `wam-sim`: every option, its default and its check. Parsing is separate
// from running so that tests can check every flag and every rejection.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "wam/sim/can_server.h"
#include "wam/sim/cli_util.h"
#include "wam/sim/experiment.h"
#include "wam/sim/fault_plan.h"
#include "wam/sim/seed_study.h"

namespace wam::sim {

struct CliOptions {
  SimConfig sim;
  // --can IFACE: serve the simulated WAM's pucks on a SocketCAN interface instead of running
  // the controller in-process (can_server.h).
  std::string can_iface;
  // --slcan SPEC: the same on an SLCAN line (slcan_port.h): a serial CAN adapter, a pty,
  // unix:PATH, or listen:PATH (wait for the bus master — or the processor-in-the-loop image's
  // QEMU — to connect; --wait bounds it).
  std::string slcan;
  // --membus: serve it on the in-memory bus to the firmware application (contact_app.h, the
  // board's and wam-ctrl's) in this very process, in lockstep: the host reference of the
  // processor-in-the-loop run (scripts/pil), with no CAN interface at all.
  bool membus = false;
  bool membus_path_only = false;  // --sequence path (--membus): the paper's experiment alone
  std::string candump_path;       // --candump FILE: every frame the virtual WAM heard and sent
  double silent_after_s = -1.0;   // --silent-after S: the WAM stops answering after S s of its time
  FaultPlan faults;               // --fault SPEC (fault_plan.h): on the served bus; period_s from the control rate
  bool can_realtime = false;   // --time realtime (wall clock) or lockstep (default)
  double can_wait_s = 10.0;    // --wait: give up when no bus master has spoken within this
  ServeOptions serve;          // --masters, --pendant, --unzeroed (can_server.h)
  std::string pendant_fifo;    // --pendant-fifo PATH
  std::string out_dir = "out/wam-sim";
  bool compare = false;
  // --seeds A-B: every seed of the range (seed_study.h), statistics in seeds.md / seeds.json;
  // --jobs N threads (0: one per core).
  bool seed_study = false;
  SeedRange seeds;
  int jobs = 0;
  bool write_log = true;
  int progress = -1;  // -1: when stderr is a terminal; 0 off; 1 on
  bool quiet = false;
  bool help = false;
};

// Applies a named scenario's settings to c (paper, disturbed, payload, direct-drive); false if unknown.
bool apply_scenario(const std::string& name, SimConfig& c);

// Parses the arguments (without the program name). On a bad flag or value returns false and
// says which and why in *error. --help sets help and stops parsing.
bool parse_cli(const std::vector<std::string>& args, CliOptions* out, std::string* error);

std::string usage();

}  // namespace wam::sim
