#include "wam/sim/cli.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace wam::sim {


bool apply_scenario(const std::string& name, SimConfig& c) {
  if (name == "paper") {
    // Section IV: infinitely stiff plane, white noise on the joint drive torques.
  } else if (name == "disturbed") {
    // Joint-level disturbances beyond the paper's noise: motor cogging ripple, joint friction.
    c.plant.disturbance.ripple_nm = 1.0;
    c.plant.disturbance.coulomb_nm = Vec4d(1.5, 1.5, 1.0, 0.5);
    c.plant.disturbance.viscous_nms = Vec4d(1.0, 1.0, 0.5, 0.2);
  } else if (name == "payload") {
    // The same disturbances with a 3 kg payload at the tool, known to the controller's model:
    // an ill-conditioned inertia matrix.
    apply_scenario("disturbed", c);
    c.plant.model_error.payload_kg = 3.0;
    c.controller_model.payload_kg = 3.0;
  } else if (name == "direct-drive") {
    // The same disturbances on the WAM without its transmissions' reflected rotor inertia (in
    // the plant and the model): the rotors dominate the WAM's H and keep it well conditioned;
    // without them cond(H) along the task rises from about 12 to about 27.
    apply_scenario("disturbed", c);
    c.plant.model_error.rotor_scale = 0.0;
    c.controller_model.rotor_scale = 0.0;
  } else {
    return false;
  }
  c.scenario = name;
  return true;
}

std::string usage() {
  return R"(Usage: wam-sim [OPTIONS]

Simulates the 4-DOF Barrett WAM doing the contact task of Shen & Hueper (2005): the tool tip
slides along an S-shaped path on a horizontal plane while the arm swings about the base-to-tip
axis and pushes on the plane with a fluctuating force. Writes log.csv and summary.json into the
output directory (and, with --compare, one subdirectory per controller and compare.md).

Run:
  --controller NAME     hybrid (the paper's Eq. 37, default), fisher (Eq. 48 projector),
                        raibert-craig, opspace (operational-space baselines), open-loop (Eq. 32)
  --compare             run every controller on the same plant with the same seed
  --scenario NAME       paper (default): rigid plane, white-noise drive torque;
                        disturbed: plus motor ripple and joint friction;
                        payload: disturbed plus a 3 kg payload at the tool, known to the
                        controller;
                        direct-drive: disturbed without the reflected rotor inertia, in the
                        plant and the model (the worst-conditioned inertia matrix here)
  --task NAME           paper (1 s, default) or long (5 s)
  --duration S          task duration, seconds (overrides the task's)
  --control-rate HZ     controller rate (default 1000)
  --plant-rate HZ       plant integration rate, an integer multiple >= 10x the control rate
                        (default 10000)
  --float               run the control core in float, as on the Cortex-M4F
  --fixed               run the control core in fixed point (Q9.22), as on the Cortex-M3/M0+
  --gain-scale X        multiply the chosen controller's feedback gains (default 1)
  --seed N              seed of every random source (default 1)
  --seeds A-B           run every seed from A to B (at most 100000) in parallel, for the
                        controller or, with --compare, for every controller, and write
                        seeds.md and seeds.json: per controller and metric the mean, standard
                        deviation and 95 % confidence interval; against the hybrid law, on how
                        many seeds it did better and the mean paired difference with its
                        interval (no log.csv)
  --jobs N              threads for --seeds (default: one per core; --fixed runs on one)

Contact:
  --contact MODEL       rigid (Eq. 19, default) or compliant (spring-damper)
  --baumgarte W         rigid: constraint stabilisation, rad/s (default 100)
  --stiffness K         compliant: normal stiffness, N/m (default 1e5)
  --damping C           compliant: normal damping, N s/m (default 300)
  --friction MU         compliant: Coulomb friction coefficient in the plane (default 0)

Disturbances (per joint: one value for all, or four comma-separated):
  --noise NM            white-noise drive torque sigma, N m (default 0.3,0.3,0.2,0.2)
  --ripple NM           motor cogging ripple amplitude, N m at the joint (default 0)
  --ripple-periods N    ripple periods per motor revolution (default 12)
  --coulomb NM          joint Coulomb friction, N m (default 0)
  --viscous NMS         joint viscous friction, N m s/rad (default 0)

Model error (the plant differs from the controller's model):
  --mass-scale X        plant link masses and inertias times X (default 1)
  --rotor-scale X       plant rotor inertias times X (default 1)
  --model-rotor-scale X the same in the controller's model (default 1)
  --payload KG          payload at the tool in the plant (default 0, or the scenario's)
  --model-payload KG    payload in the controller's model (default 0, or the scenario's)
  --elbow-mass KG       a mass at the elbow in the plant (default 0, or the scenario's)
  --model-elbow-mass KG the same in the controller's model

Sensors:
  --ft-noise N          F/T force noise sigma, N (default 0.1)
  --no-quantise         ideal encoders and F/T sensor (no CTS or 1/256 N quantisation)
  --sensor-delay N      0 (default) or 1 control tick
  --velocity-cutoff W   cutoff of the velocity estimate's low-pass filter, rad/s (default 180,
                        libbarrett's)

Serving the simulated WAM on CAN (host-in-the-loop; the controller is then the bus master,
e.g. wam-ctrl, and --controller/--compare do not apply):
  --can IFACE           serve the four motor pucks, the F/T sensor and the safety module on the
                        SocketCAN interface IFACE (vcan0, can0); log.csv gets one row per packed-
                        torque frame (the first master's task is scored). Like a real WAM it
                        stays on the bus when a master puts the arm idle: the run ends when the
                        bus has been silent for --wait seconds after a master, after --masters N
                        masters, or on SIGINT/SIGTERM
  --slcan SPEC          the same on an SLCAN line: a USB-serial CAN adapter (/dev/ttyACM0), a pty,
                        unix:PATH (connect) or listen:PATH (wait up to --wait for the master, e.g.
                        wam-ctrl --slcan unix:PATH, or the processor-in-the-loop firmware's QEMU)
  --membus              serve it on the in-memory bus to the firmware application (the very
                        ContactApp of the board and wam-ctrl, core in float with --float) run in
                        this process, in lockstep: the run the processor-in-the-loop image must
                        match (scripts/pil); also writes ctrl.csv (the application's ticks)
  --sequence KIND       --membus: full (default: approach, contact, the path, lift-off, back) or
                        path (the paper's experiment alone)
  --time MODE           lockstep (default: the plant advances one control period per torque
                        frame) or realtime (the plant follows the wall clock)
  --wait S              give up when no bus master has spoken within S seconds (default 10); end
                        the run when the bus has been silent that long after one
  --masters N           end the run once N masters have driven the arm and put it idle (their
                        shutdown, Shift-Idle, E-stop or a safety fault); 0 (default): never
  --pendant SCRIPT      the operator at the pendant: auto (default: Shift-Activate whenever a
                        master is waiting for it: the safety module IDLE, pucks 1-4 awake, and the
                        master polls the safety module's MODE), manual (only --pendant-fifo), or
                        comma-separated presses activate|idle|estop|release, each at once when
                        it can act or at @T seconds of simulated time, optionally after "auto,"
                        (e.g. auto,estop@3.5 or activate,idle@2,activate)
  --pendant-fifo PATH   a FIFO (created if missing) whose lines activate, idle, estop, release
                        press the buttons while the WAM runs
  --unzeroed            the arm was not zeroed since power-up: the safety module's ZERO reads 0
                        and each puck's P reads its MECH (the count within one motor revolution)
                        until a master zeroes it (SET P, SET ZERO = 1)
  --candump FILE        write every frame the virtual WAM hears and sends (candump -l format)
  --silent-after S      a broken link: after S seconds of the virtual WAM's time it answers
                        nothing more (it still hears, logs and obeys), as when the line from
                        the arm to the master breaks
)" + fault_spec_help() + R"(
Output:
  --out DIR             output directory (default out/wam-sim; created if missing)
  --no-log              do not write log.csv
  --progress, --no-progress
                        progress bar on stderr (default: only when stderr is a terminal)
  --quiet               print nothing but errors
  -h, --help            this text

Exit status: 0 success, 1 the run failed (the plant diverged, the task is unreachable; with
--can: the torque watchdog tripped), 2 bad usage (unknown option, bad value, unwritable output
directory), 3 the CAN interface cannot be used, 4 no bus master spoke within --wait.
)";
}

bool parse_cli(const std::vector<std::string>& args, CliOptions* o, std::string* error) {
  auto bad = [&](const std::string& msg) {
    if (error) *error = msg;
    return false;
  };
  SimConfig& c = o->sim;
  // The scenario first, so that the other flags override its settings wherever they are.
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--scenario") {
      if (i + 1 >= args.size()) return bad("option '--scenario' needs a value");
      if (!apply_scenario(args[i + 1], c))
        return bad("unknown scenario '" + args[i + 1] + "' (paper, disturbed, payload, direct-drive)");
    }
  }
  double duration = -1.0;
  bool seed_given = false;
  std::string can_only;  // a --can option given without --can
  std::string membus_only, serve_only;  // an option of --membus alone; of any served bus
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      o->help = true;
      return true;
    }
    // Flags without a value.
    if (a == "--compare") { o->compare = true; continue; }
    if (a == "--float") { c.use_float = true; continue; }
    if (a == "--fixed") { c.use_fixed = true; continue; }
    if (a == "--membus") { o->membus = true; continue; }
    if (a == "--no-quantise") { c.sensors.quantise_encoders = false; c.sensors.quantise_ft = false; continue; }
    if (a == "--no-log") { o->write_log = false; continue; }
    if (a == "--progress") { o->progress = 1; continue; }
    if (a == "--no-progress") { o->progress = 0; continue; }
    if (a == "--quiet") { o->quiet = true; continue; }
    if (a == "--unzeroed") {
      serve_only = a;
      o->serve.zeroed = false;
      continue;
    }
    if (!next_value(args, i,
                    {"--controller", "--scenario", "--task", "--duration", "--control-rate", "--plant-rate",
                     "--gain-scale", "--seed", "--contact", "--baumgarte", "--stiffness", "--damping", "--friction",
                     "--noise", "--ripple", "--ripple-periods", "--coulomb", "--viscous", "--mass-scale",
                     "--rotor-scale", "--model-rotor-scale", "--payload", "--model-payload", "--elbow-mass",
                     "--model-elbow-mass", "--ft-noise", "--sensor-delay", "--velocity-cutoff", "--out", "--can", "--slcan",
                     "--time", "--wait", "--sequence", "--candump", "--silent-after", "--fault", "--masters",
                     "--pendant", "--pendant-fifo", "--seeds", "--jobs"},
                    error))
      return false;
    const std::string& v = args[i];
    auto bad_value = [&](const char* what) { return bad("bad value '" + v + "' for " + a + ": " + what); };
    double d = 0.0;
    Vec4d v4;
    if (a == "--scenario") continue;  // applied above
    if (a == "--controller") {
      if (!parse_controller(v, &c.controller)) return bad_value("expected hybrid, fisher, raibert-craig, opspace or open-loop");
    } else if (a == "--task") {
      if (v == "paper") c.task = TaskSpec::paper_default();
      else if (v == "long") c.task = TaskSpec::long_task();
      else return bad_value("expected paper or long");
    } else if (a == "--duration") {
      if (!to_double(v, &d) || d < 0.05 || d > 3600.0) return bad_value("expected seconds within [0.05, 3600]");
      duration = d;
    } else if (a == "--control-rate") {
      if (!to_double(v, &d) || d < 50.0 || d > 20000.0) return bad_value("expected Hz within [50, 20000]");
      c.control_rate_hz = d;
    } else if (a == "--plant-rate") {
      if (!to_double(v, &d) || d <= 0.0 || d > 1e6) return bad_value("expected Hz within (0, 1e6]");
      c.plant_rate_hz = d;
    } else if (a == "--gain-scale") {
      if (!to_double(v, &d) || d <= 0.0 || d > 100.0) return bad_value("expected a factor within (0, 100]");
      c.gain_scale = d;
    } else if (a == "--seed") {
      if (!to_u64(v, &c.seed)) return bad_value("expected a non-negative integer");
      seed_given = true;
    } else if (a == "--seeds") {
      std::string e;
      if (!parse_seed_range(v, &o->seeds, &e)) return bad(e);
      o->seed_study = true;
    } else if (a == "--jobs") {
      int j = 0;
      if (!to_int(v, &j) || j < 1 || j > 1024) return bad_value("expected a number of threads within [1, 1024]");
      o->jobs = j;
    } else if (a == "--contact") {
      if (v == "rigid") c.plant.contact.kind = ContactKind::kRigid;
      else if (v == "compliant") c.plant.contact.kind = ContactKind::kCompliant;
      else return bad_value("expected rigid or compliant");
    } else if (a == "--baumgarte") {
      if (!to_double(v, &d) || d <= 0.0 || d > 1e4) return bad_value("expected rad/s within (0, 1e4]");
      c.plant.contact.baumgarte_omega_rad_s = d;
    } else if (a == "--stiffness") {
      if (!to_double(v, &d) || d <= 0.0 || d > 1e9) return bad_value("expected N/m within (0, 1e9]");
      c.plant.contact.stiffness_n_m = d;
    } else if (a == "--damping") {
      if (!to_double(v, &d) || d < 0.0 || d > 1e7) return bad_value("expected N s/m within [0, 1e7]");
      c.plant.contact.damping_n_s_m = d;
    } else if (a == "--friction") {
      if (!to_double(v, &d) || d < 0.0 || d > 5.0) return bad_value("expected a coefficient within [0, 5]");
      c.plant.contact.friction_mu = d;
    } else if (a == "--noise" || a == "--coulomb" || a == "--viscous") {
      if (!to_vec4(v, &v4) || (v4.array() < 0.0).any() || (v4.array() > 100.0).any())
        return bad_value("expected one or four comma-separated values within [0, 100]");
      if (a == "--noise") c.drive_noise_nm = v4;
      else if (a == "--coulomb") c.plant.disturbance.coulomb_nm = v4;
      else c.plant.disturbance.viscous_nms = v4;
    } else if (a == "--ripple") {
      if (!to_double(v, &d) || d < 0.0 || d > 100.0) return bad_value("expected N m within [0, 100]");
      c.plant.disturbance.ripple_nm = d;
    } else if (a == "--ripple-periods") {
      int n = 0;
      if (!to_int(v, &n) || n < 1 || n > 10000) return bad_value("expected an integer within [1, 10000]");
      c.plant.disturbance.ripple_periods_per_rev = n;
    } else if (a == "--mass-scale") {
      if (!to_double(v, &d) || d <= 0.0 || d > 10.0) return bad_value("expected a factor within (0, 10]");
      c.plant.model_error.mass_scale = d;
    } else if (a == "--rotor-scale" || a == "--model-rotor-scale") {
      if (!to_double(v, &d) || d < 0.0 || d > 10.0) return bad_value("expected a factor within [0, 10]");
      (a == "--rotor-scale" ? c.plant.model_error.rotor_scale : c.controller_model.rotor_scale) = d;
    } else if (a == "--payload" || a == "--model-payload") {
      if (!to_double(v, &d) || d < 0.0 || d > 20.0) return bad_value("expected kg within [0, 20]");
      (a == "--payload" ? c.plant.model_error.payload_kg : c.controller_model.payload_kg) = d;
    } else if (a == "--elbow-mass" || a == "--model-elbow-mass") {
      if (!to_double(v, &d) || d < 0.0 || d > 20.0) return bad_value("expected kg within [0, 20]");
      (a == "--elbow-mass" ? c.plant.model_error.elbow_mass_kg : c.controller_model.elbow_mass_kg) = d;
    } else if (a == "--ft-noise") {
      if (!to_double(v, &d) || d < 0.0 || d > 100.0) return bad_value("expected N within [0, 100]");
      c.sensors.ft_force_noise_n = d;
    } else if (a == "--sensor-delay") {
      int n = 0;
      if (!to_int(v, &n) || n > 1) return bad_value("expected 0 or 1");
      c.sensors.delay_ticks = n;
    } else if (a == "--velocity-cutoff") {
      if (!to_double(v, &d) || d <= 0.0 || d > 1e5) return bad_value("expected rad/s within (0, 1e5]");
      c.velocity_cutoff_rad_s = d;
    } else if (a == "--out") {
      if (v.empty()) return bad_value("expected a directory");
      o->out_dir = v;
    } else if (a == "--can") {
      if (!valid_iface_name(v)) return bad_value("expected an interface name such as vcan0 (at most 15 characters)");
      o->can_iface = v;
    } else if (a == "--slcan") {
      if (v.empty() || v.size() > 200) return bad_value("expected a device, unix:PATH or listen:PATH");
      o->slcan = v;
    } else if (a == "--time") {
      can_only = a;
      if (v == "lockstep") o->can_realtime = false;
      else if (v == "realtime") o->can_realtime = true;
      else return bad_value("expected lockstep or realtime");
    } else if (a == "--wait") {
      can_only = a;
      if (!to_double(v, &d) || d <= 0.0 || d > 86400.0) return bad_value("expected seconds within (0, 86400]");
      o->can_wait_s = d;
    } else if (a == "--sequence") {
      membus_only = a;
      if (v == "full") o->membus_path_only = false;
      else if (v == "path") o->membus_path_only = true;
      else return bad_value("expected full or path");
    } else if (a == "--candump") {
      serve_only = a;
      if (v.empty()) return bad_value("expected a file name");
      o->candump_path = v;
    } else if (a == "--silent-after") {
      serve_only = a;
      if (!to_double(v, &d) || d < 0.0 || d > 86400.0) return bad_value("expected seconds within [0, 86400]");
      o->silent_after_s = d;
    } else if (a == "--fault") {
      serve_only = a;
      if (!parse_fault_spec(v, &o->faults, error)) return false;
    } else if (a == "--masters") {
      can_only = a;
      int n = 0;
      if (!to_int(v, &n) || n > 1000000) return bad_value("expected a count >= 0");
      o->serve.masters = n;
    } else if (a == "--pendant") {
      serve_only = a;
      std::string perr;
      if (!parse_pendant_script(v, &o->serve.pendant, &perr)) return bad_value(perr.c_str());
    } else if (a == "--pendant-fifo") {
      can_only = a;
      if (v.empty() || v.size() > 200) return bad_value("expected a path");
      o->pendant_fifo = v;
    }
  }
  if (duration > 0.0) c.task.duration_s = duration;  // whichever order --task and --duration came in
  const int buses = !o->can_iface.empty() + !o->slcan.empty() + o->membus;
  if (buses > 1) return bad("--can, --slcan and --membus exclude each other (one bus)");
  if (o->can_iface.empty() && o->slcan.empty() && !can_only.empty())
    return bad("option '" + can_only + "' needs --can IFACE (or --slcan SPEC)");
  if (!o->membus && !membus_only.empty()) return bad("option '" + membus_only + "' needs --membus");
  if (buses == 0 && !serve_only.empty()) return bad("option '" + serve_only + "' needs --can, --slcan or --membus");
  if (o->faults.targets_master() && !o->membus)
    return bad("--fault: bus-off=master and error-passive=master need --membus (on a CAN interface the master's "
               "controller is the other process's)");
  o->faults.bus.period_s = 1.0 / c.control_rate_hz;  // delay-ticks: control periods
  if (o->membus && o->compare) return bad("--compare runs the simulator's controllers; it does not go with --membus");
  if (o->seed_study && buses > 0) return bad("--seeds runs the simulator in-process; it does not go with --can, --slcan or --membus");
  if (o->seed_study && seed_given) return bad("--seed and --seeds exclude each other (one seed, or a range)");
  if (o->jobs > 0 && !o->seed_study) return bad("option '--jobs' needs --seeds");
  if (c.use_float && c.use_fixed) return bad("--float and --fixed exclude each other (one scalar for the core)");
  if ((!o->can_iface.empty() || !o->slcan.empty()) && o->compare)
    return bad("--compare runs controllers in-process; it does not go with --can or --slcan");
  const std::string invalid = validate(c);
  if (!invalid.empty()) return bad(invalid);
  return true;
}

}  // namespace wam::sim
