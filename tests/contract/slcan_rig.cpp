// The transport contract (transport_contract.h) on SLCAN: the transport is a SlcanPort adopted
// on one end of a UNIX socketpair; the peer is the other end, speaking the Lawicel lines itself
// (wam/can/slcan.h's encoder, decoder and line reader), as an adapter or wam-sim would.
//
// Declared differences: the framing has no error frames — the nearest thing an adapter sends is
// its error BELL, which the transport must skip, not hand up — and no controller to go bus-off.
// The transmit queue is bounded: the socket's buffer and then the port's 4 KiB; frames waiting in
// the port's buffer move on the transport's next send() or receive() (the suite's tick()). The
// far end can hang up: TransportLinkLossContract.
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include "slcan_peer.h"
#include "transport_contract.h"
#include "wam/can/slcan.h"
#include "wam/sim/slcan_port.h"

namespace wam::test::contract {

// (Not in an anonymous namespace: ctest names the tests after the rig's type.)
class SlcanRig {
 public:
  static constexpr const char* kName = "socketpair";
  // At most: what the socket holds (about 280 lines with Linux's default 208 KiB, each short
  // write charged as a whole buffer) plus the port's 4 KiB of lines; bounded far above that.
  static constexpr Capabilities kCaps{TxQueue::kBounded, 1, 20000, RxClock::kWallClock, ErrorFrames::kNotCarried,
                                      BusOff::kNone, /*rx_extended=*/true, /*rx_remote=*/true,
                                      /*link_loss=*/true};

  SlcanRig() {
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
      problem_ = std::string("socketpair: ") + std::strerror(errno);
      return;
    }
    dut_ = sim::SlcanPort::adopt(sv[0], "contract");
    peer_fd_ = sv[1];
  }
  ~SlcanRig() {
    peer_settle();
    dut_.reset();  // first: it flushes what it holds, while the peer is still there to take it
    if (peer_fd_ >= 0) ::close(peer_fd_);
  }
  std::string problem() const { return problem_; }
  can::CanTransport& transport() { return *dut_; }

  void peer_send(const CanFrame& f) {
    char line[can::kSlcanMaxLine];
    const std::size_t n = can::slcan_encode(f, line);
    ASSERT_NE(n, 0u) << ::testing::PrintToString(f);
    write_all(line, n);
  }
  bool peer_receive(CanFrame& f, std::uint32_t timeout_us) {
    EXPECT_FALSE(stalled_) << "the rig's peer reads while stalled";
    timespec t0{};
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
      while (rx_pos_ < rx_len_) {
        if (lines_.feed(rx_[rx_pos_++], f)) return true;
      }
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const long long left_us = static_cast<long long>(timeout_us) -
                                ((now.tv_sec - t0.tv_sec) * 1000000LL + (now.tv_nsec - t0.tv_nsec) / 1000);
      if (left_us < 0) return false;
      pollfd p{peer_fd_, POLLIN, 0};
      const timespec ts{static_cast<time_t>(left_us / 1000000), static_cast<long>(left_us % 1000000) * 1000};
      if (::ppoll(&p, 1, &ts, nullptr) <= 0) continue;  // (the deadline check above ends it)
      const ssize_t n = ::read(peer_fd_, rx_, sizeof rx_);
      if (n <= 0) return false;
      rx_len_ = static_cast<std::size_t>(n);
      rx_pos_ = 0;
    }
  }
  void peer_send_later(const CanFrame& f, std::uint32_t delay_us) {
    later_.start(delay_us, [this, f] { peer_send(f); });
  }
  void peer_settle() { later_.settle(); }
  // An adapter's error reply: the BELL (slcan.h). Not a frame; the transport skips it.
  void peer_error() { write_all("\a", 1); }
  // The peer stops reading: the socket fills, then the port's buffer.
  void peer_stall(bool on) { stalled_ = on; }
  void peer_hang_up() {
    ::close(peer_fd_);
    peer_fd_ = -1;
  }

 private:
  void write_all(const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(peer_fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      ASSERT_GT(w, 0) << "the peer's write failed: " << std::strerror(errno);
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }

  std::string problem_;
  std::unique_ptr<sim::SlcanPort> dut_;
  int peer_fd_ = -1;
  bool stalled_ = false;
  SlcanPeerLines lines_;
  char rx_[4096] = {};
  std::size_t rx_len_ = 0, rx_pos_ = 0;
  LaterThread later_;
};

INSTANTIATE_TYPED_TEST_SUITE_P(Slcan, TransportContract, SlcanRig);
INSTANTIATE_TYPED_TEST_SUITE_P(Slcan, TransportLinkLossContract, SlcanRig);
// SLCAN has no controller state to report (the adapter's own bus-off never reaches the line).
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(TransportBusOffContract);

}  // namespace wam::test::contract
