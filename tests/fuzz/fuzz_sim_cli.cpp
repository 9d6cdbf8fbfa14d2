// libFuzzer target: wam-sim's command line (host_sim/src/cli.cpp: parse_cli), arguments
// NUL-separated (fuzz_cli_args.h).
// Invariants: no crash; a parse that fails says why (a non-empty error); one that succeeds
// gives options within the bounds the usage text documents, a simulation configuration that
// validates, at most one bus, and the same result when parsed again.
#include <cmath>

#include "fuzz_cli_args.h"
#include "fuzz_support.h"
#include "wam/sim/cli.h"

namespace {

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

void check_ok(const wam::sim::CliOptions& o) {
  const wam::sim::SimConfig& c = o.sim;
  WAM_FUZZ_CHECK(wam::sim::validate(c).empty());
  WAM_FUZZ_CHECK(within(c.task.duration_s, 0.05, 3600.0));
  WAM_FUZZ_CHECK(within(c.control_rate_hz, 50.0, 20000.0));
  WAM_FUZZ_CHECK(c.plant_rate_hz > 0.0 && within(c.plant_rate_hz, 0.0, 1e6));
  WAM_FUZZ_CHECK(c.gain_scale > 0.0 && within(c.gain_scale, 0.0, 100.0));
  for (int i = 0; i < 4; ++i) WAM_FUZZ_CHECK(within(c.drive_noise_nm(i), 0.0, 100.0));
  WAM_FUZZ_CHECK(c.velocity_cutoff_rad_s > 0.0 && within(c.velocity_cutoff_rad_s, 0.0, 1e5));
  WAM_FUZZ_CHECK(!(c.use_float && c.use_fixed));
  WAM_FUZZ_CHECK(c.sensors.delay_ticks == 0 || c.sensors.delay_ticks == 1);
  WAM_FUZZ_CHECK(!o.out_dir.empty());
  WAM_FUZZ_CHECK(o.can_iface.empty() || (o.can_iface.size() < 16 && o.can_iface.find('/') == std::string::npos));
  WAM_FUZZ_CHECK(o.slcan.size() <= 200);
  const int buses = !o.can_iface.empty() + !o.slcan.empty() + o.membus;
  WAM_FUZZ_CHECK(buses <= 1);
  WAM_FUZZ_CHECK(!(o.compare && buses > 0));
  WAM_FUZZ_CHECK(o.can_wait_s > 0.0 && within(o.can_wait_s, 0.0, 86400.0));
  WAM_FUZZ_CHECK(o.silent_after_s == -1.0 || within(o.silent_after_s, 0.0, 86400.0));
  WAM_FUZZ_CHECK(o.progress >= -1 && o.progress <= 1);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  wam::fuzz::check_cli<wam::sim::CliOptions>(data, size, wam::sim::parse_cli, check_ok);
  return 0;
}
