"""Reference numbers for duet's arm dynamics from MuJoCo, an independent
rigid-body library.

Builds the default dual arm (robots/dual_planar.toml) as MJCF: one chain of
three hinges per arm, about z, in the x-y plane, gravity along -y. MuJoCo's
hinge angles are the relative joint angles q (theta_j = q_1 + ... + q_j) and
its joint torques are duet's T, so the file stores MuJoCo's own coordinates
and tests/model_mujoco.rs converts.

Regenerate with:
    pip install mujoco
    python3 tools/mujoco_reference.py > tests/fixtures/mujoco_reference.json
"""

import json
import sys

import mujoco
import numpy as np

GRAVITY = 9.81
ARMS = {
    "left": {
        "base": (0.0, 0.0),
        "links": [
            (0.50, 0.25, 4.0, 0.0833),
            (0.40, 0.20, 3.0, 0.040),
            (0.20, 0.10, 1.0, 0.0033),
        ],
    },
    "right": {
        "base": (0.6, 0.0),
        "links": [
            (0.45, 0.20, 3.6, 0.061),
            (0.45, 0.22, 3.2, 0.054),
            (0.15, 0.07, 0.8, 0.0015),
        ],
    },
}


def chain(name, arm):
    """Nested bodies: each link's frame at its joint, the link pointing -y at q = 0."""
    bx, by = arm["base"]
    xml = ""
    closing = ""
    parent_length = None
    for j, (length, com, mass, inertia) in enumerate(arm["links"], start=1):
        pos = f"{bx} {by} 0" if parent_length is None else f"0 {-parent_length} 0"
        # Only Izz acts on a hinge about z; Ixx and Iyy just need to be valid.
        xml += (
            f'<body name="{name}{j}" pos="{pos}">'
            f'<joint name="{name}_q{j}" type="hinge" axis="0 0 1" damping="0" armature="0"/>'
            f'<inertial pos="0 {-com} 0" mass="{mass}" diaginertia="{inertia} {inertia} {inertia}"/>'
        )
        closing += "</body>"
        parent_length = length
    return xml + closing


def model_xml():
    bodies = "".join(chain(name, arm) for name, arm in ARMS.items())
    return (
        '<mujoco model="duet_dual_planar">'
        '<compiler angle="radian"/>'
        f'<option gravity="0 {-GRAVITY} 0" integrator="RK4" timestep="1e-4">'
        '<flag contact="disable" energy="enable"/></option>'
        f"<worldbody>{bodies}</worldbody></mujoco>"
    )


def main():
    model = mujoco.MjModel.from_xml_string(model_xml())
    data = mujoco.MjData(model)
    rng = np.random.default_rng(20240601)
    cases = []
    for case in range(40):
        q = rng.uniform(-np.pi, np.pi, 6)
        qdot = rng.uniform(-3.0, 3.0, 6) if case % 4 else np.zeros(6)
        tau = rng.uniform(-20.0, 20.0, 6) if case % 3 else np.zeros(6)
        data.qpos[:] = q
        data.qvel[:] = qdot
        data.qfrc_applied[:] = tau
        data.ctrl[:] = 0.0
        mujoco.mj_forward(model, data)
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        for side, dofs in (("left", slice(0, 3)), ("right", slice(3, 6))):
            cases.append(
                {
                    "arm": side,
                    "q": q[dofs].tolist(),
                    "qdot": qdot[dofs].tolist(),
                    "tau": tau[dofs].tolist(),
                    "mass_matrix_q": full[dofs, dofs].tolist(),
                    "qacc": data.qacc[dofs].tolist(),
                    "bias_q": data.qfrc_bias[dofs].tolist(),
                }
            )
    out = {
        "generator": "tools/mujoco_reference.py",
        "mujoco_version": mujoco.__version__,
        "gravity": GRAVITY,
        "coordinates": "MuJoCo hinge angles q (relative), joint torques tau; "
        "theta = P q with P lower-triangular ones",
        "cases": cases,
    }
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
