"""wam-sim in this process.

``run(args)`` takes the options of the ``wam-sim`` command, as the same strings (``usage()``
lists them), parsed by wam-sim's own parser::

    r = wam.sim.run(["--controller", "opspace", "--seed", "3"])
    r.q          # (n, 4) true joint angles, rad, one row per control tick
    r.summary    # the dict summary.json holds

A bad option raises ValueError with wam-sim's message. ``--compare`` returns a
``Comparison``, ``{controller: Run}`` in wam-sim's order, with compare.md's text as ``markdown``. With
``--out DIR`` the run also writes log.csv (unless ``--no-log``), summary.json and, for
``--compare``, one folder per controller and compare.md, as wam-sim does; without it nothing
is written. ``--progress``, ``--no-progress`` and ``--quiet`` change nothing here (nothing is
printed). ``--help`` raises ValueError (``usage()`` is the text); ``--can``, ``--slcan`` and
``--membus`` serve a bus to a bus master and raise ValueError: use the wam-sim command.

A run that diverges is returned, with ``summary["aborted"]`` true and the log up to the
divergence (wam-sim exits 1 then); a run that cannot start (the task or the initial pose is
unreachable) raises RuntimeError. The simulation releases the GIL.
"""

import json

from ._wam import sim as _sim

LOG_HEADER = _sim.LOG_HEADER  # log.csv's header line
CONTROLLERS = tuple(_sim.CONTROLLERS)  # --controller's names, in --compare's order
usage = _sim.usage


class Run:
    """One run: its log's columns (numpy arrays, one row per control tick, as TickRecord has
    them) and its summary.json as a dict."""

    #: column -> what it is (units); the arrays are attributes of the same names.
    COLUMNS = {
        "t": "time, s",
        "q": "true joint angles (n, 4), rad",
        "qd": "desired joint angles (n, 4), rad",
        "dq": "true joint velocities (n, 4), rad/s",
        "dqd": "desired joint velocities (n, 4), rad/s",
        "tau": "commanded joint torque (n, 4), N·m",
        "fz": "true normal force under tau, N",
        "fz_d": "desired normal force, N",
        "fz_meas": "normal force the F/T sensor gave the controller, N",
        "tip": "true tool point (n, 3), m",
        "tip_d": "desired tool point (n, 3), m",
        "phi": "signed distance of the tip from the plane, m",
        "in_contact": "the plant's contact state (bool)",
        "status": "the controller's status word (uint32; wam.status_names)",
        "swing": "true swing angle about the base-to-tip axis, rad",
        "swing_d": "desired swing angle, rad",
    }

    def __init__(self, data):
        self.controller = data["controller"]
        for k in self.COLUMNS:
            setattr(self, k, data[k])
        self.summary = json.loads(data["summary_json"])

    def __getitem__(self, key):
        if key in self.COLUMNS or key == "summary":
            return getattr(self, key)
        raise KeyError(key)

    def keys(self):
        return list(self.COLUMNS) + ["summary"]

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        s = self.summary
        return (f"Run({self.controller}, {len(self)} ticks, force RMS error {s['force_rms_error_n']:.3g} N, "
                f"joint RMS error {[round(1e3 * e, 3) for e in s['joint_rms_error_rad']]} mrad)")


class Comparison(dict):
    """``--compare``'s runs: {controller: Run} in wam-sim's order; ``markdown`` is compare.md's text."""

    def __init__(self, runs, markdown):
        super().__init__((r.controller, r) for r in runs)
        self.markdown = markdown


def run(args=()):
    """Runs wam-sim with these options (a list of strings) in this process; see the module."""
    if isinstance(args, (str, bytes)):
        raise ValueError("args: a list of option strings, e.g. ['--seed', '3'], not one string")
    compare, runs, markdown = _sim._run([str(a) for a in args])
    if compare:
        return Comparison([Run(r) for r in runs], markdown)
    return Run(runs[0])
