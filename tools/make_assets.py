#!/usr/bin/env python3
"""Make the shipped surfaces: ``assets/<name>_height.png`` and ``assets/<name>_color.png``.

Generated (fixed seeds, pure NumPy + Pillow) so that the repository holds no
third-party pictures and anyone can rebuild them bit for bit; every map is 256² and
tiles seamlessly (docs/history.md, "Shipped assets").
    python tools/make_assets.py [--out DIR] [--check]
"""

from __future__ import annotations

import argparse
import io
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
from PIL import Image

SIZE = 256
ROOT = Path(__file__).resolve().parent.parent


# ------------------------------------------------------------------------ building blocks


def periodic_noise(rng: np.random.Generator, size: int, cutoff: float, power: float = 1.0
                   ) -> np.ndarray:
    """Tileable noise in [-1, 1]: white noise low-passed in the Fourier domain.

    ``cutoff`` is the feature frequency in cycles per tile; ``power`` shapes the
    spectrum's fall-off (larger = smoother).
    """
    white = rng.standard_normal((size, size))
    f = np.fft.fftfreq(size) * size
    radius = np.hypot(f[:, None], f[None, :])
    spectrum = np.fft.fft2(white) * np.exp(-((radius / cutoff) ** 2) * power)
    n = np.fft.ifft2(spectrum).real
    n -= n.mean()
    return n / np.abs(n).max()


def fbm(rng: np.random.Generator, size: int, base: float, octaves: int = 4) -> np.ndarray:
    """A sum of periodic noise octaves (each twice the frequency, half the amplitude)."""
    total = np.zeros((size, size))
    amp = 1.0
    for k in range(octaves):
        total += amp * periodic_noise(rng, size, base * 2**k)
        amp *= 0.5
    return total / np.abs(total).max()


def smoothstep(e0: float, e1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def normalise(h: np.ndarray) -> np.ndarray:
    h = h - h.min()
    return h / h.max()


def grid(size: int) -> tuple[np.ndarray, np.ndarray]:
    """Texel-centre coordinates (y rows, x columns) in texels."""
    c = np.arange(size) + 0.5
    return np.meshgrid(c, c, indexing="ij")


# -------------------------------------------------------------------------------- bricks


def bricks(size: int = SIZE) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(1978)  # Blinn's year
    rows, per_row = 8, 4
    bh, bw = size / rows, size / per_row
    y, x = grid(size)
    course = np.floor(y / bh).astype(int)
    xs = x + (course % 2) * (bw / 2)  # running bond: odd courses shifted half a brick
    col = np.floor(xs / bw).astype(int) % per_row
    # Distance to the nearest joint, in texels.
    dy = np.minimum(y - course * bh, (course + 1) * bh - y)
    fx = xs % bw
    dx = np.minimum(fx, bw - fx)
    edge = np.minimum(dx, dy)
    mortar_half, bevel = 2.0, 3.5
    face = smoothstep(mortar_half, mortar_half + bevel, edge)
    brick_id = course * per_row + col
    jitter = rng.uniform(-1, 1, rows * per_row)[brick_id]
    tilt_x = rng.uniform(-1, 1, rows * per_row)[brick_id]
    surface = 0.08 * fbm(rng, size, 6) + 0.03 * periodic_noise(rng, size, 40)
    mortar = 0.05 * periodic_noise(rng, size, 50)
    height = np.where(
        face > 0,
        0.25 + face * (0.6 + 0.04 * jitter + 0.03 * tilt_x * (fx / bw - 0.5) + surface),
        0.18 + mortar,
    )
    height = normalise(height)

    tint = rng.uniform(0.8, 1.15, rows * per_row)[brick_id]
    hue = rng.uniform(-1, 1, rows * per_row)[brick_id]
    grain = fbm(rng, size, 10)
    brick_rgb = np.stack([
        0.62 * tint + 0.05 * grain + 0.03 * hue,
        0.30 * tint + 0.04 * grain,
        0.22 * tint + 0.03 * grain - 0.02 * hue,
    ], axis=-1)
    mortar_rgb = np.stack([0.72, 0.70, 0.64])[None, None, :] * (1 + 0.08 * grain[..., None])
    w = smoothstep(mortar_half - 0.5, mortar_half + 1.0, edge)[..., None]
    color = w * brick_rgb + (1 - w) * mortar_rgb
    color *= (0.85 + 0.15 * face)[..., None]  # bevels a little darker (dust in the joints)
    return height, color


# -------------------------------------------------------------------------------- rivets


def rivets(size: int = SIZE) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(2001)  # the article's year
    y, x = grid(size)
    cell, radius = size / 8, 8.5
    cy, cx = (np.floor(y / cell) + 0.5) * cell, (np.floor(x / cell) + 0.5) * cell
    r = np.hypot(y - cy, x - cx) / radius
    cap = np.sqrt(np.clip(1 - r * r, 0, None))  # spherical cap
    rim = smoothstep(1.35, 1.0, r) * 0.04  # a slight collar where the plate was pressed
    # Panel seams every 128 texels, half-way between two rivet rows (rivets sit at 16 + 32k).
    panel = size / 2
    sy, sx = y % panel, x % panel
    seam = np.minimum(np.minimum(sy, panel - sy), np.minimum(sx, panel - sx))
    groove = 1 - smoothstep(0.5, 2.5, seam)
    brushed = 0.015 * periodic_noise(rng, size, 60) + 0.02 * fbm(rng, size, 3)
    height = 0.3 + 0.5 * cap + rim - 0.2 * groove + brushed
    height = normalise(height)

    grain = fbm(rng, size, 5)
    steel = np.array([0.58, 0.61, 0.66])
    color = steel[None, None, :] * (0.9 + 0.1 * grain[..., None])
    color = color * (1 - 0.35 * groove[..., None])
    head = smoothstep(1.05, 0.9, r)[..., None]
    color = color * (1 - head) + head * np.array([0.68, 0.68, 0.70])[None, None, :]
    return height, color


# --------------------------------------------------------------------------------- stone


def stone(size: int = SIZE) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(78)
    n = 26
    # Jittered cell centres so the stones have similar sizes.
    k = int(np.ceil(np.sqrt(n)))
    gy, gx = np.meshgrid(np.arange(k), np.arange(k), indexing="ij")
    pts = (np.stack([gy.ravel(), gx.ravel()], -1) + rng.uniform(0.15, 0.85, (k * k, 2)))
    pts = pts[rng.permutation(k * k)[:n]] * (size / k)
    y, x = grid(size)
    # Periodic distances to every centre: the nearest image of each point.
    d2 = np.empty((n, size, size))
    for i, (py, px) in enumerate(pts):
        ddy = np.abs(y - py)
        ddx = np.abs(x - px)
        ddy = np.minimum(ddy, size - ddy)
        ddx = np.minimum(ddx, size - ddx)
        d2[i] = ddy * ddy + ddx * ddx
    order = np.argsort(d2, axis=0)
    d1 = np.sqrt(np.take_along_axis(d2, order[:1], 0)[0])
    d2nd = np.sqrt(np.take_along_axis(d2, order[1:2], 0)[0])
    cell = order[0]
    border = (d2nd - d1) / 2  # ≈ distance to the cell edge, in texels
    crack = 1.5
    dome = np.sqrt(np.clip(border - crack, 0, None) / 20.0).clip(0, 1)
    rough = fbm(rng, size, 8)
    stone_h = rng.uniform(0.85, 1.0, n)[cell]
    height = np.where(border > crack, 0.2 + 0.65 * dome * stone_h + 0.1 * rough, 0.12)
    height = normalise(height)

    tone = rng.uniform(0.75, 1.1, n)[cell]
    warm = rng.uniform(-1, 1, n)[cell]
    fine = periodic_noise(rng, size, 45)
    base = np.stack([0.55 + 0.04 * warm, 0.52 + 0 * warm, 0.47 - 0.04 * warm], -1)
    color = base * (tone * (0.88 + 0.08 * rough + 0.04 * fine))[..., None]
    gap = smoothstep(crack - 0.5, crack + 1.5, border)[..., None]
    color = color * gap + (1 - gap) * np.array([0.22, 0.20, 0.18])
    return height, color


ASSETS: dict[str, Callable[[int], tuple[np.ndarray, np.ndarray]]] = {
    "bricks": bricks,
    "rivets": rivets,
    "stone": stone,
}


# ---------------------------------------------------------------------------------- files


def png_bytes(height: np.ndarray, color: np.ndarray) -> tuple[bytes, bytes]:
    """16-bit grey and 8-bit RGB PNGs (pictures: top row first; GL order is the loader's job)."""
    h16 = np.round(np.clip(height, 0, 1) * 65535).astype(np.uint16)
    rgb = np.round(np.clip(color, 0, 1) * 255).astype(np.uint8)
    out = []
    for img in (Image.fromarray(h16), Image.fromarray(rgb, mode="RGB")):
        buf = io.BytesIO()
        img.save(buf, format="PNG", optimize=True)
        out.append(buf.getvalue())
    return out[0], out[1]


def build() -> dict[str, bytes]:
    files = {}
    for name, make in ASSETS.items():
        height, color = make(SIZE)
        files[f"{name}_height.png"], files[f"{name}_color.png"] = png_bytes(height, color)
    return files


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="make_assets", description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=ROOT / "assets", help="output folder")
    p.add_argument("--check", action="store_true",
                   help="compare with the folder instead of writing; exit 1 on a difference")
    args = p.parse_args(argv)
    files = build()
    if args.check:
        stale = [n for n, data in files.items()
                 if not (args.out / n).exists() or (args.out / n).read_bytes() != data]
        for n in stale:
            print(f"make_assets: {args.out / n} differs from a fresh build", file=sys.stderr)
        return 1 if stale else 0
    args.out.mkdir(parents=True, exist_ok=True)
    for n, data in files.items():
        tmp = args.out / f".{n}.tmp"
        tmp.write_bytes(data)
        tmp.replace(args.out / n)  # never half a file
        print(f"{args.out / n} ({len(data) // 1024} KiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
