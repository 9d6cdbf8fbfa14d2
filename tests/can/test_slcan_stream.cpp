// SlcanStream (wam/can/slcan_stream.h), the firmware's SLCAN transport over a byte stream, on a
// scripted stream: what goes out is whole lines or nothing, what comes in is unframed, skipped
// or counted, and receive() keeps to its timeout.
#include <gtest/gtest.h>

#include <deque>
#include <string>

#include "wam/can/slcan_stream.h"

namespace wam::can {
namespace {

// A stream with `cap` bytes of TX room, a scripted RX side, and a clock that advances `step_us`
// at every look (so a wait ends without a real clock).
struct ScriptStream final : ByteStream {
  std::string tx;
  std::size_t cap = 256;
  std::deque<char> rx;
  std::uint32_t t = 0, step_us = 10, looks = 0;
  bool write_all(const char* d, std::size_t n) override {
    if (tx.size() + n > cap) return false;
    tx.append(d, n);
    return true;
  }
  bool read(char& ch) override {
    if (rx.empty()) return false;
    ch = rx.front();
    rx.pop_front();
    return true;
  }
  std::uint32_t now_us() override {
    ++looks;
    return t += step_us;
  }
  void arrive(const std::string& s) { rx.insert(rx.end(), s.begin(), s.end()); }
};

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}

TEST(SlcanStream, SendsWholeLinesOrReportsQueueFull) {
  ScriptStream s;
  SlcanStream bus(s);
  EXPECT_EQ(bus.send(frame(0x404, {0x30})), CanStatus::kOk);
  EXPECT_EQ(s.tx, "t404130\r");
  s.cap = s.tx.size() + 10;  // room for 10 bytes: a 22-byte torque frame does not fit
  EXPECT_EQ(bus.send(frame(0x401, {0x80 | 42, 0, 0, 0, 0, 0, 0, 0})), CanStatus::kQueueFull);
  EXPECT_EQ(s.tx, "t404130\r");  // nothing of it went out
  EXPECT_EQ(bus.counters().queue_full, 1);
  EXPECT_EQ(bus.counters().frames_sent, 1);
  CanFrame bad = frame(0x404, {1});
  bad.dlc = 9;
  EXPECT_EQ(bus.send(bad), CanStatus::kInvalidFrame);
  CanFrame err = frame(0x404, {1});
  err.error = true;
  EXPECT_EQ(bus.send(err), CanStatus::kInvalidFrame);
  EXPECT_EQ(bus.send(frame(0x800, {})), CanStatus::kInvalidFrame);  // 12 bits: no standard id
}

TEST(SlcanStream, ReceivesFramesInOrderSkippingAcksAndCommands) {
  ScriptStream s;
  SlcanStream bus(s);
  s.arrive("z\rS8\rO\r\rt0632A1B2\r");
  s.arrive("T1234567820102\r");
  CanFrame f;
  ASSERT_EQ(bus.receive(f, 1000), CanStatus::kOk);
  EXPECT_EQ(f.id, 0x063u);
  EXPECT_EQ(f.dlc, 2);
  EXPECT_EQ(f.data[0], 0xA1);
  EXPECT_EQ(f.data[1], 0xB2);
  ASSERT_EQ(bus.receive(f, 0), CanStatus::kOk);  // a poll takes what is waiting
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x12345678u);
  EXPECT_EQ(bus.counters().acks, 2);      // "z" and the empty line
  EXPECT_EQ(bus.counters().commands, 2);  // S8, O
  EXPECT_EQ(bus.counters().frames_received, 2);
  EXPECT_EQ(bus.receive(f, 0), CanStatus::kTimeout);
}

TEST(SlcanStream, MalformedAndOverlongLinesAreCountedAndTheStreamResynchronises) {
  ScriptStream s;
  SlcanStream bus(s);
  s.arrive("t40G130\r");                         // bad hex
  s.arrive("t4041\r");                           // too short for its length
  s.arrive(std::string(60, '7') + "\r");         // overlong garbage
  s.arrive("\a");                                // the adapter's error bell
  s.arrive("t40413");                            // a line still coming…
  CanFrame f;
  EXPECT_EQ(bus.receive(f, 100), CanStatus::kTimeout);
  EXPECT_EQ(bus.counters().malformed, 4);
  s.arrive("0\r");                               // …and its end
  ASSERT_EQ(bus.receive(f, 100), CanStatus::kOk);
  EXPECT_EQ(f.id, 0x404u);
  EXPECT_EQ(f.data[0], 0x30);
}

TEST(SlcanStream, ReceiveKeepsToItsTimeoutEvenUnderAFloodOfNonFrames) {
  ScriptStream s;
  SlcanStream bus(s);
  CanFrame f;
  s.step_us = 10;
  EXPECT_EQ(bus.receive(f, 500), CanStatus::kTimeout);
  EXPECT_GE(s.t, 500u);
  EXPECT_LE(s.t, 520u);  // the first look after the deadline ends it
  // Acks without end: the clock is read between lines, so the wait still ends on time.
  for (int i = 0; i < 5000; ++i) s.arrive("z\r");
  s.t = 0;
  EXPECT_EQ(bus.receive(f, 300), CanStatus::kTimeout);
  EXPECT_LE(s.t, 320u);
  EXPECT_GT(s.rx.size(), 0u);  // it stopped reading when the time was up
  // A poll (timeout 0) is bounded too: at most about a kilobyte of skipped lines per call.
  const std::size_t before = s.rx.size();
  EXPECT_EQ(bus.receive(f, 0), CanStatus::kTimeout);
  EXPECT_LE(before - s.rx.size(), 1100u);
  EXPECT_GT(before - s.rx.size(), 0u);
}

}  // namespace
}  // namespace wam::can
