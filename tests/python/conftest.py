"""Shared by the package's tests: where wam-sim is, random joint states within the limits."""

import os
import pathlib

import numpy as np
import pytest

import wam


@pytest.fixture(scope="session")
def wam_sim():
    """This build's wam-sim: $WAM_SIM (ctest sets it), else beside the package in the build tree."""
    path = os.environ.get("WAM_SIM") or str(pathlib.Path(wam.__file__).resolve().parents[2] / "host_sim" / "wam-sim")
    if not os.access(path, os.X_OK):
        pytest.fail(f"wam-sim not found at {path} (build it, or set WAM_SIM)")
    return path


def random_states(n, seed, margin=0.05, speed=2.0):
    """n (q, dq) within the joint limits (less a margin), |dq| < speed, away from q2 = 0 (J singular)."""
    m = wam.model()
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        q = rng.uniform(m["q_min_rad"] + margin, m["q_max_rad"] - margin)
        if abs(q[1]) < 0.2:
            continue
        out.append((q, rng.uniform(-speed, speed, 4)))
    return out
