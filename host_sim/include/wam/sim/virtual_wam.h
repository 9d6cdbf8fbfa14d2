// The WAM's CAN nodes in software: four motor pucks (1–4), the force/torque sensor (8) and the
// safety module (10), answering on one CanTransport as spec sheet §4 says, and driving a Plant.
//
// What a host sees (spec §4):
//  - Every node starts in STAT 0 (reset/monitor) and answers only VERS (0), ROLE (1) and
//    STAT (5) there; SET STAT = 2 wakes it (STAT 2, ready), then it answers its full table.
//    (The codec's tables::kMonitor lists VERS, STAT and LOAD; ROLE 1 is answered too, as a
//    monitor-mode puck does, so that enumeration can identify nodes. LOAD is not modelled.)
//  - Addressing: a frame to node n reaches only node n; group 0x404 (all WAM pucks) reaches
//    pucks 1–4; group 0x400 (whole bus) every node but the safety module; group 0x401 carries
//    the packed torques (a non-packed message to it reaches pucks 1–4). Only frames from the
//    host (node 0) are commands; everything else is counted as "not for us".
//  - Property replies go to group 6 (0x400 | n<<5 | 6), positions to group 3, F/T to 10/11/12.
//  - Property ids follow the motor pucks' VERS (≥ 175: the full table; < 61: P 26, T 10 / 9,
//    CTS 30). VERS (0), ROLE (1) and STAT (5) are common to every node and version.
//  - An unknown or unsupported property gets no reply (a real puck ignores it) and is counted.
//    A malformed frame (RTR, error frame, extended id, invalid, wrong length, bad SET
//    encoding) gets no reply and is counted.
//
// Motion (spec §4, last paragraphs):
//  - Packed torques (8 bytes to 0x401): each puck takes its slot by PIDX. In MODE TORQUE the
//    puck units become motor torques (÷ IPNM) and joint torques (j2mpᵀ), held on the plant.
//  - IDLE braking: the arm is braked unless every motor puck is in MODE TORQUE. Braked means
//    the plant is not integrated (q held exactly) and its velocity is zeroed once on entering
//    the brake (Plant::reset(q, 0), which also resets the plant's counters and clock; this
//    class keeps its own simulated time). Torque frames received in IDLE are ignored and
//    counted; an idle puck's held torque is 0.
//  - Torque watchdog: while any puck is in TORQUE, if no torque command (packed frame or SET T)
//    came for `watchdog_timeout_s` of simulated time, every puck drops to 0 torque and MODE
//    IDLE and the fault is latched (faults(); clear_faults() clears the latch only).
//  - A puck that resets (reset_puck(), a fault to inject: a brown-out or the puck's own
//    watchdog) is back in its power-up state: STAT 0 (monitor mode: VERS, ROLE and STAT only,
//    so no position replies), MODE IDLE, no torque held (so the arm brakes), CTS, IPNM and PIDX
//    as configured. Only SET STAT = 2 and a new set-up bring it back, as after power-up.
//
// F/T sensor (node 8): GET FT → force (group 10) and torque (group 11) frames from one sample
// of plant.evaluate(τ).contact.wrench, τ the held joint torque (zero while braked), as the
// sensor measures it (−Rᵀ f̂, tool frame, sensors.h noise/quantisation), minus the tare
// (SET FT = 0 stores the current reading); raw = round(v·256) / round(v·4096), saturated to
// int16. GET FX..TZ → one axis as a property reply in the same raw units. GET A → zeros.
//
// Time:
//  - kLockstep: each packed-torque frame (TORQUE or IDLE) first sets the held torque and then
//    advances the simulation by one control period (`substeps` RK4 steps). advance(dt) lets
//    time pass without a frame.
//  - kRealTime: packed torques only set the held torque; the caller drives time from a
//    wall-clock loop with run_until(t) (simulated time) or tick_wall(now) (wall seconds; the
//    first call anchors the wall clock to the current simulated time), then poll()s. No
//    threads: a SocketCAN server calls tick_wall() each loop iteration.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "wam/can/can_transport.h"
#include "wam/can/puck_protocol.h"
#include "wam/sim/plant.h"
#include "wam/sim/sensors.h"

namespace wam::sim {

enum class TimeMode { kLockstep, kRealTime };

struct VirtualWamConfig {
  std::uint32_t motor_vers = 200;     // VERS of the motor pucks (≥ 175, or < 61 for the old table)
  std::uint32_t safety_vers = 200;    // VERS of the safety module (≥ 61)
  std::uint32_t ft_vers = 1;          // VERS of the F/T sensor (no version bands in the spec)
  can::PuckUnits units;               // CTS and IPNM of pucks 1..4 (spec §3)
  TimeMode time_mode = TimeMode::kLockstep;
  double control_period_s = 0.001;    // lockstep: simulated time per packed-torque frame
  int substeps = 10;                  // RK4 steps per control period
  double watchdog_timeout_s = 0.05;   // simulated time without torque commands in TORQUE
  // F/T noise and quantisation (ft_force_noise_n, ft_moment_noise_nm, quantise_ft). The
  // position replies are integer counts from CTS, so the encoder fields are not used, and the
  // F/T sensor answers with its current sample (delay_ticks is ignored).
  SensorParams sensors;
  // White-noise drive torque (σ per joint, N·m), a new sample every control period of
  // simulated time, added to the held torque while the arm is not braked (the simulator's
  // drive-noise disturbance; seeded by `seed`).
  Vec4d drive_noise_nm = Vec4d::Zero();
  std::uint64_t seed = 1;
  bool safety_module_present = true;
  bool ft_present = true;
};

// Empty if fine, else what is wrong.
std::string validate(const VirtualWamConfig& c);

struct VirtualWamCounters {
  long frames_received = 0;    // every frame taken off the transport
  long frames_not_for_us = 0;  // valid frames not addressed to a present node, or not from the host
  // Malformed input, by kind.
  long rtr_or_error = 0;
  long extended_id = 0;
  long invalid_frame = 0;      // dlc > 8 or id too wide
  long wrong_length = 0;       // a dlc no host message to that node has
  long bad_encoding = 0;       // SET with byte 1 ≠ 0, GET with bit 7 set, packed byte 0 ≠ T|0x80, −8192
  long unknown_property = 0;   // not in the node's table, or in it but not modelled
  long rejected_value = 0;     // e.g. MODE 3, PIDX 9, SET to a read-only property
  long torque_frames = 0;      // packed-torque frames accepted
  long torque_frames_ignored_idle = 0;  // packed-torque frames that found a puck not in TORQUE
  long watchdog_trips = 0;
  long puck_resets = 0;        // reset_puck() calls
  // What this node set sent.
  long sent_frames = 0;
  long sent_bits_worst_case = 0;  // spec §5
  long send_failures = 0;         // the transport refused a frame
  long malformed() const { return rtr_or_error + extended_id + invalid_frame + wrong_length + bad_encoding; }
};

struct VirtualWamFaults {
  bool watchdog_latched = false;
  double watchdog_trip_time_s = 0.0;
};

class VirtualWam {
 public:
  static constexpr int kPucks = 4;

  // The plant and the transport are the caller's and must outlive this object. Throws
  // std::invalid_argument if validate(config) is not empty.
  VirtualWam(Plant& plant, can::CanTransport& port, const VirtualWamConfig& config = {});
  VirtualWam(const VirtualWam&) = delete;
  VirtualWam& operator=(const VirtualWam&) = delete;

  // Handles every frame waiting on the transport (receive with timeout 0) and answers them.
  // In lockstep, each packed-torque frame advances time by one period. Returns the count.
  int poll();
  // Lets dt of simulated time pass with the held torque (or braked); watchdog checked before
  // every substep.
  void advance(double dt_s);
  // Advances the simulation to simulated time t_s (nothing if t_s ≤ time()).
  void run_until(double t_s);
  // Real-time loop step: maps wall time to simulated time (the first call anchors now_s to
  // time()), advances to it, then poll()s. Returns what poll() returned.
  int tick_wall(double now_s);
  // Puck 1..4 resets to its power-up state (see above); other numbers are ignored.
  void reset_puck(int puck);

  // Called for every accepted packed-torque frame, after the held torque is set and before
  // lockstep advances time: the plant is at the state the frame answers (wam-sim --can logs
  // one row here). Not called for frames that found a puck idle.
  void set_torque_observer(std::function<void()> f) { on_torque_ = std::move(f); }
  // Called for every well-formed frame from the host to a node the WAM does not have (such as
  // the firmware's timing and phase reports, timing_report.h), before it is counted as not ours.
  void set_other_frame_observer(std::function<void(const can::CanFrame&)> f) { on_other_ = std::move(f); }

  // ---- state, read-only ----
  double time() const { return t_; }
  const VirtualWamConfig& config() const { return cfg_; }
  const VirtualWamCounters& counters() const { return counters_; }
  const VirtualWamFaults& faults() const { return faults_; }
  void clear_faults() { faults_ = VirtualWamFaults{}; }
  // STAT of node id (1..4, 8, 10); -1 for a node that is not present.
  int stat(int node_id) const;
  can::MotorMode motor_mode(int puck) const;  // puck 1..4
  can::SafetyMode safety_mode() const { return safety_mode_; }
  // The puck units each puck holds (index = puck − 1; 0 when the puck is not in TORQUE) and
  // the joint torque they make (j2mpᵀ · units/IPNM), applied to the plant unless braked.
  const std::array<std::int16_t, 4>& held_units() const { return held_units_; }
  Vec4d held_joint_torque() const;
  // What the plant gets: the held torque plus the drive noise of the current period (zero while braked).
  Vec4d applied_joint_torque() const;
  bool braked() const;
  // The F/T tare ([force; moment], tool frame) that SET FT = 0 stored; subtracted from readings.
  const Vec6d& ft_tare() const { return tare_; }

 private:
  struct Puck {
    int stat = 0;
    can::MotorMode mode = can::MotorMode::kIdle;
    std::int32_t cts = 4096;
    std::int32_t ipnm = 2700;
    std::int32_t pidx = 1;
  };
  struct Message {  // a GET or SET from the host
    bool is_set = false;
    std::uint8_t property_id = 0;
    std::int32_t value = 0;
  };

  void handle(const can::CanFrame& f);
  bool parse_message(const can::CanFrame& f, Message* m);
  void handle_packed_torques(const can::CanFrame& f);
  void motor_message(int puck, const Message& m);
  void ft_message(const Message& m);
  void safety_message(const Message& m);
  // VERS/ROLE/STAT, common to every node; true if handled.
  bool common_message(int node_id, int& stat, std::int32_t vers, std::int32_t role, const Message& m);
  void set_motor_mode(int puck, std::int32_t v);
  void configure_conversion();

  void send(const can::CanFrame& f);
  void reply(int node_id, std::uint8_t property_id, std::int32_t value);
  void send_position(int puck);
  Vec6d ft_sample();  // [force; moment] on the arm, tool frame, noise and quantisation as configured
  // One F/T frame from a tared reading [force; moment] (ignored for kAccel: zeros).
  void send_ft(can::FtQuantity q, const Vec6d& v);

  void step_once(double h);
  bool any_torque() const;
  void check_watchdog();
  std::uint8_t motor_id(can::Property p) const;  // id in the motor pucks' table, or 0xFF

  Plant& plant_;
  can::CanTransport& port_;
  VirtualWamConfig cfg_;
  Sensors sensors_;
  can::PuckConversion<double> conv_;
  std::array<Puck, 4> pucks_{};
  std::array<std::int16_t, 4> held_units_{};
  int ft_stat_ = 0;
  int safety_stat_ = 0;
  can::SafetyMode safety_mode_ = can::SafetyMode::kIdle;
  Vec6d tare_ = Vec6d::Zero();
  double t_ = 0.0;
  double last_torque_t_ = 0.0;
  bool wall_anchored_ = false;
  double wall_offset_ = 0.0;  // simulated time = wall time − wall_offset_
  VirtualWamCounters counters_;
  VirtualWamFaults faults_;
  std::function<void()> on_torque_;
  std::function<void(const can::CanFrame&)> on_other_;
  std::array<NoiseSource, 4> drive_noise_;
  Vec4d noise_sample_ = Vec4d::Zero();
  long noise_period_ = -1;  // the control period noise_sample_ belongs to
};

}  // namespace wam::sim
