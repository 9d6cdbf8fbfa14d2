// wam-sim's command line: every option parses into the configuration, every bad flag or value
// is rejected with a message naming it.
#include <gtest/gtest.h>

#include "wam/sim/cli.h"

namespace wam::sim {
namespace {

bool parse(const std::vector<std::string>& a, CliOptions* o, std::string* e) { return parse_cli(a, o, e); }

TEST(Cli, DefaultsAreThePaperTask) {
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse({}, &o, &e)) << e;
  EXPECT_EQ(o.sim.controller, ControllerKind::kHybrid);
  EXPECT_EQ(o.sim.scenario, "paper");
  EXPECT_EQ(o.sim.plant.contact.kind, ContactKind::kRigid);
  EXPECT_DOUBLE_EQ(o.sim.task.duration_s, 1.0);
  EXPECT_DOUBLE_EQ(o.sim.control_rate_hz, 1000.0);
  EXPECT_DOUBLE_EQ(o.sim.plant_rate_hz, 10000.0);
  EXPECT_EQ(o.out_dir, "out/wam-sim");
  EXPECT_FALSE(o.compare);
  EXPECT_EQ(o.progress, -1);
}

TEST(Cli, EveryOptionLands) {
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse({"--controller", "raibert-craig", "--task", "long", "--duration", "2.5", "--control-rate", "500",
                     "--plant-rate", "20000", "--contact", "compliant", "--stiffness", "2e5", "--damping", "150",
                     "--friction", "0.3", "--baumgarte", "80", "--noise", "0.1,0.2,0.3,0.4", "--ripple", "0.5",
                     "--ripple-periods", "24", "--coulomb", "1", "--viscous", "0.1,0.1,0.05,0.02", "--mass-scale",
                     "1.2", "--rotor-scale", "0.9", "--model-rotor-scale", "0.8", "--payload", "1.5", "--model-payload", "0.5",
                     "--elbow-mass", "0.7", "--model-elbow-mass", "0.6", "--velocity-cutoff", "400", "--ft-noise", "0.2",
                     "--no-quantise", "--sensor-delay", "1", "--float", "--gain-scale", "2", "--seed", "77", "--out",
                     "/tmp/x", "--no-log", "--no-progress", "--quiet", "--compare"},
                    &o, &e))
      << e;
  const SimConfig& c = o.sim;
  EXPECT_EQ(c.controller, ControllerKind::kRaibertCraig);
  EXPECT_DOUBLE_EQ(c.task.duration_s, 2.5);
  EXPECT_DOUBLE_EQ(c.control_rate_hz, 500.0);
  EXPECT_DOUBLE_EQ(c.plant_rate_hz, 20000.0);
  EXPECT_EQ(c.plant.contact.kind, ContactKind::kCompliant);
  EXPECT_DOUBLE_EQ(c.plant.contact.stiffness_n_m, 2e5);
  EXPECT_DOUBLE_EQ(c.plant.contact.damping_n_s_m, 150.0);
  EXPECT_DOUBLE_EQ(c.plant.contact.friction_mu, 0.3);
  EXPECT_DOUBLE_EQ(c.plant.contact.baumgarte_omega_rad_s, 80.0);
  EXPECT_EQ(c.drive_noise_nm, Vec4d(0.1, 0.2, 0.3, 0.4));
  EXPECT_DOUBLE_EQ(c.plant.disturbance.ripple_nm, 0.5);
  EXPECT_EQ(c.plant.disturbance.ripple_periods_per_rev, 24);
  EXPECT_EQ(c.plant.disturbance.coulomb_nm, Vec4d::Constant(1.0));
  EXPECT_EQ(c.plant.disturbance.viscous_nms, Vec4d(0.1, 0.1, 0.05, 0.02));
  EXPECT_DOUBLE_EQ(c.plant.model_error.mass_scale, 1.2);
  EXPECT_DOUBLE_EQ(c.plant.model_error.rotor_scale, 0.9);
  EXPECT_DOUBLE_EQ(c.plant.model_error.payload_kg, 1.5);
  EXPECT_DOUBLE_EQ(c.controller_model.payload_kg, 0.5);
  EXPECT_DOUBLE_EQ(c.controller_model.rotor_scale, 0.8);
  EXPECT_DOUBLE_EQ(c.plant.model_error.elbow_mass_kg, 0.7);
  EXPECT_DOUBLE_EQ(c.controller_model.elbow_mass_kg, 0.6);
  EXPECT_DOUBLE_EQ(c.velocity_cutoff_rad_s, 400.0);
  EXPECT_DOUBLE_EQ(c.sensors.ft_force_noise_n, 0.2);
  EXPECT_FALSE(c.sensors.quantise_encoders);
  EXPECT_FALSE(c.sensors.quantise_ft);
  EXPECT_EQ(c.sensors.delay_ticks, 1);
  EXPECT_TRUE(c.use_float);
  EXPECT_DOUBLE_EQ(c.gain_scale, 2.0);
  EXPECT_EQ(c.seed, 77u);
  EXPECT_EQ(o.out_dir, "/tmp/x");
  EXPECT_FALSE(o.write_log);
  EXPECT_EQ(o.progress, 0);
  EXPECT_TRUE(o.quiet);
  EXPECT_TRUE(o.compare);
}

TEST(Cli, FixedSelectsTheFixedPointCoreAndExcludesFloat) {
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse({"--fixed"}, &o, &e)) << e;
  EXPECT_TRUE(o.sim.use_fixed);
  EXPECT_FALSE(o.sim.use_float);
  CliOptions both;
  EXPECT_FALSE(parse({"--float", "--fixed"}, &both, &e));
  EXPECT_NE(e.find("exclude each other"), std::string::npos) << e;
}

TEST(Cli, ScenarioAppliesFirstAndFlagsOverride) {
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse({"--ripple", "0.2", "--scenario", "payload"}, &o, &e)) << e;
  EXPECT_EQ(o.sim.scenario, "payload");
  EXPECT_DOUBLE_EQ(o.sim.plant.model_error.payload_kg, 3.0);
  EXPECT_DOUBLE_EQ(o.sim.controller_model.payload_kg, 3.0);
  EXPECT_DOUBLE_EQ(o.sim.plant.disturbance.ripple_nm, 0.2);  // the flag wins, wherever it is
  EXPECT_GT(o.sim.plant.disturbance.coulomb_nm(0), 0.0);
  CliOptions d;
  ASSERT_TRUE(parse({"--scenario", "direct-drive"}, &d, &e)) << e;
  EXPECT_DOUBLE_EQ(d.sim.plant.model_error.rotor_scale, 0.0);
  EXPECT_DOUBLE_EQ(d.sim.controller_model.rotor_scale, 0.0);
  EXPECT_DOUBLE_EQ(d.sim.plant.disturbance.ripple_nm, 1.0);
}

TEST(Cli, DurationOverridesTheTaskInAnyOrder) {
  for (const auto& args : {std::vector<std::string>{"--duration", "2", "--task", "long"},
                           std::vector<std::string>{"--task", "long", "--duration", "2"}}) {
    CliOptions o;
    std::string e;
    ASSERT_TRUE(parse(args, &o, &e)) << e;
    EXPECT_DOUBLE_EQ(o.sim.task.duration_s, 2.0);
  }
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse({"--task", "long"}, &o, &e)) << e;
  EXPECT_DOUBLE_EQ(o.sim.task.duration_s, 5.0);
}

TEST(Cli, CanServingOptions) {
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse({}, &o, &e)) << e;
  EXPECT_TRUE(o.can_iface.empty());
  EXPECT_FALSE(o.can_realtime);
  EXPECT_DOUBLE_EQ(o.can_wait_s, 10.0);
  CliOptions p;
  ASSERT_TRUE(parse({"--time", "realtime", "--can", "vcan1", "--wait", "2.5", "--duration", "0.3"}, &p, &e)) << e;
  EXPECT_EQ(p.can_iface, "vcan1");
  EXPECT_TRUE(p.can_realtime);
  EXPECT_DOUBLE_EQ(p.can_wait_s, 2.5);
  EXPECT_DOUBLE_EQ(p.sim.task.duration_s, 0.3);
  CliOptions q;
  ASSERT_TRUE(parse({"--slcan", "listen:/tmp/wam.sock", "--wait", "30"}, &q, &e)) << e;
  EXPECT_EQ(q.slcan, "listen:/tmp/wam.sock");
  EXPECT_TRUE(q.can_iface.empty());
  EXPECT_DOUBLE_EQ(q.can_wait_s, 30.0);
}

TEST(Cli, HelpStopsParsingAndListsEveryOption) {
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse({"--help", "--bogus"}, &o, &e));
  EXPECT_TRUE(o.help);
  const std::string u = usage();
  for (const char* flag : {"--controller", "--compare", "--scenario", "--task", "--duration", "--control-rate",
                           "--plant-rate", "--float", "--gain-scale", "--seed", "--contact", "--baumgarte",
                           "--stiffness", "--damping", "--friction", "--noise", "--ripple", "--ripple-periods",
                           "--coulomb", "--viscous", "--mass-scale", "--rotor-scale", "--payload", "--model-payload",
                           "--ft-noise", "--no-quantise", "--sensor-delay", "--velocity-cutoff", "--elbow-mass",
                           "--model-elbow-mass", "--model-rotor-scale", "--out", "--no-log", "--progress",
                           "--no-progress", "--quiet", "--help", "--can", "--slcan", "--time", "--wait", "--fault",
                           "drop=P", "delay-ticks=", "silence-at=", "bus-off=arm|master", "reset-puck=", "babble-id="})
    EXPECT_NE(u.find(flag), std::string::npos) << flag;
}

struct Bad {
  std::vector<std::string> args;
  const char* must_mention;
};

TEST(Cli, RejectsBadFlagsAndValues) {
  const Bad cases[] = {
      {{"--bogus"}, "--bogus"},
      {{"-x"}, "-x"},
      {{"--duration"}, "needs a value"},
      {{"--duration", "abc"}, "--duration"},
      {{"--duration", "-1"}, "--duration"},
      {{"--duration", "nan"}, "--duration"},
      {{"--duration", "1e999"}, "--duration"},
      {{"--duration", "2s"}, "--duration"},
      {{"--controller", "pid"}, "--controller"},
      {{"--scenario", "mars"}, "scenario"},
      {{"--scenario"}, "needs a value"},
      {{"--task", "short"}, "--task"},
      {{"--contact", "soft"}, "--contact"},
      {{"--control-rate", "10"}, "--control-rate"},
      {{"--plant-rate", "15500"}, "integer multiple"},  // not a multiple of 1 kHz
      {{"--plant-rate", "5000"}, "integer multiple"},   // fewer than 10 plant steps per tick
      {{"--noise", "1,2"}, "--noise"},
      {{"--noise", "1,2,3,-4"}, "--noise"},
      {{"--coulomb", "a,b,c,d"}, "--coulomb"},
      {{"--seed", "-3"}, "--seed"},
      {{"--seed", "12x"}, "--seed"},
      {{"--sensor-delay", "2"}, "--sensor-delay"},
      {{"--stiffness", "0"}, "--stiffness"},
      {{"--payload", "-1"}, "--payload"},
      {{"--gain-scale", "0"}, "--gain-scale"},
      {{"--ripple-periods", "0"}, "--ripple-periods"},
      {{"--out", ""}, "--out"},
      {{"--velocity-cutoff", "0"}, "--velocity-cutoff"},
      {{"--elbow-mass", "100"}, "--elbow-mass"},
      {{"--can", ""}, "--can"},
      {{"--can", "a/b"}, "--can"},
      {{"--can", "a-name-far-too-long"}, "--can"},
      {{"--can", "vcan0", "--time", "fast"}, "--time"},
      {{"--can", "vcan0", "--wait", "0"}, "--wait"},
      {{"--time", "realtime"}, "needs --can"},
      {{"--wait", "3"}, "needs --can"},
      {{"--can", "vcan0", "--compare"}, "--compare"},
      {{"--slcan", "unix:/x", "--compare"}, "--compare"},
      {{"--slcan", "unix:/x", "--can", "vcan0"}, "exclude each other"},
      {{"--slcan", ""}, "--slcan"},
      {{"--membus", "--can", "vcan0"}, "exclude each other"},
      {{"--membus", "--compare"}, "--compare"},
      {{"--sequence", "path"}, "needs --membus"},
      {{"--can", "vcan0", "--sequence", "path"}, "needs --membus"},
      {{"--membus", "--sequence", "half"}, "--sequence"},
      {{"--candump", "bus.log"}, "needs --can, --slcan or --membus"},
      {{"--silent-after", "1"}, "needs --can, --slcan or --membus"},
      {{"--membus", "--silent-after", "-1"}, "--silent-after"},
      {{"--membus", "--candump", ""}, "--candump"},
      {{"--fault", "drop=0.1"}, "needs --can, --slcan or --membus"},
      {{"--membus", "--fault"}, "needs a value"},
      {{"--membus", "--fault", "drop=2"}, "bad value '2' for drop"},
      {{"--membus", "--fault", "loss=0.1"}, "unknown key 'loss'"},
      {{"--membus", "--fault", "silence-ms=5"}, "silence-ms needs silence-at"},
      {{"--can", "vcan0", "--fault", "bus-off=master,bus-off-at=0.2,bus-off-ms=5"}, "need --membus"},
      {{"--slcan", "unix:/x", "--fault", "error-passive=master,error-passive-at=0.2,error-passive-ms=5"}, "need --membus"},
  };
  for (const Bad& b : cases) {
    CliOptions o;
    std::string e;
    EXPECT_FALSE(parse(b.args, &o, &e)) << b.args[0];
    EXPECT_NE(e.find(b.must_mention), std::string::npos) << "'" << e << "' should mention " << b.must_mention;
  }
}

TEST(Cli, FaultsLandAndAddUp) {
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse({"--membus", "--control-rate", "500", "--fault", "drop=0.05,seed=3", "--fault",
                     "delay=0.01,delay-ticks=1-5,bus-off=master,bus-off-at=0.4,bus-off-ms=3"},
                    &o, &e))
      << e;
  EXPECT_DOUBLE_EQ(o.faults.bus.drop, 0.05);
  EXPECT_EQ(o.faults.bus.seed, 3u);
  EXPECT_DOUBLE_EQ(o.faults.bus.delay, 0.01);
  EXPECT_EQ(o.faults.bus.delay_ticks_max, 5);
  EXPECT_DOUBLE_EQ(o.faults.bus.period_s, 0.002);  // a tick is a control period
  EXPECT_TRUE(o.faults.targets_master());
  CliOptions c;
  ASSERT_TRUE(parse({"--can", "vcan0", "--fault", "silence-at=0.5,silence-ms=20,reset-puck=2,reset-at=0.7"}, &c, &e)) << e;
  EXPECT_TRUE(c.faults.any());
  EXPECT_FALSE(c.faults.targets_master());
  CliOptions none;
  ASSERT_TRUE(parse({"--membus"}, &none, &e)) << e;
  EXPECT_FALSE(none.faults.any());
}

TEST(Cli, MembusCandumpAndSilenceLand) {
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse({"--membus", "--float", "--sequence", "path", "--candump", "b.log", "--silent-after", "0.5"}, &o, &e)) << e;
  EXPECT_TRUE(o.membus);
  EXPECT_TRUE(o.sim.use_float);
  EXPECT_TRUE(o.membus_path_only);
  EXPECT_EQ(o.candump_path, "b.log");
  EXPECT_DOUBLE_EQ(o.silent_after_s, 0.5);
  CliOptions d;
  ASSERT_TRUE(parse({"--slcan", "listen:/tmp/s", "--candump", "x.log"}, &d, &e)) << e;
  EXPECT_FALSE(d.membus);
  EXPECT_LT(d.silent_after_s, 0.0);  // never silent unless asked
  EXPECT_FALSE(d.membus_path_only);
}

}  // namespace
}  // namespace wam::sim
