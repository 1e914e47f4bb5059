"""``vtbt bench senses``: cost of one simulated tactile frame (240 x 320) and of RGB-D renders.

The tactile frame is measured while the gripper holds the block of ``gen3_table`` (a real
contact: depth render behind the gel, Winkler indentation, shading, markers, noise), split into
its stages; the camera is the setup's overhead RealSense-like camera at 640 x 480. Medians of
``perf_counter`` over repeats; ``MUJOCO_GL=egl`` renders on the CPU here.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from ..backends.mujoco.backend import MujocoBackend


def _median_ms(fn, n: int) -> float:
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts) * 1e3


def _hold_block(b: MujocoBackend) -> None:
    arm, grip = b.robot.parts["arm"], b.robot.parts["gripper"]

    b.run_until(grip.open())
    X = np.eye(4)
    X[:3, :3] = np.diag([1.0, -1, -1])
    X[:3, 3] = [0.5, -0.15, 0.14]
    b.run_until(arm.move_joints(arm.ik(X).q))
    X[2, 3] = 0.02
    b.run_until(arm.move_linear(X, 0.05))
    b.run_until(grip.grasp(20.0))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="vtbt bench senses")
    ap.add_argument("--frames", type=int, default=60)
    ns = ap.parse_args(argv)
    b = MujocoBackend(robot="gen3_table")
    b.start(0)
    _hold_block(b)
    pad = b.robot.parts["left_pad"]
    pad.read()  # creates the renderer
    assert pad.read().contact, "the benchmark needs the pad in contact"

    def fresh_frame():
        pad._frame = None  # bypass the 30 Hz cache: a new frame every call
        return pad.read()

    total = _median_ms(fresh_frame, ns.frames)
    surface = _median_ms(pad.surface, ns.frames)
    s = pad.surface()
    normal, shear, cloth = pad.forces()
    indent = _median_ms(lambda: pad.gel.indentation(s, normal, cloth), ns.frames)
    ind = pad.gel.indentation(s, normal, cloth)
    shade = _median_ms(lambda: pad.gel.render(ind, shear), ns.frames)
    forces = _median_ms(pad.forces, ns.frames)
    print(f"vtbt bench senses: medians of {ns.frames} frames (perf_counter), MuJoCo on the CPU")
    print(f"  tactile frame 240x320, pad pressing a block at {normal:.1f} N: {total:.2f} ms  (target <= 5 ms; "
          f"Taxim reports 67 ms on CPU)")
    print(f"    depth render behind the gel {surface:.2f} ms, contact forces {forces:.2f} ms, "
          f"indentation {indent:.2f} ms, shading + markers + noise {shade:.2f} ms")
    cam = b.robot.parts["overhead"]
    cam.capture()

    def grab(**kw):
        def f():
            cam._frame = None
            return cam.capture(**kw)
        return f

    rgb = _median_ms(grab(depth=False), max(10, ns.frames // 3))
    rgbd = _median_ms(grab(depth=True), max(10, ns.frames // 3))
    seg = _median_ms(grab(depth=True, segmentation=True), max(10, ns.frames // 3))
    print(f"  RGB-D 480x640 (overhead camera): RGB {rgb:.1f} ms, RGB + depth {rgbd:.1f} ms, "
          f"+ segmentation {seg:.1f} ms")
    b.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
