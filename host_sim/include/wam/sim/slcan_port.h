// A can::CanTransport over a serial line in the SLCAN framing (wam/can/slcan.h): a USB-serial CAN
// adapter (/dev/ttyACM0: CANable, CANtact, Lawicel CANUSB) where the kernel has no SocketCAN, a
// pty, or a UNIX stream socket — the character device QEMU gives the processor-in-the-loop
// firmware's USART (`unix:PATH`). Host only (POSIX).
//
// Contract (can_transport.h): send() never blocks — the line goes into a 4 KiB transmit buffer
// and out as fast as the descriptor takes it; a full buffer is kQueueFull. receive() waits at
// most its timeout for a complete frame line; lines that are not frames (an adapter's
// acknowledgements, set-up commands from the other side) are skipped and counted, malformed
// ones counted; the far end closing the line is kIoError. SLCAN carries no error frames, so
// none are ever handed up. No local echo.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "wam/can/can_transport.h"
#include "wam/can/slcan.h"

namespace wam::sim {

struct SlcanCounters {
  long frames_sent = 0, frames_received = 0;
  long acks = 0;          // "z", "Z", empty lines
  long commands = 0;      // S8, O, C, ... from the other side (ignored)
  long malformed = 0;     // lines that are not frames, too long, bad hex or length, the BELL
  long queue_full = 0;    // sends refused: the transmit buffer was full
};

class SlcanPort final : public can::CanTransport {
 public:
  // SPEC: "unix:PATH" (connect to a UNIX stream socket), "listen:PATH" (create that socket and
  // wait up to accept_timeout_ms for one peer: the end that starts first, e.g. wam-sim), or a
  // path to a serial device or pty (opened raw, 8N1, at `baud`). With `adapter_setup` the
  // adapter is set to 1 Mbit/s and opened ("C", "S8", "O"); a tunnel's other end skips those
  // lines. nullptr on failure with a message (*status kNoInterface: no such path, or nobody
  // connected in time; kIoError otherwise).
  static std::unique_ptr<SlcanPort> open(const std::string& spec, std::uint32_t baud, bool adapter_setup,
                                         can::CanStatus* status, std::string* error, int accept_timeout_ms = 60000);
  // Over a descriptor the caller opened (a socketpair in tests); takes ownership.
  static std::unique_ptr<SlcanPort> adopt(int fd, std::string name);
  ~SlcanPort();
  SlcanPort(const SlcanPort&) = delete;
  SlcanPort& operator=(const SlcanPort&) = delete;

  can::CanStatus send(const can::CanFrame& frame) override;
  can::CanStatus receive(can::CanFrame& frame, std::uint32_t timeout_us) override;

  // Waits until receive() has something to look at (bytes read but not parsed, or the
  // descriptor readable): 1, 0 on timeout, -1 on error.
  int wait_readable(std::uint32_t timeout_us);

  const std::string& name() const { return name_; }
  const SlcanCounters& counters() const { return counters_; }
  // Bytes waiting in the transmit buffer.
  std::size_t tx_pending() const { return tx_.size() - tx_head_; }

  static constexpr std::size_t kTxCapacity = 4096;

 private:
  SlcanPort(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}
  bool flush();  // writes what the descriptor takes now; false on a write error
  int fd_;
  std::string name_;
  std::vector<char> tx_;
  std::size_t tx_head_ = 0;
  char rx_[512] = {};
  std::size_t rx_len_ = 0, rx_pos_ = 0;
  can::SlcanLineReader reader_;
  bool closed_ = false;
  SlcanCounters counters_;
};

}  // namespace wam::sim
