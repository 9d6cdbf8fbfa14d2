// wam-sim --seeds (seed_study.h): the statistics against published values and hand-worked
// samples, the runs against single runs of the same seed, threads against one thread, and the
// command line's rejections.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "wam/sim/cli.h"
#include "wam/sim/seed_study.h"

namespace {

using namespace wam::sim;

// Two-sided 95 % critical values of Student's t, as tables print them (e.g. NIST/SEMATECH
// e-Handbook, table 1.3.6.7.2).
TEST(SeedStudy, StudentTQuantileMatchesTheTables) {
  const struct {
    int df;
    double t;
  } table[] = {{1, 12.706}, {2, 4.303}, {4, 2.776}, {9, 2.262}, {10, 2.228}, {30, 2.042}, {99, 1.984}, {100, 1.984}};
  for (const auto& r : table) EXPECT_NEAR(student_t_quantile(0.975, r.df), r.t, 5e-4) << "df " << r.df;
  EXPECT_NEAR(student_t_quantile(0.975, 100000), 1.95997, 1e-4);  // the normal's 1.959964
  EXPECT_NEAR(student_t_quantile(0.95, 10), 1.812, 5e-4);
  EXPECT_DOUBLE_EQ(student_t_quantile(0.5, 7), 0.0);
  EXPECT_NEAR(student_t_quantile(0.025, 9), -student_t_quantile(0.975, 9), 1e-12);
  // Cauchy (df 1) in closed form: tan(π (p − 1/2)).
  EXPECT_NEAR(student_t_quantile(0.9, 1), std::tan(M_PI * 0.4), 1e-9);
  EXPECT_TRUE(std::isnan(student_t_quantile(1.0, 5)));
  EXPECT_TRUE(std::isnan(student_t_quantile(0.9, 0)));
}

TEST(SeedStudy, DescribeGivesMeanSdAndTheIntervalOfTheMean) {
  const Stat s = sample_stat({1, 2, 3, 4, 5});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.sd, std::sqrt(2.5), 1e-15);
  const double half = student_t_quantile(0.975, 4) * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_NEAR(half, 1.9632, 1e-4);
  EXPECT_NEAR(s.ci_low, 3.0 - half, 1e-12);
  EXPECT_NEAR(s.ci_high, 3.0 + half, 1e-12);
  const Stat one = sample_stat({4.5});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(one.ci_low, 4.5);
  EXPECT_EQ(sample_stat({}).n, 0);
}

TEST(SeedStudy, SeedRangesAreParsedAndBadOnesRefused) {
  SeedRange r;
  std::string e;
  ASSERT_TRUE(parse_seed_range("1-100", &r, &e));
  EXPECT_EQ(r.first, 1u);
  EXPECT_EQ(r.last, 100u);
  EXPECT_EQ(r.count(), 100u);
  ASSERT_TRUE(parse_seed_range("7", &r, &e));
  EXPECT_EQ(r.count(), 1u);
  for (const char* bad : {"10-1", "a-b", "1-", "-5", "", "1-2-3", "0-100000", "1.5-3"}) {
    EXPECT_FALSE(parse_seed_range(bad, &r, &e)) << bad;
    EXPECT_NE(e.find("--seeds"), std::string::npos) << e;
  }
  EXPECT_TRUE(parse_seed_range("0-99999", &r, &e));
}

SimConfig short_run(const char* scenario) {
  SimConfig c;
  EXPECT_TRUE(apply_scenario(scenario, c));
  c.task.duration_s = 0.15;
  return c;
}

// Every (controller, seed) of a study is the run of that seed alone, whatever the threads do.
TEST(SeedStudy, EachRunIsTheSingleRunOfItsSeedOnOneOrTwoThreads) {
  const SimConfig base = short_run("disturbed");
  const std::vector<ControllerKind> ks{ControllerKind::kHybrid, ControllerKind::kRaibertCraig};
  const SeedRange seeds{3, 6};
  SeedStudy one, two;
  std::string e;
  ASSERT_TRUE(run_seed_study(base, ks, seeds, 1, {}, &one, &e)) << e;
  ASSERT_TRUE(run_seed_study(base, ks, seeds, 2, {}, &two, &e)) << e;
  EXPECT_EQ(two.jobs, 2);
  for (std::size_t ci = 0; ci < ks.size(); ++ci)
    for (std::size_t k = 0; k < seeds.count(); ++k) {
      SimConfig c = base;
      c.controller = ks[ci];
      c.seed = seeds.first + k;
      SimMetrics alone;
      ASSERT_TRUE(run_simulation(c, {}, &alone, &e)) << e;
      for (const SeedStudy* s : {&one, &two}) {
        const auto a = metric_values(alone), b = metric_values(s->runs[ci][k]);
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].second, b[i].second) << a[i].first << " seed " << c.seed;
      }
    }
  // Different seeds give different noise: the study is not one run repeated.
  EXPECT_NE(one.runs[0][0].force_rms_error_n, one.runs[0][1].force_rms_error_n);
}

TEST(SeedStudy, TablesAndJsonCarryTheStatisticsAndThePairedComparison) {
  const SimConfig base = short_run("paper");
  SeedStudy s;
  std::string e;
  ASSERT_TRUE(run_seed_study(base, {ControllerKind::kHybrid, ControllerKind::kOpSpace}, {1, 5}, 2, {}, &s, &e)) << e;
  std::ostringstream md, js;
  write_seed_study_markdown(md, s);
  write_seed_study_json(js, s);
  EXPECT_NE(md.str().find("seeds 1-5 (n = 5 per controller)"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| hybrid | 5 |"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("Paired against hybrid"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| opspace |"), std::string::npos);
  // The hybrid law's force RMS mean, as the JSON states it, is the mean of its five runs.
  double sum = 0.0;
  for (const SimMetrics& m : s.runs[0]) sum += m.force_rms_error_n;
  char want[96];
  std::snprintf(want, sizeof want, "\"force_rms_error_n\": {\"n\": 5, \"mean\": %.9g", sum / 5.0);
  EXPECT_NE(js.str().find(want), std::string::npos) << want << "\n" << js.str();
  EXPECT_NE(js.str().find("\"paired_vs_hybrid\""), std::string::npos);
  EXPECT_NE(js.str().find("\"first_better\""), std::string::npos);
}

TEST(SeedStudy, TheCommandLineTakesSeedsAndJobsAndRefusesWhatDoesNotGoWithThem) {
  CliOptions o;
  std::string e;
  ASSERT_TRUE(parse_cli({"--seeds", "1-100", "--compare", "--jobs", "2", "--scenario", "payload"}, &o, &e)) << e;
  EXPECT_TRUE(o.seed_study);
  EXPECT_EQ(o.seeds.count(), 100u);
  EXPECT_EQ(o.jobs, 2);
  EXPECT_TRUE(o.compare);
  const std::vector<std::vector<std::string>> bad = {
      {"--seeds", "1-10", "--seed", "3"},   {"--seeds", "1-10", "--can", "vcan0"}, {"--seeds", "1-10", "--membus"},
      {"--jobs", "2"},                      {"--seeds", "5-1"},                    {"--seeds", "1-10", "--jobs", "0"},
      {"--seeds", "1-10", "--jobs", "x"},   {"--seeds"}};
  for (const auto& args : bad) {
    CliOptions b;
    std::string why;
    EXPECT_FALSE(parse_cli(args, &b, &why)) << args[0] << " " << (args.size() > 1 ? args[1] : "");
    EXPECT_FALSE(why.empty());
  }
}

}  // namespace
