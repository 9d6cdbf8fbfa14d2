// wam (the package's top level): the control core in double for the WAM-4, as the firmware
// has it — FK, J, J̇q̇, H, C, g (kinematics.h, dynamics.h), the plane contact and the
// projectors (contact.h, kinematic_projectors.h, dynamic_projectors.h), the status flags
// (status.h) and the controller's tick (hybrid_controller.h). Each function calls the core;
// nothing is computed here.
//
// Bad arguments: a wrong shape, a non-number, or NaN/Inf where the core does not check its
// input itself (the model functions, the contact) is a ValueError. The controller checks its
// own input (a non-finite q, q̇, desired value or wrench gives the safe torque and the flag
// non_finite_input), so Controller.tick passes NaN through to it, as the firmware would.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <array>
#include <string>
#include <utility>

#include "convert.h"
#include "wam/core/dynamic_projectors.h"
#include "wam/core/hybrid_controller.h"
#include "wam/core/status.h"

namespace wam::python {

namespace {

constexpr int Q = wam4::kJoints;
using VecQ = Vec<double, Q>;
using MatQ = Mat<double, Q, Q>;
using Model = Wam4Model<double>;
using Fk = ForwardKinematics<double, Q>;
using Config = HybridConfig<double>;
using Controller = HybridController<double>;
using Prepared = Controller::PreparedContact;

const Model& nominal() {
  static const Model m = make_wam4_model<double>();
  return m;
}

Fk fk_of(const py::handle& q) { return forward_kinematics(nominal(), vec_arg<Q>(q, "q")); }

// The flags of a status word, by name (status.h); [] for kOk.
py::list flag_names(std::uint32_t bits) {
  py::list out;
  for (unsigned b = 0; b < 32; ++b) {
    const std::uint32_t flag = 1u << b;
    if ((bits & flag) == 0u) continue;
    const char* n = status_name(static_cast<Status>(flag));
    out.append(std::string(n) == "multiple" ? "unknown_bit_" + std::to_string(b) : std::string(n));
  }
  return out;
}
py::list flag_names(Status s) { return flag_names(static_cast<std::uint32_t>(s)); }

py::dict known_flags() {
  py::dict d;
  for (unsigned b = 0; b < 32; ++b) {
    const char* n = status_name(static_cast<Status>(1u << b));
    if (std::string(n) != "multiple") d[n] = 1u << b;
  }
  return d;
}

template <std::size_t N>
Vec<double, static_cast<int>(N)> vec_of(const std::array<double, N>& a) {
  Vec<double, static_cast<int>(N)> v;
  for (std::size_t i = 0; i < N; ++i) v(static_cast<int>(i)) = a[i];
  return v;
}

py::dict link_dict(const DhLinkParams& l) {
  py::dict d;
  d["alpha_rad"] = l.alpha_rad;
  d["a_m"] = l.a_m;
  d["d_m"] = l.d_m;
  d["mass_kg"] = l.mass_kg;
  d["com_m"] = vec_of(l.com_m);
  Mat3<double> I;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I(r, c) = l.inertia_kgm2[static_cast<std::size_t>(3 * r + c)];
  d["inertia_kgm2"] = I;
  return d;
}

// wam4_params.h and the model built from it (robot_model.h), as the core has them.
py::dict model_dict() {
  const auto& p = wam4::kParams;
  py::dict d;
  d["joints"] = Q;
  py::list links;
  for (const auto& l : p.links) links.append(link_dict(l));
  d["links"] = links;
  d["tool"] = link_dict(p.tool);
  d["home_rad"] = vec_of(wam4::kHomeRad);
  d["q_min_rad"] = nominal().q_min;
  d["q_max_rad"] = nominal().q_max;
  d["torque_limit_nm"] = nominal().torque_limit;
  d["gravity_m_s2"] = nominal().gravity;
  d["rotor_inertia_kgm2"] = vec_of(p.rotor_inertia_kgm2);  // motor side
  d["reflected_rotor_inertia"] = nominal().rotor_inertia;   // j2mpᵀ diag(I_r) j2mp, added to H
  MatQ j2mp;
  for (int r = 0; r < Q; ++r)
    for (int c = 0; c < Q; ++c) j2mp(r, c) = p.j2mp[static_cast<std::size_t>(r * Q + c)];
  d["j2mp"] = j2mp;
  return d;
}

PinvResult<double, Q> pinv_of(const Mat<double, 6, Q>& J, const PinvConfig<double>& cfg) {
  return damped_pinv<double, Q>(J, cfg);
}

py::dict pinv_dict(const PinvResult<double, Q>& r) {
  py::dict d;
  d["pinv"] = r.pinv;
  d["min_eig_bound"] = r.min_eig_bound;
  d["damping_sq"] = r.damping_sq;
  d["damped"] = r.damped;
  d["singular"] = r.singular;
  return d;
}

// Everything the contact makes of the arm at q: the joint-space contact (Eqs. 7–8), the
// kinematic projectors (Eqs. 44–48) and the dynamical ones (Eqs. 10–13).
py::dict joint_projectors(const py::handle& q_obj, const Prepared& c, const PinvConfig<double>& cfg) {
  const VecQ q = vec_arg<Q>(q_obj, "q");
  const ControlTerms<double, Q> m = update_control_terms(nominal(), q, VecQ(VecQ::Zero()), nominal().gravity);
  const PinvResult<double, Q> pinv = pinv_of(m.J, cfg);
  const auto& f = c.plane.frames;
  const JointContact<double, Q, 1> jc = joint_contact<double, Q, 1>(m.J, f.N);
  const Eigen::LDLT<MatQ> H_ldlt(m.H);
  const DynamicProjectors<double, Q> dp = dynamic_projectors<double, Q>(H_ldlt, jc.Nj);
  py::dict d = pinv_dict(pinv);
  d["J"] = m.J;
  d["H"] = m.H;
  d["Nj"] = Eigen::MatrixXd(jc.Nj);
  d["contact_rank"] = jc.rank;
  d["omega_mj"] = omega_mj<double, Q>(m.J, pinv.pinv, c.omega_mo);                     // Eq. 44
  d["omega_mj_c"] = omega_mj_complement<double, Q>(m.J, pinv.pinv, c.omega_mo);         // Eq. 45
  d["omega_fj"] = omega_fj<double, Q>(m.J, pinv.pinv, c.omega_fo);                      // Eq. 46
  d["omega_fj_c"] = omega_fj_complement<double, Q>(m.J, pinv.pinv, c.omega_fo);         // Eq. 47
  d["omega_mj_fisher"] = omega_mj_fisher<double, Q>(m.J, c.omega_mo);                   // Eq. 48
  d["decomposition_defect"] = kinematic_decomposition_defect<double, Q, 1>(m.J, pinv.pinv, f.N, f.Tp);
  d["Phi_fj"] = dp.Phi_fj;      // Eq. 10
  d["Phi_fj_c"] = dp.Phi_fj_c;  // Eq. 11
  d["Phi_mj_c"] = dp.Phi_mj_c;  // Eq. 12
  d["Phi_mj"] = dp.Phi_mj;      // Eq. 13
  return d;
}

Prepared plane_contact(const py::handle& normal, const py::handle& point) {
  const Prepared c = Controller::prepare_plane_contact(vec_arg<3>(normal, "normal"), vec_arg<3>(point, "point"));
  if (c.status != Status::kOk)
    throw py::value_error(std::string("plane contact: ") + status_name(c.status) + " (the normal must be finite and not zero)");
  return c;
}

// A Vec4 member of HybridConfig as a property: reading gives a writable view into the config
// (cfg.kp[1] = 300 edits it), assigning takes any 4 numbers (NaN is the core's to refuse:
// Controller.configure reports bad_config).
template <typename Class>
void vec4_property(Class& cls, const char* name, VecQ Config::*member, const char* doc) {
  cls.def_property(
      name, [member](Config& c) -> VecQ& { return c.*member; },
      [member, name](Config& c, const py::handle& v) { c.*member = vec_arg<Q>(v, name, Finite::kAllowed); },
      py::return_value_policy::reference_internal, doc);
}

// One of Eqs. 44–47 from J, J† and Ωmo or Ωfo (kinematic_projectors.h), its arguments checked.
using ProjectorFn = MatQ (*)(const Mat<double, 6, Q>&, const Mat<double, Q, 6>&, const Mat6<double>&);
void def_projector(py::module_& m, const char* name, ProjectorFn fn, const char* omega, const char* doc) {
  m.def(
      name,
      [fn, omega](const py::handle& J, const py::handle& Jp, const py::handle& O) {
        return fn(mat_arg<6, Q>(J, "J"), mat_arg<Q, 6>(Jp, "J_pinv"), mat_arg<6, 6>(O, omega));
      },
      py::arg("J"), py::arg("J_pinv"), py::arg(omega), doc);
}

// An enum member of HybridConfig as a property by the names of its two values.
template <typename Class, typename E>
void choice_property(Class& cls, const char* name, E Config::*member, std::pair<E, const char*> a,
                     std::pair<E, const char*> b, const char* doc) {
  const std::array<std::pair<E, const char*>, 2> names{a, b};
  cls.def_property(
      name,
      [member, names](const Config& c) { return std::string(c.*member == names[0].first ? names[0].second : names[1].second); },
      [member, names, name, doc](Config& c, const std::string& s) {
        for (const auto& [value, n] : names)
          if (s == n) {
            c.*member = value;
            return;
          }
        throw py::value_error(std::string(name) + ": expected " + doc + ", got '" + s + "'");
      },
      doc);
}

TickInput<double> tick_input(const py::handle& q, const py::handle& dq, const py::handle& qd, const py::handle& dqd,
                             const py::handle& ddqd, const py::handle& fm, const py::handle& fd) {
  TickInput<double> in;
  in.q = vec_arg<Q>(q, "q", Finite::kAllowed);
  in.dq = vec_arg<Q>(dq, "dq", Finite::kAllowed);
  in.qd = vec_arg<Q>(qd, "qd", Finite::kAllowed);
  in.dqd = vec_arg<Q>(dqd, "dqd", Finite::kAllowed);
  in.ddqd = vec_arg<Q>(ddqd, "ddqd", Finite::kAllowed);
  in.wrench_measured = fm.is_none() ? Vec6<double>::Zero() : vec_arg<6>(fm, "wrench_measured", Finite::kAllowed);
  in.wrench_desired = fd.is_none() ? Vec6<double>::Zero() : vec_arg<6>(fd, "wrench_desired", Finite::kAllowed);
  return in;
}

}  // namespace

void bind_core(py::module_& m) {
  m.attr("JOINTS") = Q;

  // ---- kinematics.h, dynamics.h ------------------------------------------------------------
  py::class_<Pose<double>>(m, "Pose", "A rigid transform: rotation R (3×3) and translation p (3,), base frame.")
      .def_property_readonly("R", [](const Pose<double>& p) -> Mat3<double> { return p.R; })
      .def_property_readonly("p", [](const Pose<double>& p) -> Vec3<double> { return p.p; })
      .def_property_readonly(
          "matrix",
          [](const Pose<double>& p) {
            Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
            T.topLeftCorner<3, 3>() = p.R;
            T.topRightCorner<3, 1>() = p.p;
            return T;
          },
          "the 4×4 homogeneous matrix")
      .def("__repr__", [](const Pose<double>& p) {
        return "Pose(p=" + std::string(py::repr(py::cast(Vec3<double>(p.p)))) + ")";
      });

  py::class_<Fk>(m, "ForwardKinematics",
                 "FK of every frame: frames[0] the base, frames[i] the DH frame at the end of link i, tool the tool point.")
      .def_property_readonly("frames",
                             [](const Fk& f) { return std::vector<Pose<double>>(f.frame.begin(), f.frame.end()); })
      .def_property_readonly("tool", [](const Fk& f) { return f.tool; })
      .def_property_readonly("R", [](const Fk& f) -> Mat3<double> { return f.tool.R; }, "the tool's rotation")
      .def_property_readonly("p", [](const Fk& f) -> Vec3<double> { return f.tool.p; }, "the tool point, m")
      .def("__repr__", [](const Fk& f) {
        return "ForwardKinematics(tool p=" + std::string(py::repr(py::cast(Vec3<double>(f.tool.p)))) + ")";
      });

  m.def("fk", &fk_of, py::arg("q"), "Forward kinematics at q (rad): the tool pose and every frame (kinematics.h).");
  m.def(
      "jacobian", [](const py::handle& q) { return jacobian(fk_of(q)); }, py::arg("q"),
      "J (6×4) at the tool point: rows [v_p; ω], base axes; v̂ = J q̇ (Eq. 3).");
  m.def(
      "jdot_qdot",
      [](const py::handle& q, const py::handle& dq) { return jdot_qdot(fk_of(q), vec_arg<Q>(dq, "dq")); },
      py::arg("q"), py::arg("dq"), "J̇(q, q̇) q̇ (6,): the tool point's acceleration at q̈ = 0, [p̈; ω̇].");
  m.def(
      "mass_matrix",
      [](const py::handle& q) {
        const Fk f = fk_of(q);
        return mass_matrix(nominal(), f, link_inertias_world(nominal(), f));
      },
      py::arg("q"), "H(q) (4×4), reflected rotor inertia included (composite rigid bodies).");
  m.def(
      "bias_forces",
      [](const py::handle& q, const py::handle& dq) {
        const Fk f = fk_of(q);
        return bias_forces(nominal(), f, link_inertias_world(nominal(), f), vec_arg<Q>(dq, "dq"), nominal().gravity);
      },
      py::arg("q"), py::arg("dq"), "C(q, q̇) (4,): Coriolis/centrifugal + gravity, the paper's C (Eq. 18).");
  m.def(
      "gravity_torque",
      [](const py::handle& q) {
        const Fk f = fk_of(q);
        return gravity_torque(nominal(), f, link_inertias_world(nominal(), f), nominal().gravity);
      },
      py::arg("q"), "g(q) (4,): the gravity torque alone.");
  m.def(
      "inverse_dynamics",
      [](const py::handle& q, const py::handle& dq, const py::handle& ddq) {
        const Fk f = fk_of(q);
        return inverse_dynamics(nominal(), f, link_inertias_world(nominal(), f), vec_arg<Q>(dq, "dq"),
                                vec_arg<Q>(ddq, "ddq"), nominal().gravity);
      },
      py::arg("q"), py::arg("dq"), py::arg("ddq"), "τ = H(q) q̈ + C(q, q̇) by recursive Newton–Euler (Eq. 18, no contact).");
  m.def("model", &model_dict, "The WAM-4's numbers (wam4_params.h) and its model's limits, gravity, rotor inertia.");

  // ---- status.h --------------------------------------------------------------------------
  m.def("status_names", [](std::uint32_t s) { return flag_names(s); }, py::arg("status"),
        "The flags of a status word by name (status.h); [] when it is 0 (ok).");
  m.def("is_fault", [](std::uint32_t s) { return is_fault(static_cast<Status>(s)); }, py::arg("status"),
        "True if a fault flag is set: the tick then commanded the safe torque.");
  m.attr("STATUS") = known_flags();

  // ---- contact.h, pseudo_inverse.h, kinematic_projectors.h, dynamic_projectors.h -------------
  py::class_<PinvConfig<double>>(m, "PinvConfig", "The damping of J† (pseudo_inverse.h): ε², λ²_max, the singular bound.")
      .def(py::init<>())
      .def_readwrite("threshold_sq", &PinvConfig<double>::threshold_sq)
      .def_readwrite("max_damping_sq", &PinvConfig<double>::max_damping_sq)
      .def_readwrite("singular_sq", &PinvConfig<double>::singular_sq);

  py::class_<Prepared>(m, "PlaneContact",
                       "A frictionless point contact of the tool point with a fixed plane (contact.h): "
                       "N = [−n; 0], T, T' (Tp), N' (Np) of Eqs. 38–39, Ωmo and Ωfo of Eq. 40.")
      .def(py::init(&plane_contact), py::arg("normal"), py::arg("point"))
      .def_property_readonly("normal", [](const Prepared& c) -> Vec3<double> { return c.plane.normal; })
      .def_property_readonly("point", [](const Prepared& c) -> Vec3<double> { return c.plane.point; })
      // N and T' as 6×1 matrices (numpy (6, 1)), as Nj is (4, m'): a fixed 6×1 would come out as (6,).
      .def_property_readonly("N", [](const Prepared& c) { return Eigen::MatrixXd(c.plane.frames.N); })
      .def_property_readonly("T", [](const Prepared& c) -> Mat<double, 6, 5> { return c.plane.frames.T; })
      .def_property_readonly("Tp", [](const Prepared& c) { return Eigen::MatrixXd(c.plane.frames.Tp); })
      .def_property_readonly("Np", [](const Prepared& c) -> Mat<double, 6, 5> { return c.plane.frames.Np; })
      .def_property_readonly("omega_mo", [](const Prepared& c) -> Mat6<double> { return c.omega_mo; })
      .def_property_readonly("omega_fo", [](const Prepared& c) -> Mat6<double> { return c.omega_fo; })
      .def(
          "signed_distance", [](const Prepared& c, const py::handle& x) { return c.plane.signed_distance(vec_arg<3>(x, "x")); },
          py::arg("x"), "distance of x from the plane, positive on the normal's side");

  m.def(
      "pinv",
      [](const py::handle& J, const PinvConfig<double>& cfg) { return pinv_dict(pinv_of(mat_arg<6, Q>(J, "J"), cfg)); },
      py::arg("J"), py::arg("config") = PinvConfig<double>{},
      "J† = (JᵀJ + λ²I)⁻¹Jᵀ, damped near singularities (pseudo_inverse.h): dict pinv, min_eig_bound, damping_sq, "
      "damped, singular.");
  def_projector(m, "omega_mj", &omega_mj<double, Q>, "omega_mo", "Eq. 44: Ωmj = J† Ωmo J + (I − J† J).");
  def_projector(m, "omega_mj_complement", &omega_mj_complement<double, Q>, "omega_mo", "Eq. 45: Ω'mj = J† (I − Ωmo) J.");
  def_projector(m, "omega_fj", &omega_fj<double, Q>, "omega_fo", "Eq. 46: Ωfj = Jᵀ Ωfo (Jᵀ)† + (I − Jᵀ (Jᵀ)†).");
  def_projector(m, "omega_fj_complement", &omega_fj_complement<double, Q>, "omega_fo", "Eq. 47: Ω'fj = Jᵀ (I − Ωfo) (Jᵀ)†.");
  m.def(
      "omega_mj_fisher",
      [](const py::handle& J, const py::handle& O) {
        return omega_mj_fisher<double, Q>(mat_arg<6, Q>(J, "J"), mat_arg<6, 6>(O, "omega_mo"));
      },
      py::arg("J"), py::arg("omega_mo"), "Eq. 48 (Fisher & Mujtaba): (Ωmo J)† (Ωmo J).");
  m.def("joint_projectors", &joint_projectors, py::arg("q"), py::arg("contact"), py::arg("pinv_config") = PinvConfig<double>{},
        "At q with a plane contact: J, H, J† (pinv, damping), Nj and its rank (Eqs. 7–8), omega_mj, omega_mj_c, "
        "omega_fj, omega_fj_c (Eqs. 44–47), omega_mj_fisher (Eq. 48), decomposition_defect, Phi_fj, Phi_fj_c, "
        "Phi_mj_c, Phi_mj (Eqs. 10–13).");

  // ---- hybrid_controller.h ---------------------------------------------------------------
  py::class_<Config> config(m, "HybridConfig",
                         "The controller's configuration (hybrid_controller.h); HybridConfig() is wam4_default(). The "
                         "vector gains are writable views: cfg.kp[1] = 300 edits the config.");
  config.def(py::init(&Config::wam4_default)).def_static("wam4_default", &Config::wam4_default);
  vec4_property(config, "kp", &Config::kp, "diagonal of Kp, 1/s² (> 0)");
  vec4_property(config, "kv", &Config::kv, "diagonal of Kv, 1/s (> 0)");
  vec4_property(config, "ki", &Config::ki, "diagonal of Ki, 1/s (≥ 0; 0 disables the force integral)");
  vec4_property(config, "torque_limit_nm", &Config::torque_limit_nm, "per-joint saturation, N·m (> 0)");
  vec4_property(config, "integral_limit_nm", &Config::integral_limit_nm, "bound on |(Ki ∫ Jᵀ e_f dt)_i|, N·m (≥ 0)");
  vec4_property(config, "safe_damping_nms", &Config::safe_damping_nms, "D of the safe torque, N·m·s/rad (≥ 0)");
  config.def_readwrite("period_s", &Config::period_s, "control period, s (> 0)")
      .def_readwrite("pinv", &Config::pinv, "the damping of J† (PinvConfig)");
  choice_property(config, "law", &Config::law, {ControlLaw::kHybrid, "hybrid"}, {ControlLaw::kOpenLoop, "open-loop"},
                  "'hybrid' (Eq. 37) or 'open-loop' (Eq. 32)");
  choice_property(config, "projector", &Config::projector,
                  {MotionProjector::kShenHueper, "shen-hueper"}, {MotionProjector::kFisher, "fisher"},
                  "'shen-hueper' (Eq. 44) or 'fisher' (Eq. 48)");

  py::class_<TickOutput<double>>(m, "TickResult", "One tick's output (TickOutput).")
      .def_property_readonly("tau", [](const TickOutput<double>& o) -> VecQ { return o.tau; }, "joint torque, N·m")
      .def_property_readonly("status", [](const TickOutput<double>& o) { return static_cast<std::uint32_t>(o.status); })
      .def_property_readonly("status_names", [](const TickOutput<double>& o) { return flag_names(o.status); })
      .def_property_readonly("fault", [](const TickOutput<double>& o) { return is_fault(o.status); },
                             "a fault flag is set: tau is the safe torque")
      .def_readonly("jacobian_min_eig", &TickOutput<double>::jacobian_min_eig)
      .def_readonly("damping_sq", &TickOutput<double>::damping_sq)
      .def_readonly("decomposition_defect", &TickOutput<double>::decomposition_defect)
      .def_readonly("contact_rank", &TickOutput<double>::contact_rank)
      .def("__repr__", [](const TickOutput<double>& o) {
        return "TickResult(tau=" + std::string(py::repr(py::cast(VecQ(o.tau)))) +
               ", status=" + std::string(py::repr(flag_names(o.status))) + ")";
      });

  py::class_<Controller>(m, "Controller",
                         "HybridController<double> on the nominal WAM-4 model: Eq. 37 (or Eq. 32), one call of tick() "
                         "per control period.")
      .def(py::init([](const Config& c) {
             auto ctl = std::make_unique<Controller>(nominal());
             ctl->configure(c);
             return ctl;
           }),
           py::arg("config") = Config::wam4_default())
      .def(
          "configure", [](Controller& c, const Config& cfg) { return flag_names(c.configure(cfg)); }, py::arg("config"),
          "Stores the configuration; returns its status flags ([] or ['bad_config']). With a bad one every tick faults.")
      .def_property_readonly("config", [](const Controller& c) { return c.config(); },
                             "a copy of the configuration (change it, then configure())")
      .def(
          "set_plane_contact",
          [](Controller& c, const py::handle& n, const py::handle& p) {
            return flag_names(c.set_plane_contact(vec_arg<3>(n, "normal", Finite::kAllowed), vec_arg<3>(p, "point", Finite::kAllowed)));
          },
          py::arg("normal"), py::arg("point"),
          "Sets the plane contact and resets the force integral; returns its status flags ([] when valid).")
      .def("clear_contact", &Controller::clear_contact, "Free motion: Ωmj = I and no force terms.")
      .def("reset_integral", &Controller::reset_integral)
      .def_property_readonly("has_contact", &Controller::has_contact)
      .def_property_readonly("force_integral", [](const Controller& c) -> VecQ { return c.force_integral(); },
                             "∫ Jᵀ (f̂cd − f̂c) dt")
      .def(
          "tick",
          [](Controller& c, const py::handle& q, const py::handle& dq, const py::handle& qd, const py::handle& dqd,
             const py::handle& ddqd, const py::handle& fm, const py::handle& fd) {
            return c.tick(tick_input(q, dq, qd, dqd, ddqd, fm, fd));
          },
          py::arg("q"), py::arg("dq"), py::arg("qd"), py::arg("dqd"), py::arg("ddqd"), py::arg("wrench_measured") = py::none(),
          py::arg("wrench_desired") = py::none(),
          "One control tick. Wrenches: [force; moment about the tool point] the tool exerts, base axes (zeros if "
          "None). NaN or Inf in any input is the core's to handle: the safe torque and non_finite_input.")
      .def(
          "safe_torque",
          [](const Controller& c, const py::handle& q, const py::handle& dq) {
            return c.safe_torque(vec_arg<Q>(q, "q", Finite::kAllowed), vec_arg<Q>(dq, "dq", Finite::kAllowed));
          },
          py::arg("q"), py::arg("dq"), "sat(g(q) − D q̇), what a faulted tick commands.");
}

}  // namespace wam::python
