// The STM32F4's bxCAN controller (RM0090 §32) behind the firmware's CanTransport.
//
//   TX: three mailboxes, filled in request order (MCR.TXFP); send() takes a free one or returns
//       kQueueFull, never waits. Automatic retransmission stays on (the bus arbitrates).
//   RX: FIFO 0, drained by on_rx0_irq() (the CAN1_RX0 interrupt) into a 32-frame ring that
//       receive() reads; without interrupts, receive() drains the FIFO itself.
//   Errors: the status-change interrupt (on_sce_irq()) counts error-warning, error-passive and
//       bus-off transitions and hands each up as an error frame (CanFrame::error, data = ESR
//       bytes, little-endian, then the counters). Bus-off is left automatically after 128 × 11
//       recessive bits (MCR.ABOM); send() returns kBusOff meanwhile; recover() re-enters and
//       leaves initialisation for a manual restart.
//   Filters: bank 0 in 32-bit mask mode, to FIFO 0, accepting every standard-id data frame
//       (the Barrett protocol's codec checks sender and receiver); extended and remote frames
//       are filtered out in hardware.
//
// The driver works on a CanRegs reference, so host tests lay the registers over RAM and model
// the hardware's responses through a PollHook, called wherever the driver waits for the
// controller. Every wait is bounded: init() on a part (or a QEMU machine) without a bxCAN
// reports kNoController instead of hanging, and with no bus (no transceiver, RX not recessive)
// kNoBus.
#pragma once

#include <atomic>
#include <cstdint>

#include "clock.h"
#include "regs.h"
#include "wam/can/can_transport.h"

namespace wam::board::stm32f4 {

enum class CanInit : std::uint8_t { kOk, kBadTiming, kNoController, kNoBus };
constexpr const char* can_init_name(CanInit s) {
  switch (s) {
    case CanInit::kOk: return "on the bus";
    case CanInit::kBadTiming: return "no valid bit timing for this clock and bit rate";
    case CanInit::kNoController: return "no bxCAN answered (initialisation request not acknowledged)";
    case CanInit::kNoBus: return "did not join the bus (no 11 recessive bits on CAN_RX: transceiver, wiring?)";
  }
  return "?";
}

struct BxCanConfig {
  CanBitTiming timing = kCan1MbitAt42MHz;
  bool loopback = false;        // BTR.LBKM: frames sent are received, the bus is not needed
  bool silent = false;          // BTR.SILM: listen only
  bool interrupts = true;       // RX/SCE by interrupt (the target); false: polled (tests)
  std::uint32_t max_polls = 100000;
};

struct BxCanCounters {
  std::uint32_t tx_frames = 0, tx_queue_full = 0, tx_rejected = 0;
  std::uint32_t rx_frames = 0, rx_ring_overflows = 0, rx_fifo_overruns = 0;
  std::uint32_t error_warnings = 0, error_passives = 0, bus_offs = 0, error_frames = 0;
};

class BxCan final : public can::CanTransport {
 public:
  using Clock = std::uint32_t (*)();  // a free-running microsecond clock, for receive() timeouts
  static constexpr std::uint32_t kRing = 32;

  BxCan(CanRegs& regs, Clock now_us, PollHook poll = {}) : r_(regs), now_us_(now_us), poll_(poll) {}

  CanInit init(const BxCanConfig& cfg);
  can::CanStatus send(const can::CanFrame& frame) override;
  can::CanStatus receive(can::CanFrame& frame, std::uint32_t timeout_us) override;
  // The state from ESR (BOFF, EPVF, EWGF) now; the entries counted by on_sce_irq().
  can::CanControllerStatus controller_status() const override;
  // Re-enter and leave initialisation mode: a manual restart after bus-off.
  CanInit recover();

  void on_rx0_irq();  // CAN1_RX0: drain FIFO 0 into the ring
  void on_sce_irq();  // CAN1_SCE: error state changes

  const BxCanCounters& counters() const { return c_; }
  bool bus_off() const { return (r_.ESR & bxcan::ESR_BOFF.mask()) != 0u; }
  std::uint32_t error_status() const { return r_.ESR; }

 private:
  bool wait_msr(std::uint32_t mask, std::uint32_t want);
  void push(const can::CanFrame& f);
  bool pop(can::CanFrame& f);

  CanRegs& r_;
  Clock now_us_;
  PollHook poll_;
  BxCanConfig cfg_;
  BxCanCounters c_;
  std::uint32_t last_esr_flags_ = 0;
  // Single-producer (the RX interrupt) single-consumer (receive()) ring.
  can::CanFrame ring_[kRing];
  std::atomic<std::uint32_t> head_{0}, tail_{0};
};

// Frame <-> mailbox words (RM0090 §32.9.3), exposed for the tests.
void write_mailbox(CanTxMailbox& mb, const can::CanFrame& f);  // TXRQ last
can::CanFrame read_fifo(const CanRxFifo& fifo);

}  // namespace wam::board::stm32f4
