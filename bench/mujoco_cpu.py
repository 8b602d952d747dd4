# MuJoCo's humanoid (dm_control's model), native rollouts as ../shared/bench/mujoco_humanoid.sh
# runs them (same model, controls and repetitions), timed in process CPU time as well: on a shared,
# loaded machine the wall time mostly measures the other processes. Run with that script's venv,
# in its model folder (bench/physics.ts does). Prints the median of 7.
import mujoco, time, numpy as np
from mujoco import rollout
m = mujoco.MjModel.from_xml_path('dm_control/suite/humanoid.xml'); d = mujoco.MjData(m)
steps = int(10 / m.opt.timestep); rng = np.random.default_rng(0)
n = mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_FULLPHYSICS)
init = np.zeros((1, n)); mujoco.mj_getState(m, d, init[0], mujoco.mjtState.mjSTATE_FULLPHYSICS)
cpu, wall = [], []
for rep in range(7):
    ctrl = rng.uniform(-1, 1, (1, steps, m.nu)); c0 = time.process_time(); t0 = time.perf_counter()
    rollout.rollout(m, d, init, ctrl)
    cpu.append(time.process_time() - c0); wall.append(time.perf_counter() - t0)
cpu.sort(); wall.sort()
print(f"mujoco humanoid: {cpu[3]*1000:.0f} ms CPU per 10 s episode (wall {wall[3]*1000:.0f} ms; median of 7; {steps} steps at {1/m.opt.timestep:.0f} Hz, {m.nbody} bodies, {m.nu} actuators)")
