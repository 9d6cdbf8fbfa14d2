// A USART driven by its interrupt, 8N1: nothing the application does ever waits on the UART.
//   - write() puts bytes in a TX ring, hands DR what it takes at once (pump()), and leaves the
//     rest to the interrupt (TXEIE on): on_irq moves bytes to DR while TXE is set and turns
//     TXEIE off when the ring is empty. A write that does not fit is dropped whole and counted
//     (a log line is either there or missing, never cut).
//   - write_all() is all-or-nothing for a caller that must not lose bytes (an SLCAN frame):
//     false when the ring has no room, and nothing is queued.
//   - With RX on, the interrupt (RXNEIE) moves each received byte into an RX ring; read() takes
//     them. A full RX ring drops the byte (counted); an overrun of the data register (ORE: a
//     byte arrived before the last was read) is counted and cleared by the SR-then-DR read.
//   - drain_polled() sends what the ring holds by polling TXE (each byte waits a bounded
//     number of polls): for the last words before a safe state, when interrupts may be off.
// Single producer, single consumer per ring: the application writes TX and reads RX; the
// interrupt reads TX and writes RX. Indices only grow (mod 2^32) and each is written by one side.
// Register-level, on regs.h's structs, so host tests lay it over RAM.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "regs.h"

namespace wam::board::stm32f4 {

// BRR for OVER8 = 0: USARTDIV = f / (16 · baud) as 12.4 fixed point, rounded.
constexpr std::uint32_t usart_brr(std::uint32_t pclk_hz, std::uint32_t baud) {
  return baud == 0 ? 0u : (pclk_hz + baud / 2u) / baud;
}
static_assert(usart_brr(42000000u, 115200u) == 0x16Du);

struct UartCounters {
  std::uint32_t tx_dropped_bytes = 0;  // write()s that did not fit, in bytes
  std::uint32_t tx_dropped_writes = 0;
  std::uint32_t rx_dropped = 0;        // bytes received with the RX ring full
  std::uint32_t rx_overruns = 0;       // ORE: bytes lost in the UART before the interrupt ran
  std::uint32_t polled_drops = 0;      // drain_polled(): bytes given up on a UART that never became ready
};

template <std::size_t kTx, std::size_t kRx>
class Uart {
  static_assert(kTx >= 2 && (kTx & (kTx - 1)) == 0, "TX ring: a power of two");
  static_assert(kRx >= 2 && (kRx & (kRx - 1)) == 0, "RX ring: a power of two");

 public:
  // `burst`: bytes one interrupt moves to DR at most while TXE stays set (on silicon TXE clears
  // after each byte; QEMU's model keeps it set, so one interrupt empties the ring).
  explicit Uart(UsartRegs& u, std::uint32_t burst = kTx) : u_(u), burst_(burst) {}

  void init(std::uint32_t pclk_hz, std::uint32_t baud, bool receive, bool rx_interrupt = true) {
    u_.CR1 = 0u;
    u_.BRR = usart_brr(pclk_hz, baud);
    u_.CR2 = 0u;
    u_.CR3 = 0u;
    std::uint32_t cr1 = usart::CR1_UE.mask() | usart::CR1_TE.mask();
    if (receive) cr1 |= usart::CR1_RE.mask() | (rx_interrupt ? usart::CR1_RXNEIE.mask() : 0u);
    u_.CR1 = cr1;
  }

  // Queues the string whole, or drops it whole (counted). Returns whether it was queued.
  bool write(const char* s) {
    std::size_t n = 0;
    while (s[n] != '\0') ++n;
    if (n == 0) return true;
    if (write_all(s, n)) return true;
    counters_.tx_dropped_bytes += static_cast<std::uint32_t>(n);
    ++counters_.tx_dropped_writes;
    return false;
  }

  // All n bytes into the TX ring, or none (false: not enough room).
  bool write_all(const char* d, std::size_t n) {
    if (n > tx_free()) return false;
    std::uint32_t h = tx_head_;
    for (std::size_t i = 0; i < n; ++i) tx_[h++ & (kTx - 1)] = static_cast<std::uint8_t>(d[i]);
    std::atomic_signal_fence(std::memory_order_release);  // the bytes before the index the interrupt reads
    tx_head_ = h;
    pump();
    return true;
  }

  std::size_t tx_free() const { return kTx - static_cast<std::size_t>(tx_head_ - tx_tail_); }
  std::size_t tx_pending() const { return static_cast<std::size_t>(tx_head_ - tx_tail_); }

  // One received byte, if the ring holds one.
  bool read(char& ch) {
    const std::uint32_t t = rx_tail_;
    if (t == rx_head_) return false;
    std::atomic_signal_fence(std::memory_order_acquire);
    ch = static_cast<char>(rx_[t & (kRx - 1)]);
    rx_tail_ = t + 1u;
    return true;
  }

  // Receiving without the RX interrupt (init(..., receive, rx_interrupt = false)): moves the
  // byte waiting in DR, if any, into the RX ring. For a link whose far end waits for DR to be
  // read (QEMU's model holds the host's next byte until then), so that no interrupt lands in
  // the middle of the application's work.
  void poll_rx() { take_rx(u_.SR); }

  // The USART's interrupt handler's body.
  void on_irq() {
    take_rx(u_.SR);
    if ((u_.CR1 & usart::CR1_TXEIE.mask()) != 0u) {
      std::uint32_t t = tx_tail_;
      for (std::uint32_t i = 0; i < burst_ && t != tx_head_ && (u_.SR & usart::SR_TXE.mask()) != 0u; ++i) {
        std::atomic_signal_fence(std::memory_order_acquire);
        u_.DR = tx_[t++ & (kTx - 1)];
      }
      tx_tail_ = t;
      if (t == tx_head_) u_.CR1 = u_.CR1 & ~usart::CR1_TXEIE.mask();
    }
  }

  // Sends the ring's bytes by polling (interrupts may be off): each waits for TXE at most
  // max_polls reads, and is dropped (counted) if it never comes.
  void drain_polled(std::uint32_t max_polls = 20000) {
    u_.CR1 = u_.CR1 & ~usart::CR1_TXEIE.mask();
    std::uint32_t t = tx_tail_;
    while (t != tx_head_) {
      std::uint32_t i = 0;
      while ((u_.SR & usart::SR_TXE.mask()) == 0u && i < max_polls) ++i;
      if (i == max_polls) ++counters_.polled_drops;
      else u_.DR = tx_[t & (kTx - 1)];
      ++t;
      tx_tail_ = t;
    }
  }

  const UartCounters& counters() const { return counters_; }

 private:
  // The byte in DR (given SR as just read), if any, into the RX ring: the interrupt's and
  // poll_rx()'s one receive path. An overrun is counted; a full ring drops the byte, counted.
  void take_rx(std::uint32_t sr) {
    if ((sr & (usart::SR_RXNE.mask() | usart::SR_ORE.mask())) == 0u) return;
    const auto byte = static_cast<std::uint8_t>(u_.DR & 0xFFu);  // clears RXNE (and ORE, after the SR read)
    if ((sr & usart::SR_ORE.mask()) != 0u) ++counters_.rx_overruns;
    if ((sr & usart::SR_RXNE.mask()) == 0u) return;
    const std::uint32_t h = rx_head_;
    if (h - rx_tail_ >= kRx) {
      ++counters_.rx_dropped;
      return;
    }
    rx_[h & (kRx - 1)] = byte;
    std::atomic_signal_fence(std::memory_order_release);
    rx_head_ = h + 1u;
  }

  // Starts the transmitter from the application's side: TXEIE off (from then on the interrupt
  // does not touch the TX ring), the bytes DR takes now (one on silicon, where TXE clears while a
  // byte shifts out; all of them in QEMU, whose transmitter is instantaneous and whose 7.2 model
  // raises no TXE interrupt at all), then TXEIE on again while bytes remain.
  void pump() {
    u_.CR1 = u_.CR1 & ~usart::CR1_TXEIE.mask();
    std::uint32_t t = tx_tail_;
    const std::uint32_t h = tx_head_;
    while (t != h && (u_.SR & usart::SR_TXE.mask()) != 0u) u_.DR = tx_[t++ & (kTx - 1)];
    tx_tail_ = t;
    if (t != h) u_.CR1 = u_.CR1 | usart::CR1_TXEIE.mask();
  }

  UsartRegs& u_;
  std::uint32_t burst_;
  std::uint8_t tx_[kTx] = {};
  std::uint8_t rx_[kRx] = {};
  volatile std::uint32_t tx_head_ = 0, tx_tail_ = 0;  // head: the application's; tail: the interrupt's
  volatile std::uint32_t rx_head_ = 0, rx_tail_ = 0;  // head: the interrupt's; tail: the application's
  UartCounters counters_;
};

}  // namespace wam::board::stm32f4
