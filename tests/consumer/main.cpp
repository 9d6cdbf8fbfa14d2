// One control tick through the installed headers; exits non-zero if it is not a clean tick.
#include <cstdio>

#include "wam/core/hybrid_controller.h"

int main() {
  wam::HybridController<double> ctl(wam::make_wam4_model<double>());
  wam::TickInput<double> in;
  in.q << 0.0, -1.0, 0.0, 1.5;
  in.dq.setZero();
  in.qd = in.q;
  in.dqd.setZero();
  in.ddqd.setZero();
  in.wrench_measured.setZero();
  in.wrench_desired.setZero();
  const wam::TickOutput<double> out = ctl.tick(in);
  std::printf("status=%s tau=(%.3f %.3f %.3f %.3f)\n", wam::status_name(out.status), out.tau(0), out.tau(1),
              out.tau(2), out.tau(3));
  return out.status == wam::Status::kOk ? 0 : 1;
}
