// The fault plan (host_sim/fault_plan.h): wam-sim --fault's syntax, every key and every
// refusal, and the bridge that throws a plan's faults at what the virtual WAM hears and sends over
// a real interface (vcan, an adapter, SLCAN).
#include <gtest/gtest.h>

#include <string>

#include "wam/sim/fault_plan.h"

namespace wam::sim {
namespace {

TEST(FaultPlan, ParsesEveryKey) {
  FaultPlan p;
  std::string e;
  ASSERT_TRUE(parse_fault_spec("drop=0.05,duplicate=0.01,corrupt=0.002,reorder=0.1,delay=0.02,delay-ticks=1-5,from=0.1,seed=9", &p, &e)) << e;
  EXPECT_DOUBLE_EQ(p.bus.drop, 0.05);
  EXPECT_DOUBLE_EQ(p.bus.duplicate, 0.01);
  EXPECT_DOUBLE_EQ(p.bus.corrupt, 0.002);
  EXPECT_DOUBLE_EQ(p.bus.reorder, 0.1);
  EXPECT_DOUBLE_EQ(p.bus.delay, 0.02);
  EXPECT_EQ(p.bus.delay_ticks_min, 1);
  EXPECT_EQ(p.bus.delay_ticks_max, 5);
  EXPECT_DOUBLE_EQ(p.bus.from_s, 0.1);
  EXPECT_EQ(p.bus.seed, 9u);
  ASSERT_TRUE(parse_fault_spec("silence-at=0.4,silence-ms=50", &p, &e)) << e;  // a second spec adds up
  EXPECT_DOUBLE_EQ(p.bus.drop, 0.05);
  EXPECT_DOUBLE_EQ(p.silence_at_s, 0.4);
  EXPECT_DOUBLE_EQ(p.silence_ms, 50.0);
  ASSERT_TRUE(parse_fault_spec("bus-off=master,bus-off-at=0.3,bus-off-ms=2,error-passive=arm,error-passive-at=0.5,"
                               "error-passive-ms=7",
                               &p, &e))
      << e;
  EXPECT_EQ(p.bus_off_node, FaultNode::kMaster);
  EXPECT_EQ(p.passive_node, FaultNode::kArm);
  EXPECT_TRUE(p.targets_master());
  ASSERT_TRUE(parse_fault_spec("reset-puck=3,reset-at=0.6,babble-id=0x443,babble-rate=8,babble-dlc=3,babble-at=0.2,babble-ms=40", &p, &e)) << e;
  EXPECT_EQ(p.reset_puck, 3);
  EXPECT_EQ(p.babble_id, 0x443u);
  EXPECT_EQ(p.babble_rate, 8);
  EXPECT_EQ(p.babble_dlc, 3);
  FaultPlan q;
  ASSERT_TRUE(parse_fault_spec("delay=0.5,delay-ticks=3", &q, &e)) << e;
  EXPECT_EQ(q.bus.delay_ticks_min, 3);
  EXPECT_EQ(q.bus.delay_ticks_max, 3);
  ASSERT_TRUE(parse_fault_spec("delay-frames=4", &q, &e)) << e;
  EXPECT_EQ(q.bus.delay_frames, 4);
  EXPECT_EQ(q.bus.delay_ticks_max, 0);
  EXPECT_NE(describe(p).find("drop 0.05"), std::string::npos) << describe(p);
  EXPECT_EQ(describe(FaultPlan{}), "no faults");
}

TEST(FaultPlan, RefusesWhatItCannotMean) {
  for (const char* bad : {"", "drop", "=1", "drop=", "drop=1.5", "drop=-0.1", "drop=x", "bogus=1", "drop=0.1,,seed=2",
                          "delay-ticks=0", "delay-ticks=5-2", "delay-ticks=1-", "delay-frames=0", "seed=-1", "silence-at=0.4",
                          "silence-ms=10", "silence-at=0.4,silence-ms=0", "bus-off=both,bus-off-at=1,bus-off-ms=1",
                          "bus-off-at=0.1", "reset-puck=5,reset-at=1", "reset-puck=2", "babble-id=0x800,babble-rate=1,babble-at=0",
                          "babble-id=0x003,babble-rate=1,babble-at=0", "babble-id=0x443,babble-at=0", "babble-rate=65",
                          "babble-dlc=9", "from=-1"}) {
    FaultPlan p;
    std::string e;
    EXPECT_FALSE(parse_fault_spec(bad, &p, &e)) << "accepted: '" << bad << "'";
    EXPECT_EQ(e.rfind("--fault: ", 0), 0u) << bad << ": " << e;
  }
}

// Over a real interface the same faults go through a bus of two nodes in front of the WAM: here
// the "interface" is another in-memory bus, whose far node is the master.
TEST(FaultBridge, ThrowsThePlansFaultsAtWhatTheWamHearsAndSends) {
  MemoryBus wire;
  auto& master = wire.attach("master");
  auto& wam_port = wire.attach("wam");
  FaultPlan plan;
  plan.silence_at_s = 1.0;
  plan.silence_ms = 10;
  std::string e;
  FaultBridge bridge(wam_port, plan, &e);
  ASSERT_TRUE(bridge.ok()) << e;
  can::CanFrame f;
  f.id = 0x404;
  f.dlc = 1;
  f.data[0] = 48;
  ASSERT_EQ(master.send(f), can::CanStatus::kOk);
  can::CanFrame g;
  ASSERT_EQ(bridge.receive(g, 0), can::CanStatus::kOk);  // through the bridge's bus to the WAM
  EXPECT_EQ(g, f);
  can::CanFrame reply;
  reply.id = 0x423;
  reply.dlc = 3;
  ASSERT_EQ(bridge.send(reply), can::CanStatus::kOk);
  ASSERT_EQ(master.receive(g, 0), can::CanStatus::kOk);
  EXPECT_EQ(g, reply);
  bridge.set_time(1.0);  // the arm silent: its frames are lost on the way out, it still hears
  ASSERT_EQ(bridge.send(reply), can::CanStatus::kOk);
  EXPECT_EQ(master.receive(g, 0), can::CanStatus::kTimeout);
  ASSERT_EQ(master.send(f), can::CanStatus::kOk);
  EXPECT_EQ(bridge.receive(g, 0), can::CanStatus::kOk);
  EXPECT_EQ(bridge.counters().silenced, 1);
  // The master's own controller is not on this bus: a plan that targets it is refused.
  FaultPlan m;
  m.bus_off_node = FaultNode::kMaster;
  m.bus_off_at_s = 0.1;
  m.bus_off_ms = 1;
  FaultBridge refused(wam_port, m, &e);
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(e.find("need --membus"), std::string::npos) << e;
}

}  // namespace
}  // namespace wam::sim
