"""Force-tracking enclose (T-shirt paper, Sec. III-D/E, Algorithm 2): the numerical core.

- :class:`TactileField` ``N_o``: an MLP (3 hidden layers of 256) from a 2-D gripper position in
  the hanger plane to the 2-D shear force the tactile pad measures there, trained on a position-force
  dataset ``D`` sampled on a 1 cm grid (:func:`train_field`; validation on linearly interpolated
  points, as the paper does).
- Eq. 3 (:func:`fit_affine`): ``A, b = argmin sum_j ||A N_o(x_j) + b - F_j||`` over the forces measured
  so far: linear least squares, solved in closed form, only once >= 6 measurements exceed 0.2 N.
- Eq. 4 (:func:`shift_trajectory`): ``w = argmin sum_{j>t} ||N_t(M x_j^d + w) - F_j^d||`` by gradient
  through the (differentiable) field; ``M = I`` by default (the paper's stable choice), a full
  affine ``M`` optionally.
- :class:`ForceTracker`: Algorithm 2's loop, one call per waypoint.

No py_trees and no robot here: numbers in, numbers out.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn


class TactileField(nn.Module):
    """``N_o``: position (m, hanger plane) -> shear force (N). Inputs are normalised inside."""

    def __init__(self, hidden: int = 256, layers: int = 3):
        super().__init__()
        dims = [2] + [hidden] * layers
        mods: list[nn.Module] = []
        for a, b in zip(dims, dims[1:]):
            mods += [nn.Linear(a, b), nn.Tanh()]
        mods.append(nn.Linear(hidden, 2))
        self.net = nn.Sequential(*mods)
        self.register_buffer("x_mean", torch.zeros(2))
        self.register_buffer("x_scale", torch.ones(2))
        self.register_buffer("f_scale", torch.ones(1))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net((x - self.x_mean) / self.x_scale) * self.f_scale

    def numpy(self, x: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return self(torch.as_tensor(np.asarray(x), dtype=torch.float32)).numpy().astype(float)


def interpolated_validation(X: np.ndarray, F: np.ndarray, k: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """``k`` points linearly interpolated between every other consecutive sample (the paper), where
    those two samples are grid neighbours (not across the end of a grid row)."""
    xs, fs = [], []
    if len(X) < 3:
        return np.zeros((0, 2)), np.zeros((0, 2))
    step = np.median(np.linalg.norm(np.diff(X, axis=0), axis=1))
    for i in range(0, len(X) - 2, 2):
        if np.linalg.norm(X[i + 2] - X[i]) > 2.5 * step:
            continue
        for a in np.linspace(0, 1, k + 2)[1:-1]:
            xs.append((1 - a) * X[i] + a * X[i + 2])
            fs.append((1 - a) * F[i] + a * F[i + 2])
    return np.array(xs), np.array(fs)


@dataclass
class TrainReport:
    train_rmse_n: float
    val_rmse_n: float
    epochs: int
    history: list[tuple[int, float, float]] = field(default_factory=list)


def train_field(X: np.ndarray, F: np.ndarray, *, epochs: int = 1500, lr: float = 2e-3, seed: int = 0,
                progress: bool = False) -> tuple[TactileField, TrainReport]:
    """Fit ``N_o`` to the dataset ``D = (X, F)``; keeps the weights of the best validation error."""
    torch.manual_seed(seed)
    X, F = np.asarray(X, float), np.asarray(F, float)
    model = TactileField()
    model.x_mean.copy_(torch.as_tensor(X.mean(0), dtype=torch.float32))
    model.x_scale.copy_(torch.as_tensor(X.std(0) + 1e-6, dtype=torch.float32))
    model.f_scale.fill_(float(np.abs(F).max()) + 1e-6)
    Xv, Fv = interpolated_validation(X, F)
    xt, ft = torch.as_tensor(X, dtype=torch.float32), torch.as_tensor(F, dtype=torch.float32)
    xv, fv = torch.as_tensor(Xv, dtype=torch.float32), torch.as_tensor(Fv, dtype=torch.float32)
    opt = torch.optim.Adam(model.parameters(), lr=lr)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, epochs)
    best, best_state = float("inf"), None
    report = TrainReport(0.0, 0.0, epochs)
    bar = None
    if progress:
        from tqdm import tqdm  # noqa: PLC0415 - only for the command line

        bar = tqdm(total=epochs, desc="tactile field", unit="epoch")
    for ep in range(epochs):
        opt.zero_grad()
        loss = ((model(xt) - ft) ** 2).mean()
        loss.backward()
        opt.step()
        sched.step()
        if ep % 25 == 0 or ep == epochs - 1:
            with torch.no_grad():
                val = float(((model(xv) - fv) ** 2).mean().sqrt()) if len(xv) else float(loss.detach().sqrt())
            report.history.append((ep, float(loss.detach().sqrt()), val))
            if val < best:
                best, best_state = val, {k: v.clone() for k, v in model.state_dict().items()}
        if bar:
            bar.update(1)
    if bar:
        bar.close()
    model.load_state_dict(best_state)
    with torch.no_grad():
        report.train_rmse_n = float(((model(xt) - ft) ** 2).mean().sqrt())
    report.val_rmse_n = best
    return model.eval(), report


def fit_affine(No: TactileField, X_run: np.ndarray, F_run: np.ndarray, *, min_points: int = 6,
               min_force_n: float = 0.2, nominal: np.ndarray | None = None, informative_only: bool = False,
               prior_points: float = 0.0, forget: float = 1.0,
               count_expected: bool = False) -> tuple[np.ndarray, np.ndarray, bool]:
    """Eq. 3. Returns (A, b, active); inactive (identity) until enough informative measurements.

    ``nominal``: ``N_o(X_run)`` if the caller already has it (the tracker keeps it per waypoint).
    ``informative_only``: fit only the measurements above ``min_force_n`` (the paper fits them all).
    ``prior_points``: ridge towards the uncorrected field (A = I, b = 0), worth this many measurements:
    0 is the paper's plain least squares; on a walk whose readings barely change, the six unknowns
    are otherwise fitted to noise.
    ``forget``: the weight of a reading falls by this factor per newer one (1: all alike, the paper):
    a shirt that pulls harder than the field only on part of the path is corrected while it does.
    ``count_expected``: a reading is also evidence where the field expected more than ``min_force_n``
    (a shirt that pulls less than the field shows it by reading little where N_o expects much).
    """
    X_run, F_run = np.asarray(X_run, float), np.asarray(F_run, float)
    if not len(F_run):
        return np.eye(2), np.zeros(2), False
    P = None if nominal is None else np.asarray(nominal, float)  # nominal predictions
    strong = np.linalg.norm(F_run, axis=1) > min_force_n
    if count_expected:
        P = No.numpy(X_run) if P is None else P
        strong |= np.linalg.norm(P, axis=1) > min_force_n
    if int(strong.sum()) < min_points:
        return np.eye(2), np.zeros(2), False
    P = No.numpy(X_run) if P is None else P  # N_o only once there is enough evidence to fit
    if informative_only:
        P, F_run = P[strong], F_run[strong]
    wt = forget ** np.arange(len(P) - 1, -1, -1, dtype=float)  # the newest reading weighs 1
    Phi = np.hstack([P, np.ones((len(P), 1))]) * np.sqrt(wt)[:, None]  # F ~ [P 1] [A^T; b^T], weighted rows
    F_run = F_run * np.sqrt(wt)[:, None]
    if prior_points <= 0:
        sol, *_ = np.linalg.lstsq(Phi, F_run, rcond=None)
    else:  # (Phi^T Phi + L) theta = Phi^T F + L theta_0, L worth prior_points readings of typical size
        typical = (wt[:, None] * P**2).sum(axis=0) / wt.sum()
        L = prior_points * np.diag(np.append(typical + 1e-9, 1.0))
        theta0 = np.vstack([np.eye(2), np.zeros((1, 2))])
        sol = np.linalg.solve(Phi.T @ Phi + L, Phi.T @ F_run + L @ theta0)
    return sol[:2].T, sol[2], True


def _counted(pred: np.ndarray, F_d: np.ndarray, above_px: float | None, below_px: float | None) -> np.ndarray:
    """Which points Eq. 4 counts (see :func:`shift_trajectory`'s ``above_px`` and ``below_px``)."""
    if above_px is None:
        return np.ones(len(F_d), bool)
    mag, mag_d = np.linalg.norm(pred, axis=1), np.linalg.norm(F_d, axis=1)
    return (mag > mag_d + above_px) | (mag < mag_d - below_px if below_px is not None else False)


def tracking_error(pred: np.ndarray, F_d: np.ndarray, above_px: float | None = None,
                   below_px: float | None = None) -> float:
    """Eq. 4's objective for predicted shear ``pred`` along the demonstration's ``F_d``: the mean
    ``||pred - F^d||`` over the points counted."""
    return float((np.linalg.norm(pred - F_d, axis=1) * _counted(pred, F_d, above_px, below_px)).mean())


def shift_trajectory(No: TactileField, A: np.ndarray, b: np.ndarray, X_d: np.ndarray, F_d: np.ndarray, *,
                     w0: np.ndarray | None = None, affine: bool = False, iters: int = 8,
                     max_shift_m: float = 0.1, h: float = 1e-4,
                     above_px: float | None = None, below_px: float | None = None,
                     bounds: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Eq. 4 over the remaining demonstration ``X_d, F_d``: returns (M, w, error before, after).

    Minimises the paper's objective, the mean force-tracking error ``||N_t(M x + w) - F^d||`` (N)
    predicted by ``N_t = A N_o + b``, by Gauss-Newton on the field's Jacobian with iteratively
    reweighted least squares (weights 1 / ||r_j|| turn the squared problem into the sum of norms)
    and a backtracking line search. The Jacobian comes from one batched evaluation of the network
    at the points and their small shifts, so a step costs a few forward passes (the control loop's
    budget), warm-started from the last step's ``w``.

    ``above_px``: count a point's error only where the predicted shear is larger than the
    demonstration's by more than this (a path is moved to pull less, never to pull more; the margin
    keeps the field's own error from moving it). None: both ways, the paper.
    ``below_px`` (with ``above_px``): count it also where the prediction is under the demonstration's
    by more than this - a dead band instead of a one-sided cost, so that a path moved to pull less
    comes back once the shirt pulls much less than demonstrated (one-sided, nothing pulls it back:
    measured on a stiff large shirt, the path moved 5.7 cm in and the shear fell to 2.8 px where the
    demonstration read 6.6, and the collar missed the tip). None: a moved path stays.
    ``bounds``: (lo, hi), each axis's range for ``w`` (default +-``max_shift_m``).
    """
    X_d, F_d = np.asarray(X_d, float), np.asarray(F_d, float)
    n = len(X_d)
    A, b = np.asarray(A, float), np.asarray(b, float)
    p = np.concatenate([np.eye(2).ravel(), np.zeros(2) if w0 is None else np.asarray(w0, float)])
    free = np.arange(6) if affine else np.arange(4, 6)
    lo, hi = (np.full(2, -max_shift_m), np.full(2, max_shift_m)) if bounds is None else map(np.asarray, bounds)

    def points(q: np.ndarray) -> np.ndarray:
        return X_d @ q[:4].reshape(2, 2).T + q[4:]

    def residuals(batch: np.ndarray) -> np.ndarray:
        return No.numpy(batch) @ A.T + b

    def counted(pred: np.ndarray) -> np.ndarray:
        return _counted(pred, F_d, above_px, below_px)

    def cost(pred: np.ndarray) -> float:
        return tracking_error(pred, F_d, above_px, below_px)

    before = best = None
    for it in range(max(1, iters)):
        # one batch: (first time only: the unshifted points,) the points, then the points moved by h
        # along each free parameter
        batch = [X_d] if before is None else []
        batch.append(points(p))
        for k in free:
            q = p.copy()
            q[k] += h
            batch.append(points(q))
        out = residuals(np.concatenate(batch)).reshape(len(batch), n, 2)
        if before is None:
            before, out = cost(out[0]), out[1:]
            best = cost(out[0])
        if it >= iters:
            break
        r = out[0] - F_d
        J = np.stack([(out[i + 1] - out[0]) / h for i in range(len(free))], axis=-1)  # n x 2 x k
        wts = counted(out[0]) / np.maximum(np.linalg.norm(r, axis=1), 1e-3)
        if not wts.any():
            break  # nothing pulls harder than the demonstration (above_px): no reason to move
        H = np.einsum("n,nik,nil->kl", wts, J, J) + 1e-9 * np.eye(len(free))
        g = np.einsum("n,nik,ni->k", wts, J, r)
        step = -np.linalg.solve(H, g)
        prev = best
        for frac in (1.0, 0.5, 0.25, 0.1):  # backtracking: keep only steps that lower the cost
            q = p.copy()
            q[free] += frac * step
            q[4:] = np.clip(q[4:], lo, hi)
            c = cost(residuals(points(q)))
            if c < best:
                p, best = q, c
                break
        if prev - best < 1e-4 * prev:
            break  # converged (or no step helps)
    return p[:4].reshape(2, 2), p[4:].copy(), before, best


class ForceTracker:
    """Algorithm 2, one waypoint at a time: ``next_waypoint(t, x_t, F_t)`` -> ``x_{t+1}``.

    Defaults are the paper's. Options for a field that is only roughly right: ``informative_only``
    and ``prior_points`` (see :func:`fit_affine`), ``horizon`` (Eq. 4 over the next waypoints
    only, not the whole remainder: far points lie where D has no samples and the field
    extrapolates), ``max_step_m`` (how much the shift may change per waypoint), ``max_shift_m`` (how far
    it may go in all: where D has samples), ``forget`` and ``count_expected`` (see :func:`fit_affine`),
    ``above_px`` and ``below_px`` (see :func:`shift_trajectory`), ``w0`` (the shift the walk starts
    from; the paper's is zero), ``bounds`` (see :meth:`limits`), ``proper_only``: Eq. 4 moves the
    path only through a corrected field that keeps N_o's orientation (det A > 0). A stiffer, softer or
    offset shirt scales and shifts the field; a fit that mirrors it comes from another contact than
    D's, and a path moved through it goes where nothing says the shirt pulls less. ``downhill_only``:
    the shift takes a step (at most ``max_step_m``) only where N_t predicts the step itself tracks
    better than staying. Eq. 4 may find its optimum on the far side of a ridge of the field; walked
    there a step at a time, the path crosses the ridge (measured on stiff large: the shift swung from
    +3 cm to -3 cm in x over three waypoints, and the shear rose from 5 to 10.7 px on the way).
    """

    def __init__(self, No: TactileField, X_d: np.ndarray, F_d: np.ndarray, *, affine: bool = False,
                 min_points: int = 6, min_force_n: float = 0.2, iters: int = 8, max_step_m: float = 0.01,
                 informative_only: bool = False, prior_points: float = 0.0, horizon: int = 0,
                 forget: float = 1.0, max_shift_m: float = 0.1, above_px: float | None = None,
                 count_expected: bool = False, w0: np.ndarray | None = None, below_px: float | None = None,
                 bounds: tuple[int, np.ndarray, np.ndarray] | None = None, proper_only: bool = False,
                 downhill_only: bool = False):
        self.No, self.X_d, self.F_d = No, np.asarray(X_d, float), np.asarray(F_d, float)
        self.affine, self.min_points, self.min_force_n, self.iters = affine, min_points, min_force_n, iters
        self.max_step_m = max_step_m  # a fit on the first few, nearly equal readings is ill-conditioned
        # and once moved the arm 5+ cm in one step (saturating the pad)
        self.informative_only, self.prior_points, self.horizon = informative_only, prior_points, horizon
        self.forget, self.max_shift_m = forget, max_shift_m  # the shift stays where D has samples
        self.above_px, self.below_px, self.count_expected = above_px, below_px, count_expected
        self.proper_only, self.downhill_only = proper_only, downhill_only
        self.bounds = None if bounds is None else (int(bounds[0]), np.asarray(bounds[1], float), np.asarray(bounds[2], float))
        self.X_run: list[np.ndarray] = []
        self.F_run: list[np.ndarray] = []
        self.P_run: list[np.ndarray] = []  # N_o at each visited waypoint
        self.w = np.zeros(2) if w0 is None else np.asarray(w0, float).copy()  # a walk may start shifted
        self.M = np.eye(2)
        self.A, self.b, self.active = np.eye(2), np.zeros(2), False
        self._w_from = self.w.copy()

    @property
    def steps(self) -> int:
        return len(self.X_d)

    def first_waypoint(self) -> np.ndarray:
        return self.X_d[0] + self.w

    def observe(self, x: np.ndarray, F: np.ndarray) -> None:
        """One more reading for Eq. 3 (a waypoint's, or one taken on the way to it)."""
        self.X_run.append(np.asarray(x, float))
        self.F_run.append(np.asarray(F, float))
        self.P_run.append(self.No.numpy(np.asarray(x, float)[None])[0])

    def next_waypoint(self, t: int, x_t: np.ndarray, F_t: np.ndarray) -> np.ndarray | None:
        """Record the force measured at waypoint ``t`` (0-based); the next waypoint, None at the end."""
        self.observe(x_t, F_t)
        if t + 1 >= self.steps:
            return None
        self._w_from = self.w.copy()  # the most the shift may change is counted per waypoint
        return self.replan(t)

    def limits(self, j: int) -> tuple[np.ndarray, np.ndarray]:
        """The range of the shift at waypoint ``j``: +-``max_shift_m``, narrowed by ``bounds`` = (k, lo,
        hi), a task constraint kept through Eq. 4: from waypoint k on the shift stays in [lo, hi] (the
        medium's lift past and over the free tip may reach further, never less far). The range widens
        by ``max_step_m`` per waypoint before k, so the shift comes into it at the pace it may move."""
        lo, hi = np.full(2, -self.max_shift_m), np.full(2, self.max_shift_m)
        if self.bounds is None:
            return lo, hi
        k, b_lo, b_hi = self.bounds
        slack = max(0, k - j) * self.max_step_m
        return np.clip(b_lo - slack, lo, hi), np.clip(b_hi + slack, lo, hi)

    def replan(self, t: int) -> np.ndarray:
        """Waypoint ``t + 1`` from all readings so far: after :meth:`next_waypoint`, again after each
        reading taken on the way there (the shift still changes by at most ``max_step_m`` in all)."""
        lo, hi = self.limits(t + 1)
        self.w = np.clip(self.w, lo, hi)  # without evidence too: the bounds are the task's, not the field's
        if len(self.X_run) < self.min_points:  # the paper: the demonstration's own next point while t < 6
            return self.X_d[t + 1] + self.w  # (readings taken on the way count too)
        self.A, self.b, self.active = fit_affine(self.No, np.array(self.X_run), np.array(self.F_run),
                                                 min_points=self.min_points, min_force_n=self.min_force_n,
                                                 nominal=np.array(self.P_run), informative_only=self.informative_only,
                                                 prior_points=self.prior_points, forget=self.forget,
                                                 count_expected=self.count_expected)
        unfitted = not self.active and self.informative_only
        mirrored = self.active and self.proper_only and np.linalg.det(self.A) <= 0
        if unfitted or mirrored:  # no evidence yet, or none for a move: keep the path as it is
            return self.M @ self.X_d[t + 1] + self.w
        end = self.steps if self.horizon <= 0 else min(self.steps, t + 1 + self.horizon)
        X_d, F_d = self.X_d[t + 1:end], self.F_d[t + 1:end]
        M_was, w_was = self.M, self.w
        self.M, w, _, _ = shift_trajectory(self.No, self.A, self.b, X_d, F_d,
                                           w0=self.w, affine=self.affine, iters=self.iters,
                                           max_shift_m=self.max_shift_m, above_px=self.above_px,
                                           below_px=self.below_px, bounds=(lo, hi))
        self.w = np.clip(self._w_from + np.clip(w - self._w_from, -self.max_step_m, self.max_step_m), lo, hi)
        if self.downhill_only and not (np.array_equal(self.w, w_was) and np.array_equal(self.M, M_was)):
            stepped, stayed = self.predicted_errors(X_d, F_d, [(self.M, self.w), (M_was, w_was)])
            if stepped >= stayed:
                self.M, self.w = M_was, w_was  # the step Eq. 4 would take now is not the better for it
        return self.M @ self.X_d[t + 1] + self.w

    def predicted_errors(self, X_d: np.ndarray, F_d: np.ndarray, walks: list[tuple[np.ndarray, np.ndarray]]) -> list[float]:
        """Eq. 4's objective along ``X_d, F_d`` walked as each ``M x + w`` of ``walks``, through the
        latest fit of Eq. 3: one pass of N_o over them all (the update's cost is N_o's passes)."""
        pred = self.No.numpy(np.concatenate([X_d @ M.T + w for M, w in walks])) @ self.A.T + self.b
        return [tracking_error(p, F_d, self.above_px, self.below_px) for p in np.split(pred, len(walks))]
