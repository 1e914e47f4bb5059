"""Eq. 3 and Eq. 4 of the T-shirt paper, numbers in, numbers out, on a field learned from a grid."""

from __future__ import annotations

import numpy as np
import pytest

from skills.force_tracking_enclose.model import ForceTracker, fit_affine, shift_trajectory, train_field


def hanger_field(X: np.ndarray) -> np.ndarray:
    """A smooth stand-in for the shear a stretched neckline pulls with (N): saturating spring."""
    x, y = X[:, 0], X[:, 1]
    fx = -3.0 * np.tanh((x - 0.05) / 0.08) - 0.6 * y / 0.1
    fy = -2.0 * np.tanh(y / 0.06) + 0.8 * np.sin(x / 0.07)
    return np.stack([fx, fy], 1)


@pytest.fixture(scope="module")
def nominal():
    gx, gy = np.meshgrid(np.arange(0.0, 0.21, 0.01), np.arange(-0.02, 0.11, 0.01))  # a 1 cm grid, as D
    X = np.stack([gx.ravel(), gy.ravel()], 1)
    No, rep = train_field(X, hanger_field(X), epochs=1500, seed=0)
    return No, rep, X


def test_the_field_learns_the_grid(nominal):
    No, rep, X = nominal
    span = np.ptp(hanger_field(X))
    assert rep.val_rmse_n < 0.03 * span, rep  # interpolated points between grid samples
    assert rep.train_rmse_n < 0.03 * span


def test_eq3_recovers_a_known_affine_distortion_exactly(nominal):
    No, _, X = nominal
    A_true, b_true = np.array([[1.3, 0.2], [-0.1, 0.7]]), np.array([0.4, -0.25])
    Xr = X[::17][:12]
    Fr = No.numpy(Xr) @ A_true.T + b_true  # a shirt whose field is an affine map of the nominal one
    A, b, active = fit_affine(No, Xr, Fr)
    assert active
    assert np.allclose(A, A_true, atol=1e-5) and np.allclose(b, b_true, atol=1e-5)


def test_eq3_waits_for_six_informative_points(nominal):
    No, _, X = nominal
    Fr = np.full((8, 2), 0.05)  # all below 0.2 N
    A, b, active = fit_affine(No, X[:8], Fr)
    assert not active and np.array_equal(A, np.eye(2)) and np.array_equal(b, np.zeros(2))


def test_eq3_with_a_prior_stays_near_the_nominal_field_on_uninformative_readings(nominal):
    """A walk's first readings: the grasp's squeeze plus noise, nearly the same at every point."""
    No, _, X = nominal
    rng = np.random.default_rng(3)
    Xr = X[:8]
    Fr = np.array([0.8, 0.3]) + 0.05 * rng.standard_normal((8, 2))
    A_plain, *_ = fit_affine(No, Xr, Fr)
    A_prior, b_prior, active = fit_affine(No, Xr, Fr, prior_points=6)
    assert active
    assert np.linalg.norm(A_plain - np.eye(2)) > 0.5  # six unknowns fitted to noise
    assert np.linalg.norm(A_prior - np.eye(2)) < 0.5 * np.linalg.norm(A_plain - np.eye(2))
    # and with informative readings the prior barely moves the exact answer
    A_true, b_true = np.array([[1.3, 0.2], [-0.1, 0.7]]), np.array([0.4, -0.25])
    Xr = X[::5][:40]
    A, b, _ = fit_affine(No, Xr, No.numpy(Xr) @ A_true.T + b_true, prior_points=2)
    assert np.allclose(A, A_true, atol=0.1) and np.allclose(b, b_true, atol=0.1)


def test_eq3_informative_only_ignores_the_flat_start(nominal):
    No, _, X = nominal
    A_true, b_true = np.array([[1.3, 0.2], [-0.1, 0.7]]), np.array([0.4, -0.25])
    Xr = X[::7][:20]
    Fr = No.numpy(Xr) @ A_true.T + b_true
    Fr[:6] = 0.05  # before the cloth pulls: readings that no affine map of the field explains
    strong = np.linalg.norm(Fr, axis=1) > 0.2
    A, b, active = fit_affine(No, Xr, Fr, informative_only=True)
    assert active and np.allclose(A, A_true, atol=1e-4) and np.allclose(b, b_true, atol=1e-4), strong.sum()


def test_eq3_with_forgetting_follows_a_distortion_that_changes_along_the_path(nominal):
    No, _, X = nominal
    Xr = X[::5][:30]
    P = No.numpy(Xr)
    A1, b1 = np.eye(2), np.zeros(2)
    A2, b2 = np.array([[1.4, 0.1], [0.0, 1.2]]), np.array([-0.6, 0.3])  # the shirt pulls harder from here on
    Fr = np.concatenate([P[:20] @ A1.T + b1, P[20:] @ A2.T + b2])
    err = {}
    for forget in (1.0, 0.6):
        A, b, _ = fit_affine(No, Xr, Fr, forget=forget)
        err[forget] = np.abs(P[20:] @ A.T + b - Fr[20:]).mean()
    assert err[0.6] < 0.2 * err[1.0], err


def demo(No):
    s = np.linspace(0, 1, 25)
    X_d = np.stack([0.02 + 0.15 * s, 0.01 + 0.07 * s**2], 1)  # a 1 cm-step sweep up and across
    return X_d, No.numpy(X_d)  # the demonstration's forces on the trained shirt


@pytest.mark.parametrize("A,b,factor", [
    (np.eye(2), np.array([0.8, -0.5]), 0.5),  # a shirt that pulls harder one way: a shift fixes most
    (np.array([[1.25, 0.0], [0.0, 0.85]]), np.array([0.3, 0.2]), 0.9),  # stiffer and offset: a shift helps less
])
def test_eq4_lowers_the_predicted_tracking_error_on_a_distorted_field(nominal, A, b, factor):
    No, _, _ = nominal
    X_d, F_d = demo(No)
    _, w, before, after = shift_trajectory(No, A, b, X_d, F_d, iters=60)
    assert after < factor * before, (before, after)
    assert np.linalg.norm(w) > 1e-3


def test_eq4_with_a_full_affine_m_does_at_least_as_well_as_a_shift(nominal):
    No, _, _ = nominal
    X_d, F_d = demo(No)
    A, b = np.array([[1.25, 0.0], [0.0, 0.85]]), np.array([0.3, 0.2])
    *_, shift_only = shift_trajectory(No, A, b, X_d, F_d, iters=60)
    M, _, _, with_m = shift_trajectory(No, A, b, X_d, F_d, iters=60, affine=True)
    assert with_m <= shift_only + 1e-6 and not np.allclose(M, np.eye(2))


def test_eq4_above_only_moves_a_path_that_pulls_harder_and_leaves_one_that_pulls_less(nominal):
    No, _, _ = nominal
    X_d, F_d = demo(No)
    _, w_soft, *_ = shift_trajectory(No, 0.6 * np.eye(2), np.zeros(2), X_d, F_d, iters=60, above_px=0.1)
    assert np.allclose(w_soft, 0.0)  # a softer shirt: the demonstration's path pulls less - left alone
    _, w_stiff, before, after = shift_trajectory(No, 1.6 * np.eye(2), np.zeros(2), X_d, F_d, iters=60, above_px=0.1)
    assert np.linalg.norm(w_stiff) > 1e-3 and after < 0.9 * before, (before, after)  # measured: 1.03 -> 0.83 px


def test_eq4_with_a_dead_band_moves_a_path_where_the_shirt_pulls_far_less(nominal):
    """One-sided (above_px), a shirt pulling less than demonstrated everywhere leaves the path
    where it is - so a path once moved in to pull less never comes back; with below_px it is moved
    to pull more."""
    No, _, _ = nominal
    X_d, F_d = demo(No)
    soft = 0.5 * np.eye(2)
    _, w_stay, *_ = shift_trajectory(No, soft, np.zeros(2), X_d, F_d, iters=60, above_px=0.3)
    assert np.array_equal(w_stay, np.zeros(2))
    _, w_moved, before, after = shift_trajectory(No, soft, np.zeros(2), X_d, F_d, iters=60, above_px=0.3,
                                                 below_px=0.3)
    assert np.linalg.norm(w_moved) > 0.005 and after < 0.9 * before, (w_moved, before, after)  # 0.83 -> 0.71 px


def closed_loop(tracker: ForceTracker, true_field, F_d: np.ndarray) -> tuple[list[float], int | None]:
    """Walk ``tracker`` on a shirt whose shear is ``true_field``: the force error at each waypoint,
    and the waypoint where Eq. 3 switched on (None: never)."""
    x, errs, first = tracker.first_waypoint(), [], None
    for t in range(tracker.steps):
        F = true_field(x)[0]
        errs.append(np.linalg.norm(F - F_d[t]))
        x = tracker.next_waypoint(t, x, F)
        first = t if first is None and tracker.active else first
        if x is None:
            break
    return errs, first


def test_algorithm_2_tracks_the_demonstrated_forces_better_than_fixed_positions(nominal):
    No, _, _ = nominal
    X_d, F_d = demo(No)
    A, b = np.array([[1.2, 0.1], [0.0, 0.9]]), np.array([0.9, -0.4])
    true_field = lambda X: No.numpy(np.atleast_2d(X)) @ A.T + b  # noqa: E731 - the new shirt
    tracker = ForceTracker(No, X_d, F_d)
    errs, _ = closed_loop(tracker, true_field, F_d)
    fixed = np.linalg.norm(true_field(X_d) - F_d, axis=1)
    assert tracker.active  # Eq. 3 switched on after six informative points
    assert np.mean(errs[8:]) < 0.6 * np.mean(fixed[8:]), (np.mean(errs[8:]), np.mean(fixed[8:]))


def test_algorithm_2_counting_expected_pulls_corrects_a_shirt_that_pulls_less(nominal):
    """A slacker shirt reads little where N_o expects much; with only its own strong readings as
    evidence (informative_only) Eq. 3 starts late and the path is hardly corrected."""
    No, _, _ = nominal
    X_d, F_d = demo(No)
    true_field = lambda X: 0.6 * No.numpy(np.atleast_2d(X))  # noqa: E731

    def walk(**options):
        tracker = ForceTracker(No, X_d, F_d, min_force_n=1.0, informative_only=True, **options)
        errs, first = closed_loop(tracker, true_field, F_d)
        return first, float(np.mean(errs[8:]))

    fixed = float(np.linalg.norm(true_field(X_d) - F_d, axis=1)[8:].mean())
    first_read, err_read = walk()
    first_both, err_both = walk(count_expected=True)
    assert first_both < first_read  # measured: waypoint 13 vs 17
    assert err_both < 0.9 * fixed and err_both < 0.9 * err_read, (err_both, err_read, fixed)  # 0.78 vs 0.93, 0.92


def test_a_walk_started_shifted_keeps_its_shift_where_the_shirt_pulls_as_the_field_says(nominal):
    """``w0``: a second walk that must stretch the collar further starts from a shift; Eq. 4 then
    moves it only by what the forces ask for (above_px: only to pull less)."""
    No, _, _ = nominal
    X_d, F_d = demo(No)
    w0 = np.array([-0.02, 0.0])
    tracker = ForceTracker(No, X_d, F_d, w0=w0, above_px=3.0)
    path = [tracker.first_waypoint()]
    for t in range(tracker.steps):
        nxt = tracker.next_waypoint(t, path[-1], No.numpy(path[-1][None])[0])
        if nxt is None:
            break
        path.append(nxt)
    assert len(path) == len(X_d)
    np.testing.assert_allclose(np.array(path) - X_d, np.tile(w0, (len(X_d), 1)), atol=1e-9)


def test_a_task_bound_keeps_the_shift_out_of_a_direction_from_its_waypoint_on(nominal):
    """``bounds``: a stiffer shirt makes Eq. 4 move the path in and down; from waypoint 15 on the task
    allows no shift down (the lift must top out where demonstrated), so the shift comes back up at
    ``max_step_m`` per waypoint before it and stays within the bound after, while the shift in x,
    which the bound allows, is kept."""
    No, _, _ = nominal
    X_d, F_d = demo(No)
    stiff = lambda x: 1.6 * No.numpy(np.atleast_2d(x))[0]  # noqa: E731

    def walk(**options):
        tracker = ForceTracker(No, X_d, F_d, above_px=0.1, max_shift_m=0.03, **options)
        path = [tracker.first_waypoint()]
        while (nxt := tracker.next_waypoint(len(path) - 1, path[-1], stiff(path[-1]))) is not None:
            path.append(nxt)
        return np.array(path) - X_d

    free, kept = walk(), walk(bounds=(15, [-0.03, 0.0], [0.03, 0.03]))
    assert free[15:, 1].max() < -0.009  # measured: 1.1-1.3 cm down
    assert (kept[15:, 1] >= 0).all()
    j = np.arange(15)
    assert (kept[:15, 1] >= -0.01 * (15 - j) - 1e-12).all() and kept[14, 1] > free[14, 1]  # it narrows before
    np.testing.assert_allclose(kept[:, 0], free[:, 0], atol=1e-9)  # x: as the tracker moved it


def test_a_fit_that_mirrors_the_field_moves_no_path_with_proper_only(nominal):
    """``proper_only``: a shirt whose pull turns against what the field says (one axis mirrored) makes
    Eq. 3 fit det A < 0, and Eq. 4 would move the path through it; a stiffer shirt (det A > 0) is
    still tracked."""
    No, _, _ = nominal
    X_d, F_d = demo(No)

    def walk(A, **options):
        tracker = ForceTracker(No, X_d, F_d, above_px=0.1, max_shift_m=0.03, **options)
        path = [tracker.first_waypoint()]
        while (nxt := tracker.next_waypoint(len(path) - 1, path[-1], No.numpy(path[-1][None])[0] @ A.T)) is not None:
            path.append(nxt)
        return np.abs(np.array(path) - X_d).max(), tracker

    mirrored, stiff = np.diag([1.6, -1.6]), 1.6 * np.eye(2)
    moved, tracker = walk(mirrored)
    assert moved > 0.005 and np.linalg.det(tracker.A) < 0  # the paper's Eq. 4 follows the mirrored fit
    kept, tracker = walk(mirrored, proper_only=True)
    assert kept == 0.0 and tracker.active  # fitted, and not followed
    assert walk(stiff, proper_only=True)[0] > 0.005


class RidgeField:
    """Shear in x rising along +x (the shirt as demonstrated pulls where the path is 3 cm further -x),
    with or without a ridge 1 cm to the path's -x side: a field Eq. 4 sees across at once."""

    def __init__(self, ridge_px: float):
        self.ridge_px = ridge_px

    def numpy(self, X: np.ndarray) -> np.ndarray:
        x, y = np.atleast_2d(X).T
        return np.stack([10 * (x + 0.03) + self.ridge_px * np.exp(-((x + 0.01) / 0.004) ** 2), 20 * y**2 + 0.5], 1)


def test_downhill_only_takes_no_step_over_a_ridge_eq4_looks_across():
    """``downhill_only``: Eq. 4 finds the demonstration's pull 3 cm to the side and the paper's tracker
    walks there at ``max_step_m`` a waypoint, over the ridge between; each step must now itself be
    predicted to track better. Without a ridge it goes the whole way as the paper's does."""
    s = np.linspace(0, 1, 25)
    X_d = np.stack([np.zeros(25), 0.1 * s], 1)

    def walk(field, **options):
        F_d = field.numpy(X_d - [0.03, 0.0])
        tracker = ForceTracker(field, X_d, F_d, max_shift_m=0.03, **options)
        x, errs, path = tracker.first_waypoint(), [], []
        for t in range(tracker.steps):
            F = field.numpy(x)[0]  # the shirt is the field (Eq. 3 has nothing to correct)
            errs.append(np.linalg.norm(F - F_d[t]))
            path.append(x)
            if (x := tracker.next_waypoint(t, x, F)) is None:
                break
        return max(errs), np.array(path)[-1] - X_d[-1]

    crossed, w_paper = walk(RidgeField(4.0))
    assert crossed > 3.0 and np.allclose(w_paper, [-0.03, 0.0])  # measured: 4.2 on the ridge
    stayed, w_kept = walk(RidgeField(4.0), downhill_only=True)
    assert stayed < 0.5 and np.allclose(w_kept, 0.0)  # measured: 0.31, the unshifted path's own error
    _, w_open = walk(RidgeField(0.0), downhill_only=True)
    assert np.allclose(w_open, [-0.03, 0.0])
