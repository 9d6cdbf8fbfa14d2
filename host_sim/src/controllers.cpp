#include "wam/sim/controllers.h"

#include <cmath>

#include "wam/core/contact.h"
#include "wam/core/fixed_eigen.h"
#include "wam/core/hybrid_controller.h"
#include "wam/core/model_terms.h"
#include "wam/core/pseudo_inverse.h"

namespace wam::sim {

const char* controller_name(ControllerKind k) {
  switch (k) {
    case ControllerKind::kHybrid: return "hybrid";
    case ControllerKind::kFisher: return "fisher";
    case ControllerKind::kOpenLoop: return "open-loop";
    case ControllerKind::kRaibertCraig: return "raibert-craig";
    case ControllerKind::kOpSpace: return "opspace";
  }
  return "?";
}

bool parse_controller(const std::string& name, ControllerKind* out) {
  for (ControllerKind k : kAllControllers)
    if (name == controller_name(k)) {
      *out = k;
      return true;
    }
  return false;
}

namespace {

// The firmware's controller, in scalar S.
template <typename S>
class CoreController final : public Controller {
 public:
  explicit CoreController(const ControllerSetup& s) : ctl_(Wam4Model<S>::from_params(wam4_params_with(s.model))) {}

  Status init(const ControllerSetup& s) {
    HybridConfig<S> c = HybridConfig<S>::wam4_default();
    c.kp *= sc<S>(s.gain_scale);
    c.kv *= sc<S>(s.gain_scale);
    c.ki *= sc<S>(s.gain_scale);
    c.period_s = sc<S>(s.period_s);
    c.law = s.kind == ControllerKind::kOpenLoop ? ControlLaw::kOpenLoop : ControlLaw::kHybrid;
    c.projector = s.kind == ControllerKind::kFisher ? MotionProjector::kFisher : MotionProjector::kShenHueper;
    return ctl_.configure(c) | ctl_.set_plane_contact(s.plane_normal.cast<S>(), s.plane_point.cast<S>());
  }

  ControllerOutput tick(const ControllerInput& in) override {
    TickInput<S> t;
    t.q = in.q.cast<S>();
    t.dq = in.dq.cast<S>();
    t.qd = in.desired.qd.cast<S>();
    t.dqd = in.desired.dqd.cast<S>();
    t.ddqd = in.desired.ddqd.cast<S>();
    t.wrench_measured = in.wrench_measured.cast<S>();
    t.wrench_desired = in.desired.wrench.cast<S>();
    const TickOutput<S> o = ctl_.tick(t);
    ControllerOutput out;
    out.tau = o.tau.template cast<double>();
    out.status = o.status;
    return out;
  }

 private:
  HybridController<S> ctl_;
};

// The operational-space errors both baselines use: position and orientation of the tool at the
// measured q against those at the planned qd (the plan's pose), and the twist error.
struct TaskErrors {
  ModelTerms<double, 4> m;   // at the measured state
  Vec6d e = Vec6d::Zero();   // [p_d − p; ½ Σ r_i × r_d,i]
  Vec6d de = Vec6d::Zero();  // J(qd) q̇d − J(q) q̇
  Vec6d a_d = Vec6d::Zero(); // J(qd) q̈d + J̇(qd) q̇d
  PinvResult<double, 4> pinv;
};

TaskErrors task_errors(const Wam4Model<double>& model, const ControllerInput& in) {
  TaskErrors t;
  t.m = update_model(model, in.q, in.dq, model.gravity);
  const ForwardKinematics<double, 4> fkd = forward_kinematics(model, in.desired.qd);
  const Mat<double, 6, 4> Jd = jacobian(fkd);
  t.e.head<3>() = fkd.tool.p - t.m.fk.tool.p;
  Vec3d eo = Vec3d::Zero();
  for (int i = 0; i < 3; ++i) eo += 0.5 * t.m.fk.tool.R.col(i).cross(fkd.tool.R.col(i));
  t.e.tail<3>() = eo;
  t.de = Jd * in.desired.dqd - t.m.J * in.dq;
  t.a_d = Jd * in.desired.ddqd + jdot_qdot(fkd, in.desired.dqd);
  t.pinv = damped_pinv<double, 4>(t.m.J, PinvConfig<double>{});
  return t;
}

class BaselineController : public Controller {
 public:
  // Both baselines: the safety checks, the operational-space errors, then their law.
  ControllerOutput tick(const ControllerInput& in) final {
    ControllerOutput out;
    if (!guard(in, nullptr, out)) return out;
    const TaskErrors t = task_errors(model_, in);
    if (!guard(in, &t, out)) return out;
    if (t.pinv.damped) out.status |= Status::kJacobianDamped;
    law(in, t, out);
    return out;
  }

 protected:
  static constexpr double kForceKi = 20.0;  // 1/s, as the hybrid law's Ki

  virtual void law(const ControllerInput& in, const TaskErrors& t, ControllerOutput& out) = 0;

  explicit BaselineController(const ControllerSetup& s) : s_(s), model_(make_wam4_model_with(s.model)) {
    PlaneContact<double> pc;
    plane_status_ = make_plane_contact(s.plane_normal, s.plane_point, pc);
    S_ = omega_mo(pc.frames);                 // motion selection (Eq. 40)
    Sf_ = Mat6<double>::Identity() - S_;      // force selection
    for (int i = 0; i < 4; ++i) limit_(i) = model_.torque_limit(i);
  }

  // Common safety handling: a non-finite input or a singular J gives the safe torque
  // (gravity compensation and damping), as the firmware does.
  bool guard(const ControllerInput& in, const TaskErrors* t, ControllerOutput& out) const {
    if (!in.q.allFinite() || !in.dq.allFinite() || !in.wrench_measured.allFinite()) out.status |= Status::kNonFiniteInput;
    if (t && t->pinv.singular) out.status |= Status::kJacobianSingular;
    if (!is_fault(out.status)) return true;
    Vec4d tau = Vec4d::Zero();
    if (in.q.allFinite()) {
      const ForwardKinematics<double, 4> fk = forward_kinematics(model_, in.q);
      tau = gravity_torque(model_, fk, link_inertias_world(model_, fk), model_.gravity);
    }
    if (in.dq.allFinite())
      for (int i = 0; i < 4; ++i) tau(i) -= wam4::kKd[static_cast<std::size_t>(i)] * in.dq(i);
    out.tau = saturate(tau, out.status);
    return false;
  }

  Vec4d saturate(const Vec4d& tau, Status& st) const {
    Vec4d o = tau.cwiseMax(-limit_).cwiseMin(limit_);
    if (o != tau) st |= Status::kTorqueSaturated;
    return o;
  }

  // Force PI in 𝒯' (the constrained direction): f̂cd + Ki ∫ S'(f̂cd − f̂c) dt, anti-windup by
  // not integrating on a saturated tick (decided by the caller).
  Vec6d force_command(const ControllerInput& in, double ki, Vec6d& integral_candidate) const {
    integral_candidate = force_integral_ + s_.period_s * (Sf_ * (in.desired.wrench - in.wrench_measured));
    return in.desired.wrench + ki * integral_candidate;
  }

  ControllerSetup s_;
  Wam4Model<double> model_;
  Status plane_status_ = Status::kOk;
  Mat6<double> S_, Sf_;
  Vec4d limit_;
  Vec6d force_integral_ = Vec6d::Zero();
};

class RaibertCraigController final : public BaselineController {
 public:
  explicit RaibertCraigController(const ControllerSetup& s) : BaselineController(s) {
    for (int i = 0; i < 4; ++i) {
      const auto u = static_cast<std::size_t>(i);
      kp_(i) = wam4::kKp[u] * s.gain_scale;
      kd_(i) = wam4::kKd[u] * s.gain_scale;
      ki_(i) = wam4::kKi[u] * s.gain_scale;
    }
  }

 private:
  void law(const ControllerInput& in, const TaskErrors& t, ControllerOutput& out) override {
    // Operational-space errors selected into the motion subspace, mapped to the joints by J†.
    const Vec4d eq = t.pinv.pinv * (S_ * t.e);
    const Vec4d deq = t.pinv.pinv * (S_ * t.de);
    const Vec4d zq = joint_integral_ + s_.period_s * eq;
    Vec6d zf;
    const Vec6d f = force_command(in, kForceKi * s_.gain_scale, zf);
    const Vec4d g = gravity_torque(model_, t.m.fk, link_inertias_world(model_, t.m.fk), model_.gravity);
    const Vec4d tau = kp_.cwiseProduct(eq) + kd_.cwiseProduct(deq) + ki_.cwiseProduct(zq) + g + t.m.J.transpose() * f;
    out.tau = saturate(tau, out.status);
    if (!has(out.status, Status::kTorqueSaturated)) {
      joint_integral_ = zq;
      force_integral_ = zf;
    }
  }

  Vec4d kp_, kd_, ki_;
  Vec4d joint_integral_ = Vec4d::Zero();
};

class OpSpaceController final : public BaselineController {
 public:
  explicit OpSpaceController(const ControllerSetup& s) : BaselineController(s) {}

 private:
  void law(const ControllerInput& in, const TaskErrors& t, ControllerOutput& out) override {
    const double kp = 400.0 * s_.gain_scale, kv = 40.0 * s_.gain_scale;  // as the hybrid law's
    const Vec6d ax = S_ * (t.a_d + kv * t.de + kp * t.e - t.m.jdot_qdot);
    Vec6d zf;
    const Vec6d f = force_command(in, kForceKi * s_.gain_scale, zf);
    const Vec4d tau = t.m.H * (t.pinv.pinv * ax) + t.m.C + t.m.J.transpose() * f;
    out.tau = saturate(tau, out.status);
    if (!has(out.status, Status::kTorqueSaturated)) force_integral_ = zf;
  }
};

bool finite_setup(const ControllerSetup& s) {
  return std::isfinite(s.period_s) && s.period_s > 0.0 && std::isfinite(s.gain_scale) && s.gain_scale > 0.0 &&
         s.plane_normal.allFinite() && s.plane_point.allFinite() && s.plane_normal.norm() > 1e-9;
}

template <typename S>
std::unique_ptr<Controller> make_core(const ControllerSetup& s, std::string* error) {
  auto c = std::make_unique<CoreController<S>>(s);
  const Status st = c->init(s);
  if (st == Status::kOk) return c;
  if (error) *error = std::string("the control core rejected its configuration: ") + status_name(st);
  return nullptr;
}

}  // namespace

std::unique_ptr<Controller> make_controller(const ControllerSetup& s, std::string* error) {
  if (!finite_setup(s)) {
    if (error) *error = "controller setup: period and gain scale must be finite and > 0, the plane non-degenerate";
    return nullptr;
  }
  switch (s.kind) {
    case ControllerKind::kHybrid:
    case ControllerKind::kFisher:
    case ControllerKind::kOpenLoop: {
      if (s.use_fixed) return make_core<FixedCore>(s, error);
      return s.use_float ? make_core<float>(s, error) : make_core<double>(s, error);
    }
    case ControllerKind::kRaibertCraig: return std::make_unique<RaibertCraigController>(s);
    case ControllerKind::kOpSpace: return std::make_unique<OpSpaceController>(s);
  }
  return nullptr;
}

}  // namespace wam::sim
