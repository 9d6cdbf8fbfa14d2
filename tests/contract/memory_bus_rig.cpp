// The transport contract (transport_contract.h) on the in-memory bus: the transport is one
// endpoint of a MemoryBus, the peer another endpoint on the same bus.
//
// Declared differences: the bus has no wall clock (receive() returns at once, as the lockstep
// simulation needs: a frame "sent later" comes from the bus's idle hook, which runs the other
// nodes while a receiver finds its queue empty); its queues have no limit (kQueueFull never);
// there is no controller, so no error frames and no bus-off — a node that tries to put an error
// frame on the bus is refused, and the suite checks that nothing comes up instead.
#include <optional>
#include <string>

#include "transport_contract.h"
#include "wam/sim/memory_bus.h"

namespace wam::test::contract {

// (Not in an anonymous namespace: ctest names the tests after the rig's type.)
class MemoryBusRig {
 public:
  static constexpr const char* kName = "memory_bus";
  static constexpr Capabilities kCaps{TxQueue::kUnbounded, 0, 0, RxClock::kNone, ErrorFrames::kNotCarried,
                                      BusOff::kNone, /*rx_extended=*/true, /*rx_remote=*/true,
                                      /*link_loss=*/false};

  MemoryBusRig() {
    bus_.set_idle_hook([this] {
      if (!later_) return;
      const CanFrame f = *later_;
      later_.reset();
      EXPECT_EQ(peer_.send(f), CanStatus::kOk);
    });
  }
  std::string problem() const { return {}; }
  can::CanTransport& transport() { return dut_; }

  void peer_send(const CanFrame& f) { ASSERT_EQ(peer_.send(f), CanStatus::kOk) << ::testing::PrintToString(f); }
  bool peer_receive(CanFrame& f, std::uint32_t timeout_us) { return peer_.receive(f, timeout_us) == CanStatus::kOk; }
  // No clock to wait on: the frame goes when the transport's receive() finds nothing and lets the
  // other nodes run (the idle hook).
  void peer_send_later(const CanFrame& f, std::uint32_t /*delay_us*/) { later_ = f; }
  void peer_settle() { EXPECT_FALSE(later_) << "the frame was never sent: receive() did not run the idle hook"; }
  // The nearest thing: a node trying to send an error frame (the bus refuses it, as a controller
  // would never transmit one).
  void peer_error() {
    CanFrame e;
    e.error = true;
    e.id = 0x004;
    e.dlc = 8;
    EXPECT_EQ(peer_.send(e), CanStatus::kInvalidFrame);
  }

 private:
  sim::MemoryBus bus_;
  sim::MemoryBus::Endpoint& dut_ = bus_.attach("dut");
  sim::MemoryBus::Endpoint& peer_ = bus_.attach("peer");
  std::optional<CanFrame> later_;
};

INSTANTIATE_TYPED_TEST_SUITE_P(MemoryBus, TransportContract, MemoryBusRig);
// No controller: no bus-off, and no line to lose (the suites are declared, not skipped quietly).
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(TransportBusOffContract);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(TransportLinkLossContract);

}  // namespace wam::test::contract
