"""The peer figure of issue 13 on this machine: OpenCV's cv2.remap (bilinear, float maps, two
threads) of a 2048-spoke x 1024-sample rotation into a 2048^2 raster, plus a one-word-a-level
palette lookup into RGBA: a rotation scan-converted the whole-frame way, without despeckle or
planning. docs/BENCHMARKS.md compares it with the CPU reference's rotation in the same hour.

    python3 -m venv /tmp/cvenv && /tmp/cvenv/bin/pip install opencv-python-headless numpy
    /tmp/cvenv/bin/python scripts/peer-opencv.py
"""
import cv2, numpy as np, time, statistics as st
cv2.setNumThreads(2)
n, s, size = 2048, 1024, 2048
rng = np.random.default_rng(1)
polar = rng.integers(0, 256, (n, s), dtype=np.uint8)
c = size / 2
y, x = np.mgrid[0:size, 0:size].astype(np.float32)
dx, dy = x + 0.5 - c, y + 0.5 - c
map_x = np.sqrt(dx * dx + dy * dy).astype(np.float32)               # sample (1 px = 1 sample)
map_y = ((np.arctan2(dx, -dy) % (2 * np.pi)) * n / (2 * np.pi)).astype(np.float32)  # spoke
palette = rng.integers(0, 2**32, 256, dtype=np.uint64).astype(np.uint32)
remap, whole = [], []
for _ in range(30):
    t0 = time.perf_counter()
    out = cv2.remap(polar, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
    t1 = time.perf_counter()
    rgba = np.take(palette, out)
    t2 = time.perf_counter()
    remap.append((t1 - t0) * 1e3); whole.append((t2 - t0) * 1e3)
print(f"remap {st.median(remap[5:]):.1f} ms, remap + palette {st.median(whole[5:]):.1f} ms (median of 25)")
