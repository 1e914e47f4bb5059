"""A GelSight-Mini-like optical tactile image from what touches the gel (numpy + OpenCV only).

Inputs per frame: the distance map of whatever lies in front of the gel (an orthographic depth
render from behind it, the pad itself hidden), the normal and shear force on the pad, and whether
the contact is cloth. The pipeline:

1. *Indentation* (Winkler elastic foundation): the gel sinks in by ``delta - s(x)`` wherever the
   surface ``s`` of the object is within ``delta``; ``delta`` is solved so that
   ``stiffness * sum(indentation) * pixel_area = normal force``. Cloth adds a woven height texture.
   Indentation saturates at ``max_indent_m``.
2. *Shading*: surface normals of the indented membrane lit by three coloured lights from three
   sides, over the unloaded pad's colour, as in GelSight sensors.
3. *Markers*: a 7 x 9 dot grid displaced by the shear traction spread over the contact: each
   marker moves by ``gain * F_shear * w``, ``w`` the local indentation over its mean, so the mean
   displacement is ``gain * |F_shear|``; a marker saturates at ``marker_max_px`` (stiff shirts
   saturate the sensor in the T-shirt paper).
4. Sensor noise.

All gains live in the robot config (``robots/*/robot.yaml``, part ``type: tactile``); calibrating
them against a real sensor is described in ``docs/tactile.md``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np


@dataclass
class GelConfig:
    width: int = 320  # px, along the finger
    height: int = 240  # px, across it
    m_per_px: float = 0.0143 / 240  # the orthographic view's extent / rows
    camera_gap_m: float = 0.006  # gel surface distance from its camera
    stiffness_n_per_m3: float = 1.0e8  # Winkler modulus ~ E / thickness (0.3 MPa / 3 mm)
    max_indent_m: float = 1.5e-3  # the gel bottoms out
    max_surface_m: float = 3.0e-3  # farther than this from the gel touches nothing
    texture_amp_m: float = 1.2e-4  # woven cloth height variation
    texture_period_m: float = 6.0e-4  # thread spacing
    light_elevation_deg: float = 30.0
    shading_gain: float = 420.0  # intensity per unit of normal tilt
    base_rgb: tuple[float, float, float] = (118.0, 124.0, 132.0)
    marker_rows: int = 7
    marker_cols: int = 9
    marker_radius_px: int = 4
    marker_gain_px_per_n: float = 3.0  # mean marker displacement per newton of shear
    marker_max_px: float = 14.0
    noise_std: float = 1.5
    contact_force_n: float = 0.05  # normal force above which the pad reports contact
    depth_scale: float = 0.5  # the geometry behind the gel is rendered at this fraction of the image size
    # and upsampled (0.12 mm per sample at 0.5): the gel blurs finer detail anyway, the fabric texture is
    # added at full resolution, and the GL readback is the frame's largest cost on a CPU
    seed: int = 0
    _rng: np.random.Generator = field(default=None, repr=False)  # type: ignore[assignment]

    @classmethod
    def from_settings(cls, settings: dict) -> "GelConfig":
        known = {f for f in cls.__dataclass_fields__ if not f.startswith("_")}
        unknown = set(settings) - known
        if unknown:
            raise ValueError(f"unknown tactile setting(s): {', '.join(sorted(unknown))} (known: {', '.join(sorted(known))})")
        kw = {}
        for k, v in settings.items():
            default = cls.__dataclass_fields__[k].default
            try:  # YAML 1.1 reads 1.0e8 (no exponent sign) as text: accept numbers written either way
                kw[k] = tuple(float(x) for x in v) if k == "base_rgb" else type(default)(v)
            except (TypeError, ValueError):
                raise ValueError(f"tactile setting '{k}' must be a {type(default).__name__}, got {v!r}") from None
        return cls(**kw)


class GelSightModel:
    """Turns (surface distance map, forces) into a tactile image and marker field."""

    def __init__(self, cfg: GelConfig):
        self.cfg = cfg
        h, w = cfg.height, cfg.width
        self.rng = np.random.default_rng(cfg.seed)
        vv, uu = np.mgrid[0:h, 0:w].astype(np.float32)
        p = cfg.texture_period_m / cfg.m_per_px
        # a plain weave: two crossed sinusoids, thread crossings raised
        self.texture = (0.5 * (np.sin(2 * np.pi * uu / p) * np.sin(2 * np.pi * vv / p) + 1.0)).astype(np.float32)
        el = np.radians(cfg.light_elevation_deg)
        az = np.radians([90.0, 210.0, 330.0])  # R, G, B LEDs from three sides
        self.lights = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.full(3, np.sin(el))], 1)
        ys = np.linspace(0.1, 0.9, cfg.marker_rows) * h
        xs = np.linspace(0.08, 0.92, cfg.marker_cols) * w
        self.markers0 = np.array([(x, y) for y in ys for x in xs], np.float32)  # (u, v) px
        # the unloaded pad: base colour with the slight vignetting of the LEDs
        r = np.hypot((uu - w / 2) / w, (vv - h / 2) / h)
        vign = 1.0 - 0.25 * r**2
        self.background = np.stack([c * vign for c in cfg.base_rgb], -1).astype(np.float32)
        self.shade_matrix = np.hstack([cfg.shading_gain * self.lights,
                                       np.full((3, 1), -18.0 / cfg.max_indent_m)]).astype(np.float32)
        # sensor noise: a bank of frames drawn once, picked and shifted at random per frame
        # (drawing 230k normals per frame would cost more than the rest of the model)
        self.noise = (cfg.noise_std * self.rng.standard_normal((8, h, w, 3), dtype=np.float32)
                      if cfg.noise_std > 0 else None)

    def indentation(self, surface_m: np.ndarray, normal_force_n: float, cloth: bool) -> np.ndarray:
        """Gel indentation (m) under the pressing object; zeros without force."""
        cfg = self.cfg
        s = np.asarray(surface_m, np.float32)
        if cloth:
            s = s + cfg.texture_amp_m * (1.0 - self.texture)
        near = s < cfg.max_surface_m
        if normal_force_n <= 0 or not near.any():
            return np.zeros_like(s)
        target = normal_force_n / (cfg.stiffness_n_per_m3 * cfg.m_per_px**2)  # sum of indentation, m
        sv = s[near]
        M = cfg.max_indent_m
        # load(delta) = sum(clip(delta - s, 0, M)) is piecewise linear and increasing: find the
        # piece by bisection on a coarse grid, then solve it exactly
        lo, hi = float(sv.min()), float(sv.min()) + M + target / max(1, sv.size) + 1e-6
        for _ in range(14):
            mid = 0.5 * (lo + hi)
            if float(np.clip(mid - sv, 0.0, M).sum()) < target:
                lo = mid
            else:
                hi = mid
        d = lo - sv
        load = float(np.clip(d, 0.0, M).sum())
        slope = int(np.count_nonzero((d > 0) & (d < M)))
        hi = min(hi, lo + (target - load) / slope) if slope else hi
        ind = np.zeros_like(s)
        ind[near] = np.clip(hi - sv, 0.0, cfg.max_indent_m)
        return ind

    def render(self, indentation_m: np.ndarray, shear_n: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(RGB image uint8, marker positions px, marker displacements px)."""
        cfg = self.cfg
        hmap = cv2.GaussianBlur(indentation_m.astype(np.float32), (0, 0), 1.2)  # the membrane is smooth
        k = 1.0 / (8 * cfg.m_per_px)
        gx = cv2.Sobel(hmap, cv2.CV_32F, 1, 0, ksize=3, scale=k)
        gy = cv2.Sobel(hmap, cv2.CV_32F, 0, 1, ksize=3, scale=k)
        inv = 1.0 / np.sqrt(1.0 + gx * gx + gy * gy)  # membrane normal (gx, gy, 1) normalised
        nx, ny, nz1 = gx * inv, gy * inv, inv - 1.0
        dark = np.minimum(hmap, cfg.max_indent_m)
        # per pixel, one 3x4 product: RGB = gain * L (nx, ny, nz - 1) - 18 * indent / max + background
        img = cv2.transform(cv2.merge([nx, ny, nz1, dark]), self.shade_matrix)
        img += self.background
        # markers: displacement follows the shear traction, spread over the indentation
        m0 = self.markers0
        small = cv2.resize(hmap, (cfg.width // 8, cfg.height // 8), interpolation=cv2.INTER_AREA)
        small = cv2.GaussianBlur(small, (0, 0), 1.5)
        spread = small[np.clip((m0[:, 1] / 8).astype(int), 0, small.shape[0] - 1),
                       np.clip((m0[:, 0] / 8).astype(int), 0, small.shape[1] - 1)]
        total = float(spread.sum())
        weight = spread * (len(m0) / total) if total > 0 else np.zeros(len(m0), np.float32)
        disp = cfg.marker_gain_px_per_n * weight[:, None] * np.asarray(shear_n, np.float32)[None, :]
        mag = np.linalg.norm(disp, axis=1, keepdims=True)
        disp = np.where(mag > cfg.marker_max_px, disp * (cfg.marker_max_px / np.maximum(mag, 1e-9)), disp)
        markers = m0 + disp
        if self.noise is not None:
            k, du, dv = self.rng.integers(0, 8), self.rng.integers(0, cfg.width), self.rng.integers(0, cfg.height)
            n = self.noise[k]  # a random cyclic shift of a stored noise frame
            img[dv:, du:] += n[: cfg.height - dv, : cfg.width - du]
            img[:dv, du:] += n[cfg.height - dv:, : cfg.width - du]
            img[dv:, :du] += n[: cfg.height - dv, cfg.width - du:]
            img[:dv, :du] += n[cfg.height - dv:, cfg.width - du:]
            markers = markers + self.rng.normal(0.0, 0.05, markers.shape).astype(np.float32)
        out = np.clip(img, 0, 255).astype(np.uint8)
        for u, v in markers:
            cv2.circle(out, (int(round(u)), int(round(v))), cfg.marker_radius_px, (28, 28, 30), -1, lineType=cv2.LINE_AA)
        return out, markers.astype(np.float32), disp.astype(np.float32)
