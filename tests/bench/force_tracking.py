"""Per-step compute of the force-tracking update (Eq. 3 + Eq. 4), the T-shirt paper's Algorithm 2.

    .venv/bin/python tests/bench/force_tracking.py

Trains N_o on a 1 cm grid of a synthetic field (as dataset D would be), then times each online
step of the tracker over a 25-waypoint demonstration on a distorted field: median and p90 in ms
(target median <= 5 ms on these CPUs).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "skills" / "force_tracking_enclose" / "tests"))

from skills.force_tracking_enclose.model import ForceTracker, train_field  # noqa: E402
from test_model import demo, hanger_field  # noqa: E402


def main() -> int:
    torch.set_num_threads(1)  # a control process keeps to one core
    gx, gy = np.meshgrid(np.arange(0.0, 0.21, 0.01), np.arange(-0.02, 0.11, 0.01))
    X = np.stack([gx.ravel(), gy.ravel()], 1)
    t0 = time.perf_counter()
    No, rep = train_field(X, hanger_field(X), epochs=1500, seed=0)
    train_s = time.perf_counter() - t0
    X_d, F_d = demo(No)
    A, b = np.array([[1.2, 0.1], [0.0, 0.9]]), np.array([0.9, -0.4])
    times = []
    for _ in range(5):
        tracker = ForceTracker(No, X_d, F_d)
        x = tracker.first_waypoint()
        for t in range(tracker.steps):
            F = (No.numpy(x[None]) @ A.T + b)[0]
            t1 = time.perf_counter()
            x = tracker.next_waypoint(t, x, F)
            if t + 1 >= tracker.min_points:
                times.append(time.perf_counter() - t1)
            if x is None:
                break
    ms = np.array(times[:-1]) * 1e3
    print(f"force tracking: N_o (3 x 256 MLP) trained on {len(X)} grid points in {train_s:.1f} s, "
          f"validation RMSE {rep.val_rmse_n:.3f} N")
    print(f"  per-step update (Eq. 3 + Eq. 4, {tracker.iters} gradient steps, warm start): "
          f"median {statistics.median(ms):.2f} ms, p90 {np.percentile(ms, 90):.2f} ms over {len(ms)} steps "
          f"(target median <= 5 ms)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
