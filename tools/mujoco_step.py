"""Times one RK4 step of the two bare arms in MuJoCo, the reference figure
beside duet's cost per plant step (docs/run.md, Speed).

The model is tools/mujoco_reference.py's (robots/dual_planar.toml's arms,
no contacts), with a 1 ms step as duet's runs take by default. The steps
run inside MuJoCo (`mj_step(..., nstep=N)`), so Python's call costs almost
nothing. Prints the median and the fastest of the rounds, ns per step.

    pip install mujoco
    python3 tools/mujoco_step.py
"""

import statistics
import time

import mujoco
import numpy as np

from mujoco_reference import model_xml

STEPS = 100_000
ROUNDS = 15


def main():
    xml = model_xml().replace('timestep="1e-4"', 'timestep="1e-3"')
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(20240601)
    per_step = []
    for _ in range(ROUNDS):
        mujoco.mj_resetData(model, data)
        data.qpos[:] = rng.uniform(-1.0, 1.0, model.nq)
        # Torques that hold the arms up about as the controllers do.
        data.qfrc_applied[:] = rng.uniform(-5.0, 5.0, model.nv)
        start = time.perf_counter_ns()
        mujoco.mj_step(model, data, nstep=STEPS)
        per_step.append((time.perf_counter_ns() - start) / STEPS)
    print(
        f"mujoco {mujoco.__version__} RK4 step, dual arm: "
        f"median {statistics.median(per_step):.0f} ns, fastest {min(per_step):.0f} ns "
        f"({ROUNDS} rounds of {STEPS} steps)"
    )


if __name__ == "__main__":
    main()
