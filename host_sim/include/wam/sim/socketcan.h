// The SocketCAN backend of can::CanTransport (Linux, host only): a raw CAN socket bound to one
// named interface (can0, vcan0, ...), non-blocking, error frames enabled and handed up.
//
// Opening says exactly what is wrong when it cannot work: a kernel without CAN support
// (socket(AF_CAN) fails: this machine's and CI's kernels; use scripts/vm-run), no such
// interface, the interface down.
#pragma once

#include <memory>
#include <string>

#include "wam/can/can_transport.h"

namespace wam::sim {

class SocketCan final : public can::CanTransport {
 public:
  // nullptr on failure, with *status (kNoInterface, kInterfaceDown, kIoError) and a message.
  static std::unique_ptr<SocketCan> open(const std::string& iface, can::CanStatus* status, std::string* error);
  ~SocketCan();
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;

  can::CanStatus send(const can::CanFrame& frame) override;
  can::CanStatus receive(can::CanFrame& frame, std::uint32_t timeout_us) override;
  // From the driver's error frames handed up so far (CAN_ERR_CRTL warning/passive/active,
  // CAN_ERR_BUSOFF, CAN_ERR_RESTARTED).
  can::CanControllerStatus controller_status() const override { return status_; }

  // Waits until a frame can be read: 1 readable, 0 timed out (or interrupted by a signal), -1 error.
  int wait_readable(std::uint32_t timeout_us);

  const std::string& iface() const { return iface_; }
  long error_frames() const { return error_frames_; }

 private:
  SocketCan(int fd, std::string iface) : fd_(fd), iface_(std::move(iface)) {}
  int fd_;
  std::string iface_;
  long error_frames_ = 0;
  can::CanControllerStatus status_;
};

}  // namespace wam::sim
