// The Barrett WAM puck CAN protocol as data and pure functions: identifiers, property ids by
// firmware version, encoders and decoders of every message the hybrid control cycle uses, the
// joint ↔ motor ↔ puck unit conversions of the 4-DOF WAM, and the bus budget of one cycle.
//
// Provenance: ../shared/spec/wam4-barrett.md §3 (transmission, puck units), §4 (the bus and
// its messages), §5 (the cycle and its bus budget), which records facts from Barrett's public
// libbarrett and the WAM manual. No libbarrett code is used here.
//
// Conventions.
//  * Every function is pure: frames in, values out (or values in, frames out). Nothing here
//    touches a bus; the host, the MCU and the simulator's virtual pucks share these functions.
//  * Failure is a returned ProtocolStatus, never a guess: a property the table for that role
//    and VERS does not list is an error, a value that does not fit its field is an error.
//  * A decoder checks, in this order, and reports the first failure: remote/error frame,
//    frame validity (dlc ≤ 8, id width), extended id, the addressed group, the sender, the
//    length, then the payload. It reads no data byte at or past dlc.
//  * An encoder that fails returns a frame with id kInvalidId, which CanFrame::valid()
//    rejects, so a caller that ignores the status cannot put it on the wire.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <limits>

#include "wam/can/can_frame.h"
#include "wam/core/scalar.h"
#include "wam/core/sensing.h"
#include "wam/core/types.h"
#include "wam/core/wam4_params.h"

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

// =============================================================================================
// Messages (spec §4)
// =============================================================================================

// Data lengths of the messages (one source for the encoders, decoders and the bus budget).
inline constexpr std::uint8_t kGetDlc = 1;
inline constexpr std::uint8_t kSetDlc = 6;
inline constexpr std::uint8_t kPropertyReplyDlc = 6;
inline constexpr std::uint8_t kPropertyReplyShortDlc = 4;
inline constexpr std::uint8_t kPositionReplyDlc = 3;
inline constexpr std::uint8_t kPositionReplyWithJointDlc = 6;  // motor + joint encoder
inline constexpr std::uint8_t kPackedTorqueDlc = 8;
inline constexpr std::uint8_t kFtReplyDlc = 6;
inline constexpr std::uint8_t kFtReplyLongDlc = 7;  // "a 7th [byte] may follow"

// Packed torques are 14-bit signed and saturate at ±8191 (spec §3): −8192, though
// representable, is not a command.
inline constexpr std::int32_t kTorqueMax = 8191;
// Positions are 22-bit two's complement.
inline constexpr std::int32_t kPositionMax = (1 << 21) - 1;
inline constexpr std::int32_t kPositionMin = -(1 << 21);

namespace detail {
constexpr std::uint8_t lo_byte(std::uint32_t v, unsigned shift) noexcept {
  return static_cast<std::uint8_t>((v >> shift) & 0xFFu);
}
// Two's complement of the low `bits` bits of `raw` (1 ≤ bits ≤ 32), without relying on
// implementation-defined unsigned → signed conversion.
constexpr std::int32_t sign_extend(std::uint32_t raw, unsigned bits) noexcept {
  if (bits >= 32u) {
    if ((raw & 0x80000000u) == 0u) return static_cast<std::int32_t>(raw);
    return static_cast<std::int32_t>(raw & 0x7FFFFFFFu) + std::numeric_limits<std::int32_t>::min();
  }
  const std::uint32_t sign = 1u << (bits - 1u);
  return static_cast<std::int32_t>(raw & (sign - 1u)) - static_cast<std::int32_t>(raw & sign);
}
constexpr CanFrame make_frame(std::uint16_t id, std::uint8_t dlc) noexcept {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}
constexpr Result<CanFrame> fail(ProtocolStatus s) noexcept {
  Result<CanFrame> r;
  r.status = s;
  r.value.id = kInvalidId;
  return r;
}
constexpr Result<CanFrame> done(const CanFrame& f) noexcept { return {ProtocolStatus::kOk, f}; }
constexpr bool standard_id(std::uint16_t id) noexcept { return id <= CanFrame::kStandardIdMask; }

// The group a reply must go to and the sender check; see the order in the file comment.
constexpr ProtocolStatus check_addressing(const IdFields& f, std::uint8_t expected_group) noexcept {
  if (!f.is_group || f.receiver_or_group != expected_group) return ProtocolStatus::kUnexpectedGroup;
  return ProtocolStatus::kOk;
}
constexpr std::int32_t position_22(const CanFrame& f, std::uint8_t first) noexcept {
  // Top two bits of the first byte unused (spec §4).
  const std::uint32_t raw = (static_cast<std::uint32_t>(f.data[first] & 0x3Fu) << 16) |
                            (static_cast<std::uint32_t>(f.data[first + 1u]) << 8) |
                            static_cast<std::uint32_t>(f.data[first + 2u]);
  return sign_extend(raw, 22);
}
constexpr void put_position_22(CanFrame& f, std::uint8_t first, std::int32_t counts) noexcept {
  const std::uint32_t u = static_cast<std::uint32_t>(counts) & 0x3FFFFFu;
  f.data[first] = lo_byte(u, 16);
  f.data[first + 1u] = lo_byte(u, 8);
  f.data[first + 2u] = lo_byte(u, 0);
}
constexpr bool position_fits(std::int32_t c) noexcept { return c >= kPositionMin && c <= kPositionMax; }
}  // namespace detail

// The checks every decoder starts with: a data frame with a valid 11-bit id.
constexpr ProtocolStatus check_frame(const CanFrame& f) noexcept {
  if (f.rtr || f.error) return ProtocolStatus::kRtrOrErrorFrame;
  if (!f.valid()) return ProtocolStatus::kInvalidFrame;
  if (f.extended) return ProtocolStatus::kExtendedId;
  return ProtocolStatus::kOk;
}

// ---- host → node -----------------------------------------------------------------------------

// GET property: 1 byte, p & 0x7F. `id` from make_id (to a node or a group).
constexpr Result<CanFrame> encode_get(std::uint16_t id, std::uint8_t property_id) noexcept {
  if (!detail::standard_id(id)) return detail::fail(ProtocolStatus::kInvalidFrame);
  if (property_id > 0x7F) return detail::fail(ProtocolStatus::kValueOutOfRange);
  CanFrame f = detail::make_frame(id, kGetDlc);
  f.data[0] = static_cast<std::uint8_t>(property_id & 0x7Fu);
  return detail::done(f);
}

// SET property = value: 6 bytes, (p & 0x7F) | 0x80, 0, then the value little endian.
constexpr Result<CanFrame> encode_set(std::uint16_t id, std::uint8_t property_id, std::int32_t value) noexcept {
  if (!detail::standard_id(id)) return detail::fail(ProtocolStatus::kInvalidFrame);
  if (property_id > 0x7F) return detail::fail(ProtocolStatus::kValueOutOfRange);
  CanFrame f = detail::make_frame(id, kSetDlc);
  const std::uint32_t u = static_cast<std::uint32_t>(value);  // modular: two's complement bytes
  f.data[0] = static_cast<std::uint8_t>((property_id & 0x7Fu) | 0x80u);
  f.data[1] = 0;
  f.data[2] = detail::lo_byte(u, 0);
  f.data[3] = detail::lo_byte(u, 8);
  f.data[4] = detail::lo_byte(u, 16);
  f.data[5] = detail::lo_byte(u, 24);
  return detail::done(f);
}

// GET P to group 0x404: every WAM puck answers with its position (to group 3).
constexpr Result<CanFrame> encode_get_position(std::uint8_t p_id = kPIdV175) noexcept {
  return encode_get(make_id(node::kHost, group::kAllWamPucks, true), p_id);
}
// GET FT to the F/T sensor (node 8): answered by a force and a torque frame.
constexpr Result<CanFrame> encode_get_ft() noexcept {
  return encode_get(make_id(node::kHost, node::kForceTorque, false), kFtId);
}

// Packed torques: one 8-byte frame to group 0x401 (lower WAM). Byte 0 = T | 0x80, then four
// 14-bit two's complement values, most significant bit first, joint (puck) 1 first:
//   AAAAAAaa aaaaaaBB BBBBbbbb bbbbCCCC CCcccccc ccDDDDDD dddddddd
// Each value must lie within ±kTorqueMax (the conversion below saturates; this does not).
constexpr Result<CanFrame> encode_packed_torques(const std::array<std::int16_t, 4>& units,
                                                 std::uint8_t to_group = group::kLowerWam,
                                                 std::uint8_t t_id = kTIdV175) noexcept {
  const std::uint16_t id = make_id(node::kHost, to_group, true);
  if (!detail::standard_id(id)) return detail::fail(ProtocolStatus::kInvalidFrame);
  if (t_id > 0x7F) return detail::fail(ProtocolStatus::kValueOutOfRange);
  std::uint64_t bits = 0;  // the 56 bits after byte 0
  for (std::size_t i = 0; i < 4; ++i) {
    const std::int32_t v = units[i];
    if (v > kTorqueMax || v < -kTorqueMax) return detail::fail(ProtocolStatus::kValueOutOfRange);
    bits = (bits << 14) | (static_cast<std::uint64_t>(static_cast<std::uint32_t>(v)) & 0x3FFFu);
  }
  CanFrame f = detail::make_frame(id, kPackedTorqueDlc);
  f.data[0] = static_cast<std::uint8_t>(t_id | 0x80u);
  for (unsigned k = 0; k < 7; ++k)
    f.data[k + 1u] = static_cast<std::uint8_t>((bits >> (8u * (6u - k))) & 0xFFu);
  return detail::done(f);
}

// ---- node → host (what the pucks and the simulator's virtual pucks send) ----------------------

// Property reply: 6 bytes to group 6, byte 0 = p | 0x80, byte 1 = 0, value little endian.
constexpr Result<CanFrame> encode_property_reply(std::uint8_t sender, std::uint8_t property_id,
                                                 std::int32_t value) noexcept {
  const std::uint16_t id = make_id(sender, group::kPropertyReply, true);
  if (!detail::standard_id(id)) return detail::fail(ProtocolStatus::kInvalidFrame);
  return encode_set(id, property_id, value);  // the same payload as a SET
}

// Position reply to group 3: 3 bytes (motor), or 6 (motor, then joint encoder), each a 22-bit
// two's complement count, most significant byte first.
constexpr Result<CanFrame> encode_position_reply(std::uint8_t sender, std::int32_t motor_counts) noexcept {
  const std::uint16_t id = make_id(sender, group::kPosition, true);
  if (!detail::standard_id(id)) return detail::fail(ProtocolStatus::kInvalidFrame);
  if (!detail::position_fits(motor_counts)) return detail::fail(ProtocolStatus::kValueOutOfRange);
  CanFrame f = detail::make_frame(id, kPositionReplyDlc);
  detail::put_position_22(f, 0, motor_counts);
  return detail::done(f);
}
constexpr Result<CanFrame> encode_position_reply(std::uint8_t sender, std::int32_t motor_counts,
                                                 std::int32_t joint_encoder_counts) noexcept {
  const std::uint16_t id = make_id(sender, group::kPosition, true);
  if (!detail::standard_id(id)) return detail::fail(ProtocolStatus::kInvalidFrame);
  if (!detail::position_fits(motor_counts) || !detail::position_fits(joint_encoder_counts))
    return detail::fail(ProtocolStatus::kValueOutOfRange);
  CanFrame f = detail::make_frame(id, kPositionReplyWithJointDlc);
  detail::put_position_22(f, 0, motor_counts);
  detail::put_position_22(f, 3, joint_encoder_counts);
  return detail::done(f);
}

enum class FtQuantity : std::uint8_t { kForce, kTorque, kAccel };
constexpr std::uint8_t ft_reply_group(FtQuantity q) noexcept {
  return q == FtQuantity::kForce ? group::kFtForce : q == FtQuantity::kTorque ? group::kFtTorque : group::kFtAccel;
}

// F/T reply from node 8: three int16 little endian, 6 bytes, to group 10, 11 or 12.
constexpr Result<CanFrame> encode_ft_reply(FtQuantity q, const std::array<std::int16_t, 3>& raw) noexcept {
  CanFrame f = detail::make_frame(make_id(node::kForceTorque, ft_reply_group(q), true), kFtReplyDlc);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::uint32_t u = static_cast<std::uint32_t>(static_cast<std::uint16_t>(raw[i]));
    f.data[2 * i] = detail::lo_byte(u, 0);
    f.data[2 * i + 1] = detail::lo_byte(u, 8);
  }
  return detail::done(f);
}

// ---- decoders ---------------------------------------------------------------------------------

inline constexpr std::uint8_t kAnySender = 0xFF;

struct RawPropertyReply {
  std::uint8_t sender = 0;
  std::uint8_t property_id = 0;
  std::int32_t value = 0;
};

// A property reply (group 6), 6 or 4 bytes: byte 0 = p | 0x80, byte 1 = 0, the value little
// endian and sign-extended from the top bit of the last byte. Any sender but the host, or only
// `expected_sender`.
constexpr Result<RawPropertyReply> decode_property_reply_raw(const CanFrame& f,
                                                             std::uint8_t expected_sender = kAnySender) noexcept {
  Result<RawPropertyReply> r;
  if ((r.status = check_frame(f)) != ProtocolStatus::kOk) return r;
  const IdFields id = decode_id(f.id);
  if ((r.status = detail::check_addressing(id, group::kPropertyReply)) != ProtocolStatus::kOk) return r;
  if (id.sender == node::kHost || (expected_sender != kAnySender && id.sender != expected_sender))
    return {ProtocolStatus::kUnexpectedSender, {}};
  if (f.dlc != kPropertyReplyDlc && f.dlc != kPropertyReplyShortDlc) return {ProtocolStatus::kWrongLength, {}};
  if ((f.data[0] & 0x80u) == 0u || f.data[1] != 0u) return {ProtocolStatus::kMalformed, {}};
  std::uint32_t raw = 0;
  for (std::uint8_t i = 2; i < f.dlc; ++i) raw |= static_cast<std::uint32_t>(f.data[i]) << (8u * (i - 2u));
  r.value.sender = id.sender;
  r.value.property_id = static_cast<std::uint8_t>(f.data[0] & 0x7Fu);
  r.value.value = detail::sign_extend(raw, 8u * (f.dlc - 2u));
  return r;
}

struct PropertyReply {
  std::uint8_t sender = 0;
  Property property = Property::kVers;
  std::uint8_t property_id = 0;
  std::int32_t value = 0;
};

// The same, with the property named from the sender's table (ROLE, VERS): an id the table does
// not list is kUnknownProperty.
constexpr Result<PropertyReply> decode_property_reply(const CanFrame& f, Role role, std::uint32_t version,
                                                      std::uint8_t expected_sender = kAnySender) noexcept {
  const Result<RawPropertyReply> raw = decode_property_reply_raw(f, expected_sender);
  if (!raw.ok()) return {raw.status, {}};
  const Result<Property> p = property_from_id(raw.value.property_id, role, version);
  if (!p.ok()) return {p.status, {}};
  return {ProtocolStatus::kOk, PropertyReply{raw.value.sender, p.value, raw.value.property_id, raw.value.value}};
}

struct PositionReply {
  std::uint8_t sender = 0;
  bool has_motor = false;          // group 3
  std::int32_t motor_counts = 0;
  bool has_joint_encoder = false;  // group 3 with 6 bytes, or group 7
  std::int32_t joint_encoder_counts = 0;
};

// A position reply from motor puck 1..num_pucks: group 3 with 3 bytes (motor) or 6 (motor,
// then joint encoder), or group 7 with 3 bytes (joint encoder).
constexpr Result<PositionReply> decode_position_reply(const CanFrame& f,
                                                      std::uint8_t num_pucks = wam4::kJoints) noexcept {
  Result<PositionReply> r;
  if ((r.status = check_frame(f)) != ProtocolStatus::kOk) return r;
  const IdFields id = decode_id(f.id);
  const bool secondary = id.is_group && id.receiver_or_group == group::kSecondaryPosition;
  if (!secondary && (r.status = detail::check_addressing(id, group::kPosition)) != ProtocolStatus::kOk) return r;
  if (id.sender < node::kPuck1 || id.sender > num_pucks) return {ProtocolStatus::kUnexpectedSender, {}};
  r.value.sender = id.sender;
  if (secondary) {
    if (f.dlc != kPositionReplyDlc) return {ProtocolStatus::kWrongLength, {}};
    r.value.has_joint_encoder = true;
    r.value.joint_encoder_counts = detail::position_22(f, 0);
    return r;
  }
  if (f.dlc != kPositionReplyDlc && f.dlc != kPositionReplyWithJointDlc) return {ProtocolStatus::kWrongLength, {}};
  r.value.has_motor = true;
  r.value.motor_counts = detail::position_22(f, 0);
  if (f.dlc == kPositionReplyWithJointDlc) {
    r.value.has_joint_encoder = true;
    r.value.joint_encoder_counts = detail::position_22(f, 3);
  }
  return r;
}

// A packed-torque frame as a virtual puck sees it: from the host to `to_group`, 8 bytes,
// byte 0 = T | 0x80 (a different byte 0 is another property: kUnknownProperty). A 14-bit value
// of −8192 is not a command (kValueOutOfRange).
constexpr Result<std::array<std::int16_t, 4>> decode_packed_torques(
    const CanFrame& f, std::uint8_t to_group = group::kLowerWam,
    std::uint8_t t_id = kTIdV175) noexcept {
  Result<std::array<std::int16_t, 4>> r;
  if ((r.status = check_frame(f)) != ProtocolStatus::kOk) return r;
  const IdFields id = decode_id(f.id);
  if ((r.status = detail::check_addressing(id, to_group)) != ProtocolStatus::kOk) return r;
  if (id.sender != node::kHost) return {ProtocolStatus::kUnexpectedSender, {}};
  if (f.dlc != kPackedTorqueDlc) return {ProtocolStatus::kWrongLength, {}};
  if (f.data[0] != static_cast<std::uint8_t>((t_id & 0x7Fu) | 0x80u)) return {ProtocolStatus::kUnknownProperty, {}};
  std::uint64_t bits = 0;
  for (std::size_t k = 1; k < kPackedTorqueDlc; ++k) bits = (bits << 8) | f.data[k];
  for (std::size_t i = 0; i < 4; ++i) {
    const auto raw = static_cast<std::uint32_t>((bits >> (14u * (3u - i))) & 0x3FFFu);
    const std::int32_t v = detail::sign_extend(raw, 14);
    if (v < -kTorqueMax) return {ProtocolStatus::kValueOutOfRange, {}};
    r.value[i] = static_cast<std::int16_t>(v);
  }
  return r;
}

// The one value a puck with this PIDX (1..4) takes from a packed-torque frame.
constexpr Result<std::int16_t> decode_packed_torque_slot(const CanFrame& f, std::int32_t pidx,
                                                         std::uint8_t to_group = group::kLowerWam,
                                                         std::uint8_t t_id = kTIdV175) noexcept {
  if (pidx < 1 || pidx > 4) return {ProtocolStatus::kValueOutOfRange, 0};
  const Result<std::array<std::int16_t, 4>> all = decode_packed_torques(f, to_group, t_id);
  if (!all.ok()) return {all.status, 0};
  return {ProtocolStatus::kOk, all.value[static_cast<std::size_t>(pidx - 1)]};
}

struct FtReply {
  FtQuantity quantity = FtQuantity::kForce;
  std::array<std::int16_t, 3> raw{};  // x, y, z
  bool has_extra_byte = false;        // force/torque frames may carry a 7th byte
  std::uint8_t extra_byte = 0;
};

// A reply of the F/T sensor (node 8): force (group 10) or torque (group 11), 6 or 7 bytes, or
// acceleration (group 12), 6 bytes; three int16 little endian.
constexpr Result<FtReply> decode_ft_reply(const CanFrame& f) noexcept {
  Result<FtReply> r;
  if ((r.status = check_frame(f)) != ProtocolStatus::kOk) return r;
  const IdFields id = decode_id(f.id);
  if (!id.is_group) return {ProtocolStatus::kUnexpectedGroup, {}};
  switch (id.receiver_or_group) {
    case group::kFtForce: r.value.quantity = FtQuantity::kForce; break;
    case group::kFtTorque: r.value.quantity = FtQuantity::kTorque; break;
    case group::kFtAccel: r.value.quantity = FtQuantity::kAccel; break;
    default: return {ProtocolStatus::kUnexpectedGroup, {}};
  }
  if (id.sender != node::kForceTorque) return {ProtocolStatus::kUnexpectedSender, {}};
  const bool long_ok = r.value.quantity != FtQuantity::kAccel && f.dlc == kFtReplyLongDlc;
  if (f.dlc != kFtReplyDlc && !long_ok) return {ProtocolStatus::kWrongLength, {}};
  for (std::size_t i = 0; i < 3; ++i) {
    const std::uint32_t u = static_cast<std::uint32_t>(f.data[2 * i]) | (static_cast<std::uint32_t>(f.data[2 * i + 1]) << 8);
    r.value.raw[i] = static_cast<std::int16_t>(detail::sign_extend(u, 16));
  }
  if (long_ok) {
    r.value.has_extra_byte = true;
    r.value.extra_byte = f.data[6];
  }
  return r;
}

// F/T scaling (spec §4): force = raw/256 N, torque = raw/4096 N·m, acceleration = raw/1024 g.
inline constexpr double kFtForceLsbPerN = 256.0;
inline constexpr double kFtTorqueLsbPerNm = 4096.0;
inline constexpr double kFtAccelLsbPerG = 1024.0;

// An integer from a frame in the scalar S: for float (and double) a direct conversion, exact up
// to 2^24 (a single instruction on the M4F; through double it would be two libgcc calls in the
// tick); other scalars (fixed point) through double.
template <typename S>
S from_count(std::int32_t v) noexcept {
  if constexpr (std::is_floating_point<S>::value) return static_cast<S>(v);
  else return sc<S>(static_cast<double>(v));
}

// The reply in N, N·m or g (by its quantity).
template <typename S>
Vec3<S> ft_value(const FtReply& r) {
  const double lsb = r.quantity == FtQuantity::kForce    ? kFtForceLsbPerN
                     : r.quantity == FtQuantity::kTorque ? kFtTorqueLsbPerNm
                                                         : kFtAccelLsbPerG;
  const S scale = sc<S>(1.0 / lsb);  // a power of two: exact in any binary floating type
  return Vec3<S>(from_count<S>(r.raw[0]) * scale, from_count<S>(r.raw[1]) * scale, from_count<S>(r.raw[2]) * scale);
}

// =============================================================================================
// Units of the 4-DOF WAM (spec §3): joint ↔ motor (Transmission, sensing.h) ↔ puck.
//   puck position [counts] = CTS/2π · motor angle [rad]
//   puck torque [units]    = IPNM · motor torque [N·m], 14-bit, saturated at ±8191
// =============================================================================================

// Per-puck constants as the pucks report them (CTS and IPNM properties). Defaults: spec §3.
struct PuckUnits {
  std::array<std::int32_t, 4> cts{4096, 4096, 4096, 4096};  // encoder counts per motor revolution
  std::array<std::int32_t, 4> ipnm{2700, 2562, 2562, 2700};  // puck torque units per motor N·m
};

// Puck torques with the pucks (bit i = puck i+1 = motor i+1) whose value was saturated. On the
// WAM, motors 2 and 3 both drive joints 2 and 3 through the differential, so a saturated motor
// 2 or 3 limits both joints. status: kOk, or kValueOutOfRange when a torque was not finite
// (then every unit is 0).
struct PuckTorques {
  std::array<std::int16_t, 4> units{};
  std::uint8_t saturated = 0;
  ProtocolStatus status = ProtocolStatus::kOk;
  bool saturated_at(int puck_index) const noexcept { return ((saturated >> puck_index) & 1u) != 0u; }
};

// Motor positions in counts. status: kOk, or kValueOutOfRange when a count was not finite (then
// 0) or outside the 22 bits of a position reply (then clamped to kPositionMin/kPositionMax).
struct PuckPositions {
  std::array<std::int32_t, 4> counts{};
  ProtocolStatus status = ProtocolStatus::kOk;
};

template <typename S>
class PuckConversion {
 public:
  static constexpr int N = wam4::kJoints;

  PuckConversion() { configure(make_wam4_transmission<S>(), PuckUnits{}); }

  // CTS and IPNM must be positive; otherwise returns false and keeps the previous settings.
  bool configure(const Transmission<S, N>& t, const PuckUnits& u) {
    for (std::size_t i = 0; i < 4; ++i)
      if (u.cts[i] <= 0 || u.ipnm[i] <= 0) return false;
    t_ = t;
    for (int i = 0; i < N; ++i) {
      const auto k = static_cast<std::size_t>(i);
      counts_per_rad_(i) = sc<S>(static_cast<double>(u.cts[k]) / kTwoPi);
      rad_per_count_(i) = sc<S>(kTwoPi / static_cast<double>(u.cts[k]));
      ipnm_(i) = sc<S>(static_cast<double>(u.ipnm[k]));
    }
    return true;
  }

  const Transmission<S, N>& transmission() const { return t_; }

  // Motor angle (rad) → counts, rounded to nearest.
  PuckPositions motor_angle_to_counts(const Vec<S, N>& motor_rad) const {
    PuckPositions out;
    for (int i = 0; i < N; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const S x = motor_rad(i) * counts_per_rad_(i);
      if (!isfinite_<S>(x)) {
        out.counts[k] = 0;
        out.status = ProtocolStatus::kValueOutOfRange;
        continue;
      }
      const double d = ScalarMath<S>::to_double(x);
      if (!(d < kPositionMax + 0.5)) {
        out.counts[k] = kPositionMax;
        out.status = ProtocolStatus::kValueOutOfRange;
      } else if (!(d > kPositionMin - 0.5)) {
        out.counts[k] = kPositionMin;
        out.status = ProtocolStatus::kValueOutOfRange;
      } else {
        out.counts[k] = round_nearest(d);
      }
    }
    return out;
  }
  // Joint angle (rad) → motor angle (j2mp) → counts.
  PuckPositions joint_to_counts(const Vec<S, N>& q_rad) const { return motor_angle_to_counts(t_.motor_angle(q_rad)); }

  Vec<S, N> counts_to_motor_angle(const std::array<std::int32_t, 4>& counts) const {
    Vec<S, N> m;
    for (int i = 0; i < N; ++i) m(i) = from_count<S>(counts[static_cast<std::size_t>(i)]) * rad_per_count_(i);
    return m;
  }
  // Counts → motor angle → joint angle (m2jp).
  Vec<S, N> counts_to_joint(const std::array<std::int32_t, 4>& counts) const {
    return t_.joint_angle(counts_to_motor_angle(counts));
  }

  // Motor torque (N·m) → puck units, rounded to nearest and saturated at ±8191: a puck is
  // flagged when the nearest integer lies beyond ±8191.
  PuckTorques motor_torque_to_puck(const Vec<S, N>& tau_motor_nm) const {
    PuckTorques out;
    for (int i = 0; i < N; ++i) {
      const S x = tau_motor_nm(i) * ipnm_(i);
      if (!isfinite_<S>(x)) {
        out = PuckTorques{};
        out.status = ProtocolStatus::kValueOutOfRange;
        return out;
      }
      std::int32_t v;
      if constexpr (std::is_floating_point<S>::value) {  // in S: no double in the master's tick
        const S lim = static_cast<S>(kTorqueMax) + S(0.5);  // 8191.5, exact
        if (!(x < lim)) {
          v = kTorqueMax;
          out.saturated = static_cast<std::uint8_t>(out.saturated | (1u << i));
        } else if (!(x > -lim)) {
          v = -kTorqueMax;
          out.saturated = static_cast<std::uint8_t>(out.saturated | (1u << i));
        } else {
          v = round_nearest_floating(x);
        }
      } else {
        const double d = ScalarMath<S>::to_double(x);
        if (!(d < kTorqueMax + 0.5)) {
          v = kTorqueMax;
          out.saturated = static_cast<std::uint8_t>(out.saturated | (1u << i));
        } else if (!(d > -kTorqueMax - 0.5)) {
          v = -kTorqueMax;
          out.saturated = static_cast<std::uint8_t>(out.saturated | (1u << i));
        } else {
          v = round_nearest(d);
        }
      }
      out.units[static_cast<std::size_t>(i)] = static_cast<std::int16_t>(v);
    }
    return out;
  }
  // Joint torque (N·m) → motor torque (j2mt) → puck units.
  PuckTorques joint_torque_to_puck(const Vec<S, N>& tau_joint_nm) const {
    return motor_torque_to_puck(t_.motor_torque(tau_joint_nm));
  }

  // Puck units → motor torque (N·m) → joint torque (j2mpᵀ): what a virtual puck applies.
  Vec<S, N> puck_to_motor_torque(const std::array<std::int16_t, 4>& units) const {
    Vec<S, N> m;
    for (int i = 0; i < N; ++i) m(i) = sc<S>(static_cast<double>(units[static_cast<std::size_t>(i)])) / ipnm_(i);
    return m;
  }
  Vec<S, N> puck_to_joint_torque(const std::array<std::int16_t, 4>& units) const {
    return t_.joint_torque(puck_to_motor_torque(units));
  }

 private:
  static constexpr double kTwoPi = 6.283185307179586;
  // Nearest integer, halves away from zero; |d| < 2^31 − 1 (the callers clamp first). In double
  // so that a float one ulp below 0.5 does not round up, as float(x + 0.5f) would.
  static std::int32_t round_nearest(double d) noexcept {
    return static_cast<std::int32_t>(d >= 0.0 ? d + 0.5 : d - 0.5);
  }
  // The same in a floating S without double and without x + 0.5 (which rounds a value one ulp
  // below a half up): truncate, then compare the exact remainder with a half; |x| < 2^23.
  template <typename F>
  static std::int32_t round_nearest_floating(F x) noexcept {
    const std::int32_t t = static_cast<std::int32_t>(x);  // toward zero
    const F frac = x - static_cast<F>(t);               // exact
    return frac >= F(0.5) ? t + 1 : (frac <= F(-0.5) ? t - 1 : t);
  }

  Transmission<S, N> t_;
  Vec<S, N> counts_per_rad_;
  Vec<S, N> rad_per_count_;
  Vec<S, N> ipnm_;
};

// =============================================================================================
// Bus budget (spec §5)
// =============================================================================================

// Bits on the wire of one classic data frame with an 11-bit id and `dlc` data bytes, 3-bit
// interframe space included. A DLC code above 8 carries 8 bytes (ISO 11898-1).
constexpr std::uint32_t frame_bits_unstuffed(std::uint8_t dlc) noexcept {
  const std::uint32_t s = dlc > CanFrame::kMaxDlc ? CanFrame::kMaxDlc : dlc;
  return 8u * s + 47u;
}
// ... with worst-case bit stuffing: 8s + 47 + ⌊(34 + 8s − 1)/4⌋ (spec §5).
constexpr std::uint32_t frame_bits_worst_case(std::uint8_t dlc) noexcept {
  const std::uint32_t s = dlc > CanFrame::kMaxDlc ? CanFrame::kMaxDlc : dlc;
  return frame_bits_unstuffed(dlc) + (34u + 8u * s - 1u) / 4u;
}

struct BusBits {
  std::uint32_t unstuffed = 0;
  std::uint32_t worst_case = 0;
  std::uint32_t frames = 0;
};

constexpr BusBits add_frame(BusBits b, std::uint8_t dlc, std::uint32_t count = 1) noexcept {
  b.unstuffed += count * frame_bits_unstuffed(dlc);
  b.worst_case += count * frame_bits_worst_case(dlc);
  b.frames += count;
  return b;
}

// One hybrid control cycle (spec §5): GET P, one position reply per puck, [GET FT, force and
// torque replies,] one packed-torque frame.
constexpr BusBits hybrid_cycle_bits(std::uint8_t num_pucks = wam4::kJoints, bool with_force_sensor = true) noexcept {
  BusBits b;
  b = add_frame(b, kGetDlc);                       // GET P to 0x404
  b = add_frame(b, kPositionReplyDlc, num_pucks);  // one 3-byte position reply per puck
  if (with_force_sensor) {
    b = add_frame(b, kGetDlc);          // GET FT to node 8
    b = add_frame(b, kFtReplyDlc, 2u);  // force and torque replies
  }
  b = add_frame(b, kPackedTorqueDlc);  // packed torques to 0x401
  return b;
}

inline constexpr double kBarrettBitRateBps = 1.0e6;  // spec §4

// Time on the bus, µs.
constexpr double bus_time_us(std::uint32_t bits, double bit_rate_bps = kBarrettBitRateBps) noexcept {
  return static_cast<double>(bits) * 1.0e6 / bit_rate_bps;
}
// Fraction of the bus's time taken by `bits_per_cycle` repeated at `cycle_rate_hz`.
constexpr double bus_load(std::uint32_t bits_per_cycle, double cycle_rate_hz,
                          double bit_rate_bps = kBarrettBitRateBps) noexcept {
  return static_cast<double>(bits_per_cycle) * cycle_rate_hz / bit_rate_bps;
}
// The highest cycle rate the bus can carry (load 1).
constexpr double max_cycle_rate_hz(std::uint32_t bits_per_cycle, double bit_rate_bps = kBarrettBitRateBps) noexcept {
  return bit_rate_bps / static_cast<double>(bits_per_cycle);
}

}  // namespace wam::can
