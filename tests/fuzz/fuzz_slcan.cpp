// libFuzzer target: the SLCAN framing (slcan.h: slcan_decode, slcan_encode, SlcanLineReader),
// the firmware's SlcanStream over a byte stream (slcan_stream.h) and the host's SlcanPort over a
// socket (slcan_port.h), all fed the same arbitrary bytes.
// Invariants: a line that decodes to a frame gives a valid frame (never an error frame) whose
// encoding is that very line (hex digits in upper case), and parse(format(f)) == f for every
// frame SLCAN can carry; SlcanStream and SlcanPort hand up exactly the frames a line-by-line
// reading of the bytes finds, in order, and their counters add up to the lines read; a frame
// sent is one whole line that decodes to it; the port reports the far end closing as kIoError.
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <vector>

#include "fuzz_support.h"
#include "wam/can/slcan.h"
#include "wam/can/slcan_stream.h"
#include "wam/sim/slcan_port.h"

namespace {

using namespace wam::can;
using wam::fuzz::Input;

// Equal as SLCAN carries them: a remote frame has a length but no data on the wire.
bool same_on_wire(const CanFrame& a, const CanFrame& b) {
  if (!a.rtr) return a == b;
  CanFrame x = a, y = b;
  x.data = {};
  y.data = {};
  return x == y;
}

// What a line-by-line reading of the bytes finds: the frames in order, and the count of lines.
struct Reference {
  std::vector<CanFrame> frames;
  long lines = 0, acks = 0, commands = 0, malformed = 0;
};

void check_frame_line(const char* line, std::size_t len, const CanFrame& f) {
  WAM_FUZZ_CHECK(f.valid() && !f.error);
  WAM_FUZZ_CHECK(f.extended == (line[0] == 'T' || line[0] == 'R'));
  WAM_FUZZ_CHECK(f.rtr == (line[0] == 'r' || line[0] == 'R'));
  char out[kSlcanMaxLine];
  const std::size_t n = slcan_encode(f, out);
  WAM_FUZZ_CHECK(n == len + 1 && out[len] == '\r');  // the same line, its CR
  WAM_FUZZ_CHECK(out[0] == line[0]);
  for (std::size_t i = 1; i < len; ++i)
    WAM_FUZZ_CHECK(out[i] == static_cast<char>(std::toupper(static_cast<unsigned char>(line[i]))));
  CanFrame g;
  WAM_FUZZ_CHECK(slcan_decode(out, n - 1, g) == SlcanLine::kFrame && g == f);
  if (f.rtr) for (std::uint8_t b : f.data) WAM_FUZZ_CHECK(b == 0);  // a remote frame decodes with no data
}

Reference read_lines(const std::string& bytes) {
  Reference r;
  SlcanLineReader reader;
  for (char ch : bytes) {
    if (!reader.feed(ch)) continue;
    ++r.lines;
    WAM_FUZZ_CHECK(reader.length() <= kSlcanMaxLine);
    if (reader.overlong()) {  // (a BELL right after an overlong line is reported with it: one malformed line)
      ++r.malformed;
      continue;
    }
    CanFrame f;
    f.id = 0x12345u;  // untouched unless a frame decoded
    const SlcanLine kind = slcan_decode(reader.line(), reader.length(), f);
    switch (kind) {
      case SlcanLine::kFrame:
        check_frame_line(reader.line(), reader.length(), f);
        r.frames.push_back(f);
        break;
      case SlcanLine::kAck: ++r.acks; WAM_FUZZ_CHECK(f.id == 0x12345u); break;
      case SlcanLine::kCommand: ++r.commands; WAM_FUZZ_CHECK(f.id == 0x12345u); break;
      case SlcanLine::kMalformed: ++r.malformed; WAM_FUZZ_CHECK(f.id == 0x12345u); break;
    }
  }
  return r;
}

// The firmware's byte stream: reads the fuzz bytes; each clock read advances by `step` µs;
// writes go to `written` unless the input said the ring is full.
class FuzzStream final : public ByteStream {
 public:
  FuzzStream(const std::string& bytes, std::uint32_t step) : bytes_(bytes), step_(step) {}
  bool write_all(const char* data, std::size_t n) override {
    if (full) return false;
    written.append(data, n);
    return true;
  }
  bool read(char& ch) override {
    if (pos_ >= bytes_.size()) return false;
    ch = bytes_[pos_++];
    return true;
  }
  std::uint32_t now_us() override { return t_ += step_; }
  bool drained() const { return pos_ >= bytes_.size(); }
  bool full = false;
  std::string written;

 private:
  const std::string& bytes_;
  std::size_t pos_ = 0;
  std::uint32_t step_;
  std::uint32_t t_ = 0xFFFFFF00u;  // wraps during the run: the waits count modulo 2^32
};

// The line a frame went out as: one whole line that decodes to it.
void check_sent(const std::string& line, const CanFrame& f) {
  WAM_FUZZ_CHECK(!line.empty() && line.back() == '\r' && line.size() <= kSlcanMaxLine);
  WAM_FUZZ_CHECK(line.find('\r') == line.size() - 1);
  CanFrame g;
  WAM_FUZZ_CHECK(slcan_decode(line.data(), line.size() - 1, g) == SlcanLine::kFrame && same_on_wire(g, f));
}

void stream(const std::string& bytes, Input& in, const Reference& ref) {
  const std::uint32_t step = in.range(1, 3000);  // a clock that advances (a stuck one would hold a wait forever)
  const std::uint32_t timeout = in.flag() ? 0u : in.range(1, 5000);
  FuzzStream bs(bytes, step);
  SlcanStream s(bs);
  std::size_t k = 0;
  // Bounded: every call takes at least one byte, or returns kTimeout with none left.
  for (std::size_t calls = 0; calls <= bytes.size() + 1; ++calls) {
    CanFrame f;
    const CanStatus st = s.receive(f, timeout);
    if (st == CanStatus::kOk) {
      WAM_FUZZ_CHECK(k < ref.frames.size() && f == ref.frames[k]);
      ++k;
      continue;
    }
    WAM_FUZZ_CHECK(st == CanStatus::kTimeout);
    if (bs.drained()) break;
  }
  WAM_FUZZ_CHECK(bs.drained() && k == ref.frames.size());
  const SlcanStreamCounters& c = s.counters();
  WAM_FUZZ_CHECK(c.frames_received == static_cast<long>(ref.frames.size()));
  WAM_FUZZ_CHECK(c.acks == ref.acks && c.commands == ref.commands && c.malformed == ref.malformed);
  // Sending: whole lines or nothing.
  for (int i = 0; i < 3; ++i) {
    const CanFrame f = in.frame();
    bs.full = in.flag() && in.flag();
    const std::size_t before = bs.written.size();
    const CanStatus st = s.send(f);
    if (st == CanStatus::kOk) {
      check_sent(bs.written.substr(before), f);
    } else {
      WAM_FUZZ_CHECK(bs.written.size() == before);
      char line[kSlcanMaxLine];
      WAM_FUZZ_CHECK(st == (f.valid() && !f.error && slcan_encode(f, line) != 0 ? CanStatus::kQueueFull
                                                                                : CanStatus::kInvalidFrame));
    }
  }
}

void port(const std::string& bytes, Input& in, const Reference& ref) {
  int sv[2];
  WAM_FUZZ_CHECK(::socketpair(AF_UNIX, SOCK_STREAM, 0, sv) == 0);
  // Small inputs only (the libFuzzer default max_len is 4096): the whole input fits the
  // socket's buffer, so one write, then close (or not: then the port must report kTimeout).
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(sv[1], bytes.data() + off, bytes.size() - off);
    WAM_FUZZ_CHECK(n > 0);
    off += static_cast<std::size_t>(n);
  }
  const bool close_peer = in.flag();
  if (close_peer) ::shutdown(sv[1], SHUT_WR);
  std::unique_ptr<wam::sim::SlcanPort> p = wam::sim::SlcanPort::adopt(sv[0], "fuzz");
  std::size_t k = 0;
  CanStatus last = CanStatus::kOk;
  for (std::size_t calls = 0; calls <= bytes.size() + 2; ++calls) {
    CanFrame f;
    last = p->receive(f, 0);
    if (last != CanStatus::kOk) break;
    WAM_FUZZ_CHECK(k < ref.frames.size() && f == ref.frames[k]);
    ++k;
  }
  WAM_FUZZ_CHECK(k == ref.frames.size());
  WAM_FUZZ_CHECK(last == (close_peer ? CanStatus::kIoError : CanStatus::kTimeout));
  const wam::sim::SlcanCounters& c = p->counters();
  WAM_FUZZ_CHECK(c.frames_received == static_cast<long>(ref.frames.size()));
  WAM_FUZZ_CHECK(c.acks == ref.acks && c.commands == ref.commands && c.malformed == ref.malformed);
  if (!close_peer) {
    const CanFrame f = in.frame();
    const CanStatus st = p->send(f);
    if (st == CanStatus::kOk) {
      char line[kSlcanMaxLine + 1] = {};
      const ssize_t n = ::read(sv[1], line, sizeof line);
      WAM_FUZZ_CHECK(n > 0);
      check_sent(std::string(line, static_cast<std::size_t>(n)), f);
    } else {
      WAM_FUZZ_CHECK(st == CanStatus::kInvalidFrame);
    }
  }
  ::close(sv[1]);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the split: the bytes on the line, then the parameters (timeouts, the
  // clock's step, frames to send). Seeds are SLCAN text after that byte.
  Input in(data, size);
  const std::size_t tail = in.u8() & 0x1Fu;  // parameter bytes at the end
  const std::size_t n = size > 1 + tail ? size - 1 - tail : 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + (size ? 1 : 0), n);
  Input params(data + (size ? 1 : 0) + n, size - (size ? 1 : 0) - n);
  const Reference ref = read_lines(bytes);
  // Every frame SLCAN can carry survives parse(format(f)).
  const CanFrame f = params.frame();
  char line[kSlcanMaxLine];
  const std::size_t len = slcan_encode(f, line);
  WAM_FUZZ_CHECK((len != 0) == (f.valid() && !f.error));
  if (len != 0) check_sent(std::string(line, len), f);
  stream(bytes, params, ref);
  if (bytes.size() <= 16384) port(bytes, params, ref);
  return 0;
}
