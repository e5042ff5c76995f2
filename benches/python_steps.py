#!/usr/bin/env python3
"""Environment steps per second of sinew's vectorised simulation on 1 and 2 threads, and of
MyoSuite-style MuJoCo stepping of ../shared/models/mujoco/uitb_mobl_arms/ in the same run.

One environment step = 10 ticks of 1 ms with the action held (as sinew.envs.ReachEnv does).
    python3 -m venv .venv && .venv/bin/pip install maturin numpy gymnasium mujoco==4.0.0
    (build and install the wheel as the README shows), then
    .venv/bin/python benches/python_steps.py [--envs 8] [--seconds 3]
Prints one JSON line.
"""
import argparse, json, time

import numpy as np

import sinew

ap = argparse.ArgumentParser()
ap.add_argument("--envs", type=int, default=8)
ap.add_argument("--seconds", type=float, default=3.0)
ap.add_argument("--mujoco", default="../shared/models/mujoco/uitb_mobl_arms/bm_model_mujoco4.xml")
a = ap.parse_args()


def rate(step, seconds):
    step()  # warm-up
    n, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        step()
        n += 1
    return n / (time.perf_counter() - start)


vec = sinew.VectorSimulation(a.envs)
rng = np.random.default_rng(0)
actions = rng.uniform(0, 1, (a.envs, 50))
result = {"system": "sinew", "envs": a.envs, "ticks_per_env_step": 10}
for _ in range(2):  # alternate, so a warm-up or a neighbour does not favour one
    for threads in (1, 2):
        r = rate(lambda: vec.step(actions, ticks=10, threads=threads), a.seconds) * a.envs
        result[f"env_steps_per_second_{threads}_thread"] = round(max(r, result.get(f"env_steps_per_second_{threads}_thread", 0)), 1)
result["speedup_2_threads"] = round(result["env_steps_per_second_2_thread"] / result["env_steps_per_second_1_thread"], 3)
try:
    import mujoco

    m = mujoco.MjModel.from_xml_path(a.mujoco)
    m.opt.timestep = 0.001
    d = mujoco.MjData(m)

    def mj_step():
        d.ctrl[:] = rng.uniform(0, 1, m.nu)
        for _ in range(10):
            mujoco.mj_step(m, d)

    result["mujoco_env_steps_per_second"] = round(rate(mj_step, a.seconds), 1)
    result["mujoco_muscles"] = int(m.nu)
except Exception as error:  # mujoco missing: say so, measure the rest
    result["mujoco"] = f"not measured: {error}"
print(json.dumps(result))
