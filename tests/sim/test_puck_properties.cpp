// What a real puck answers for the properties the virtual WAM does not model
// (host_sim/puck_properties.h): every property of the real tables (motor VERS >= 175, safety
// VERS >= 61, monitor mode) is either modelled by the virtual WAM or has a static value, never
// both, never neither; and the values libbarrett relies on (groups, JIDX, no index pulse) are
// the ones it expects, written out here by hand.
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "wam/can/puck_protocol.h"
#include "wam/sim/puck_properties.h"

namespace wam::sim {
namespace {

using can::Property;
using can::Role;

struct Table {
  const char* what;
  PuckIdentity who;
  can::PropertyTable table;
};

std::vector<Table> real_tables() {
  std::vector<Table> t;
  for (int id = 1; id <= 4; ++id)
    t.push_back({"motor VERS 175", {Role::kMotorPuck, 175, id}, can::property_table(Role::kMotorPuck, 175).value});
  t.push_back({"safety VERS 61", {Role::kSafetyModule, 61, can::node::kSafety},
               can::property_table(Role::kSafetyModule, 61).value});
  t.push_back({"F/T", {Role::kForceTorque, 0, can::node::kForceTorque}, can::property_table(Role::kForceTorque, 0).value});
  // Monitor mode, any role: the same properties, with the role's values.
  t.push_back({"monitor, motor", {Role::kMotorPuck, 175, 1}, can::monitor_property_table()});
  t.push_back({"monitor, safety", {Role::kSafetyModule, 61, can::node::kSafety}, can::monitor_property_table()});
  t.push_back({"monitor, F/T", {Role::kForceTorque, 0, can::node::kForceTorque}, can::monitor_property_table()});
  return t;
}

std::int32_t value_of(const PuckIdentity& who, Property p) {
  const std::optional<std::int32_t> v = static_property_value(who, p);
  EXPECT_TRUE(v.has_value()) << can::property_name(p);
  return v.value_or(-999999);
}

// The partition: modelled by the virtual WAM, or a static value — exactly one.
TEST(PuckProperties, EveryPropertyOfTheRealTablesIsModelledOrHasAValue) {
  std::size_t modelled = 0, with_value = 0;
  for (const Table& t : real_tables()) {
    ASSERT_GT(t.table.size, 0u) << t.what;
    for (std::size_t i = 0; i < t.table.size; ++i) {
      const Property p = t.table.entries[i].property;
      const bool m = modelled_by_virtual_wam(t.who.role, p);
      const bool v = static_property_value(t.who, p).has_value();
      EXPECT_NE(m, v) << t.what << ": " << can::property_name(p) << (m ? " modelled and has a value" : " neither");
      modelled += m ? 1 : 0;
      with_value += v ? 1 : 0;
    }
  }
  // Motor (x4): 10 modelled of 96; safety: 15 of 57; F/T: 11 of 11; monitor (x3, 11 each):
  // VERS, ROLE, STAT, and the safety module's SAVE and LOAD.
  EXPECT_EQ(modelled, 4u * 10u + 15u + 11u + 3u + 5u + 3u);
  EXPECT_EQ(with_value, 4u * 86u + 42u + 0u + 8u + 6u + 8u);
}

// The brief's modelled set, by hand.
TEST(PuckProperties, ModelledSetByHand) {
  for (Property p : {Property::kVers, Property::kRole, Property::kStat, Property::kMode, Property::kP, Property::kT,
                     Property::kCts, Property::kIpnm, Property::kPidx, Property::kMech})
    EXPECT_TRUE(modelled_by_virtual_wam(Role::kMotorPuck, p)) << can::property_name(p);
  for (Property p : {Property::kVers, Property::kRole, Property::kStat, Property::kMode, Property::kZero,
                     Property::kPen, Property::kVl1, Property::kVl2, Property::kTl1, Property::kTl2,
                     Property::kIfault, Property::kSafe, Property::kDef, Property::kLoad, Property::kSave})
    EXPECT_TRUE(modelled_by_virtual_wam(Role::kSafetyModule, p)) << can::property_name(p);
  for (Property p : {Property::kFt, Property::kFx, Property::kFy, Property::kFz, Property::kTx, Property::kTy,
                     Property::kTz, Property::kA, Property::kAx, Property::kAy, Property::kAz})
    EXPECT_TRUE(modelled_by_virtual_wam(Role::kForceTorque, p)) << can::property_name(p);
  // SN is not modelled; a motor puck's SAVE, LOAD, DEF are not either (a safety module's are).
  for (Property p : {Property::kSn, Property::kSave, Property::kLoad, Property::kDef, Property::kZero})
    EXPECT_FALSE(modelled_by_virtual_wam(Role::kMotorPuck, p)) << can::property_name(p);
  EXPECT_FALSE(modelled_by_virtual_wam(Role::kHand, Property::kVers));
  // The list itself: each entry once, each in its role's table.
  std::set<std::pair<int, int>> seen;
  for (const ModelledProperty& m : modelled::kByVirtualWam) {
    EXPECT_TRUE(seen.insert({static_cast<int>(m.role), static_cast<int>(m.property)}).second)
        << can::property_name(m.property) << " twice";
    const std::uint32_t vers = m.role == Role::kMotorPuck ? 175 : m.role == Role::kSafetyModule ? 61 : 0;
    const bool in_table = can::property_id(m.property, m.role, vers).ok() ||
                          can::find_id(can::monitor_property_table(), m.property).ok();
    EXPECT_TRUE(in_table) << can::property_name(m.property);
  }
  EXPECT_EQ(seen.size(), 39u);  // 3 x 3 common, 7 motor, 12 safety, 11 F/T
}

TEST(PuckProperties, MotorPuckValuesLibbarrettRelies) {
  for (int id = 1; id <= 4; ++id) {
    const PuckIdentity who{Role::kMotorPuck, 175, id};
    // Groups: whole bus 0, lower-WAM torque group 1, whole WAM 4.
    EXPECT_EQ(value_of(who, Property::kGrpA), 0) << id;
    EXPECT_EQ(value_of(who, Property::kGrpB), 1) << id;
    EXPECT_EQ(value_of(who, Property::kGrpC), 4) << id;
    EXPECT_EQ(value_of(who, Property::kJidx), id);
    EXPECT_EQ(value_of(who, Property::kId), id);
    EXPECT_EQ(value_of(who, Property::kSn), 4000 + id);
    // No joint encoder, no index pulse.
    EXPECT_EQ(value_of(who, Property::kEcMin), 0);
    EXPECT_EQ(value_of(who, Property::kEcMax), 0);
    EXPECT_EQ(value_of(who, Property::kJp), 0);
    EXPECT_EQ(value_of(who, Property::kHold), 0);
    EXPECT_EQ(value_of(who, Property::kTstop), 0);
    EXPECT_EQ(value_of(who, Property::kPoles), 12);
    EXPECT_EQ(value_of(who, Property::kMt), 8191);
    EXPECT_EQ(value_of(who, Property::kBaud), 1000);
    const std::int32_t temp = value_of(who, Property::kTemp);
    EXPECT_TRUE(temp >= 25 && temp <= 35) << temp;
    EXPECT_LT(temp, value_of(who, Property::kOtemp));
    EXPECT_LE(temp, value_of(who, Property::kPtemp));
    EXPECT_EQ(value_of(who, Property::kVbus), 48);
    // Modelled state: none.
    for (Property p : {Property::kRole, Property::kVers, Property::kStat, Property::kMode, Property::kP,
                       Property::kMech, Property::kCts})
      EXPECT_FALSE(static_property_value(who, p).has_value()) << can::property_name(p);
  }
}

TEST(PuckProperties, SafetyModuleValues) {
  const PuckIdentity who{Role::kSafetyModule, 61, can::node::kSafety};
  EXPECT_EQ(value_of(who, Property::kSn), 4010);
  EXPECT_EQ(value_of(who, Property::kId), 10);
  // Not in the whole-bus group 0, nor in a group a host sends to.
  for (Property g : {Property::kGrpA, Property::kGrpB, Property::kGrpC}) {
    const std::int32_t v = value_of(who, g);
    EXPECT_TRUE(v != 0 && v != 1 && v != 2 && v != 4 && v != 5) << v;
  }
  // Voltage thresholds around the nominal 48 V, in order.
  const std::int32_t vnom = value_of(who, Property::kVnom);
  EXPECT_EQ(vnom, 48);
  EXPECT_LT(value_of(who, Property::kVoltl2), value_of(who, Property::kVoltl1));
  EXPECT_LT(value_of(who, Property::kVoltl1), vnom);
  EXPECT_LT(vnom, value_of(who, Property::kVolth1));
  EXPECT_LT(value_of(who, Property::kVolth1), value_of(who, Property::kVolth2));
  EXPECT_EQ(value_of(who, Property::kVbus), vnom);
  EXPECT_LT(0, value_of(who, Property::kPwr));
  EXPECT_LT(value_of(who, Property::kPwr), value_of(who, Property::kMaxpwr));
  for (Property p : {Property::kMode, Property::kZero, Property::kPen, Property::kSafe, Property::kIfault,
                     Property::kLoad})
    EXPECT_FALSE(static_property_value(who, p).has_value()) << can::property_name(p);
}

TEST(PuckProperties, NotInTheTableHasNoValue) {
  const PuckIdentity motor{Role::kMotorPuck, 175, 1};
  const PuckIdentity safety{Role::kSafetyModule, 61, can::node::kSafety};
  EXPECT_FALSE(static_property_value(motor, Property::kVnom).has_value());   // a safety property
  EXPECT_FALSE(static_property_value(motor, Property::kFx).has_value());     // an F/T property
  EXPECT_FALSE(static_property_value(safety, Property::kPoles).has_value()); // a motor property
  EXPECT_FALSE(static_property_value(safety, Property::kJidx).has_value());
  // Old motor firmware: its table is P, T, CTS, STAT, MODE (all modelled); the monitor-mode
  // properties still have their values.
  const PuckIdentity old{Role::kMotorPuck, 40, 2};
  EXPECT_FALSE(static_property_value(old, Property::kPoles).has_value());
  EXPECT_FALSE(static_property_value(old, Property::kGrpA).has_value());
  EXPECT_EQ(static_property_value(old, Property::kSn), std::optional<std::int32_t>(4002));
  // The F/T sensor's table has only its measurements; the monitor-mode ones have values.
  const PuckIdentity ft{Role::kForceTorque, 0, can::node::kForceTorque};
  EXPECT_FALSE(static_property_value(ft, Property::kTemp).has_value());
  EXPECT_EQ(static_property_value(ft, Property::kId), std::optional<std::int32_t>(8));
}

TEST(PuckProperties, Writable) {
  // Identity and readings are read-only.
  for (Role r : {Role::kMotorPuck, Role::kSafetyModule})
    for (Property p : {Property::kVers, Property::kRole, Property::kSn, Property::kId, Property::kTemp,
                       Property::kVbus, Property::kImotor, Property::kVlogic})
      EXPECT_FALSE(property_writable(r, p)) << can::property_name(p);
  EXPECT_FALSE(property_writable(Role::kMotorPuck, Property::kMech));
  EXPECT_FALSE(property_writable(Role::kSafetyModule, Property::kPen));
  EXPECT_FALSE(property_writable(Role::kForceTorque, Property::kFx));
  // Configuration, commands and state a host sets.
  for (Property p : {Property::kStat, Property::kMode, Property::kT, Property::kCts, Property::kIpnm, Property::kPidx,
                     Property::kHold, Property::kTstop, Property::kKp, Property::kGrpA, Property::kX0,
                     Property::kSave, Property::kEcMin, Property::kPoles})
    EXPECT_TRUE(property_writable(Role::kMotorPuck, p)) << can::property_name(p);
  for (Property p : {Property::kMode, Property::kZero, Property::kVl2, Property::kTl2, Property::kIfault,
                     Property::kVoltl1, Property::kVnom, Property::kMaxpwr})
    EXPECT_TRUE(property_writable(Role::kSafetyModule, p)) << can::property_name(p);
  EXPECT_TRUE(property_writable(Role::kForceTorque, Property::kFt));  // SET FT = 0 tares
  // Not in the role's table: nothing to set.
  EXPECT_FALSE(property_writable(Role::kMotorPuck, Property::kVnom));
  EXPECT_FALSE(property_writable(Role::kSafetyModule, Property::kMech));
  EXPECT_FALSE(property_writable(Role::kForceTorque, Property::kPoles));
}

}  // namespace
}  // namespace wam::sim
