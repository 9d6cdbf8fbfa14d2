#include "semihost.h"

namespace wam::board {

namespace {

constexpr int kSysWrite0 = 0x04;
constexpr int kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026u;

int call(int op, const void* arg) {
  register int r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void semihost_write(const char* s) { call(kSysWrite0, s); }

void semihost_exit(int status) {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(status)};
  call(kSysExitExtended, block);
  for (;;) {
  }
}

char* format_int(char* buf, long long v) {
  char tmp[24];
  int n = 0;
  const bool neg = v < 0;
  unsigned long long u = neg ? 0ull - static_cast<unsigned long long>(v) : static_cast<unsigned long long>(v);
  do {
    tmp[n++] = static_cast<char>('0' + u % 10u);
    u /= 10u;
  } while (u != 0u);
  int k = 0;
  if (neg) buf[k++] = '-';
  while (n > 0) buf[k++] = tmp[--n];
  buf[k] = '\0';
  return buf;
}

char* format_sci(char* buf, double v, int digits) {
  if (digits < 1) digits = 1;
  if (digits > 9) digits = 9;
  int k = 0;
  if (v != v) {
    buf[0] = 'n', buf[1] = 'a', buf[2] = 'n', buf[3] = '\0';
    return buf;
  }
  if (v < 0) {
    buf[k++] = '-';
    v = -v;
  }
  if (v > 1e300) {
    buf[k++] = 'i', buf[k++] = 'n', buf[k++] = 'f', buf[k] = '\0';
    return buf;
  }
  int e = 0;
  if (v != 0.0) {
    while (v >= 10.0) v /= 10.0, ++e;
    while (v < 1.0) v *= 10.0, --e;
  }
  long long scale = 1;
  for (int i = 1; i < digits; ++i) scale *= 10;
  long long m = static_cast<long long>(v * static_cast<double>(scale) + 0.5);
  if (m >= scale * 10) m /= 10, ++e;  // rounding carried into a new digit
  char d[12];
  format_int(d, m);
  buf[k++] = d[0];
  if (digits > 1) {
    buf[k++] = '.';
    for (int i = 1; d[i] != '\0'; ++i) buf[k++] = d[i];
  }
  buf[k++] = 'e';
  if (e < 0) buf[k++] = '-', e = -e;
  else buf[k++] = '+';
  buf[k++] = static_cast<char>('0' + (e / 10) % 10);
  buf[k++] = static_cast<char>('0' + e % 10);
  buf[k] = '\0';
  return buf;
}

char* format_fixed(char* buf, double v, int decimals) {
  if (decimals < 0) decimals = 0;
  if (decimals > 6) decimals = 6;
  long long scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const bool neg = v < 0;
  const long long m = static_cast<long long>((neg ? -v : v) * static_cast<double>(scale) + 0.5);
  int k = 0;
  if (neg && m != 0) buf[k++] = '-';
  format_int(buf + k, m / scale);
  while (buf[k] != '\0') ++k;
  if (decimals > 0) {
    buf[k++] = '.';
    long long f = m % scale;
    for (long long d = scale / 10; d > 0; d /= 10) {
      buf[k++] = static_cast<char>('0' + f / d);
      f %= d;
    }
  }
  buf[k] = '\0';
  return buf;
}

}  // namespace wam::board
