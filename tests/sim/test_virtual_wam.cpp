// The virtual WAM's CAN nodes (host_sim/virtual_wam.h) against spec sheet §3–5: enumeration and
// monitor mode, property get/set, positions, packed torques and braking, lockstep and real-time
// time, the torque watchdog, the F/T sensor and its tare, and malformed input. The host's
// frames are built with the codec's encoders; replies are checked with its decoders and, for
// a few, against bytes written out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <set>
#include <vector>

#include "wam/can/puck_protocol.h"
#include "wam/core/dynamics.h"
#include "wam/core/kinematics.h"
#include "wam/sim/memory_bus.h"
#include "wam/sim/plant.h"
#include "wam/sim/puck_properties.h"
#include "wam/sim/virtual_wam.h"
#include "can_frames.h"

namespace wam::sim {
namespace {

using can::CanFrame;
namespace node = can::node;
namespace group = can::group;

const Vec4d kPose(0.3, 1.1, -0.4, 1.6);

// Spec §3, written out again here (not taken from the code under test).
Mat4d spec_j2mp() {
  Mat4d j;
  j << -42, 0, 0, 0,  //
      0, 28.25, -16.8155, 0,  //
      0, -28.25, -16.8155, 0,  //
      0, 0, 0, -18;
  return j;
}
constexpr double kPi = 3.14159265358979323846;

// Property ids, VERS ≥ 175 (spec §4).
constexpr std::uint8_t kVers = 0, kRole = 1, kStat = 5, kMode = 8, kSn = 2, kTemp = 9, kP = 48, kT = 42,
                       kCts = 68, kPidx = 70, kIpnm = 86, kFt = 54, kA = 64;

using wam::test::frame;
CanFrame get(std::uint8_t to, std::uint8_t prop, bool is_group = false) {
  const auto r = can::encode_get(can::make_id(node::kHost, to, is_group), prop);
  EXPECT_TRUE(r.ok());
  return r.value;
}
CanFrame set(std::uint8_t to, std::uint8_t prop, std::int32_t v, bool is_group = false) {
  const auto r = can::encode_set(can::make_id(node::kHost, to, is_group), prop, v);
  EXPECT_TRUE(r.ok());
  return r.value;
}
CanFrame torques(std::array<std::int16_t, 4> u, std::uint8_t t_id = kT) {
  const auto r = can::encode_packed_torques(u, group::kLowerWam, t_id);
  EXPECT_TRUE(r.ok());
  return r.value;
}

PlantParams free_params(Vec3d gravity = Vec3d::Zero()) {
  PlantParams p;
  p.gravity = gravity;
  p.contact.kind = ContactKind::kNone;
  return p;
}
VirtualWamConfig quiet_config() {
  VirtualWamConfig c;
  c.sensors.ft_force_noise_n = 0.0;
  c.sensors.ft_moment_noise_nm = 0.0;
  return c;
}

// A host endpoint and the virtual WAM on another endpoint of one MemoryBus.
struct Rig {
  MemoryBus bus;
  MemoryBus::Endpoint& host;
  MemoryBus::Endpoint& port;
  Plant plant;
  VirtualWam wam;

  explicit Rig(const PlantParams& pp = free_params(), const VirtualWamConfig& c = quiet_config(),
               const Vec4d& q0 = kPose)
      : host(bus.attach("host")), port(bus.attach("wam")), plant(pp), wam((plant.reset(q0, Vec4d::Zero()), plant), port, c) {}

  // Sends one frame, lets the WAM answer, returns every reply.
  std::vector<CanFrame> exchange(const CanFrame& f) {
    EXPECT_EQ(host.send(f), can::CanStatus::kOk);
    wam.poll();
    return drain();
  }
  std::vector<CanFrame> drain() {
    std::vector<CanFrame> out;
    CanFrame r;
    while (host.receive(r, 0) == can::CanStatus::kOk) out.push_back(r);
    return out;
  }
  void wake_all() {
    for (std::uint8_t n : {1, 2, 3, 4, 8, 10}) EXPECT_TRUE(exchange(set(n, kStat, 2)).empty());
  }
  // TORQUE the way a WAM enters it: the operator's Shift-Activate on the pendant (issue 16).
  void torque_mode() {
    wam.press(PendantButton::kShiftActivate);
    for (int p = 1; p <= 4; ++p) EXPECT_EQ(wam.motor_mode(p), can::MotorMode::kTorque) << "puck " << p;
  }
  // The one property reply to a GET, raw-decoded (value), with the expected sender.
  std::int32_t get_value(std::uint8_t to, std::uint8_t prop) {
    const auto replies = exchange(get(to, prop));
    EXPECT_EQ(replies.size(), 1u) << "node " << int(to) << " property " << int(prop);
    if (replies.size() != 1u) return -99999;
    const auto r = can::decode_property_reply_raw(replies[0], to);
    EXPECT_TRUE(r.ok()) << can::protocol_status_name(r.status);
    EXPECT_EQ(r.value.property_id, prop);
    return r.value.value;
  }
};

// ---- enumeration and monitor mode -----------------------------------------------------------

TEST(VirtualWamEnumeration, ExactlyTheWamNodesAnswerInMonitorModeThenWake) {
  Rig rig;
  std::set<int> senders;
  for (std::uint8_t id = 1; id <= 31; ++id) {
    for (const CanFrame& f : rig.exchange(get(id, kStat))) {
      const auto r = can::decode_property_reply_raw(f);
      ASSERT_TRUE(r.ok());
      EXPECT_EQ(r.value.sender, id);
      EXPECT_EQ(r.value.property_id, kStat);
      // STAT 0 (reset/monitor), but the safety module is awake from power-up (issue 16).
      EXPECT_EQ(r.value.value, id == 10 ? 2 : 0);
      EXPECT_EQ(f.id, 0x400u | (unsigned(id) << 5) | 6u);
      senders.insert(r.value.sender);
    }
  }
  EXPECT_EQ(senders, (std::set<int>{1, 2, 3, 4, 8, 10}));

  // Monitor mode: the monitor-mode table, by its own ids (puck_ids.h tables::kMonitor): VERS,
  // ROLE, STAT, and SN, ID, ERROR, ADDR, VALUE, LOCK with puck_properties.h's values; id 8 is
  // LOCK there, not MODE.
  EXPECT_EQ(rig.get_value(1, kVers), 200);
  EXPECT_EQ(rig.get_value(1, kRole), 0);
  const can::PropertyTable mon = can::monitor_property_table();
  for (int n : {1, 8}) {
    const auto role = n == 8 ? can::Role::kForceTorque : can::Role::kMotorPuck;
    const PuckIdentity who{role, n == 8 ? rig.wam.config().ft_vers : rig.wam.config().motor_vers, n};
    for (can::Property p : {can::Property::kSn, can::Property::kId, can::Property::kError, can::Property::kLock}) {
      const std::uint8_t id = can::find_id(mon, p).value;
      EXPECT_EQ(rig.get_value(static_cast<std::uint8_t>(n), id), *static_property_value(who, p))
          << "node " << n << " " << can::property_name(p);
    }
  }
  EXPECT_EQ(can::find_id(mon, can::Property::kLock).value, 8);
  const long unknown0 = rig.wam.counters().unknown_property;
  EXPECT_TRUE(rig.exchange(get(1, kCts)).empty());
  EXPECT_TRUE(rig.exchange(get(8, kFt)).empty());
  EXPECT_EQ(rig.wam.counters().unknown_property, unknown0 + 2);
  EXPECT_EQ(rig.get_value(10, kMode), 1);  // the awake safety module: IDLE

  rig.wake_all();
  for (int n : {1, 2, 3, 4, 8, 10}) EXPECT_EQ(rig.wam.stat(n), 2);
  EXPECT_EQ(rig.get_value(1, kCts), 4096);
  // Puck 1's STAT reply, by hand: id 0x426, 0x85 0x00 then 2 little endian.
  const auto replies = rig.exchange(get(1, kStat));
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0], frame(0x426, {0x85, 0x00, 0x02, 0x00, 0x00, 0x00}));
  // The bytes of the GET itself, by hand (host → node 1: id 0x001, one byte 0x05).
  EXPECT_EQ(get(1, kStat), frame(0x001, {0x05}));
  // SET STAT = 0 puts a node back into monitor mode.
  EXPECT_TRUE(rig.exchange(set(3, kStat, 0)).empty());
  EXPECT_EQ(rig.get_value(3, kStat), 0);
  EXPECT_TRUE(rig.exchange(get(3, kCts)).empty());
}

TEST(VirtualWamEnumeration, AbsentSafetyModuleAndSensorDoNotAnswer) {
  VirtualWamConfig c = quiet_config();
  c.safety_module_present = false;
  c.ft_present = false;
  Rig rig(free_params(), c);
  std::set<int> senders;
  for (std::uint8_t id = 1; id <= 31; ++id)
    for (const CanFrame& f : rig.exchange(get(id, kStat))) senders.insert(can::decode_id(f.id).sender);
  EXPECT_EQ(senders, (std::set<int>{1, 2, 3, 4}));
  EXPECT_EQ(rig.wam.stat(8), -1);
  EXPECT_EQ(rig.wam.stat(10), -1);
}

TEST(VirtualWamEnumeration, WholeBusGroupReachesEveryNodeButTheSafetyModule) {
  Rig rig;
  std::set<int> senders;
  for (const CanFrame& f : rig.exchange(get(group::kBus, kStat, true))) senders.insert(can::decode_id(f.id).sender);
  EXPECT_EQ(senders, (std::set<int>{1, 2, 3, 4, 8}));
}

// ---- properties -----------------------------------------------------------------------------

TEST(VirtualWamProperties, GetAndSetRoundTrips) {
  Rig rig;
  rig.wake_all();
  const std::array<int, 4> ipnm{2700, 2562, 2562, 2700};
  for (std::uint8_t p = 1; p <= 4; ++p) {
    // Decoded by name with the codec's motor-puck table too.
    const auto replies = rig.exchange(get(p, kIpnm));
    ASSERT_EQ(replies.size(), 1u);
    const auto r = can::decode_property_reply(replies[0], can::Role::kMotorPuck, 200, p);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value.property, can::Property::kIpnm);
    EXPECT_EQ(r.value.value, ipnm[p - 1u]);
    EXPECT_EQ(rig.get_value(p, kVers), 200);
    EXPECT_EQ(rig.get_value(p, kRole), 0);
    EXPECT_EQ(rig.get_value(p, kCts), 4096);
    EXPECT_EQ(rig.get_value(p, kPidx), p);
    EXPECT_EQ(rig.get_value(p, kMode), 0);
    rig.get_value(p, kSn);  // any serial number, but an answer
  }
  // Puck 2's IPNM reply by hand: 0x446, 86|0x80 = 0xD6, 0, 2562 = 0x0A02 little endian.
  EXPECT_EQ(rig.exchange(get(2, kIpnm)).at(0), frame(0x446, {0xD6, 0x00, 0x02, 0x0A, 0x00, 0x00}));

  EXPECT_EQ(can::decode_role(rig.get_value(8, kRole)).value, can::Role::kForceTorque);
  EXPECT_EQ(can::decode_role(rig.get_value(10, kRole)).value, can::Role::kSafetyModule);
  EXPECT_EQ(rig.get_value(10, kVers), 200);
  EXPECT_EQ(rig.get_value(8, kVers), 1);

  // MODE: a host's TORQUE is refused while the safety module is not ACTIVE (issue 16); the
  // pendant's Shift-Activate puts the pucks in TORQUE; other modes are refused and counted.
  long rejected0 = rig.wam.counters().rejected_value;
  EXPECT_TRUE(rig.exchange(set(3, kMode, 2)).empty());
  EXPECT_EQ(rig.get_value(3, kMode), 0);
  EXPECT_EQ(rig.wam.counters().torque_refused, 1);
  EXPECT_EQ(rig.wam.counters().rejected_value, rejected0 + 1);
  rig.torque_mode();
  EXPECT_EQ(rig.get_value(3, kMode), 2);
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kActive);
  rejected0 = rig.wam.counters().rejected_value;
  EXPECT_TRUE(rig.exchange(set(3, kMode, 3)).empty());
  EXPECT_EQ(rig.get_value(3, kMode), 2);
  EXPECT_TRUE(rig.exchange(set(3, kMode, 0)).empty());
  EXPECT_EQ(rig.get_value(3, kMode), 0);
  // IPNM, CTS, PIDX are settable (as on a real puck); VERS/ROLE are not; PIDX must be 1..4.
  EXPECT_TRUE(rig.exchange(set(2, kIpnm, 3000)).empty());
  EXPECT_EQ(rig.get_value(2, kIpnm), 3000);
  EXPECT_TRUE(rig.exchange(set(4, kCts, 8192)).empty());
  EXPECT_EQ(rig.get_value(4, kCts), 8192);
  EXPECT_TRUE(rig.exchange(set(1, kPidx, 9)).empty());
  EXPECT_EQ(rig.get_value(1, kPidx), 1);
  EXPECT_TRUE(rig.exchange(set(1, kVers, 5)).empty());
  EXPECT_EQ(rig.get_value(1, kVers), 200);
  EXPECT_EQ(rig.wam.counters().rejected_value, rejected0 + 3);

  // Safety module MODE (0 E-STOP, 1 IDLE, 2 ACTIVE): a host may take it down, never up.
  EXPECT_EQ(rig.get_value(10, kMode), 2);
  EXPECT_TRUE(rig.exchange(set(10, kMode, 7)).empty());
  EXPECT_EQ(rig.get_value(10, kMode), 2);
  EXPECT_TRUE(rig.exchange(set(10, kMode, 1)).empty());  // ACTIVE → IDLE: the pucks IDLE
  EXPECT_EQ(rig.get_value(10, kMode), 1);
  EXPECT_EQ(rig.wam.motor_mode(3), can::MotorMode::kIdle);
  const long rejected1 = rig.wam.counters().rejected_value;
  EXPECT_TRUE(rig.exchange(set(10, kMode, 2)).empty());  // IDLE → ACTIVE: the pendant's, refused
  EXPECT_EQ(rig.get_value(10, kMode), 1);
  EXPECT_EQ(rig.wam.counters().rejected_value, rejected1 + 1);
}

TEST(VirtualWamProperties, GroupGetAnsweredByEachPuckAndUnknownPropertiesIgnored) {
  Rig rig;
  rig.wake_all();
  const auto replies = rig.exchange(get(group::kAllWamPucks, kCts, true));
  ASSERT_EQ(replies.size(), 4u);
  std::set<int> senders;
  for (const CanFrame& f : replies) {
    const auto r = can::decode_property_reply(f, can::Role::kMotorPuck, 200);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value.property, can::Property::kCts);
    EXPECT_EQ(r.value.value, 4096);
    senders.insert(r.value.sender);
  }
  EXPECT_EQ(senders, (std::set<int>{1, 2, 3, 4}));

  const long unknown0 = rig.wam.counters().unknown_property;
  EXPECT_TRUE(rig.exchange(get(1, 127)).empty());    // in no table
  EXPECT_TRUE(rig.exchange(get(1, 49)).empty());     // reserved (P is 32-bit): not a property
  EXPECT_TRUE(rig.exchange(get(10, 120)).empty());   // not in the safety module's table
  EXPECT_EQ(rig.wam.counters().unknown_property, unknown0 + 3);
  EXPECT_EQ(rig.get_value(1, kTemp) > 0, true);      // every property of the table is answered
  EXPECT_EQ(rig.get_value(10, 42), 1);               // the safety module's ZERO (zeroed)
  EXPECT_TRUE(rig.exchange(get(group::kAllWamPucks, 127, true)).empty());
  EXPECT_EQ(rig.wam.counters().unknown_property, unknown0 + 3 + 4);  // once per puck
}

TEST(VirtualWamProperties, OldFirmwareTable) {
  VirtualWamConfig c = quiet_config();
  c.motor_vers = 40;  // VERS < 50: P 26, T 10, CTS 30
  Rig rig(free_params(), c);
  rig.wake_all();
  EXPECT_EQ(rig.get_value(1, kVers), 40);
  EXPECT_EQ(rig.get_value(2, 30), 4096);
  EXPECT_TRUE(rig.exchange(get(2, kCts)).empty());  // 68 is not a property there
  const auto pos = rig.exchange(get(group::kAllWamPucks, 26, true));
  EXPECT_EQ(pos.size(), 4u);
  for (const CanFrame& f : pos) EXPECT_TRUE(can::decode_position_reply(f).ok());
  rig.torque_mode();
  EXPECT_TRUE(rig.exchange(torques({10, 20, 30, 40}, 10)).empty());
  EXPECT_EQ(rig.wam.held_units(), (std::array<std::int16_t, 4>{10, 20, 30, 40}));
  const long bad0 = rig.wam.counters().bad_encoding;
  rig.exchange(torques({1, 2, 3, 4}, kT));  // byte 0 = 0xAA: not this firmware's T
  EXPECT_EQ(rig.wam.counters().bad_encoding, bad0 + 1);
  EXPECT_EQ(rig.wam.held_units(), (std::array<std::int16_t, 4>{10, 20, 30, 40}));
}

// ---- position -------------------------------------------------------------------------------

TEST(VirtualWamPosition, GetPositionGivesTheMotorCountsOfTheTrueJointAngles) {
  Rig rig;
  rig.wake_all();
  const Vec4d motor = spec_j2mp() * kPose;
  const auto replies = rig.exchange(can::encode_get_position().value);
  ASSERT_EQ(replies.size(), 4u);
  std::set<int> seen;
  for (const CanFrame& f : replies) {
    const auto r = can::decode_position_reply(f);
    ASSERT_TRUE(r.ok()) << can::protocol_status_name(r.status);
    ASSERT_TRUE(r.value.has_motor);
    const int i = r.value.sender - 1;
    EXPECT_EQ(r.value.motor_counts, static_cast<std::int32_t>(std::round(4096.0 / (2.0 * kPi) * motor(i))));
    seen.insert(r.value.sender);
  }
  EXPECT_EQ(seen.size(), 4u);
  // By hand (q = kPose): puck 1 −8214 → 3F DF EA, puck 2 24643 → 00 60 43, id 0x423 / 0x443.
  EXPECT_EQ(replies[0], frame(0x423, {0x3F, 0xDF, 0xEA}));
  EXPECT_EQ(replies[1], frame(0x443, {0x00, 0x60, 0x43}));
  EXPECT_EQ(replies[2], frame(0x463, {0x3F, 0xC1, 0xFF}));
  EXPECT_EQ(replies[3], frame(0x483, {0x3F, 0xB6, 0xA9}));
  // GET P to one puck: only that puck answers, to group 3.
  const auto one = rig.exchange(get(3, kP));
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].id, 0x463u);
}

// ---- torques, braking, time -----------------------------------------------------------------

TEST(VirtualWamTorque, PackedTorquesBecomeJointTorquesAndAdvanceOnePeriod) {
  Rig rig;
  rig.wake_all();
  rig.torque_mode();
  const std::array<std::int16_t, 4> u{100, -200, 300, -400};
  EXPECT_DOUBLE_EQ(rig.wam.time(), 0.0);
  EXPECT_TRUE(rig.exchange(torques(u)).empty());
  const Vec4d motor(100.0 / 2700, -200.0 / 2562, 300.0 / 2562, -400.0 / 2700);
  const Vec4d expected = spec_j2mp().transpose() * motor;
  EXPECT_LT((rig.wam.held_joint_torque() - expected).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(rig.wam.time(), 0.001);

  // The plant stepped exactly as 10 RK4 steps of 0.1 ms with that torque.
  Plant ref(free_params());
  ref.reset(kPose, Vec4d::Zero());
  for (int k = 0; k < 10; ++k) ref.step(rig.wam.held_joint_torque(), 1e-4);
  EXPECT_EQ(rig.plant.q(), ref.q());
  EXPECT_EQ(rig.plant.dq(), ref.dq());
  EXPECT_GT(rig.plant.dq().norm(), 0.0);

  for (int k = 0; k < 4; ++k) rig.exchange(torques(u));
  EXPECT_NEAR(rig.wam.time(), 0.005, 1e-15);
  EXPECT_EQ(rig.wam.counters().torque_frames, 5);

  // The spec's example frame by hand: (1, −1, 100, −8191) → AA 00 07 FF F0 19 20 01.
  rig.exchange(frame(0x401, {0xAA, 0x00, 0x07, 0xFF, 0xF0, 0x19, 0x20, 0x01}));
  EXPECT_EQ(rig.wam.held_units(), (std::array<std::int16_t, 4>{1, -1, 100, -8191}));
}

TEST(VirtualWamTorque, EachPuckTakesItsSlotByPidx) {
  Rig rig;
  rig.wake_all();
  rig.exchange(set(1, kPidx, 2));
  rig.exchange(set(2, kPidx, 1));
  rig.torque_mode();
  rig.exchange(torques({11, 22, 33, 44}));
  EXPECT_EQ(rig.wam.held_units(), (std::array<std::int16_t, 4>{22, 11, 33, 44}));
}

TEST(VirtualWamTorque, IdleIgnoresTorquesAndBrakesAgainstGravity) {
  Rig rig(free_params(Vec3d(0, 0, -9.805)));
  rig.wake_all();
  for (int k = 0; k < 50; ++k) EXPECT_TRUE(rig.exchange(torques({500, 500, 500, 500})).empty());
  EXPECT_EQ(rig.wam.counters().torque_frames_ignored_idle, 50);
  EXPECT_EQ(rig.wam.held_units(), (std::array<std::int16_t, 4>{}));
  EXPECT_TRUE(rig.wam.braked());
  EXPECT_EQ(rig.plant.q(), kPose);  // held exactly
  EXPECT_EQ(rig.plant.dq(), Vec4d::Zero());
  EXPECT_NEAR(rig.wam.time(), 0.05, 1e-12);  // time still passes, one period per frame

  // The same 50 ms in TORQUE with zero torque: the arm falls.
  rig.torque_mode();
  for (int k = 0; k < 50; ++k) rig.exchange(torques({0, 0, 0, 0}));
  EXPECT_GT((rig.plant.q() - kPose).norm(), 1e-3);
  // Back to IDLE: braked, velocity zeroed, q frozen from then on.
  rig.exchange(set(group::kAllWamPucks, kMode, 0, true));
  rig.wam.advance(0.01);
  const Vec4d q_held = rig.plant.q();
  EXPECT_EQ(rig.plant.dq(), Vec4d::Zero());
  rig.wam.advance(0.1);
  EXPECT_EQ(rig.plant.q(), q_held);
}

TEST(VirtualWamTorque, SingleSetTorqueInTorqueMode) {
  Rig rig;
  rig.wake_all();
  rig.exchange(set(2, kT, 123));  // IDLE: ignored
  EXPECT_EQ(rig.wam.held_units()[1], 0);
  rig.torque_mode();
  rig.exchange(set(2, kT, 123));
  EXPECT_EQ(rig.wam.held_units()[1], 123);
  EXPECT_EQ(rig.get_value(2, kT), 123);
}

TEST(VirtualWamTime, AdvanceAndRealTimeMode) {
  VirtualWamConfig c = quiet_config();
  c.time_mode = TimeMode::kRealTime;
  Rig rig(free_params(), c);
  rig.wake_all();
  rig.torque_mode();
  rig.exchange(torques({100, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(rig.wam.time(), 0.0);  // real time: a frame does not advance time
  EXPECT_EQ(rig.wam.held_units()[0], 100);
  rig.wam.tick_wall(1000.0);  // anchors
  EXPECT_DOUBLE_EQ(rig.wam.time(), 0.0);
  for (int k = 1; k <= 30; ++k) {  // a 2 ms wall loop, torque refreshed every tick
    rig.host.send(torques({100, 0, 0, 0}));
    rig.wam.tick_wall(1000.0 + 0.002 * k);
  }
  EXPECT_NEAR(rig.wam.time(), 0.06, 1e-9);
  EXPECT_FALSE(rig.wam.faults().watchdog_latched);
  EXPECT_EQ(rig.wam.motor_mode(1), can::MotorMode::kTorque);
  EXPECT_GT(std::fabs(rig.plant.q()(0) - kPose(0)), 0.0);
  rig.wam.run_until(0.05);  // in the past: nothing
  EXPECT_NEAR(rig.wam.time(), 0.06, 1e-9);
  rig.wam.run_until(0.2);  // no torque frames for 140 ms: the watchdog trips
  EXPECT_TRUE(rig.wam.faults().watchdog_latched);
}

// ---- watchdog -------------------------------------------------------------------------------

TEST(VirtualWamWatchdog, NoTorqueFramesDropsToIdleAndLatches) {
  Rig rig(free_params(Vec3d(0, 0, -9.805)));
  rig.wake_all();
  rig.torque_mode();
  rig.exchange(torques({300, 300, 300, 300}));  // t = 0.001, last frame at 0
  rig.wam.advance(0.04);
  EXPECT_FALSE(rig.wam.faults().watchdog_latched);
  EXPECT_EQ(rig.wam.motor_mode(1), can::MotorMode::kTorque);
  rig.wam.advance(0.02);  // now 61 ms after the last frame
  EXPECT_TRUE(rig.wam.faults().watchdog_latched);
  EXPECT_EQ(rig.wam.counters().watchdog_trips, 1);
  EXPECT_NEAR(rig.wam.faults().watchdog_trip_time_s, 0.05, 1e-3);
  for (int p = 1; p <= 4; ++p) EXPECT_EQ(rig.wam.motor_mode(p), can::MotorMode::kIdle);
  EXPECT_EQ(rig.wam.held_units(), (std::array<std::int16_t, 4>{}));
  EXPECT_EQ(rig.wam.held_joint_torque(), Vec4d::Zero());
  EXPECT_EQ(rig.get_value(1, kMode), 0);
  const Vec4d q = rig.plant.q();
  rig.wam.advance(0.1);
  EXPECT_EQ(rig.plant.q(), q);  // braked
  // The latch stays until cleared; it does not trip again while idle.
  EXPECT_EQ(rig.wam.counters().watchdog_trips, 1);
  rig.wam.clear_faults();
  EXPECT_FALSE(rig.wam.faults().watchdog_latched);
}

// A puck that resets (a fault to inject, for the fault campaign) is a freshly started puck: monitor
// mode, IDLE, no torque held, its configured CTS/IPNM/PIDX; it answers VERS, ROLE and STAT only
// (no position), the arm brakes, and only a new wake and MODE = TORQUE bring it back.
TEST(VirtualWamFaults, APuckThatResetsIsBackInItsPowerUpState) {
  Rig rig;
  rig.wake_all();
  EXPECT_TRUE(rig.exchange(set(3, kPidx, 4)).empty());  // set up differently from power-up
  EXPECT_TRUE(rig.exchange(set(3, kPidx, 3)).empty());
  EXPECT_TRUE(rig.exchange(set(3, kCts, 8192)).empty());
  rig.torque_mode();
  rig.exchange(torques({100, 200, 300, 400}));
  EXPECT_EQ(rig.wam.held_units()[2], 300);
  rig.wam.reset_puck(3);
  EXPECT_EQ(rig.wam.counters().puck_resets, 1);
  EXPECT_EQ(rig.wam.stat(3), 0);
  EXPECT_EQ(rig.wam.motor_mode(3), can::MotorMode::kIdle);
  EXPECT_EQ(rig.wam.held_units()[2], 0);
  EXPECT_TRUE(rig.wam.braked());
  EXPECT_EQ(rig.wam.motor_mode(1), can::MotorMode::kTorque);  // the others are as they were
  // GET P to the group: three answers, none from puck 3.
  const auto replies = rig.exchange(get(group::kAllWamPucks, kP, true));
  ASSERT_EQ(replies.size(), 3u);
  for (const CanFrame& f : replies) EXPECT_NE(can::decode_id(f.id).sender, 3);
  EXPECT_EQ(rig.get_value(3, kStat), 0);
  EXPECT_EQ(rig.get_value(3, kVers), 200);
  EXPECT_TRUE(rig.exchange(get(3, kCts)).empty());  // monitor mode: CTS is not in its table
  // and id 8 is LOCK there, not MODE.
  EXPECT_EQ(rig.get_value(3, kMode),
            *static_property_value({can::Role::kMotorPuck, rig.wam.config().motor_vers, 3}, can::Property::kLock));
  rig.exchange(torques({100, 200, 300, 400}));
  EXPECT_EQ(rig.wam.held_units()[2], 0);  // ignored
  // A new start-up brings it back with its configured values.
  EXPECT_TRUE(rig.exchange(set(3, kStat, 2)).empty());
  EXPECT_EQ(rig.get_value(3, kCts), 4096);
  EXPECT_EQ(rig.get_value(3, kMode), 0);
  rig.wam.reset_puck(0);  // not a puck: nothing
  rig.wam.reset_puck(5);
  EXPECT_EQ(rig.wam.counters().puck_resets, 1);
}

// ---- F/T sensor -----------------------------------------------------------------------------

Vec4d gravity_comp(const Wam4Model<double>& m, const Vec4d& q) {
  const auto fk = forward_kinematics(m, q);
  return gravity_torque(m, fk, link_inertias_world(m, fk), m.gravity);
}
Vec4d push(const Wam4Model<double>& m, const Vec4d& q, double force_n) {
  Vec6d w = Vec6d::Zero();
  w(2) = -force_n;
  return jacobian(forward_kinematics(m, q)).transpose() * w;
}

struct FtReading {
  Vec3d force = Vec3d::Zero(), moment = Vec3d::Zero();
};
FtReading read_ft(Rig& rig) {
  const auto replies = rig.exchange(can::encode_get_ft().value);
  EXPECT_EQ(replies.size(), 2u);
  FtReading out;
  for (const CanFrame& f : replies) {
    const auto r = can::decode_ft_reply(f);
    EXPECT_TRUE(r.ok()) << can::protocol_status_name(r.status);
    if (r.value.quantity == can::FtQuantity::kForce) {
      EXPECT_EQ(f.id, 0x50Au);
      out.force = can::ft_value<double>(r.value);
    } else {
      EXPECT_EQ(f.id, 0x50Bu);
      out.moment = can::ft_value<double>(r.value);
    }
  }
  return out;
}

TEST(VirtualWamForceTorque, ReadsThePlaneForceInTheToolFrameAndTares) {
  const double z0 = forward_kinematics(make_wam4_model<double>(), kPose).tool.p.z();
  PlantParams pp;
  pp.contact.kind = ContactKind::kRigid;
  pp.contact.point = Vec3d(0, 0, z0);
  Rig rig(pp);
  ASSERT_TRUE(rig.plant.in_contact());
  rig.wake_all();
  rig.torque_mode();
  const can::PuckConversion<double> conv;
  auto command = [&](double force_n) {
    const Vec4d tau = gravity_comp(rig.plant.model(), rig.plant.q()) + push(rig.plant.model(), rig.plant.q(), force_n);
    const auto units = conv.joint_torque_to_puck(tau);
    ASSERT_EQ(units.saturated, 0);
    rig.exchange(torques(units.units));
  };
  command(12.0);
  ASSERT_TRUE(rig.plant.in_contact());

  // Expected: what the environment applies to the arm, in the tool frame, F_s = −Rᵀ f̂.
  const Vec6d w = rig.plant.evaluate(rig.wam.held_joint_torque()).contact.wrench;
  const Mat3<double> R = rig.plant.tool_rotation();
  const Vec3d f_expected = -(R.transpose() * w.head<3>());
  const Vec3d m_expected = -(R.transpose() * w.tail<3>());
  const FtReading r = read_ft(rig);
  EXPECT_LT((r.force - f_expected).cwiseAbs().maxCoeff(), 0.5 / 256 + 1e-9);
  EXPECT_LT((r.moment - m_expected).cwiseAbs().maxCoeff(), 0.5 / 4096 + 1e-9);
  EXPECT_NEAR(r.force.norm(), 12.0, 0.2);  // puck-unit rounding of the command
  EXPECT_NEAR((R * r.force).z(), r.force.norm(), 1e-2);  // the plane pushes the arm up (+z)

  // Tare: the same state now reads zero; a harder push reads the difference.
  EXPECT_TRUE(rig.exchange(set(node::kForceTorque, kFt, 0)).empty());
  const FtReading zero = read_ft(rig);
  EXPECT_EQ(zero.force, Vec3d::Zero());
  EXPECT_EQ(zero.moment, Vec3d::Zero());
  command(20.0);
  const FtReading delta = read_ft(rig);
  EXPECT_NEAR(delta.force.norm(), 8.0, 0.2);

  // GET A: group 12, zeros.
  const auto acc = rig.exchange(get(node::kForceTorque, kA));
  ASSERT_EQ(acc.size(), 1u);
  EXPECT_EQ(acc[0], frame(0x50C, {0, 0, 0, 0, 0, 0}));
}

TEST(VirtualWamForceTorque, NoiseIsAddedWhenConfigured) {
  VirtualWamConfig c;  // default noise: 0.1 N, 0.005 N·m
  Rig rig(free_params(), c);
  rig.wake_all();
  double sum = 0.0, sum2 = 0.0;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    const double fx = read_ft(rig).force.x();
    sum += fx;
    sum2 += fx * fx;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.03);
  EXPECT_NEAR(sd, 0.1, 0.02);
}

// ---- malformed input ------------------------------------------------------------------------

// A transport that hands up queued frames, any frame (the MemoryBus refuses invalid ones).
class QueueTransport final : public can::CanTransport {
 public:
  can::CanStatus send(const CanFrame& f) override {
    sent.push_back(f);
    return can::CanStatus::kOk;
  }
  can::CanStatus receive(CanFrame& f, std::uint32_t) override {
    if (rx.empty()) return can::CanStatus::kTimeout;
    f = rx.front();
    rx.pop_front();
    return f.error ? can::CanStatus::kErrorFrame : can::CanStatus::kOk;
  }
  std::deque<CanFrame> rx;
  std::vector<CanFrame> sent;
};

TEST(VirtualWamMalformed, EveryKindIsIgnoredAndCounted) {
  Plant plant(free_params());
  plant.reset(kPose, Vec4d::Zero());
  QueueTransport t;
  VirtualWam wam(plant, t, quiet_config());
  for (std::uint8_t n : {1, 2, 3, 4, 8, 10}) t.rx.push_back(set(n, kStat, 2));
  t.rx.push_back(set(group::kAllWamPucks, kMode, 2, true));
  wam.poll();
  ASSERT_TRUE(t.sent.empty());

  CanFrame rtr = get(1, kStat);
  rtr.rtr = true;
  CanFrame err;
  err.error = true;
  err.id = 0x20000004u;
  CanFrame ext = get(1, kStat);
  ext.extended = true;
  CanFrame bad_dlc = get(1, kStat);
  bad_dlc.dlc = 9;
  CanFrame wide_id = get(1, kStat);
  wide_id.id = 0x801;
  const std::vector<CanFrame> malformed{
      rtr, err, ext, bad_dlc, wide_id,
      frame(0x001, {}),                                    // dlc 0
      frame(0x001, {0x05, 0x00, 0x02}),                    // dlc 3
      frame(0x001, {0x85}),                                // GET with bit 7 set
      frame(0x001, {0x05, 0x00, 0x02, 0x00, 0x00, 0x00}),  // SET with bit 7 clear
      frame(0x001, {0x88, 0x01, 0x00, 0x00, 0x00, 0x00}),  // SET with byte 1 ≠ 0
      frame(0x401, {0xAB, 0, 0, 0, 0, 0, 0, 0}),           // packed, byte 0 not T|0x80
      frame(0x401, {0xAA, 0x80, 0, 0, 0, 0, 0, 0}),        // packed, slot 1 = −8192
      frame(0x401, {0xAA, 0, 0, 0, 0, 0, 0}),              // packed, 7 bytes
  };
  for (const CanFrame& f : malformed) t.rx.push_back(f);
  // Not for us: the hand's group, node 5, another node's reply, the upper WAM.
  for (const CanFrame& f : {get(group::kHand, kStat, true), get(5, kStat), frame(0x426, {0x85, 0, 2, 0, 0, 0}),
                            get(group::kUpperWam, kStat, true)})
    t.rx.push_back(f);
  EXPECT_EQ(wam.poll(), static_cast<int>(malformed.size()) + 4);
  EXPECT_TRUE(t.sent.empty());  // never a reply
  const VirtualWamCounters& c = wam.counters();
  EXPECT_EQ(c.rtr_or_error, 2);
  EXPECT_EQ(c.extended_id, 1);
  EXPECT_EQ(c.invalid_frame, 2);
  EXPECT_EQ(c.wrong_length, 3);
  EXPECT_EQ(c.bad_encoding, 5);
  EXPECT_EQ(c.malformed(), static_cast<long>(malformed.size()));
  EXPECT_EQ(c.frames_not_for_us, 4);
  EXPECT_EQ(c.torque_frames, 0);
  EXPECT_EQ(wam.held_units(), (std::array<std::int16_t, 4>{}));
  EXPECT_DOUBLE_EQ(wam.time(), 0.0);

  // Still alive: a good GET is answered, and counted in the send statistics.
  t.rx.push_back(get(1, kStat));
  wam.poll();
  ASSERT_EQ(t.sent.size(), 1u);
  EXPECT_EQ(t.sent[0], frame(0x426, {0x85, 0, 2, 0, 0, 0}));
  EXPECT_EQ(wam.counters().sent_frames, 1);
  EXPECT_EQ(wam.counters().sent_bits_worst_case, static_cast<long>(can::frame_bits_worst_case(6)));
}

TEST(VirtualWamConfigTest, Validation) {
  EXPECT_EQ(validate(VirtualWamConfig{}), "");
  VirtualWamConfig c;
  c.motor_vers = 100;  // between the bands the spec gives
  EXPECT_NE(validate(c), "");
  c = VirtualWamConfig{};
  c.substeps = 0;
  EXPECT_NE(validate(c), "");
  Plant plant(free_params());
  QueueTransport t;
  EXPECT_THROW(VirtualWam(plant, t, c), std::invalid_argument);
}

// ---- the safety module and the pendant (issue 16) --------------------------------------------

// Safety-module ids, VERS ≥ 61 (spec §4; libbarrett's property list), written out by hand.
constexpr std::uint8_t kLoad = 31, kDef = 32, kZero = 42, kPen = 43, kVl1 = 45, kVl2 = 46, kTl2 = 48, kIfault = 55,
                       kMech = 66;
// PEN with no button held, the idle light on, '0' shown, every parameter safe.
constexpr std::int32_t kPenIdleSafe = (3 << 26) | (1 << 24) | (0x3f << 16) | 1 | (1 << 3) | (1 << 6) | (1 << 9) | (1 << 12);

VirtualWamConfig manual_pendant() {
  VirtualWamConfig c = quiet_config();
  c.pendant.auto_activate = false;
  return c;
}

TEST(VirtualWamSafety, AwakeFromPowerUpWithLimitsThatLoadRestores) {
  Rig rig;
  EXPECT_EQ(rig.wam.stat(10), 2);
  EXPECT_EQ(rig.get_value(10, kStat), 2);
  EXPECT_EQ(rig.get_value(10, kMode), 1);  // IDLE
  EXPECT_EQ(rig.get_value(10, kZero), 1);  // zeroed (the default: an earlier program did it)
  EXPECT_EQ(rig.get_value(10, kVl2), 8192);
  EXPECT_EQ(rig.get_value(10, kPen), kPenIdleSafe);
  EXPECT_TRUE(rig.exchange(set(10, kVl2, 1000)).empty());
  EXPECT_EQ(rig.get_value(10, kVl2), 1000);
  // libbarrett's Puck::resetProperty: SET DEF = id, SET LOAD = id (then its blocking GET STAT).
  EXPECT_TRUE(rig.exchange(set(10, kDef, kVl2)).empty());
  EXPECT_TRUE(rig.exchange(set(10, kLoad, kVl2)).empty());
  EXPECT_EQ(rig.get_value(10, kStat), 2);
  EXPECT_EQ(rig.get_value(10, kVl2), 8192);
  EXPECT_EQ(rig.get_value(10, kVl1), 7372);
  // An id in no table of the safety module: no answer, counted.
  const long unknown0 = rig.wam.counters().unknown_property;
  EXPECT_TRUE(rig.exchange(get(10, 120)).empty());
  EXPECT_EQ(rig.wam.counters().unknown_property, unknown0 + 1);
}

TEST(VirtualWamSafety, ThePendantActivatesIdlesAndEStops) {
  Rig rig(free_params(), manual_pendant());
  rig.wake_all();
  rig.wam.press(PendantButton::kShiftActivate);
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kActive);
  for (int p = 1; p <= 4; ++p) EXPECT_EQ(rig.get_value(static_cast<std::uint8_t>(p), kMode), 2);
  EXPECT_EQ(rig.get_value(10, kPen) >> 16 & 0xff, 0x77);  // 'A'
  EXPECT_EQ(rig.get_value(10, kPen) >> 25 & 1, 1);        // the Activate light
  rig.wam.press(PendantButton::kShiftIdle);
  EXPECT_EQ(rig.get_value(10, kMode), 1);
  for (int p = 1; p <= 4; ++p) EXPECT_EQ(rig.wam.motor_mode(p), can::MotorMode::kIdle);
  rig.wam.press(PendantButton::kShiftActivate);
  ASSERT_EQ(rig.wam.safety_mode(), can::SafetyMode::kActive);
  // The E-stop: ESTOP, the pucks lose power (monitor mode, no positions), the arm unzeroed.
  rig.wam.press(PendantButton::kEStop);
  EXPECT_EQ(rig.get_value(10, kMode), 0);
  EXPECT_EQ((rig.get_value(10, kPen) >> 26) & 3, 0);  // the E-stop button held
  for (int p = 1; p <= 4; ++p) EXPECT_EQ(rig.wam.stat(p), 0);
  EXPECT_TRUE(rig.exchange(can::encode_get_position().value).empty());
  EXPECT_EQ(rig.get_value(10, kZero), 0);
  EXPECT_TRUE(rig.wam.braked());
  // Nothing brings it back while the button is held; released, Shift-Idle does; then a new start.
  rig.wam.press(PendantButton::kShiftIdle);
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kEStop);
  rig.wam.press(PendantButton::kEStopRelease);
  rig.wam.press(PendantButton::kShiftActivate);
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kEStop);
  rig.wam.press(PendantButton::kShiftIdle);
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kIdle);
  rig.wam.press(PendantButton::kShiftActivate);  // the pucks are asleep: nothing to activate
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kIdle);
  rig.wake_all();
  rig.wam.press(PendantButton::kShiftActivate);
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kActive);
  EXPECT_EQ(rig.wam.counters().estops, 1);
  EXPECT_EQ(rig.wam.counters().activations, 3);
  // A host's software E-stop (SET MODE = 0) is one too, without a button held.
  EXPECT_TRUE(rig.exchange(set(10, kMode, 0)).empty());
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kEStop);
  rig.wam.press(PendantButton::kShiftIdle);
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kIdle);
}

TEST(VirtualWamSafety, AutoActivateWaitsForAHostWhoseCycleRuns) {
  Rig rig;  // the default pendant: auto-activate
  rig.wake_all();
  EXPECT_EQ(rig.get_value(10, kMode), 1);  // a MODE read alone (a start-up's) activates nothing
  EXPECT_TRUE(rig.exchange(torques({0, 0, 0, 0})).empty());  // the cycle runs, the pucks IDLE
  EXPECT_EQ(rig.wam.counters().torque_frames_ignored_idle, 1);
  EXPECT_EQ(rig.get_value(10, kMode), 2);  // the operator pressed as the host polled
  EXPECT_EQ(rig.wam.motor_mode(1), can::MotorMode::kTorque);
}

TEST(VirtualWamSafety, HeartbeatFaultWhenPositionsStopBeingRequested) {
  Rig rig(free_params(), manual_pendant());
  rig.wake_all();
  rig.torque_mode();
  // Positions requested every period: no fault.
  for (int k = 0; k < 300; ++k) {
    EXPECT_EQ(rig.exchange(can::encode_get_position().value).size(), 4u);
    rig.exchange(torques({0, 0, 0, 0}));
  }
  EXPECT_EQ(rig.wam.safety_fault(), SafetyFault::kNone);
  // Torque frames alone: the host's position cycle stopped.
  for (int k = 0; k < 300 && rig.wam.safety_fault() == SafetyFault::kNone; ++k) rig.exchange(torques({0, 0, 0, 0}));
  EXPECT_EQ(rig.wam.safety_fault(), SafetyFault::kHeartbeat);
  EXPECT_NEAR(rig.wam.time(), 0.300 + 0.250, 1.5e-3);
  EXPECT_EQ(rig.get_value(10, kMode), 0);
  const std::int32_t pen = rig.get_value(10, kPen);
  EXPECT_EQ(pen >> 16 & 0xff, 0x76);  // 'H'
  EXPECT_EQ(pen >> 9 & 7, 4);         // HEARTBEAT: fault
  EXPECT_TRUE(rig.wam.braked());
  rig.wam.press(PendantButton::kShiftIdle);  // clears it
  EXPECT_EQ(rig.wam.safety_fault(), SafetyFault::kNone);
  EXPECT_EQ(rig.get_value(10, kPen), kPenIdleSafe);
}

TEST(VirtualWamSafety, ATorqueBeyondTl2FaultsBeforeAnyPuckAppliesIt) {
  Rig rig(free_params(), manual_pendant());
  rig.wake_all();
  EXPECT_TRUE(rig.exchange(set(10, kTl2, 300)).empty());
  rig.torque_mode();
  rig.exchange(torques({100, -300, 0, 0}));
  EXPECT_EQ(rig.wam.safety_fault(), SafetyFault::kNone);
  EXPECT_EQ(rig.wam.held_units(), (std::array<std::int16_t, 4>{100, -300, 0, 0}));
  rig.exchange(torques({100, -301, 0, 0}));
  EXPECT_EQ(rig.wam.safety_fault(), SafetyFault::kTorque);
  EXPECT_EQ(rig.wam.held_units(), (std::array<std::int16_t, 4>{}));
  EXPECT_EQ(rig.get_value(10, kPen) >> 3 & 7, 4);  // TORQUE: fault
}

TEST(VirtualWamSafety, AVelocityBeyondVl2FaultsUnlessIfaultSkipsIt) {
  // Zero torque under gravity: the arm falls and the elbow speeds up past 0.05 m/s.
  Rig rig(free_params(Vec3d(0, 0, -9.805)), manual_pendant());
  rig.wake_all();
  EXPECT_TRUE(rig.exchange(set(10, kVl2, 205)).empty());  // 0.05 m/s × 4096
  EXPECT_TRUE(rig.exchange(set(10, kIfault, 1000)).empty());
  rig.torque_mode();
  for (int k = 0; k < 100; ++k) {
    rig.exchange(can::encode_get_position().value);
    rig.exchange(torques({0, 0, 0, 0}));
  }
  EXPECT_EQ(rig.wam.safety_fault(), SafetyFault::kNone);  // skipped: IFAULT 1000
  EXPECT_EQ(rig.get_value(10, kIfault), 900);
  EXPECT_TRUE(rig.exchange(set(10, kIfault, 0)).empty());
  rig.exchange(can::encode_get_position().value);
  EXPECT_EQ(rig.wam.safety_fault(), SafetyFault::kVelocity);
  EXPECT_EQ(rig.get_value(10, kPen) & 7, 4);  // VELOCITY: fault
  EXPECT_EQ(rig.get_value(10, kPen) >> 16 & 0xff, 0x38);  // 'L'
}

TEST(VirtualWamSafety, AnUnzeroedArmReadsMechUntilSetPDefinesItsPosition) {
  VirtualWamConfig c = quiet_config();
  c.zeroed = false;
  Rig rig(free_params(), c);
  rig.wake_all();
  EXPECT_EQ(rig.get_value(10, kZero), 0);
  const Vec4d motor = spec_j2mp() * kPose;
  for (const CanFrame& f : rig.exchange(can::encode_get_position().value)) {
    const auto r = can::decode_position_reply(f);
    ASSERT_TRUE(r.ok());
    const int i = r.value.sender - 1;
    const long counts = std::lround(4096.0 / (2.0 * kPi) * motor(i));
    const long mech = ((counts % 4096) + 4096) % 4096;  // within one motor revolution
    EXPECT_EQ(r.value.motor_counts, mech) << "puck " << i + 1;
    EXPECT_EQ(rig.get_value(static_cast<std::uint8_t>(i + 1), kMech), mech);
  }
  // SET P: the host defines the position (libbarrett's definePosition), then SET ZERO = 1.
  for (std::uint8_t p = 1; p <= 4; ++p) EXPECT_TRUE(rig.exchange(set(p, kP, 1000 * p - 2500)).empty());
  for (const CanFrame& f : rig.exchange(can::encode_get_position().value)) {
    const auto r = can::decode_position_reply(f);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value.motor_counts, 1000 * r.value.sender - 2500);
  }
  EXPECT_TRUE(rig.exchange(set(10, kZero, 1)).empty());
  EXPECT_EQ(rig.get_value(10, kZero), 1);
  EXPECT_TRUE(rig.wam.zeroed());
  // A puck that restarts loses its position, and the arm its zero.
  rig.wam.reset_puck(2);
  EXPECT_EQ(rig.get_value(10, kZero), 0);
}

TEST(VirtualWamSafety, WithoutASafetyModuleAHostCommandsTorque) {
  VirtualWamConfig c = quiet_config();
  c.safety_module_present = false;
  Rig rig(free_params(), c);
  rig.wake_all();
  EXPECT_TRUE(rig.exchange(set(group::kAllWamPucks, kMode, 2, true)).empty());
  for (int p = 1; p <= 4; ++p) EXPECT_EQ(rig.wam.motor_mode(p), can::MotorMode::kTorque);
  EXPECT_EQ(rig.wam.counters().torque_refused, 0);
}

TEST(VirtualWamSafety, PendantScripts) {
  PendantScript s;
  std::string e;
  ASSERT_TRUE(parse_pendant_script("auto", &s, &e));
  EXPECT_TRUE(s.auto_activate);
  EXPECT_TRUE(s.actions.empty());
  ASSERT_TRUE(parse_pendant_script("manual", &s, &e));
  EXPECT_FALSE(s.auto_activate);
  ASSERT_TRUE(parse_pendant_script("auto,estop@3.5,release@4,idle", &s, &e)) << e;
  EXPECT_TRUE(s.auto_activate);
  ASSERT_EQ(s.actions.size(), 3u);
  EXPECT_EQ(s.actions[0].button, PendantButton::kEStop);
  EXPECT_DOUBLE_EQ(s.actions[0].at_s, 3.5);
  EXPECT_EQ(s.actions[2].button, PendantButton::kShiftIdle);
  EXPECT_LT(s.actions[2].at_s, 0.0);
  for (const char* bad : {"", "push", "estop@", "estop@-1", "estop@x", "idle@2,idle@1", "activate,,idle", "estop@nan"})
    EXPECT_FALSE(parse_pendant_script(bad, &s, &e)) << bad;
  // A script in simulated time: the E-stop at 0.02 s of a lockstep run.
  VirtualWamConfig c = quiet_config();
  ASSERT_TRUE(parse_pendant_script("activate,estop@0.02", &c.pendant, &e));
  Rig rig(free_params(), c);
  rig.wake_all();
  rig.exchange(torques({0, 0, 0, 0}));
  EXPECT_EQ(rig.get_value(10, kMode), 2);  // activate: as soon as a waiting host polls
  for (int k = 0; k < 30; ++k) {
    rig.exchange(can::encode_get_position().value);
    rig.exchange(torques({0, 0, 0, 0}));
  }
  EXPECT_EQ(rig.wam.safety_mode(), can::SafetyMode::kEStop);
  EXPECT_TRUE(rig.wam.estop_held());
}

}  // namespace
}  // namespace wam::sim
