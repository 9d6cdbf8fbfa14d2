// libFuzzer target: the virtual WAM's frame handler (host_sim/src/virtual_wam.cpp) fed arbitrary
// frames and well-formed host messages (GET/SET of any property to any node or group, packed
// torques), with its plant, between polls, advances of time and refused sends.
// Invariants: every frame it sends is a valid 11-bit data frame from one of its nodes that the
// firmware's decoder for its group accepts (a property reply, a position, an F/T frame); its
// state stays finite (time, the held torques, and while they are sane q, q̇ and the applied
// torque: kSaneJointTorqueNm); the held units stay within
// ±8191 and are 0 for a puck not in TORQUE; braked() is "some puck not in TORQUE"; its
// counters add up (every frame handed up is counted as received, and the malformed kinds,
// frames not for it and frames sent never exceed what it received and tried to send).
#include <cmath>
#include <cstdint>
#include <deque>
#include <stdexcept>

#include "fuzz_support.h"
#include "wam/sim/planner.h"
#include "wam/sim/plant.h"
#include "wam/sim/virtual_wam.h"

namespace {

using namespace wam;
using namespace wam::can;
using wam::fuzz::Input;
using wam::sim::Vec3d;
using wam::sim::Vec4d;

class FuzzPort final : public CanTransport {
 public:
  CanStatus send(const CanFrame& f) override {
    ++tried;
    check_sent(f);
    if (refuse > 0) {
      --refuse;
      return CanStatus::kQueueFull;
    }
    ++accepted;
    return CanStatus::kOk;
  }
  CanStatus receive(CanFrame& f, std::uint32_t) override {
    if (queue.empty()) return CanStatus::kTimeout;
    f = queue.front();
    queue.pop_front();
    ++handed_up;
    return f.error ? CanStatus::kErrorFrame : CanStatus::kOk;
  }

  std::deque<CanFrame> queue;
  int refuse = 0;
  long tried = 0, accepted = 0, handed_up = 0;

 private:
  static void check_sent(const CanFrame& f) {
    WAM_FUZZ_CHECK(f.valid() && !f.rtr && !f.error && !f.extended);
    const IdFields id = decode_id(f.id);
    WAM_FUZZ_CHECK(id.is_group);
    const bool puck = id.sender >= 1 && id.sender <= 4;
    WAM_FUZZ_CHECK(puck || id.sender == node::kForceTorque || id.sender == node::kSafety);
    switch (id.receiver_or_group) {
      case group::kPropertyReply: WAM_FUZZ_CHECK(decode_property_reply_raw(f, id.sender).ok()); break;
      case group::kPosition: {
        WAM_FUZZ_CHECK(puck);
        const Result<PositionReply> p = decode_position_reply(f);
        WAM_FUZZ_CHECK(p.ok() && p.value.has_motor);
        break;
      }
      case group::kFtForce:
      case group::kFtTorque:
      case group::kFtAccel: WAM_FUZZ_CHECK(decode_ft_reply(f).ok()); break;
      default: WAM_FUZZ_CHECK(!"a frame to a group no reply goes to");
    }
  }
};

struct Setup {
  Vec4d q0;
  Vec3d plane_point;
};

const Setup& setup() {
  static const Setup s = [] {
    sim::ContactTaskPlanner planner;
    std::string e;
    if (!planner.init(sim::TaskSpec::paper_default(), make_wam4_model<double>(), &e)) {
      std::fprintf(stderr, "planner: %s\n", e.c_str());
      std::abort();
    }
    return Setup{planner.initial_q(), planner.plane_point()};
  }();
  return s;
}

// A host message: GET or SET of a property that matters (or any id) to a node or a group.
CanFrame host_message(Input& in) {
  static constexpr std::uint8_t kIds[] = {0, 1, 5, 8, 9, 10, 26, 30, 42, 48, 54, 55, 64, 68, 70, 86, 2, 44, 50, 53};
  static constexpr std::uint16_t kTo[] = {0x001, 0x002, 0x003, 0x004, 0x008, 0x00A, 0x400, 0x404, 0x401, 0x405, 0x005, 0x01F};
  const std::uint8_t sel = in.u8();
  const std::uint16_t to = kTo[sel % 12u];
  const std::uint8_t pid = (sel & 0x80u) ? static_cast<std::uint8_t>(in.u8() & 0x7Fu) : kIds[in.u8() % 20u];
  if (in.flag()) return encode_get(to, pid).value;
  std::int32_t v;
  switch (in.u8() & 3u) {
    case 0: v = static_cast<std::int32_t>(in.u8() % 6u); break;  // modes and STATs
    case 1: v = in.i32(); break;
    case 2: v = static_cast<std::int32_t>(in.range(0, 20000)) - 10000; break;
    default: v = 0; break;
  }
  return encode_set(to, pid, v).value;
}

CanFrame torques(Input& in) {
  std::array<std::int16_t, 4> u{};
  for (auto& x : u) x = static_cast<std::int16_t>(static_cast<std::int32_t>(in.range(0, 2 * kTorqueMax)) - kTorqueMax);
  const std::uint8_t t_id = in.flag() ? kTIdV175 : static_cast<std::uint8_t>(in.u8() & 0x7Fu);
  return encode_packed_torques(u, group::kLowerWam, t_id).value;
}

// Held joint torques beyond this (10x joint 1's limit) are ones no controller of the arm
// commands; a host gets there only by setting IPNM far below the pucks' (SET IPNM = 1: 8191 N m
// per motor), and then the plant may diverge (VirtualWamServer ends such a run: kDiverged).
// From then on the plant's state is not asserted finite; everything else still is.
constexpr double kSaneJointTorqueNm = 250.0;

void check_state(const sim::VirtualWam& w, const sim::Plant& plant, const FuzzPort& port, double& t_prev,
                 bool& insane_torque) {
  WAM_FUZZ_CHECK(std::isfinite(w.time()) && w.time() >= t_prev);
  t_prev = w.time();
  insane_torque = insane_torque || !(w.held_joint_torque().cwiseAbs().maxCoeff() <= kSaneJointTorqueNm);
  if (!insane_torque) WAM_FUZZ_CHECK(plant.q().allFinite() && plant.dq().allFinite());
  WAM_FUZZ_CHECK(w.held_joint_torque().allFinite());
  if (!insane_torque) WAM_FUZZ_CHECK(w.applied_joint_torque().allFinite());
  bool all_torque = true;
  for (int p = 1; p <= 4; ++p) {
    const std::int16_t u = w.held_units()[static_cast<std::size_t>(p - 1)];
    WAM_FUZZ_CHECK(u >= -kTorqueMax && u <= kTorqueMax);
    if (w.motor_mode(p) != MotorMode::kTorque) {
      WAM_FUZZ_CHECK(u == 0);
      all_torque = false;
    }
    const int st = w.stat(p);
    WAM_FUZZ_CHECK(st == 0 || st == 2);
  }
  WAM_FUZZ_CHECK(w.braked() == !all_torque);
  if (w.braked()) WAM_FUZZ_CHECK(w.applied_joint_torque().isZero());
  const sim::VirtualWamCounters& c = w.counters();
  WAM_FUZZ_CHECK(c.frames_received == port.handed_up);
  WAM_FUZZ_CHECK(c.malformed() + c.frames_not_for_us <= c.frames_received);
  WAM_FUZZ_CHECK(c.torque_frames + c.torque_frames_ignored_idle <= c.frames_received * 4);
  WAM_FUZZ_CHECK(c.sent_frames == port.accepted && c.sent_frames + c.send_failures == port.tried);
  WAM_FUZZ_CHECK(c.watchdog_trips >= 0 && (c.watchdog_trips > 0) == w.faults().watchdog_latched);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  const Setup& s = setup();
  sim::VirtualWamConfig vc;
  const std::uint8_t cfg = in.u8();
  static constexpr std::uint32_t kVers[] = {200, 175, 60, 49, 50, 0, 200, 200};
  vc.motor_vers = kVers[cfg & 7u];
  vc.time_mode = (cfg & 8u) ? sim::TimeMode::kRealTime : sim::TimeMode::kLockstep;
  vc.safety_module_present = (cfg & 16u) == 0u;
  vc.ft_present = (cfg & 32u) == 0u;
  vc.substeps = 1 + in.u8() % 4;  // few RK4 steps: speed (the plant is not what is fuzzed)
  vc.watchdog_timeout_s = in.unit(0.002, 0.1);
  if (cfg & 64u) vc.drive_noise_nm = Vec4d::Constant(in.unit(0.0, 1.0));
  vc.sensors.ft_force_noise_n = 0.0;
  vc.seed = in.u8();
  sim::PlantParams pp;
  pp.contact.point = s.plane_point;
  if (cfg & 128u) pp.contact.kind = sim::ContactKind::kCompliant;
  sim::Plant plant(pp);
  plant.reset(s.q0, Vec4d::Zero());
  FuzzPort port;
  WAM_FUZZ_CHECK(sim::validate(vc).empty());
  sim::VirtualWam w(plant, port, vc);
  double t_prev = w.time();
  bool insane_torque = false;
  double wall = 0.0;
  long torque_observed = 0;
  w.set_torque_observer([&] { ++torque_observed; });
  for (int steps = 0; steps < 2000 && !in.empty(); ++steps) {
    const std::uint8_t op = in.u8();
    if (op < 0x50) {
      port.queue.push_back(host_message(in));
    } else if (op < 0x70) {
      port.queue.push_back(torques(in));
    } else if (op < 0xA0) {
      port.queue.push_back(in.frame());
    } else if (op < 0xC0) {
      const int n = w.poll();
      WAM_FUZZ_CHECK(n >= 0 && port.queue.empty());
    } else if (op < 0xD0) {
      const std::uint8_t k = in.u8();  // mostly a step of time; NaN, ∞ and negative ones too
      const double dt = k < 200 ? in.unit(-0.01, 0.05) : k < 220 ? std::nan("") : k < 240 ? HUGE_VAL : -1.0;
      w.advance(dt);
    } else if (op < 0xE0) {
      w.run_until(w.time() + in.unit(-0.01, 0.05));
    } else if (op < 0xF0) {
      wall += in.unit(0.0, 0.03);
      w.tick_wall(wall);
    } else {
      port.refuse = in.u8() % 4;
    }
    check_state(w, plant, port, t_prev, insane_torque);
  }
  w.poll();
  check_state(w, plant, port, t_prev, insane_torque);
  WAM_FUZZ_CHECK(torque_observed <= w.counters().torque_frames);
  return 0;
}
