"""``vtbt show-sensors DIR``: one PNG with every camera, its depth and every tactile pad at a few
moments of a recorded run, so a person can look at what the robot sensed."""

from __future__ import annotations

import json
import os
from pathlib import Path

import cv2
import numpy as np

from ..errors import VtbtError

TILE_H = 240


def _read_index(folder: Path) -> list[dict]:
    out = []
    for line in (folder / "index.jsonl").read_text(encoding="utf-8").splitlines():
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError:
            break  # a truncated last line
    return out


def _fit(img: np.ndarray, h: int = TILE_H) -> np.ndarray:
    w = max(1, int(round(img.shape[1] * h / img.shape[0])))
    return cv2.resize(img, (w, h), interpolation=cv2.INTER_AREA)


def _depth_rgb(depth: np.ndarray) -> np.ndarray:
    valid = np.isfinite(depth) & (depth > 0)
    lo, hi = (np.percentile(depth[valid], [1, 99]) if valid.any() else (0.0, 1.0))
    norm = np.clip((depth - lo) / max(hi - lo, 1e-6), 0, 1)
    return cv2.cvtColor(cv2.applyColorMap((255 * (1 - norm)).astype(np.uint8), cv2.COLORMAP_VIRIDIS), cv2.COLOR_BGR2RGB)


def _label(img: np.ndarray, text: str) -> np.ndarray:
    out = img.copy()
    cv2.rectangle(out, (0, 0), (min(out.shape[1], 9 * len(text) + 8), 20), (0, 0, 0), -1)
    cv2.putText(out, text, (4, 15), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1, cv2.LINE_AA)
    return out


def contact_sheet(recording: str, moments: int = 4) -> np.ndarray:
    root = Path(recording)
    meta_path = root / "meta.json"
    if not meta_path.is_file():
        raise VtbtError(f"{recording}: not a recording (run with --record DIR first)")
    meta = json.loads(meta_path.read_text(encoding="utf-8"))
    streams = {n: k for n, k in meta.get("parts", {}).items() if k in ("camera", "tactile")}
    if not streams:
        raise VtbtError(f"{recording}: no camera or tactile streams recorded")
    index = {n: _read_index(root / "streams" / n) for n in streams}
    t_end = max((r[-1]["t"] for r in index.values() if r), default=0.0)
    times = np.linspace(0.0, t_end, moments)
    rows = []
    for t in times:
        tiles = []
        for name, kind in sorted(streams.items(), key=lambda x: (x[1] != "camera", x[0])):
            recs = [r for r in index[name] if r["t"] <= t + 1e-9] or index[name][:1]
            if not recs:
                continue
            r, folder = recs[-1], root / "streams" / name
            if kind == "camera":
                rgb = cv2.cvtColor(cv2.imread(str(folder / r["rgb"])), cv2.COLOR_BGR2RGB)
                tiles.append(_label(_fit(rgb), f"{name} t={r['t']:.2f}s"))
                if "depth_m" in r:
                    tiles.append(_label(_fit(_depth_rgb(np.load(folder / r["depth_m"])["a"])), f"{name} depth"))
            else:
                img = cv2.cvtColor(cv2.imread(str(folder / r["image"])), cv2.COLOR_BGR2RGB)
                img = img.copy()
                for (u, v), (du, dv) in zip(r["markers_px"], r["marker_disp_px"]):  # shear arrows, x3
                    cv2.arrowedLine(img, (int(u - du), int(v - dv)), (int(u + 2 * du), int(v + 2 * dv)), (255, 255, 0), 1)
                tiles.append(_label(_fit(img), f"{name} {r['normal_force_n']:.1f} N"))
        rows.append(np.hstack(tiles))
    width = max(r.shape[1] for r in rows)
    rows = [np.pad(r, ((0, 0), (0, width - r.shape[1]), (0, 0))) for r in rows]
    return np.vstack(rows)


def write_contact_sheet(recording: str, output: str, moments: int = 4) -> str:
    sheet = contact_sheet(recording, moments)
    ok, buf = cv2.imencode(".png", cv2.cvtColor(sheet, cv2.COLOR_RGB2BGR))
    if not ok:
        raise VtbtError("cannot encode the contact sheet")
    tmp = f"{output}.tmp-{os.getpid()}"
    Path(tmp).write_bytes(buf.tobytes())
    os.replace(tmp, output)  # never a half-written picture
    return output
