// libFuzzer target: wam-ctrl's command line (host_sim/src/ctrl_app.cpp: parse_ctrl_cli),
// arguments NUL-separated (fuzz_cli_args.h).
// Invariants: no crash; a parse that fails says why (a non-empty error); one that succeeds
// has exactly one bus and a name for it, and every option within the bounds the usage text
// documents (rate, reply timeout, missed and late ticks, the task's duration); a replay runs
// in lockstep; the same arguments parse the same way again.
#include <cmath>

#include "fuzz_cli_args.h"
#include "fuzz_support.h"
#include "wam/sim/ctrl_app.h"

namespace {

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

void check_ok(const wam::sim::CtrlOptions& o) {
  const int buses = (!o.slcan.empty()) + (!o.replay.empty()) + (o.slcan.empty() && o.replay.empty() && !o.iface.empty());
  WAM_FUZZ_CHECK(buses == 1 && !o.iface.empty());
  WAM_FUZZ_CHECK(!(!o.slcan.empty() && !o.replay.empty()));
  if (!o.replay.empty()) WAM_FUZZ_CHECK(!o.realtime);
  WAM_FUZZ_CHECK(o.slcan.size() <= 200);
  WAM_FUZZ_CHECK(within(o.rate_hz, 50.0, 2000.0));
  WAM_FUZZ_CHECK(o.master.reply_timeout_us >= 1 && o.master.reply_timeout_us <= 10000000u);
  WAM_FUZZ_CHECK(o.master.max_missed_ticks >= 2 && o.master.max_missed_ticks <= 1000);
  WAM_FUZZ_CHECK(o.max_late_periods >= 2 && o.max_late_periods <= 100000u);
  WAM_FUZZ_CHECK(within(o.task.duration_s, 0.05, 3600.0));
  WAM_FUZZ_CHECK(!o.out_dir.empty());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  wam::fuzz::check_cli<wam::sim::CtrlOptions>(data, size, wam::sim::parse_ctrl_cli, check_ok);
  return 0;
}
