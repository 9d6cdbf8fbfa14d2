// wam-barrett-client: libbarrett's standard start-up and run, played frame by frame by our own
// client (barrett_client.h) over a SocketCAN interface, against wam-sim --can or a real WAM.
// Prints every exchange; exit status 0 only if every exchange of every run passed.
//   wam-barrett-client --can IFACE [--runs N] [--run-seconds S] [--idle-seconds S]
//                      [--shift-activate fifo:PATH|wait] [--shift-idle fifo:PATH|host|wait]
//                      [--check-tables] [--reply-timeout-ms MS]
//                      [--enum-window-ms MS] [--gap S] [--full]
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "barrett_client.h"
#include "wam/sim/socketcan.h"

namespace {

using wam::can::CanFrame;
using wam::can::CanStatus;

class SocketEnv final : public wam::compat::ClientEnv {
 public:
  explicit SocketEnv(wam::sim::SocketCan& port) : port_(port), t0_(std::chrono::steady_clock::now()) {}
  CanStatus send(const CanFrame& f) override {
    // A full transmit queue is retried briefly, as a blocking write on libbarrett's socket would.
    for (int i = 0;; ++i) {
      const CanStatus s = port_.send(f);
      if (s != CanStatus::kQueueFull || i >= 100) return s;
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  CanStatus receive(CanFrame& f, double timeout_s) override {
    const double us = timeout_s <= 0 ? 0.0 : timeout_s * 1e6;
    return port_.receive(f, static_cast<std::uint32_t>(us > 4e9 ? 4e9 : us));
  }
  double now() override { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  void sleep(double dt_s) override {
    if (dt_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(dt_s));
  }

 private:
  wam::sim::SocketCan& port_;
  std::chrono::steady_clock::time_point t0_;
};

// The operator's Shift-idle through wam-sim's pendant FIFO (--pendant-fifo).
bool write_fifo(const std::string& path, const char* line) {
  for (int i = 0; i < 200; ++i) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) {
      const ssize_t n = ::write(fd, line, std::strlen(line));
      ::close(fd);
      return n == static_cast<ssize_t>(std::strlen(line));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::fprintf(stderr, "wam-barrett-client: cannot open the pendant FIFO %s: %s\n", path.c_str(), std::strerror(errno));
  return false;
}

int usage(const char* why) {
  std::fprintf(stderr,
               "wam-barrett-client: %s\n"
               "usage: wam-barrett-client --can IFACE [--runs N] [--run-seconds S] [--idle-seconds S]\n"
               "         [--shift-activate fifo:PATH|wait] [--shift-idle fifo:PATH|host|wait]\n"
               "         [--check-tables] [--reply-timeout-ms MS]\n"
               "         [--enum-window-ms MS] [--gap S] [--full]\n"
               "Plays libbarrett's standard program on the bus (enumerate, safety limits, waitForWam, wake,\n"
               "LowLevelWam<4>, the 500 Hz loop, wait for Shift-activate, run, Shift-idle, keep polling), N\n"
               "times in a row, and checks every answer. --shift-activate: fifo:PATH writes 'activate' to\n"
               "wam-sim's --pendant-fifo as libbarrett asks for it (the operator), wait waits for someone to\n"
               "press it (wam-sim --pendant auto; the default). --shift-idle: how the arm goes idle after the run:\n"
               "fifo:PATH writes 'idle' to wam-sim's --pendant-fifo (the operator), host sends SET MODE = IDLE\n"
               "to the safety module (SafetyModule::setMode), wait waits for someone to press it (default).\n"
               "Exit status: 0 every exchange passed, 1 one failed, 2 bad usage, 3 the interface cannot be used.\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string iface, shift_idle = "wait", shift_activate = "wait";
  int runs = 1;
  double run_s = 1.0, idle_s = 1.0, gap_s = 0.5;
  bool tables = false, full = false;
  wam::compat::ClientConfig cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* what) -> const char* {
      if (i + 1 >= argc) {
        usage((std::string(what) + " needs a value").c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    auto number = [&](const char* what) {
      const char* v = value(what);
      char* end = nullptr;
      const double d = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(d >= 0)) {
        usage((std::string("bad ") + what + ": " + v).c_str());
        std::exit(2);
      }
      return d;
    };
    if (a == "--can") iface = value("--can");
    else if (a == "--runs") runs = static_cast<int>(number("--runs"));
    else if (a == "--run-seconds") run_s = number("--run-seconds");
    else if (a == "--idle-seconds") idle_s = number("--idle-seconds");
    else if (a == "--gap") gap_s = number("--gap");
    else if (a == "--shift-idle") shift_idle = value("--shift-idle");
    else if (a == "--shift-activate") shift_activate = value("--shift-activate");
    else if (a == "--check-tables") tables = true;
    else if (a == "--full") full = true;
    else if (a == "--reply-timeout-ms") cfg.blocking_timeout_s = number("--reply-timeout-ms") / 1e3;
    else if (a == "--enum-window-ms") cfg.enumerate_window_s = number("--enum-window-ms") / 1e3;
    else if (a == "-h" || a == "--help") return usage("help"), 0;
    else return usage(("unknown option " + a).c_str());
  }
  if (iface.empty()) return usage("--can IFACE is required");
  if (runs < 1) return usage("--runs must be at least 1");
  if (shift_idle != "host" && shift_idle != "wait" && shift_idle.rfind("fifo:", 0) != 0)
    return usage("--shift-idle takes fifo:PATH, host or wait");
  if (shift_activate != "wait" && shift_activate.rfind("fifo:", 0) != 0)
    return usage("--shift-activate takes fifo:PATH or wait");
  CanStatus st{};
  std::string err;
  auto port = wam::sim::SocketCan::open(iface, &st, &err);
  if (!port) {
    std::fprintf(stderr, "wam-barrett-client: %s\n", err.c_str());
    return 3;
  }
  SocketEnv env(*port);
  bool all_ok = true;
  for (int r = 1; r <= runs; ++r) {
    cfg.name = "master " + std::to_string(r);
    wam::compat::BarrettClient c(env, cfg);
    // The operator presses Shift-activate when libbarrett asks for it (its first MODE poll).
    const auto activate = [&](int poll) {
      if (poll == 1 && shift_activate != "wait") write_fifo(shift_activate.substr(5), "activate\n");
    };
    bool ok = c.start_up(60.0, activate) && c.run(run_s);
    if (ok) {
      const auto press = [&] {
        if (shift_idle == "host") c.host_set_safety_idle();
        else if (shift_idle.rfind("fifo:", 0) == 0) write_fifo(shift_idle.substr(5), "idle\n");
      };
      ok = c.wait_for_idle(shift_idle == "wait" ? 600.0 : 10.0, press) && c.keep_polling(idle_s);
      if (ok && tables && r == 1) ok = c.check_property_tables() && c.keep_polling(0.5);
    }
    c.stop();
    ok = ok && c.all_ok();
    std::printf("==== %s: %zu exchanges, %ld cycles, %s ====\n%s", cfg.name.c_str(), c.exchanges().size(), c.cycles(),
                ok ? "every exchange passed" : "FAILED", c.report(!full).c_str());
    for (const auto* e : c.failures()) std::printf("FAIL: %s (%s)\n", e->note.c_str(), e->what.c_str());
    std::fflush(stdout);
    all_ok = all_ok && ok;
    if (!ok) break;
    if (r < runs) env.sleep(gap_s);
  }
  std::printf("wam-barrett-client: %s\n", all_ok ? "all runs passed" : "FAILED");
  return all_ok ? 0 : 1;
}
