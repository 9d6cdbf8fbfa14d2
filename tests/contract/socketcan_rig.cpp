// The transport contract (transport_contract.h) on SocketCAN: the transport is a SocketCan bound
// to a live vcan interface, the peer a raw CAN socket of its own on the same interface (raw, so
// that it can also write what a controller driver would report: error frames, bus-off).
//
// Runs where a vcan interface exists: tests/sim/run_vcan.sh sets WAM_VCAN_IFACE, natively where
// the kernel has vcan, else inside scripts/vm-run (this machine's kernel has no CAN). Without it
// every test FAILS, saying so: the SocketCAN contract never passes without running.
//
// Declared differences: vcan takes every frame as it is written (the kernel delivers within the
// write), so the peer cannot stall the transmit queue; the suite checks that a burst goes through
// at once instead. A bus-off error frame is handed up like any error frame; there is no
// controller under vcan to stop sending, so send() goes on. (Natively, run_vcan.sh gives every
// vcan test vcan0; run this one alone there, as other traffic would be frames it did not expect.)
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "transport_contract.h"
#include "wam/sim/socketcan.h"

namespace wam::test::contract {

// (Not in an anonymous namespace: ctest names the tests after the rig's type.)
class SocketCanRig {
 public:
  static constexpr const char* kName = "vcan";
  static constexpr Capabilities kCaps{TxQueue::kNeverStalls, 0, 0, RxClock::kWallClock, ErrorFrames::kHandedUp,
                                      BusOff::kReportedOnly, /*rx_extended=*/true, /*rx_remote=*/true,
                                      /*link_loss=*/false};

  SocketCanRig() {
    const char* env = std::getenv("WAM_VCAN_IFACE");
    if (env == nullptr || *env == '\0') {
      problem_ = "WAM_VCAN_IFACE is not set: the SocketCAN contract runs on a vcan interface, through "
                 "tests/sim/run_vcan.sh (ctest -R contract_socketcan), natively or in a VM";
      return;
    }
    iface_ = env;
    can::CanStatus st;
    std::string e;
    dut_ = sim::SocketCan::open(iface_, &st, &e);
    if (!dut_) {
      problem_ = "SocketCan::open(" + iface_ + "): " + e;
      return;
    }
    peer_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, iface_.c_str(), iface_.size() < IFNAMSIZ ? iface_.size() : IFNAMSIZ - 1);
    sockaddr_can a{};
    a.can_family = AF_CAN;
    if (peer_ < 0 || ::ioctl(peer_, SIOCGIFINDEX, &ifr) != 0 ||
        (a.can_ifindex = ifr.ifr_ifindex, ::bind(peer_, reinterpret_cast<sockaddr*>(&a), sizeof a)) != 0)
      problem_ = "the peer's raw socket on " + iface_ + ": " + std::strerror(errno);
  }
  ~SocketCanRig() {
    peer_settle();
    if (peer_ >= 0) ::close(peer_);
  }
  std::string problem() const { return problem_; }
  can::CanTransport& transport() { return *dut_; }

  void peer_send(const CanFrame& f) {
    can_frame cf{};
    cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u);
    cf.can_dlc = f.dlc;
    std::memcpy(cf.data, f.data.data(), f.dlc);
    write_and_wait(cf);
  }
  bool peer_receive(CanFrame& f, std::uint32_t timeout_us) {
    pollfd p{peer_, POLLIN, 0};
    const timespec ts{static_cast<time_t>(timeout_us / 1000000u), static_cast<long>(timeout_us % 1000000u) * 1000L};
    if (::ppoll(&p, 1, &ts, nullptr) <= 0) return false;
    can_frame cf{};
    if (::read(peer_, &cf, sizeof cf) != static_cast<ssize_t>(sizeof cf)) return false;
    f = CanFrame{};
    f.extended = (cf.can_id & CAN_EFF_FLAG) != 0u;
    f.rtr = (cf.can_id & CAN_RTR_FLAG) != 0u;
    f.id = cf.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    f.dlc = cf.can_dlc;
    std::memcpy(f.data.data(), cf.data, cf.can_dlc <= 8 ? cf.can_dlc : 8);
    return true;
  }
  void peer_send_later(const CanFrame& f, std::uint32_t delay_us) {
    peer_settle();
    later_ = std::thread([this, f, delay_us] {
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
      can_frame cf{};
      cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u);
      cf.can_dlc = f.dlc;
      std::memcpy(cf.data, f.data.data(), f.dlc);
      EXPECT_EQ(::write(peer_, &cf, sizeof cf), static_cast<ssize_t>(sizeof cf)) << std::strerror(errno);
    });
  }
  void peer_settle() {
    if (later_.joinable()) later_.join();
  }
  // What a CAN driver reports when its controller reaches error-warning (linux/can/error.h).
  void peer_error() { write_error(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING); }
  // A driver's bus-off report, and its "restarted" once the controller is back.
  void peer_bus_off(bool on) { write_error(on ? CAN_ERR_BUSOFF : CAN_ERR_RESTARTED, 0); }

 private:
  void write_error(canid_t cls, std::uint8_t ctrl) {
    can_frame cf{};
    cf.can_id = CAN_ERR_FLAG | cls;
    cf.can_dlc = CAN_ERR_DLC;
    cf.data[1] = ctrl;
    write_and_wait(cf);
  }
  // Writes, then waits until the transport's socket has it (so that a poll finds it).
  void write_and_wait(const can_frame& cf) {
    ASSERT_EQ(::write(peer_, &cf, sizeof cf), static_cast<ssize_t>(sizeof cf))
        << "the peer's write: " << std::strerror(errno);
    ASSERT_EQ(dut_->wait_readable(kArriveUs), 1) << "the peer's frame did not reach the transport's socket";
  }

  std::string problem_, iface_;
  std::unique_ptr<sim::SocketCan> dut_;
  int peer_ = -1;
  std::thread later_;
};

INSTANTIATE_TYPED_TEST_SUITE_P(SocketCan, TransportContract, SocketCanRig);
INSTANTIATE_TYPED_TEST_SUITE_P(SocketCan, TransportBusOffContract, SocketCanRig);
// The link is the kernel's interface: taking it away is socketcan_vcan's ADownInterfaceIsReported.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(TransportLinkLossContract);

}  // namespace wam::test::contract
