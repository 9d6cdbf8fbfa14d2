"""The WAM-4 hybrid motion/force controller of Shen & Hüper (2005) from Python.

The firmware's control core in double, through pybind11 (the extension ``wam._wam``):

- ``fk(q)``, ``jacobian(q)`` (6×4, rows [v; ω] at the tool point), ``jdot_qdot(q, dq)``,
  ``mass_matrix(q)`` (H), ``bias_forces(q, dq)`` (C, gravity included, Eq. 18),
  ``gravity_torque(q)`` (g), ``inverse_dynamics(q, dq, ddq)``, ``model()`` (the WAM's numbers);
- ``PlaneContact(normal, point)`` (N, T, T', N', Ωmo, Ωfo of Eqs. 38–40), ``pinv(J)``,
  ``omega_mj``/``omega_mj_complement``/``omega_fj``/``omega_fj_complement`` (Eqs. 44–47),
  ``omega_mj_fisher`` (Eq. 48), ``joint_projectors(q, contact)`` (all of them at q, with Nj and
  the dynamical projectors of Eqs. 10–13);
- ``HybridConfig``, ``Controller`` (one ``tick`` of Eq. 37), ``STATUS``, ``status_names``.

Submodules: ``wam.sim`` (wam-sim in this process), ``wam.can`` (the puck protocol).

Arrays go in as any sequence of numbers and come out as numpy arrays; a wrong shape, a
non-number, or NaN where the core does not check for it itself is a ValueError.
"""

try:
    import numpy as _numpy  # noqa: F401  (the extension's arrays are numpy arrays)
except ImportError as e:  # pragma: no cover - depends on the interpreter
    import sys as _sys

    raise ImportError(
        f"wam needs numpy, which {_sys.executable} does not have (Debian: python3-numpy; "
        "use /usr/bin/python3, the interpreter the package is built for)") from e

from ._wam import (  # noqa: F401
    JOINTS,
    STATUS,
    Controller,
    ForwardKinematics,
    HybridConfig,
    PinvConfig,
    PlaneContact,
    Pose,
    TickResult,
    bias_forces,
    fk,
    gravity_torque,
    inverse_dynamics,
    is_fault,
    jacobian,
    jdot_qdot,
    joint_projectors,
    mass_matrix,
    model,
    omega_fj,
    omega_fj_complement,
    omega_mj,
    omega_mj_complement,
    omega_mj_fisher,
    pinv,
    status_names,
)
from . import can, sim  # noqa: F401,E402
