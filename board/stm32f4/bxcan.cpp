// The bxCAN driver (bxcan.h): RM0090 §32.4 (modes), §32.7 (TX/RX, filters), §32.9 (registers).
#include "bxcan.h"

namespace wam::board::stm32f4 {

namespace b = bxcan;

void write_mailbox(CanTxMailbox& mb, const can::CanFrame& f) {
  std::uint32_t lo = 0, hi = 0;
  for (int i = 0; i < 4; ++i) {
    lo |= static_cast<std::uint32_t>(f.data[static_cast<std::size_t>(i)]) << (8 * i);
    hi |= static_cast<std::uint32_t>(f.data[static_cast<std::size_t>(i + 4)]) << (8 * i);
  }
  mb.TDTR = b::TDTR_DLC.value(f.dlc);
  mb.TDLR = lo;
  mb.TDHR = hi;
  const std::uint32_t id = f.extended ? (b::TIR_EXID.value(f.id & 0x3FFFFu) | b::TIR_STID.value(f.id >> 18) |
                                         b::TIR_IDE.mask())
                                      : b::TIR_STID.value(f.id);
  mb.TIR = id | (f.rtr ? b::TIR_RTR.mask() : 0u) | b::TIR_TXRQ.mask();  // the request, last
}

can::CanFrame read_fifo(const CanRxFifo& fifo) {
  can::CanFrame f;
  const std::uint32_t rir = fifo.RIR, rdtr = fifo.RDTR, lo = fifo.RDLR, hi = fifo.RDHR;
  f.extended = (rir & b::RIR_IDE.mask()) != 0u;
  f.id = f.extended ? (b::RIR_STID.get(rir) << 18) | b::RIR_EXID.get(rir) : b::RIR_STID.get(rir);
  f.rtr = (rir & b::RIR_RTR.mask()) != 0u;
  const std::uint32_t dlc = b::RDTR_DLC.get(rdtr);
  f.dlc = static_cast<std::uint8_t>(dlc > 8u ? 8u : dlc);  // DLC 9..15 means 8 bytes (ISO 11898-1)
  for (int i = 0; i < 4; ++i) {
    f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(lo >> (8 * i));
    f.data[static_cast<std::size_t>(i + 4)] = static_cast<std::uint8_t>(hi >> (8 * i));
  }
  return f;
}

bool BxCan::wait_msr(std::uint32_t mask, std::uint32_t want) {
  for (std::uint32_t i = 0; i < cfg_.max_polls; ++i) {
    if ((r_.MSR & mask) == want) return true;
    poll_();
  }
  return (r_.MSR & mask) == want;
}

CanInit BxCan::init(const BxCanConfig& cfg) {
  cfg_ = cfg;
  if (!cfg.timing.valid) return CanInit::kBadTiming;
  // Out of sleep, into initialisation mode: INAK = 1, SLAK = 0.
  r_.MCR = (r_.MCR & ~b::MCR_SLEEP.mask()) | b::MCR_INRQ.mask();
  poll_();
  if (!wait_msr(b::MSR_INAK.mask() | b::MSR_SLAK.mask(), b::MSR_INAK.mask())) return CanInit::kNoController;
  // Automatic bus-off recovery and wake-up, TX in request order, retransmission on, FIFO
  // overrun overwrites nothing (RFLM = 1: the newest frame is lost, counted as an overrun).
  r_.MCR = b::MCR_INRQ.mask() | b::MCR_ABOM.mask() | b::MCR_AWUM.mask() | b::MCR_TXFP.mask() | b::MCR_RFLM.mask();
  r_.BTR = cfg.timing.btr() | (cfg.loopback ? b::BTR_LBKM.mask() : 0u) | (cfg.silent ? b::BTR_SILM.mask() : 0u);
  // Filter bank 0: 32-bit mask mode, FIFO 0; id 0 with IDE and RTR in the mask: standard data
  // frames only. Banks 14.. stay CAN2's (CAN2SB = 14, the reset value).
  r_.FMR = b::FMR_FINIT.mask() | b::FMR_CAN2SB.value(14);
  r_.FA1R = r_.FA1R & ~1u;
  r_.FM1R = r_.FM1R & ~1u;  // mask mode
  r_.FS1R = r_.FS1R | 1u;   // 32-bit scale
  r_.FFA1R = r_.FFA1R & ~1u;  // FIFO 0
  r_.filter[0].FR1 = 0u;
  r_.filter[0].FR2 = b::RIR_IDE.mask() | b::RIR_RTR.mask();
  r_.FA1R = r_.FA1R | 1u;
  r_.FMR = r_.FMR & ~b::FMR_FINIT.mask();
  r_.IER = cfg.interrupts ? (b::IER_FMPIE0.mask() | b::IER_FOVIE0.mask() | b::IER_EWGIE.mask() | b::IER_EPVIE.mask() |
                             b::IER_BOFIE.mask() | b::IER_ERRIE.mask())
                          : 0u;
  head_.store(0, std::memory_order_relaxed);
  tail_.store(0, std::memory_order_relaxed);
  last_esr_flags_ = 0;
  // Leave initialisation: the controller joins after 11 recessive bits on CAN_RX.
  r_.MCR = r_.MCR & ~b::MCR_INRQ.mask();
  poll_();
  return wait_msr(b::MSR_INAK.mask(), 0u) ? CanInit::kOk : CanInit::kNoBus;
}

CanInit BxCan::recover() {
  r_.MCR = r_.MCR | b::MCR_INRQ.mask();
  poll_();
  if (!wait_msr(b::MSR_INAK.mask(), b::MSR_INAK.mask())) return CanInit::kNoController;
  r_.MCR = r_.MCR & ~b::MCR_INRQ.mask();
  poll_();
  return wait_msr(b::MSR_INAK.mask(), 0u) ? CanInit::kOk : CanInit::kNoBus;
}

can::CanStatus BxCan::send(const can::CanFrame& f) {
  if (!f.valid() || f.error) {
    ++c_.tx_rejected;
    return can::CanStatus::kInvalidFrame;
  }
  if (bus_off()) return can::CanStatus::kBusOff;
  const std::uint32_t tsr = r_.TSR;
  if ((tsr & (b::TSR_TME0.mask() | b::TSR_TME1.mask() | b::TSR_TME2.mask())) == 0u) {
    ++c_.tx_queue_full;
    return can::CanStatus::kQueueFull;
  }
  const std::uint32_t m = b::TSR_CODE.get(tsr);  // the next empty mailbox
  if (m > 2u || (tsr & b::tsr_tme(static_cast<int>(m))) == 0u) return can::CanStatus::kIoError;
  write_mailbox(r_.tx[m], f);
  poll_();
  ++c_.tx_frames;
  return can::CanStatus::kOk;
}

void BxCan::push(const can::CanFrame& f) {
  const std::uint32_t h = head_.load(std::memory_order_relaxed);
  const std::uint32_t next = (h + 1u) % kRing;
  if (next == tail_.load(std::memory_order_acquire)) {
    ++c_.rx_ring_overflows;  // the consumer is behind: drop the newest
    return;
  }
  ring_[h] = f;
  head_.store(next, std::memory_order_release);
}

bool BxCan::pop(can::CanFrame& f) {
  const std::uint32_t t = tail_.load(std::memory_order_relaxed);
  if (t == head_.load(std::memory_order_acquire)) return false;
  f = ring_[t];
  tail_.store((t + 1u) % kRing, std::memory_order_release);
  return true;
}

void BxCan::on_rx0_irq() {
  // At most the FIFO's depth (3) per call, so that a controller stuck reporting frames cannot
  // keep the interrupt (or receive()) spinning.
  for (int n = 0; n < 3 && b::RFR_FMP.get(r_.RF0R) != 0u; ++n) {
    push(read_fifo(r_.rx[0]));
    ++c_.rx_frames;
    r_.RF0R = b::RFR_RFOM.mask();  // release the mailbox; the next frame (if any) moves up
    poll_();
  }
  if ((r_.RF0R & b::RFR_FOVR.mask()) != 0u) {
    ++c_.rx_fifo_overruns;
    r_.RF0R = b::RFR_FOVR.mask();  // write 1 to clear
  }
}

can::CanControllerStatus BxCan::controller_status() const {
  can::CanControllerStatus s;
  const std::uint32_t esr = r_.ESR;
  s.state = (esr & b::ESR_BOFF.mask()) != 0u   ? can::CanErrorState::kBusOff
            : (esr & b::ESR_EPVF.mask()) != 0u ? can::CanErrorState::kPassive
            : (esr & b::ESR_EWGF.mask()) != 0u ? can::CanErrorState::kWarning
                                               : can::CanErrorState::kActive;
  s.passive_events = c_.error_passives;
  s.bus_off_events = c_.bus_offs;
  return s;
}

void BxCan::on_sce_irq() {
  const std::uint32_t esr = r_.ESR;
  const std::uint32_t flags = esr & (b::ESR_EWGF.mask() | b::ESR_EPVF.mask() | b::ESR_BOFF.mask());
  const std::uint32_t rose = flags & ~last_esr_flags_;
  if (rose & b::ESR_EWGF.mask()) ++c_.error_warnings;
  if (rose & b::ESR_EPVF.mask()) ++c_.error_passives;
  if (rose & b::ESR_BOFF.mask()) ++c_.bus_offs;
  if (flags != last_esr_flags_) {
    can::CanFrame e;
    e.error = true;
    e.dlc = 8;
    for (int i = 0; i < 4; ++i) e.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(esr >> (8 * i));
    e.data[4] = static_cast<std::uint8_t>(c_.bus_offs);
    e.data[5] = static_cast<std::uint8_t>(c_.error_passives);
    e.data[6] = static_cast<std::uint8_t>(c_.error_warnings);
    push(e);
    ++c_.error_frames;
  }
  last_esr_flags_ = flags;
  r_.MSR = b::MSR_ERRI.mask();  // write 1 to clear the error interrupt
}

can::CanStatus BxCan::receive(can::CanFrame& f, std::uint32_t timeout_us) {
  const std::uint32_t t0 = now_us_ != nullptr ? now_us_() : 0u;
  for (;;) {
    if (!cfg_.interrupts) {
      on_rx0_irq();
      on_sce_irq();
    }
    if (pop(f)) return f.error ? can::CanStatus::kErrorFrame : can::CanStatus::kOk;
    if (timeout_us == 0 || now_us_ == nullptr || now_us_() - t0 >= timeout_us) return can::CanStatus::kTimeout;
    poll_();
  }
}

}  // namespace wam::board::stm32f4
