// The transport contract (transport_contract.h) on the firmware's SLCAN transport
// (wam/can/slcan_stream.h: the processor-in-the-loop image's bus, over its USART1 rings): a
// SlcanStream over a bounded byte stream, the peer on the stream's far side speaking the Lawicel
// lines itself (slcan.h), as wam-sim --slcan does at the other end of QEMU's socket. The stream
// here is a pair of locked byte queues standing in for the UART's rings (uart.h, tested on its
// register model in test_board): a TX side of 2 KiB that only the peer drains, an RX side the
// peer fills, and a steady microsecond clock.
//
// Declared differences, as for the host's SLCAN port: no error frames (the adapter's BELL is
// skipped, not handed up), no controller to go bus-off, and a UART has no hang-up to report (a
// broken line is silence: receive() times out, which the PIL's broken-link test covers).
#include <chrono>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include "slcan_peer.h"
#include "transport_contract.h"
#include "wam/can/slcan.h"
#include "wam/can/slcan_stream.h"

namespace wam::test::contract {

class LockedStream final : public can::ByteStream {
 public:
  static constexpr std::size_t kTxBytes = 2048;
  bool write_all(const char* d, std::size_t n) override {
    std::lock_guard<std::mutex> l(m_);
    if (tx_.size() + n > kTxBytes) return false;
    tx_.insert(tx_.end(), d, d + n);
    return true;
  }
  bool read(char& ch) override {
    std::lock_guard<std::mutex> l(m_);
    if (rx_.empty()) return false;
    ch = rx_.front();
    rx_.pop_front();
    return true;
  }
  std::uint32_t now_us() override {
    return static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0_).count());
  }
  // The peer's side.
  void put(const char* d, std::size_t n) {
    std::lock_guard<std::mutex> l(m_);
    rx_.insert(rx_.end(), d, d + n);
  }
  bool take(char& ch) {
    std::lock_guard<std::mutex> l(m_);
    if (tx_.empty()) return false;
    ch = tx_.front();
    tx_.pop_front();
    return true;
  }

 private:
  std::mutex m_;
  std::deque<char> tx_, rx_;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

// (Not in an anonymous namespace: ctest names the tests after the rig's type.)
class SlcanStreamRig {
 public:
  static constexpr const char* kName = "slcan-stream";
  // 2 KiB of lines: 73 of the longest standard frames (28 bytes), 292 of the shortest (7).
  static constexpr Capabilities kCaps{TxQueue::kBounded, 70, 300, RxClock::kWallClock, ErrorFrames::kNotCarried,
                                      BusOff::kNone, /*rx_extended=*/true, /*rx_remote=*/true,
                                      /*link_loss=*/false};

  ~SlcanStreamRig() { peer_settle(); }
  std::string problem() const { return {}; }
  can::CanTransport& transport() { return dut_; }

  void peer_send(const CanFrame& f) {
    char line[can::kSlcanMaxLine];
    const std::size_t n = can::slcan_encode(f, line);
    ASSERT_NE(n, 0u) << ::testing::PrintToString(f);
    stream_.put(line, n);
  }
  bool peer_receive(CanFrame& f, std::uint32_t timeout_us) {
    EXPECT_FALSE(stalled_) << "the rig's peer reads while stalled";
    const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(timeout_us);
    for (;;) {
      char ch = 0;
      while (stream_.take(ch)) {
        if (lines_.feed(ch, f)) return true;
      }
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  void peer_send_later(const CanFrame& f, std::uint32_t delay_us) {
    later_.start(delay_us, [this, f] { peer_send(f); });
  }
  void peer_settle() { later_.settle(); }
  // An adapter's error reply: the BELL (slcan.h). Not a frame; the transport skips it.
  void peer_error() { stream_.put("\a", 1); }
  // The peer stops draining the TX side: it fills.
  void peer_stall(bool on) { stalled_ = on; }

 private:
  LockedStream stream_;
  can::SlcanStream dut_{stream_};
  bool stalled_ = false;
  SlcanPeerLines lines_;
  LaterThread later_;
};

INSTANTIATE_TYPED_TEST_SUITE_P(SlcanStream, TransportContract, SlcanStreamRig);
// A byte stream has no controller state and no hang-up (see the header comment).
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(TransportBusOffContract);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(TransportLinkLossContract);

}  // namespace wam::test::contract
