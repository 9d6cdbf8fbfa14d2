// Faults to throw at a run, as `wam-sim --fault SPEC` and the fault campaign give them: the
// per-frame faults of the in-memory bus (memory_bus.h), the scheduled faults of a node (the arm
// falls silent, a controller goes error-passive or bus-off, a babbling node) and a puck that
// resets (virtual_wam.h). One plan, applied to whichever bus the run uses:
//   --membus      the in-memory bus between the firmware application and the virtual WAM;
//   --can/--slcan a FaultBridge between the virtual WAM and the interface: an in-memory bus of two
//                 nodes (the wire and the arm) in front of the WAM, so that the same faults act on
//                 what the WAM hears and sends over vcan, a CAN adapter or an SLCAN line. The
//                 master's own controller is then in the other process: faults of the master's
//                 node are refused there.
// Times are the bus's (the virtual WAM's, in wam-sim: its lockstep time advances with the torque
// frames it receives; the campaign's: the master's ticks).
//
// SPEC: comma-separated KEY=VALUE (several --fault options add up, a later key wins):
//   drop=P duplicate=P corrupt=P reorder=P delay=P   probabilities per delivered frame, [0, 1]
//   delay-frames=N                                   a delayed frame waits N later frames (default 3)
//   delay-ticks=N | A-B                              ... or N (A to B, uniform) ticks of bus time
//   from=S                                           the per-frame faults act from S s on
//   seed=N                                           the faults' random stream (default 1)
//   silence-at=S silence-ms=MS                       the arm's frames are lost for MS from S
//   bus-off=arm|master bus-off-at=S bus-off-ms=MS    that node's controller is bus-off
//   error-passive=arm|master error-passive-at=S error-passive-ms=MS
//   reset-puck=1..4 reset-at=S                       that puck resets to its power-up state at S
//   babble-id=ID babble-rate=N [babble-dlc=N] babble-at=S [babble-ms=MS]
//                                                    a node that sends N frames of id ID (not the
//                                                    host's: sender bits 0) after every other frame
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "wam/can/can_transport.h"
#include "wam/sim/memory_bus.h"

namespace wam::sim {

enum class FaultNode : std::uint8_t { kArm, kMaster };

struct FaultPlan {
  BusFaults bus;  // per-frame faults and the seed; period_s: one tick (the control period)
  double silence_at_s = -1.0, silence_ms = 0.0;
  FaultNode bus_off_node = FaultNode::kArm;
  double bus_off_at_s = -1.0, bus_off_ms = 0.0;
  FaultNode passive_node = FaultNode::kMaster;
  double passive_at_s = -1.0, passive_ms = 0.0;
  int reset_puck = 0;  // 1..4; 0: none
  double reset_at_s = -1.0;
  std::uint32_t babble_id = 0;
  int babble_dlc = 8, babble_rate = 0;
  double babble_at_s = -1.0, babble_ms = 0.0;  // babble_ms 0: until the end

  bool any() const;
  // Whether it needs the master's own node on the bus (bus-off or error-passive of the master).
  bool targets_master() const;
};

// Adds SPEC's keys to *plan; false with *error naming the key and why.
bool parse_fault_spec(const std::string& spec, FaultPlan* plan, std::string* error);
// The keys, for --help.
std::string fault_spec_help();
// One line saying what the plan throws, e.g. "drop 0.05, seed 3".
std::string describe(const FaultPlan& p);

// The bus part of the plan on `bus`: the per-frame faults, the arm's and the master's scheduled
// faults on their nodes, and a babbler attached if there is one. `master` may be null (not on
// this bus): a plan that targets it is then refused. The puck reset is the caller's (it is the
// virtual WAM's): due_puck_reset().
bool apply_fault_plan(const FaultPlan& p, MemoryBus& bus, MemoryBus::Endpoint& arm, MemoryBus::Endpoint* master,
                      std::string* error);
// Whether the plan's puck reset is due at t_s and has not happened yet (*done tracks it).
bool due_puck_reset(const FaultPlan& p, double t_s, bool* done);

// The faults on a real interface: a transport for the virtual WAM in front of `wire` (SocketCAN,
// SLCAN), with an in-memory bus of two nodes between them. What the wire hands up is sent into
// that bus by its "wire" node and reaches the WAM's node with the plan's faults; what the WAM
// sends reaches the wire node with them and goes out on the wire. Set the bus's time with
// set_time() (the WAM's). Error frames from the wire are handed up as they come.
class FaultBridge final : public can::CanTransport {
 public:
  FaultBridge(can::CanTransport& wire, const FaultPlan& plan, std::string* error);
  bool ok() const { return ok_; }
  can::CanStatus send(const can::CanFrame& f) override;
  can::CanStatus receive(can::CanFrame& f, std::uint32_t timeout_us) override;
  can::CanControllerStatus controller_status() const override { return arm_.controller_status(); }
  void set_time(double t_s);
  const BusCounters& counters() const { return bus_.counters(); }

 private:
  static constexpr int kMaxPump = 256;  // wire frames taken per receive() (a flood cannot hold it)
  void forward_to_wire();
  can::CanTransport& wire_;
  MemoryBus bus_{"fault-bridge"};
  MemoryBus::Endpoint& wire_node_ = bus_.attach("wire");
  MemoryBus::Endpoint& arm_ = bus_.attach("arm");
  bool ok_ = false;
  long wire_send_failures_ = 0;
};

}  // namespace wam::sim
