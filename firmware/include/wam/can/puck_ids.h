// The Barrett puck protocol's vocabulary (spec §4): the status of every protocol function and
// its Result, the CAN identifier's fields (nodes, groups), and the properties with their ids by
// role and firmware version (VERS). Part of puck_protocol.h, which includes all of it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <limits>

#include "wam/can/can_frame.h"

namespace wam::can {

// =============================================================================================
// Status and result
// =============================================================================================

enum class ProtocolStatus : std::uint8_t {
  kOk = 0,
  kRtrOrErrorFrame,     // a remote request or an error frame: not a Barrett message
  kInvalidFrame,        // CanFrame::valid() is false (dlc > 8, id wider than its format)
  kExtendedId,          // a 29-bit id: the Barrett bus uses 11-bit ids only (spec §4)
  kUnexpectedGroup,     // not addressed to the group (or node) this message kind goes to
  kUnexpectedSender,    // the sender is not a node that sends this message kind
  kWrongLength,         // dlc is not one this message kind has
  kMalformed,           // a fixed byte is wrong (reply bit clear, byte 1 of a reply not 0)
  kUnknownProperty,     // the property (or its id) is not in the table for this role and VERS
  kUnsupportedVersion,  // the spec gives no property table for this role at this VERS
  kUnsupportedRole,     // the spec gives no property table for this ROLE
  kValueOutOfRange,     // a value does not fit its field, or is not finite
};

constexpr const char* protocol_status_name(ProtocolStatus s) noexcept {
  switch (s) {
    case ProtocolStatus::kOk: return "ok";
    case ProtocolStatus::kRtrOrErrorFrame: return "rtr_or_error_frame";
    case ProtocolStatus::kInvalidFrame: return "invalid_frame";
    case ProtocolStatus::kExtendedId: return "extended_id";
    case ProtocolStatus::kUnexpectedGroup: return "unexpected_group";
    case ProtocolStatus::kUnexpectedSender: return "unexpected_sender";
    case ProtocolStatus::kWrongLength: return "wrong_length";
    case ProtocolStatus::kMalformed: return "malformed";
    case ProtocolStatus::kUnknownProperty: return "unknown_property";
    case ProtocolStatus::kUnsupportedVersion: return "unsupported_version";
    case ProtocolStatus::kUnsupportedRole: return "unsupported_role";
    case ProtocolStatus::kValueOutOfRange: return "value_out_of_range";
  }
  return "unknown_status";
}

// A value and the status of the call that produced it; `value` is value-initialised (and
// meaningless) unless ok().
template <typename T>
struct Result {
  ProtocolStatus status = ProtocolStatus::kOk;
  T value{};
  constexpr bool ok() const noexcept { return status == ProtocolStatus::kOk; }
};

// =============================================================================================
// Identifiers (spec §4): `G FFFFF TTTTT` — bit 10 group flag, bits 9..5 sender, bits 4..0
// receiver node or group number.
// =============================================================================================

namespace node {
inline constexpr std::uint8_t kHost = 0;
inline constexpr std::uint8_t kPuck1 = 1;  // motor pucks 1..4 on the 4-DOF WAM (1..7 on a 7-DOF)
inline constexpr std::uint8_t kPuck2 = 2;
inline constexpr std::uint8_t kPuck3 = 3;
inline constexpr std::uint8_t kPuck4 = 4;
inline constexpr std::uint8_t kForceTorque = 8;
inline constexpr std::uint8_t kSafety = 10;
inline constexpr std::uint8_t kHandFirst = 11;  // hand pucks 11..14
inline constexpr std::uint8_t kHandLast = 14;
inline constexpr std::uint8_t kMax = 31;         // the 5-bit field
}  // namespace node

namespace group {
// Groups the host sends to.
inline constexpr std::uint8_t kBus = 0;          // 0x400: whole bus (not the safety module)
inline constexpr std::uint8_t kLowerWam = 1;     // 0x401: packed torques to pucks 1..4
inline constexpr std::uint8_t kUpperWam = 2;     // 0x402: pucks 5..7 of a 7-DOF arm
inline constexpr std::uint8_t kAllWamPucks = 4;  // 0x404: property get/set to all WAM pucks
inline constexpr std::uint8_t kHand = 5;         // 0x405
// Groups replies go to.
inline constexpr std::uint8_t kPosition = 3;           // motor position
inline constexpr std::uint8_t kPropertyReply = 6;      // every other property reply
inline constexpr std::uint8_t kSecondaryPosition = 7;  // joint-encoder position
inline constexpr std::uint8_t kFtForce = 10;
inline constexpr std::uint8_t kFtTorque = 11;
inline constexpr std::uint8_t kFtAccel = 12;
}  // namespace group

inline constexpr std::uint16_t kGroupBit = 0x400;
// Not an 11-bit id: what make_id and failed encoders return.
inline constexpr std::uint16_t kInvalidId = 0xFFFF;

// The id of a message from `sender` to node `receiver_or_group` (is_group false) or to group
// `receiver_or_group` (is_group true). kInvalidId if a field does not fit its 5 bits.
constexpr std::uint16_t make_id(std::uint8_t sender, std::uint8_t receiver_or_group, bool is_group) noexcept {
  if (sender > node::kMax || receiver_or_group > node::kMax) return kInvalidId;
  return static_cast<std::uint16_t>((is_group ? kGroupBit : 0u) | (static_cast<unsigned>(sender) << 5) |
                                    static_cast<unsigned>(receiver_or_group));
}

struct IdFields {
  bool is_group = false;
  std::uint8_t sender = 0;
  std::uint8_t receiver_or_group = 0;
};
constexpr bool operator==(const IdFields& a, const IdFields& b) noexcept {
  return a.is_group == b.is_group && a.sender == b.sender && a.receiver_or_group == b.receiver_or_group;
}

// The fields of the low 11 bits of `id` (a caller checks the frame first: check_frame()).
constexpr IdFields decode_id(std::uint32_t id) noexcept {
  IdFields f;
  f.is_group = (id & kGroupBit) != 0u;
  f.sender = static_cast<std::uint8_t>((id >> 5) & 0x1Fu);
  f.receiver_or_group = static_cast<std::uint8_t>(id & 0x1Fu);
  return f;
}

// =============================================================================================
// Properties (spec §4): names, and their ids per role and firmware version.
// =============================================================================================

enum class Property : std::uint8_t {
  // Motor pucks (and properties every puck has).
  kVers, kRole, kSn, kId, kError, kStat, kMode, kTemp, kVbus, kImotor, kGrpA, kGrpB, kGrpC,
  kCmd, kSave, kLoad, kDef, kT, kMt, kV, kMv, kP, kE, kOt, kCt, kM, kMofst, kIofst, kMech, kCts,
  kPidx, kHold, kTstop, kKp, kKd, kKi, kAccel, kJidx, kIpnm, kPoles, kJp, kJofst, kEcMax, kEcMin,
  // Safety module.
  kZero, kPen, kSafe, kVl1, kVl2, kTl1, kTl2, kPwr, kIfault,
  // Force/torque sensor.
  kFx, kFy, kFz, kTx, kTy, kTz, kFt, kAx, kAy, kAz, kA,
};

struct PropertyEntry {
  Property property;
  std::uint8_t id;
};

// A view of one constexpr table.
struct PropertyTable {
  const PropertyEntry* entries = nullptr;
  std::size_t size = 0;
};

// ROLE & 0x1F (spec §4).
enum class Role : std::uint8_t { kMotorPuck = 0, kSafetyModule = 2, kHand = 5, kForceTorque = 6 };
inline constexpr std::int32_t kRoleMask = 0x1F;

// STAT values.
enum class PuckStat : std::uint8_t { kResetMonitor = 0, kError = 1, kReady = 2 };
// MODE of a motor puck.
enum class MotorMode : std::uint8_t { kIdle = 0, kDuty = 1, kTorque = 2, kPid = 3, kVelocity = 4, kTrapezoidal = 5 };
// MODE of the safety module.
enum class SafetyMode : std::uint8_t { kEStop = 0, kIdle = 1, kActive = 2 };

// Firmware-version bands (VERS) of the tables the spec gives.
namespace vers {
inline constexpr std::uint32_t kMotorCurrent = 175;  // motor pucks, VERS ≥ 175: the full table
inline constexpr std::uint32_t kMotorOldEnd = 61;    // motor pucks, VERS < 61: the old ids
inline constexpr std::uint32_t kMotorOldT9 = 50;     // ... within which T is 9 from VERS 50 (10 before)
inline constexpr std::uint32_t kSafetyFirst = 61;    // safety module, VERS ≥ 61
}  // namespace vers

// VERS is read before the version (and so the table) is known; it is 0 in every table the
// spec gives that lists it (VERS ≥ 175 and monitor mode).
inline constexpr std::uint8_t kVersPropertyId = 0;

namespace tables {
using E = PropertyEntry;
using P = Property;

// Motor puck, VERS ≥ 175 (spec §4; id 49 is reserved, P being 32-bit).
inline constexpr std::array kMotorV175{
    E{P::kVers, 0},    E{P::kRole, 1},   E{P::kSn, 2},      E{P::kId, 3},     E{P::kError, 4},
    E{P::kStat, 5},    E{P::kMode, 8},   E{P::kTemp, 9},    E{P::kVbus, 21},  E{P::kImotor, 22},
    E{P::kGrpA, 26},   E{P::kGrpB, 27},  E{P::kGrpC, 28},   E{P::kCmd, 29},   E{P::kSave, 30},
    E{P::kLoad, 31},   E{P::kDef, 32},   E{P::kT, 42},      E{P::kMt, 43},    E{P::kV, 44},
    E{P::kMv, 45},     E{P::kP, 48},     E{P::kE, 52},      E{P::kOt, 54},    E{P::kCt, 56},
    E{P::kM, 58},      E{P::kMofst, 61}, E{P::kIofst, 62},  E{P::kMech, 66},  E{P::kCts, 68},
    E{P::kPidx, 70},   E{P::kHold, 77},  E{P::kTstop, 78},  E{P::kKp, 79},    E{P::kKd, 80},
    E{P::kKi, 81},     E{P::kAccel, 82}, E{P::kJidx, 85},   E{P::kIpnm, 86},  E{P::kPoles, 90},
    E{P::kJp, 96},     E{P::kJofst, 98}, E{P::kEcMax, 101}, E{P::kEcMin, 102},
};
// Motor puck, VERS < 50 and 50 ≤ VERS < 61: only the ids the spec gives for that band.
inline constexpr std::array kMotorOld{
    E{P::kStat, 5}, E{P::kMode, 8}, E{P::kT, 10}, E{P::kP, 26}, E{P::kCts, 30},
};
inline constexpr std::array kMotorOldT9{
    E{P::kStat, 5}, E{P::kMode, 8}, E{P::kT, 9}, E{P::kP, 26}, E{P::kCts, 30},
};
// A puck in monitor mode (STAT = 0), any role.
inline constexpr std::array kMonitor{
    E{P::kVers, 0}, E{P::kStat, 5}, E{P::kLoad, 10},
};
// Safety module, VERS ≥ 61.
inline constexpr std::array kSafetyV61{
    E{P::kZero, 42}, E{P::kPen, 43}, E{P::kSafe, 44}, E{P::kVl1, 45},   E{P::kVl2, 46},
    E{P::kTl1, 47},  E{P::kTl2, 48}, E{P::kPwr, 53},  E{P::kIfault, 55},
};
// Force/torque sensor (no version band given).
inline constexpr std::array kForceTorque{
    E{P::kFx, 48}, E{P::kFy, 49}, E{P::kFz, 50}, E{P::kTx, 51}, E{P::kTy, 52}, E{P::kTz, 53},
    E{P::kFt, 54}, E{P::kAx, 55}, E{P::kAy, 56}, E{P::kAz, 57}, E{P::kA, 64},
};

template <std::size_t N>
constexpr PropertyTable view(const std::array<PropertyEntry, N>& t) noexcept {
  return PropertyTable{t.data(), N};
}

// A table's contract: ids are 7-bit, no property and no id appears twice.
template <std::size_t N>
constexpr bool consistent(const std::array<PropertyEntry, N>& t) noexcept {
  for (std::size_t i = 0; i < N; ++i) {
    if (t[i].id > 0x7F) return false;
    for (std::size_t j = i + 1; j < N; ++j)
      if (t[i].property == t[j].property || t[i].id == t[j].id) return false;
  }
  return true;
}
static_assert(consistent(kMotorV175) && consistent(kMotorOld) && consistent(kMotorOldT9) &&
              consistent(kMonitor) && consistent(kSafetyV61) && consistent(kForceTorque));
}  // namespace tables

// The table of a node with this ROLE and VERS.
constexpr Result<PropertyTable> property_table(Role role, std::uint32_t version) noexcept {
  switch (role) {
    case Role::kMotorPuck:
      if (version >= vers::kMotorCurrent) return {ProtocolStatus::kOk, tables::view(tables::kMotorV175)};
      if (version >= vers::kMotorOldEnd) return {ProtocolStatus::kUnsupportedVersion, {}};
      if (version >= vers::kMotorOldT9) return {ProtocolStatus::kOk, tables::view(tables::kMotorOldT9)};
      return {ProtocolStatus::kOk, tables::view(tables::kMotorOld)};
    case Role::kSafetyModule:
      if (version >= vers::kSafetyFirst) return {ProtocolStatus::kOk, tables::view(tables::kSafetyV61)};
      return {ProtocolStatus::kUnsupportedVersion, {}};
    case Role::kForceTorque: return {ProtocolStatus::kOk, tables::view(tables::kForceTorque)};
    case Role::kHand: break;
  }
  return {ProtocolStatus::kUnsupportedRole, {}};
}
constexpr PropertyTable monitor_property_table() noexcept { return tables::view(tables::kMonitor); }

constexpr Result<std::uint8_t> find_id(PropertyTable t, Property p) noexcept {
  for (std::size_t i = 0; i < t.size; ++i)
    if (t.entries[i].property == p) return {ProtocolStatus::kOk, t.entries[i].id};
  return {ProtocolStatus::kUnknownProperty, 0};
}
constexpr Result<Property> find_property(PropertyTable t, std::uint8_t id) noexcept {
  for (std::size_t i = 0; i < t.size; ++i)
    if (t.entries[i].id == id) return {ProtocolStatus::kOk, t.entries[i].property};
  return {ProtocolStatus::kUnknownProperty, Property::kVers};
}

// The id of property p on a node with this ROLE and VERS.
constexpr Result<std::uint8_t> property_id(Property p, Role role, std::uint32_t version) noexcept {
  const Result<PropertyTable> t = property_table(role, version);
  if (!t.ok()) return {t.status, 0};
  return find_id(t.value, p);
}
// The property with id `id` on a node with this ROLE and VERS.
constexpr Result<Property> property_from_id(std::uint8_t id, Role role, std::uint32_t version) noexcept {
  const Result<PropertyTable> t = property_table(role, version);
  if (!t.ok()) return {t.status, Property::kVers};
  return find_property(t.value, id);
}

// A property of the current motor-puck table, at compile time (defaults of the encoders).
constexpr std::uint8_t motor_v175_id(Property p) noexcept {
  return find_id(tables::view(tables::kMotorV175), p).value;
}
// A property of the F/T sensor's table.
constexpr std::uint8_t force_torque_id(Property p) noexcept {
  return find_id(tables::view(tables::kForceTorque), p).value;
}
// The ids the cycle's encoders default to (current motor-puck firmware), fixed at compile time.
inline constexpr std::uint8_t kPIdV175 = motor_v175_id(Property::kP);  // 48
inline constexpr std::uint8_t kTIdV175 = motor_v175_id(Property::kT);  // 42
inline constexpr std::uint8_t kFtId = force_torque_id(Property::kFt);  // 54

// Property values → enums (kValueOutOfRange for a value the spec does not define).
constexpr Result<Role> decode_role(std::int32_t role_value) noexcept {
  const std::int32_t r = role_value & kRoleMask;
  switch (r) {
    case 0: return {ProtocolStatus::kOk, Role::kMotorPuck};
    case 2: return {ProtocolStatus::kOk, Role::kSafetyModule};
    case 5: return {ProtocolStatus::kOk, Role::kHand};
    case 6: return {ProtocolStatus::kOk, Role::kForceTorque};
    default: return {ProtocolStatus::kValueOutOfRange, Role::kMotorPuck};
  }
}
constexpr Result<PuckStat> decode_stat(std::int32_t v) noexcept {
  if (v < 0 || v > 2) return {ProtocolStatus::kValueOutOfRange, PuckStat::kResetMonitor};
  return {ProtocolStatus::kOk, static_cast<PuckStat>(v)};
}
constexpr Result<MotorMode> decode_motor_mode(std::int32_t v) noexcept {
  if (v < 0 || v > 5) return {ProtocolStatus::kValueOutOfRange, MotorMode::kIdle};
  return {ProtocolStatus::kOk, static_cast<MotorMode>(v)};
}
constexpr Result<SafetyMode> decode_safety_mode(std::int32_t v) noexcept {
  if (v < 0 || v > 2) return {ProtocolStatus::kValueOutOfRange, SafetyMode::kEStop};
  return {ProtocolStatus::kOk, static_cast<SafetyMode>(v)};
}

}  // namespace wam::can
