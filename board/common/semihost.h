// ARM semihosting (the debugger's or QEMU's `-semihosting-config enable=on`): text to the
// host's console and the program's exit status. On a board without a debugger attached a
// semihosting call faults, so only the QEMU self-test images use it; the board's log is its UART.
#pragma once

#include <cstdint>

namespace wam::board {

// Prints a NUL-terminated string (SYS_WRITE0).
void semihost_write(const char* s);
// Ends the program with `status` (SYS_EXIT_EXTENDED, ADP_Stopped_ApplicationExit): QEMU exits
// with it. Never returns.
[[noreturn]] void semihost_exit(int status);

// Small formatting without printf (newlib's printf pulls in more than a control loop needs).
// Each writes into buf (at least 24 bytes) and returns buf.
char* format_int(char* buf, long long v);
// v in scientific notation with `digits` significant digits (1..9), e.g. 1.234e-04.
char* format_sci(char* buf, double v, int digits = 4);
// v with `decimals` digits after the point (0..6), rounded, e.g. 40.000; |v| < 9e12.
char* format_fixed(char* buf, double v, int decimals);

}  // namespace wam::board
