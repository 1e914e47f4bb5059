"""``vtbt bench robot``: IK solve time, control-step time and the MuJoCo backend's real-time factor.

Figures are medians over repeats (``perf_counter``); the real-time factor is simulated seconds
per wall second while the arm executes motions with its control loop at the physics rate.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from ..backends.mujoco.backend import MujocoBackend


def ik_times(backend: MujocoBackend, n: int, seed: int = 0) -> tuple[list[float], int]:
    arm = backend.robot.parts["arm"]
    kin = arm.kinematics
    rng = np.random.default_rng(seed)
    lo, hi = np.maximum(kin.lower, -np.pi), np.minimum(kin.upper, np.pi)
    poses = [kin.fk(rng.uniform(lo, hi)) for _ in range(n)]
    times, ok = [], 0
    for i, X in enumerate(poses):
        t0 = time.perf_counter()
        r = kin.ik(X, arm.home, seed=i)
        times.append(time.perf_counter() - t0)
        ok += r.success
    return times, ok


def step_times(backend: MujocoBackend, mode: str, steps: int) -> tuple[list[float], list[float]]:
    """Per step: (controller only, whole physics step with the controller)."""
    backend.start(0)
    arm = backend.robot.parts["arm"]
    if mode == "joint":
        arm.move_joints(arm.home + np.array([0.5, -0.3, 0.4, 0.4, -0.5, 0.3, 0.6]))
    else:
        X = arm.fk()
        X[:3, 3] += [0.0, 0.1, -0.1]
        arm.move_linear(X)
    ctrl_t, step_t = [], []
    for _ in range(steps):
        t0 = time.perf_counter()
        backend.step()
        step_t.append(time.perf_counter() - t0)
        t1 = time.perf_counter()
        arm.control(backend.data.time)  # the same call the step makes, timed alone
        ctrl_t.append(time.perf_counter() - t1)
    return ctrl_t, step_t


def real_time_factor(backend: MujocoBackend, sim_s: float) -> float:
    backend.start(0)
    arm = backend.robot.parts["arm"]
    goals = [arm.home + d for d in (np.array([0.5, -0.3, 0.4, 0.4, -0.5, 0.3, 0.6]), np.zeros(7))]
    t0, k = time.perf_counter(), 0
    st = arm.move_joints(goals[0])
    while backend.data.time < sim_s:
        if st.done:
            k += 1
            st = arm.move_joints(goals[k % 2])
        backend.advance(0.02)  # a 50 Hz tree tick
    return backend.data.time / (time.perf_counter() - t0)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="vtbt bench robot")
    ap.add_argument("--robot", default="kinova_gen3_2f85")
    ap.add_argument("--ik", type=int, default=200, help="random reachable poses")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--sim-s", type=float, default=20.0)
    ns = ap.parse_args(argv)
    b = MujocoBackend(robot=ns.robot)
    b.start(0)
    print(f"vtbt bench robot: {ns.robot}, control {1 / b.model.opt.timestep:.0f} Hz, medians (perf_counter)")
    times, ok = ik_times(b, ns.ik)
    ms = np.array(times) * 1e3
    print(f"  IK, {ns.ik} random reachable poses from home: median {np.median(ms):.3f} ms, p90 {np.percentile(ms, 90):.3f} ms, "
          f"solved {ok}/{ns.ik}  (target median < 0.5 ms)")
    for mode in ("joint", "linear"):
        c, s = step_times(b, mode, ns.steps)
        print(f"  control step ({mode:6s}): controller {statistics.median(c) * 1e6:6.1f} us, physics step with it "
              f"{statistics.median(s) * 1e6:6.1f} us  (budget {b.model.opt.timestep * 1e6:.0f} us of sim time)")
    rtf = [real_time_factor(b, ns.sim_s) for _ in range(3)]
    print(f"  real-time factor, arm alone, joint motions ticked at 50 Hz: median {statistics.median(rtf):.1f}x "
          f"(runs {', '.join(f'{r:.1f}' for r in rtf)})  (target >= 5)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
