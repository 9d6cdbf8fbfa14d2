// libFuzzer target: the puck protocol's decoders and encoders (puck_codec.h, puck_ids.h) and the
// unit conversion (puck_units.h), on arbitrary frames, parameters and values.
// Invariants: a decoder that says ok saw a valid 11-bit data frame of the right group, sender
// and length, and its values lie in their fields' ranges; where an encoder exists, encoding the
// decoded message gives the frame back (decode(encode(x)) == x the other way round); a failed
// encoder returns an invalid frame; the conversion never yields a torque beyond ±8191 or a
// position beyond 22 bits, and reports non-finite input instead of passing it on.
#include <cmath>
#include <cstdint>

#include "fuzz_support.h"
#include "wam/can/puck_protocol.h"

namespace {

using namespace wam;
using namespace wam::can;
using wam::fuzz::Input;

bool same_bytes(const CanFrame& a, const CanFrame& b, std::uint8_t n) {
  for (std::uint8_t i = 0; i < n; ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}

// A frame that check_frame accepted: the checks every decoder starts with.
void check_data_frame(const CanFrame& f) {
  WAM_FUZZ_CHECK(check_frame(f) == ProtocolStatus::kOk);
  WAM_FUZZ_CHECK(f.valid() && !f.rtr && !f.error && !f.extended && f.id <= 0x7FFu);
}

void decoders(const CanFrame& f, Input& in) {
  const ProtocolStatus cf = check_frame(f);
  WAM_FUZZ_CHECK((cf == ProtocolStatus::kOk) == (f.valid() && !f.rtr && !f.error && !f.extended));
  const IdFields id = decode_id(f.id);
  WAM_FUZZ_CHECK(id.sender <= node::kMax && id.receiver_or_group <= node::kMax);
  if (cf == ProtocolStatus::kOk) WAM_FUZZ_CHECK(make_id(id.sender, id.receiver_or_group, id.is_group) == f.id);

  // Property replies, raw and by table.
  const std::uint8_t expected = in.flag() ? kAnySender : static_cast<std::uint8_t>(in.u8() & 0x3Fu);
  const Result<RawPropertyReply> raw = decode_property_reply_raw(f, expected);
  if (raw.ok()) {
    check_data_frame(f);
    WAM_FUZZ_CHECK(id.is_group && id.receiver_or_group == group::kPropertyReply);
    WAM_FUZZ_CHECK(raw.value.sender == id.sender && raw.value.sender != node::kHost);
    WAM_FUZZ_CHECK(expected == kAnySender || raw.value.sender == expected);
    WAM_FUZZ_CHECK(f.dlc == kPropertyReplyDlc || f.dlc == kPropertyReplyShortDlc);
    WAM_FUZZ_CHECK(raw.value.property_id <= 0x7F);
    if (f.dlc == kPropertyReplyShortDlc) WAM_FUZZ_CHECK(raw.value.value >= -32768 && raw.value.value <= 32767);
    const Result<CanFrame> back = encode_property_reply(raw.value.sender, raw.value.property_id, raw.value.value);
    WAM_FUZZ_CHECK(back.ok() && back.value.id == f.id && back.value.valid());
    if (f.dlc == kPropertyReplyDlc) WAM_FUZZ_CHECK(back.value == f);
    else WAM_FUZZ_CHECK(same_bytes(back.value, f, 4));  // the short form: the same first four bytes
  }
  const Role roles[] = {Role::kMotorPuck, Role::kSafetyModule, Role::kHand, Role::kForceTorque};
  const Role role = roles[in.u8() & 3u];
  const std::uint32_t version = in.flag() ? in.u32() : in.u8();
  const Result<PropertyReply> named = decode_property_reply(f, role, version, expected);
  if (named.ok()) {
    WAM_FUZZ_CHECK(raw.ok() && named.value.property_id == raw.value.property_id &&
                   named.value.value == raw.value.value && named.value.sender == raw.value.sender);
    const Result<std::uint8_t> pid = property_id(named.value.property, role, version);
    WAM_FUZZ_CHECK(pid.ok() && pid.value == named.value.property_id);
  } else if (raw.ok()) {
    WAM_FUZZ_CHECK(!property_from_id(raw.value.property_id, role, version).ok());
  }

  // Position replies.
  const std::uint8_t num_pucks = in.u8();
  const Result<PositionReply> pos = decode_position_reply(f, num_pucks);
  if (pos.ok()) {
    check_data_frame(f);
    WAM_FUZZ_CHECK(pos.value.sender == id.sender && pos.value.sender >= 1 && pos.value.sender <= num_pucks);
    WAM_FUZZ_CHECK(pos.value.has_motor || pos.value.has_joint_encoder);
    WAM_FUZZ_CHECK(pos.value.motor_counts >= kPositionMin && pos.value.motor_counts <= kPositionMax);
    WAM_FUZZ_CHECK(pos.value.joint_encoder_counts >= kPositionMin && pos.value.joint_encoder_counts <= kPositionMax);
    if (pos.value.has_motor) {
      WAM_FUZZ_CHECK(id.receiver_or_group == group::kPosition);
      const Result<CanFrame> back =
          pos.value.has_joint_encoder
              ? encode_position_reply(pos.value.sender, pos.value.motor_counts, pos.value.joint_encoder_counts)
              : encode_position_reply(pos.value.sender, pos.value.motor_counts);
      WAM_FUZZ_CHECK(back.ok() && back.value.id == f.id && back.value.dlc == f.dlc);
      // The top two bits of each count's first byte are unused: equal but for those.
      for (std::uint8_t i = 0; i < f.dlc; ++i) {
        const std::uint8_t mask = (i % 3 == 0) ? 0x3Fu : 0xFFu;
        WAM_FUZZ_CHECK((back.value.data[i] & mask) == (f.data[i] & mask));
      }
    } else {
      WAM_FUZZ_CHECK(id.receiver_or_group == group::kSecondaryPosition && f.dlc == kPositionReplyDlc);
    }
  }

  // Packed torques, the whole frame and one slot.
  const std::uint8_t to_group = in.flag() ? group::kLowerWam : static_cast<std::uint8_t>(in.u8() & 0x3Fu);
  const std::uint8_t t_id = in.flag() ? kTIdV175 : in.u8();
  const Result<std::array<std::int16_t, 4>> pt = decode_packed_torques(f, to_group, t_id);
  if (pt.ok()) {
    check_data_frame(f);
    WAM_FUZZ_CHECK(f.dlc == kPackedTorqueDlc && id.sender == node::kHost && id.is_group && id.receiver_or_group == to_group);
    for (std::int16_t v : pt.value) WAM_FUZZ_CHECK(v >= -kTorqueMax && v <= kTorqueMax);
    if (t_id <= 0x7F) {
      const Result<CanFrame> back = encode_packed_torques(pt.value, to_group, t_id);
      WAM_FUZZ_CHECK(back.ok() && back.value == f);
    }
  }
  const std::int32_t pidx = static_cast<std::int32_t>(in.u8() % 7u) - 1;  // -1..5
  const Result<std::int16_t> slot = decode_packed_torque_slot(f, pidx, to_group, t_id);
  if (pidx >= 1 && pidx <= 4) {
    WAM_FUZZ_CHECK(slot.status == pt.status);
    if (slot.ok()) WAM_FUZZ_CHECK(slot.value == pt.value[static_cast<std::size_t>(pidx - 1)]);
  } else {
    WAM_FUZZ_CHECK(slot.status == ProtocolStatus::kValueOutOfRange);
  }

  // F/T replies and their values.
  const Result<FtReply> ft = decode_ft_reply(f);
  if (ft.ok()) {
    check_data_frame(f);
    WAM_FUZZ_CHECK(id.sender == node::kForceTorque && id.is_group &&
                   id.receiver_or_group == ft_reply_group(ft.value.quantity));
    WAM_FUZZ_CHECK(f.dlc == kFtReplyDlc || (f.dlc == kFtReplyLongDlc && ft.value.quantity != FtQuantity::kAccel));
    WAM_FUZZ_CHECK(ft.value.has_extra_byte == (f.dlc == kFtReplyLongDlc));
    const Result<CanFrame> back = encode_ft_reply(ft.value.quantity, ft.value.raw);
    WAM_FUZZ_CHECK(back.ok() && back.value.id == f.id && same_bytes(back.value, f, kFtReplyDlc));
    const Vec3<double> vd = ft_value<double>(ft.value);
    const Vec3<float> vf = ft_value<float>(ft.value);
    for (int i = 0; i < 3; ++i) {
      WAM_FUZZ_CHECK(std::isfinite(vd(i)) && std::abs(vd(i)) <= 32768.0 / 256.0);
      WAM_FUZZ_CHECK(static_cast<double>(vf(i)) == vd(i));  // a power-of-two scale: exact in float
    }
  }
}

void encoders(Input& in) {
  const std::uint16_t id = in.u16();
  const std::uint8_t pid = in.u8();
  const std::int32_t value = in.i32();
  const Result<CanFrame> get = encode_get(id, pid);
  WAM_FUZZ_CHECK(get.ok() == (id <= 0x7FFu && pid <= 0x7F));
  WAM_FUZZ_CHECK(get.ok() == get.value.valid());  // a failed encoder's frame cannot go on the wire
  if (get.ok()) WAM_FUZZ_CHECK(get.value.dlc == kGetDlc && get.value.data[0] == pid && get.value.id == id);
  const Result<CanFrame> set = encode_set(id, pid, value);
  WAM_FUZZ_CHECK(set.ok() == (id <= 0x7FFu && pid <= 0x7F) && set.ok() == set.value.valid());
  if (set.ok()) {
    // A SET's payload is a property reply's: decode it as one when the id makes it one.
    CanFrame as_reply = set.value;
    const std::uint8_t sender = static_cast<std::uint8_t>(1u + (id % 31u));
    as_reply.id = make_id(sender, group::kPropertyReply, true);
    const Result<RawPropertyReply> r = decode_property_reply_raw(as_reply);
    WAM_FUZZ_CHECK(r.ok() && r.value.value == value && r.value.property_id == pid && r.value.sender == sender);
  }
  const std::uint8_t sender = in.u8();
  const std::int32_t motor = in.flag() ? static_cast<std::int32_t>(in.range(0, (1u << 22) - 1u)) + kPositionMin : in.i32();
  const std::int32_t joint = in.flag() ? static_cast<std::int32_t>(in.range(0, (1u << 22) - 1u)) + kPositionMin : in.i32();
  const bool fits = motor >= kPositionMin && motor <= kPositionMax;
  const bool both_fit = fits && joint >= kPositionMin && joint <= kPositionMax;
  const Result<CanFrame> p3 = encode_position_reply(sender, motor);
  WAM_FUZZ_CHECK(p3.ok() == (sender <= node::kMax && fits) && p3.ok() == p3.value.valid());
  const Result<CanFrame> p6 = encode_position_reply(sender, motor, joint);
  WAM_FUZZ_CHECK(p6.ok() == (sender <= node::kMax && both_fit) && p6.ok() == p6.value.valid());
  if (sender >= 1 && sender <= wam4::kJoints) {
    if (p3.ok()) {
      const Result<PositionReply> d = decode_position_reply(p3.value);
      WAM_FUZZ_CHECK(d.ok() && d.value.has_motor && !d.value.has_joint_encoder && d.value.motor_counts == motor);
    }
    if (p6.ok()) {
      const Result<PositionReply> d = decode_position_reply(p6.value);
      WAM_FUZZ_CHECK(d.ok() && d.value.motor_counts == motor && d.value.has_joint_encoder &&
                     d.value.joint_encoder_counts == joint);
    }
  }
  std::array<std::int16_t, 4> units{};
  bool in_range = true;
  for (auto& u : units) {
    u = in.flag() ? static_cast<std::int16_t>(static_cast<std::int32_t>(in.range(0, 2 * kTorqueMax)) - kTorqueMax)
                  : static_cast<std::int16_t>(in.u16());
    in_range = in_range && u >= -kTorqueMax && u <= kTorqueMax;
  }
  const Result<CanFrame> pt = encode_packed_torques(units);
  WAM_FUZZ_CHECK(pt.ok() == in_range && pt.ok() == pt.value.valid());
  if (pt.ok()) {
    const Result<std::array<std::int16_t, 4>> d = decode_packed_torques(pt.value);
    WAM_FUZZ_CHECK(d.ok() && d.value == units);
  }
  std::array<std::int16_t, 3> raw{};
  for (auto& r : raw) r = static_cast<std::int16_t>(in.u16());
  const FtQuantity q = static_cast<FtQuantity>(in.u8() % 3u);
  const Result<CanFrame> ft = encode_ft_reply(q, raw);
  const Result<FtReply> d = decode_ft_reply(ft.value);
  WAM_FUZZ_CHECK(ft.ok() && d.ok() && d.value.quantity == q && d.value.raw == raw && !d.value.has_extra_byte);
  // sign_extend stays within its width.
  const unsigned bits = 1u + in.u8() % 32u;
  const std::int32_t s = detail::sign_extend(in.u32(), bits);
  const std::int64_t half = std::int64_t{1} << (bits - 1u);
  WAM_FUZZ_CHECK(s >= -half && s < half);
  // Property values → enums.
  const std::int32_t v = in.i32();
  WAM_FUZZ_CHECK(decode_stat(v).ok() == (v >= 0 && v <= 2));
  WAM_FUZZ_CHECK(decode_motor_mode(v).ok() == (v >= 0 && v <= 5));
  WAM_FUZZ_CHECK(decode_safety_mode(v).ok() == (v >= 0 && v <= 2));
  const Result<Role> role = decode_role(v);
  if (role.ok()) WAM_FUZZ_CHECK(static_cast<std::int32_t>(role.value) == (v & kRoleMask));
}

template <typename S>
void conversion(Input& in) {
  PuckConversion<S> conv;
  PuckUnits u;
  const bool custom = in.flag();
  if (custom) {
    for (auto& c : u.cts) c = in.flag() ? in.i32() : static_cast<std::int32_t>(in.range(1, 1u << 24));
    for (auto& c : u.ipnm) c = in.flag() ? in.i32() : static_cast<std::int32_t>(in.range(1, 1u << 20));
  }
  bool positive = true;
  for (std::size_t i = 0; i < 4; ++i) positive = positive && u.cts[i] > 0 && u.ipnm[i] > 0;
  WAM_FUZZ_CHECK(conv.configure(make_wam4_transmission<S>(), u) == positive);
  Vec<S, 4> tau, q;
  for (int i = 0; i < 4; ++i) tau(i) = static_cast<S>(in.flag() ? in.any_double() : in.unit(-40.0, 40.0));
  for (int i = 0; i < 4; ++i) q(i) = static_cast<S>(in.flag() ? in.any_double() : in.unit(-4.0, 4.0));
  const PuckTorques pt = conv.joint_torque_to_puck(tau);
  bool finite_tau = true;
  for (int i = 0; i < 4; ++i) finite_tau = finite_tau && std::isfinite(static_cast<double>(tau(i)));
  for (std::int16_t v : pt.units) WAM_FUZZ_CHECK(v >= -kTorqueMax && v <= kTorqueMax);
  if (pt.status != ProtocolStatus::kOk) {
    WAM_FUZZ_CHECK(pt.status == ProtocolStatus::kValueOutOfRange && pt.saturated == 0);
    for (std::int16_t v : pt.units) WAM_FUZZ_CHECK(v == 0);
  }
  if (!finite_tau) WAM_FUZZ_CHECK(pt.status == ProtocolStatus::kValueOutOfRange);
  WAM_FUZZ_CHECK(encode_packed_torques(pt.units).ok());
  const Vec<S, 4> back = conv.puck_to_joint_torque(pt.units);
  for (int i = 0; i < 4; ++i) WAM_FUZZ_CHECK(std::isfinite(static_cast<double>(back(i))));
  // Unsaturated, with the default units: the torque comes back within the rounding of ±0.5 unit
  // per motor, through j2mpᵀ: Σ_m |j2mp(m, j)| · 0.5/IPNM(m) for joint j.
  if (!custom && pt.status == ProtocolStatus::kOk && pt.saturated == 0)
    for (int j = 0; j < 4; ++j) {
      double tol = 1e-4 + 1e-5 * std::abs(static_cast<double>(tau(j)));
      for (std::size_t m = 0; m < 4; ++m)
        tol += std::abs(wam4::kParams.j2mp[4 * m + static_cast<std::size_t>(j)]) * 0.5 / static_cast<double>(u.ipnm[m]);
      WAM_FUZZ_CHECK(std::abs(static_cast<double>(back(j) - tau(j))) <= tol);
    }
  const PuckPositions pp = conv.joint_to_counts(q);
  bool finite_q = true;
  for (int i = 0; i < 4; ++i) finite_q = finite_q && std::isfinite(static_cast<double>(q(i)));
  for (std::int32_t c : pp.counts) WAM_FUZZ_CHECK(c >= kPositionMin && c <= kPositionMax);
  if (!finite_q) WAM_FUZZ_CHECK(pp.status == ProtocolStatus::kValueOutOfRange);
  const Vec<S, 4> qb = conv.counts_to_joint(pp.counts);
  for (int i = 0; i < 4; ++i) WAM_FUZZ_CHECK(std::isfinite(static_cast<double>(qb(i))));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  // A frame first (so that the seeds, real frames, lead with one), then the parameters.
  const CanFrame f = in.frame();
  decoders(f, in);
  encoders(in);
  if (in.flag()) conversion<double>(in);
  else conversion<float>(in);
  return 0;
}
