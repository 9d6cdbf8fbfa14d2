"""scripts/report's parsers and formats (scripts/lib/report_parse.py) on sample outputs of the
tools, and scripts/lib/check_readme.py on a small README and results document: it must fail when
a quoted figure differs. Standard library only (ctest report_parsers: python3 -m unittest).
"""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "lib"))

import check_readme  # noqa: E402
import report_parse as rp  # noqa: E402

# Abridged from selftest_m3_fixed.elf under scripts/run-qemu --icount (December 2026).
SELFTEST_M3 = """qemu-system-arm: warning: nic lan9118.0 has no peer
calibration: 2000000 loop instructions in 50000 SysTick counts: 40.000 instructions per count; expected 40.000 (SysTick on SYSCLK, 25 MHz)
selftest: 192 vectors, 128 compared; max |dtau| = 9.40e-05 N m at vector 81 (tolerance 2.0e-03 N m); status mismatches 0, non-finite 0
instruction counts are valid under -icount shift=0 (SysTick counts x the calibration's instructions per count)
instructions per tick (all, 192 ticks): min 23240 mean 24079 max 30120
instructions per tick (status ok: the full hybrid law, 128 ticks): min 23240 mean 23285 max 23320
instructions per tick (J damped, 52 ticks): min 24600 mean 24645 max 24680
instructions per tick (saturated, clamped or faulted, 12 ticks): min 30040 mean 30093 max 30120
instructions per component (mean over the 128 kOk vectors):
  forward kinematics: 2452
  J: 312
  Jdot qdot (not in the tick): 1505
  H (CRBA): 6726
  C (RNEA): 5127
  J pseudo-inverse: 3627
  Nj rank + decomposition defect: 1494
  Omega_mj u, Omega_fj z: 1563
selftest: PASS
"""

CHECK_IMAGE = """check-image: build/m4f/board/wam_fw.elf.map: 59 library members linked
check-image: wam_fw.elf: flash 151716 bytes (.text 151132), static RAM 11244 bytes (.data 184, .bss 11008)
check-image: flash budget 163840 bytes: within
"""

STACK_DEPTH = """stack-depth: 11 call-graph files, 454 functions
Reset_Handler: worst-case stack 6328 bytes
       8  Reset_Handler
   budget 8192 bytes: within
ContactApp<float>::control_tick: worst-case stack 3744 bytes
     288  wam::app::ContactApp<float>::control_tick(wam::app::ContactApp<float>::Step&)
USART2_IRQHandler: worst-case stack 8 bytes
ContactApp<float>::control_tick: nothing matching '^__aeabi_d' is reachable (61 functions)
library leaves counted at 128 bytes: __aeabi_d2f, cosf
"""

BENCH = {
    "context": {"num_cpus": 2},
    "benchmarks": [
        {"name": "BM_Tick<double>_mean", "run_name": "BM_Tick<double>", "run_type": "aggregate",
         "aggregate_name": "mean", "real_time": 700.0, "cpu_time": 690.0, "time_unit": "ns"},
        {"name": "BM_Tick<double>_median", "run_name": "BM_Tick<double>", "run_type": "aggregate",
         "aggregate_name": "median", "real_time": 648.2, "cpu_time": 640.0, "time_unit": "ns"},
        {"name": "BM_KDL_H_C_g_J", "run_name": "BM_KDL_H_C_g_J", "run_type": "iteration",
         "real_time": 3.0, "cpu_time": 3.0, "time_unit": "us"},
        {"name": "BM_KDL_H_C_g_J", "run_name": "BM_KDL_H_C_g_J", "run_type": "iteration",
         "real_time": 3.5, "cpu_time": 3.4, "time_unit": "us"},
        {"name": "BM_KDL_H_C_g_J", "run_name": "BM_KDL_H_C_g_J", "run_type": "iteration",
         "real_time": 3.361, "cpu_time": 3.3, "time_unit": "us"},
    ],
}


class Formats(unittest.TestCase):
    def test_as_the_readme_prints_them(self):
        self.assertEqual(rp.thousands(5371), "5,371")
        self.assertEqual(rp.thousands(1197.6), "1,198")
        self.assertEqual(rp.exp_form(1.17e-05), "1.17e-5")
        self.assertEqual(rp.exp_form(2.17e-14, 2), "2.2e-14")
        self.assertEqual(rp.sig(7.0), "7.00")
        self.assertEqual(rp.sig(0.6712, 4), "0.6712")
        self.assertEqual(rp.sig(3.97, 4), "3.970")
        self.assertEqual(rp.sig(466.4), "466")
        self.assertEqual(rp.sig(9.996), "10.0")
        self.assertEqual(rp.percent(0.3475), "34.75")
        self.assertEqual(rp.percent(0.695), "69.5")
        self.assertEqual(rp.percent(0.5), "50")
        self.assertEqual(rp.ratio(5.19), "5.2")
        self.assertEqual(rp.ratio(22.3), "22")


class Parsers(unittest.TestCase):
    def test_selftest(self):
        r = rp.parse_selftest(SELFTEST_M3)
        self.assertEqual(r["compared"], 128)
        self.assertAlmostEqual(r["max_dtau"], 9.40e-05)
        self.assertEqual(r["ticks"]["ok"], {"n": 128, "min": 23240, "mean": 23285, "max": 23320})
        self.assertEqual(r["ticks"]["damped"]["max"], 24680)
        self.assertEqual(r["ticks"]["safe"]["n"], 12)
        self.assertEqual(r["components"]["h"], 6726)
        self.assertEqual(r["components"]["jdot"], 1505)
        self.assertEqual(r["calibration"], (40.0, 40.0))

    def test_selftest_that_failed_or_changed_its_format_is_an_error(self):
        with self.assertRaises(rp.ParseError):
            rp.parse_selftest(SELFTEST_M3.replace("selftest: PASS", "selftest: FAIL"))
        with self.assertRaises(rp.ParseError):
            rp.parse_selftest(SELFTEST_M3.replace("J damped", "damped"))
        with self.assertRaises(rp.ParseError):
            rp.parse_selftest(SELFTEST_M3.replace("  H (CRBA): 6726\n", ""))
        with self.assertRaises(rp.ParseError):
            rp.parse_selftest("")

    def test_selftest_budget_from_the_test_command(self):
        self.assertEqual(rp.selftest_budget(["/p/tests/mcu/selftest_qemu.sh", "/p/scripts/run-qemu", "x.elf", "6000"]), 6000)
        self.assertIsNone(rp.selftest_budget(["/p/tests/mcu/selftest_qemu.sh", "--calibrated", "/p/scripts/run-qemu",
                                              "x.elf", "none", "--machine", "mps2-an385"]))
        with self.assertRaises(rp.ParseError):
            rp.selftest_budget(["run-qemu", "x.elf"])

    def test_check_image(self):
        self.assertEqual(rp.parse_check_image(CHECK_IMAGE), (151716, 11244))
        with self.assertRaises(rp.ParseError):
            rp.parse_check_image("check-image: no such file\n")

    def test_stack_depth(self):
        depths, clean = rp.parse_stack_depth(STACK_DEPTH)
        self.assertEqual(depths, {"Reset_Handler": 6328, "ContactApp<float>::control_tick": 3744, "USART2_IRQHandler": 8})
        self.assertEqual(clean, {"ContactApp<float>::control_tick"})
        with self.assertRaises(rp.ParseError):
            rp.parse_stack_depth("stack-depth: no call-graph files\n")

    def test_option_values(self):
        cmd = ["stack-depth", "--root", "A", "--budget", "A=3072", "--budget", "Reset_Handler=8192", "dir"]
        self.assertEqual(rp.option_values(cmd, "--budget"), ["A=3072", "Reset_Handler=8192"])

    def test_bench_medians(self):
        m = rp.bench_medians(BENCH)
        self.assertAlmostEqual(m["BM_Tick<double>"], 648.2)  # the median aggregate, not the mean
        self.assertAlmostEqual(m["BM_KDL_H_C_g_J"], 3361.0)  # no aggregate: the iterations' median, in ns
        with self.assertRaises(rp.ParseError):
            rp.bench_medians({"benchmarks": []})

    def test_bus_measured(self):
        s = {"ticks": 1011, "safety_polls": 102,
             "bus": {"frames_per_tick": 9.2018, "bits_per_tick_worst_case": 853.16, "load_1khz": 0.8532,
                     "load_500hz": 0.4266, "error_frames": 0}}
        m = rp.bus_measured(s)
        self.assertAlmostEqual(m["bits_per_tick"], 853.16)
        self.assertEqual(m["ticks"], 1011)
        with self.assertRaises(rp.ParseError):
            rp.bus_measured({"ticks": 3})

    def test_fixed_core(self):
        t = ("[ RUN      ] FixedCore.ContactTask\n"
             "[ fixed   ] contact task: 1001 law ticks (0 with a range event), 0 faulted (0 with one); 1000 kOk compared, 0 status mismatches\n"
             "[ fixed   ] contact task: |dtau| p50 3.08e-05, p99 7.79e-05, max 9.45e-05 N m; puck units p50 0, p99 0, max 1\n")
        r = rp.parse_fixed_core(t)
        self.assertEqual(list(r), ["contact task"])
        self.assertEqual(r["contact task"]["compared"], 1000)
        self.assertAlmostEqual(r["contact task"]["p99"], 7.79e-05)
        self.assertEqual(r["contact task"]["units_max"], 1)
        with self.assertRaises(rp.ParseError):
            rp.parse_fixed_core(t.splitlines()[1])  # ticks without the |dtau| line

    def test_campaign_runs(self):
        t = ("fault\tseed\tticks\tcomputed\tundetectable_stale\toutcome\tmax_joint_error_mrad\n"
             "delay 1-5 ticks\t1\t1011\t990\t2\tcompleted\t12.5\n"
             "delay 1-5 ticks\t2\t400\t390\t1\tstopped cleanly\t30.0\n"
             "corrupt 1 %\t7\t1011\t1000\t0\tcompleted\t17.7\n")
        r = rp.campaign_runs(t)
        self.assertEqual(r["stale"], {"delay 1-5 ticks": (3, 1411)})
        self.assertEqual(r["worst_completed"], (17.7, "corrupt 1 %", 7))  # a stopped run does not count
        with self.assertRaises(rp.ParseError):
            rp.campaign_runs("fault\tseed\n")

    def test_campaign_rows(self):
        t = "x\n\n| fault | runs |\n|---|---:|\n| drop 1 % | 50 |\n\nwall 49 s\n"
        self.assertEqual(rp.campaign_rows(t), ["| fault | runs |", "|---|---:|", "| drop 1 % | 50 |"])
        with self.assertRaises(rp.ParseError):
            rp.campaign_rows("no table\n")


RESULTS = """# Results

<!-- part: bench -->

| benchmark (median) | double | float |
|---|---|---|
| **full tick** (`BM_Tick`) | **648 ns** | 470 ns |

KDL (H, C, g, J) / double tick: **5.2×**.

<!-- part: bus -->

one hybrid cycle is 9 frames, 695 bits unstuffed and 835 bits worst case, 1,198 Hz at 1 kHz.
"""

README = """# X

<!-- results: bench -->
| benchmark (median) | double | float |
|---|---|---|
| **full tick** (`BM_Tick`) | **648 ns** | 470 ns |

<!-- results: bench bus -->
The double tick is 5.2× faster than KDL; a cycle is 9 frames and 835 bits, a ceiling of 1,198 Hz
at 1 kHz.
"""


class CheckReadme(unittest.TestCase):
    def test_faithful_copies_pass(self):
        self.assertEqual(check_readme.check_quotes(README, RESULTS), [])

    def test_a_changed_figure_in_a_table_fails(self):
        p = check_readme.check_quotes(README.replace("**648 ns**", "**650 ns**"), RESULTS)
        self.assertEqual(len(p), 1)
        self.assertIn("650 ns", p[0])

    def test_a_changed_figure_in_a_paragraph_fails(self):
        p = check_readme.check_quotes(README.replace("1,198 Hz", "1,197 Hz"), RESULTS)
        self.assertEqual(len(p), 1)
        self.assertIn("1,197", p[0])
        p = check_readme.check_quotes(README.replace("5.2×", "5.3×"), RESULTS)
        self.assertIn("5.3", p[0])

    def test_a_part_the_readme_does_not_quote_or_the_document_lacks_fails(self):
        p = check_readme.check_quotes(README.replace("<!-- results: bench bus -->\n", ""), RESULTS)
        self.assertTrue(any("quotes nothing" in x and "bus" in x for x in p), p)
        p = check_readme.check_quotes(README.replace("results: bench -->", "results: mcu -->"), RESULTS)
        self.assertTrue(any("part mcu" in x for x in p), p)

    def test_numbers(self):
        self.assertEqual(check_readme.numbers("M4F 5,371 and 1.17e-5, Q9.22 (1.5, 1.5, 1) x86-64 −0.004"),
                         {"5,371", "1.17e-5", "1.5", "1", "0.004"})


if __name__ == "__main__":
    unittest.main()
