#include "wam/sim/socketcan.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace wam::sim {

namespace {

#ifndef CAN_ERR_CRTL_ACTIVE
#define CAN_ERR_CRTL_ACTIVE 0x40  // back to error-active (linux/can/error.h since 4.x)
#endif

// The controller state a driver's error frame reports (linux/can/error.h), onto *s.
void note_error_state(const can_frame& cf, can::CanControllerStatus* s) {
  using can::CanErrorState;
  const auto enter = [s](CanErrorState st) {
    if (st == s->state) return;
    if (st == CanErrorState::kBusOff) ++s->bus_off_events;
    if (st == CanErrorState::kPassive && s->state != CanErrorState::kBusOff) ++s->passive_events;
    s->state = st;
  };
  if (cf.can_id & CAN_ERR_BUSOFF) return enter(CanErrorState::kBusOff);
  if (cf.can_id & CAN_ERR_RESTARTED) return enter(CanErrorState::kActive);
  if (!(cf.can_id & CAN_ERR_CRTL)) return;
  const std::uint8_t c = cf.data[1];
  if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) enter(CanErrorState::kPassive);
  else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) enter(CanErrorState::kWarning);
  else if (c & CAN_ERR_CRTL_ACTIVE) enter(CanErrorState::kActive);
}

}  // namespace

using can::CanFrame;
using can::CanStatus;

std::unique_ptr<SocketCan> SocketCan::open(const std::string& iface, CanStatus* status, std::string* error) {
  auto fail = [&](CanStatus s, const std::string& msg, int fd) -> std::unique_ptr<SocketCan> {
    if (fd >= 0) ::close(fd);
    if (status) *status = s;
    if (error) *error = msg;
    return nullptr;
  };
  if (iface.empty() || iface.size() >= IFNAMSIZ) return fail(CanStatus::kNoInterface, "bad CAN interface name '" + iface + "'", -1);
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT)
      return fail(CanStatus::kNoInterface,
                  std::string("this kernel has no CAN support (socket(AF_CAN): ") + std::strerror(e) +
                      "); run the SocketCAN parts in a VM with vcan: scripts/vm-run",
                  -1);
    return fail(CanStatus::kIoError, std::string("socket(AF_CAN): ") + std::strerror(e), -1);
  }
  struct ifreq ifr;
  std::memset(&ifr, 0, sizeof ifr);
  std::memcpy(ifr.ifr_name, iface.c_str(), iface.size());
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0)
    return fail(CanStatus::kNoInterface, "no CAN interface '" + iface + "' (" + std::strerror(errno) + ")", fd);
  const int index = ifr.ifr_ifindex;
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP))
    return fail(CanStatus::kInterfaceDown, "CAN interface '" + iface + "' is down (ip link set up " + iface + ")", fd);
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask);
  struct sockaddr_can addr;
  std::memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = index;
  if (::bind(fd, reinterpret_cast<struct sockaddr*>(&addr), sizeof addr) < 0)
    return fail(CanStatus::kIoError, "bind to '" + iface + "': " + std::strerror(errno), fd);
  if (status) *status = CanStatus::kOk;
  return std::unique_ptr<SocketCan>(new SocketCan(fd, iface));
}

SocketCan::~SocketCan() { ::close(fd_); }

CanStatus SocketCan::send(const CanFrame& f) {
  if (!f.valid() || f.error) return CanStatus::kInvalidFrame;
  struct can_frame cf;
  std::memset(&cf, 0, sizeof cf);
  cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u);
  cf.can_dlc = f.dlc;
  std::memcpy(cf.data, f.data.data(), f.dlc);
  const ssize_t n = ::write(fd_, &cf, sizeof cf);
  if (n == static_cast<ssize_t>(sizeof cf)) return CanStatus::kOk;
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) return CanStatus::kQueueFull;
  if (n < 0 && errno == ENETDOWN) return CanStatus::kInterfaceDown;
  return CanStatus::kIoError;
}

int SocketCan::wait_readable(std::uint32_t timeout_us) {
  struct pollfd p{fd_, POLLIN, 0};
  struct timespec ts{static_cast<time_t>(timeout_us / 1000000u), static_cast<long>(timeout_us % 1000000u) * 1000L};
  const int r = ::ppoll(&p, 1, &ts, nullptr);  // microsecond timeouts (poll's are milliseconds)
  if (r < 0) return errno == EINTR ? 0 : -1;
  return r > 0 ? 1 : 0;
}

CanStatus SocketCan::receive(CanFrame& f, std::uint32_t timeout_us) {
  const int r = wait_readable(timeout_us);
  if (r == 0) return CanStatus::kTimeout;
  if (r < 0) return CanStatus::kIoError;
  struct can_frame cf;
  const ssize_t n = ::read(fd_, &cf, sizeof cf);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return CanStatus::kTimeout;
  if (n < 0 && errno == ENETDOWN) return CanStatus::kInterfaceDown;
  if (n != static_cast<ssize_t>(sizeof cf)) return CanStatus::kIoError;
  f = CanFrame{};
  f.error = (cf.can_id & CAN_ERR_FLAG) != 0u;
  f.extended = (cf.can_id & CAN_EFF_FLAG) != 0u;
  f.rtr = (cf.can_id & CAN_RTR_FLAG) != 0u;
  f.id = cf.can_id & (f.error ? CAN_ERR_MASK : f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  f.dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
  std::memcpy(f.data.data(), cf.data, f.dlc);
  if (f.error) {
    // Every error frame, bus-off included, is kErrorFrame (can_transport.h; kBusOff is send()'s
    // answer). Its class bits stay in f.id (CAN_ERR_BUSOFF, CAN_ERR_CRTL, ...).
    ++error_frames_;
    note_error_state(cf, &status_);
    return CanStatus::kErrorFrame;
  }
  return CanStatus::kOk;
}

}  // namespace wam::sim
