#!/usr/bin/env python3
"""The seam between two INR windows, with and without overlap (docs/inr.md, "Long videos").

For each case (a built-in moving scene, seed, photons) and each overlap K, reconstruct a
64-frame video with the plan's model (windows of 25) and measure the error of the frame-to-frame
change, e_f = mean |(x_{f+1} - x_f) - (t_{f+1} - t_f)| (x at the eval scale of the truth t):
at the seams (the pairs from the last frame before a later window's first to the end of the
earlier window: one pair without overlap, K + 1 with) against inside the windows. Also PSNR
overall and on still and moving pixels, and the time.

  PYTHONPATH=build/python /usr/bin/python3 tools/bench/seams.py --cases hydra:1:20 duck:1:20 \\
      --overlaps 0 2 5 8 --frames 64 --out seams.json [--keep DIR]
  ... tools/bench/seams.py --table seams.json   (the table of an earlier run again)

--keep DIR writes each run's frames and frame-to-frame changes as .npy (DIR/<case>_k<K>_f<NN>.npy,
..._d<NN>.npy) for a montage (stinr montage).
"""
import argparse
import json
import os
import time

import numpy as np
import stinr


def spans(frames, window, overlap):
    if window >= frames:
        return [(0, frames)]
    out, f0 = [], 0
    while True:
        out.append((f0, min(window, frames - f0)))
        if f0 + window >= frames:
            return out
        f0 += window - overlap


def seam_pairs(sp):
    """Pairs (f, f + 1) where one window hands over to the next, blended or not."""
    pairs = set()
    for k in range(1, len(sp)):
        start, (p0, pn) = sp[k][0], sp[k - 1]
        pairs.update(range(start - 1, p0 + pn))
    return sorted(pairs)


def run(case, overlap, frames, keep):
    scene, seed, photons = case.split(":")
    d = stinr.simulate(scene=scene, frames=frames, size=(48, 48), photons=float(photons), seed=int(seed), device="cpu")
    t0 = time.time()
    r = stinr.reconstruct(d["psf"], d["meas"], "inr", device="cpu", progress=False, truth=d["truth"], overlap=overlap)
    seconds = time.time() - t0
    q = r.info["quality"]
    x = np.asarray(r, dtype=np.float64) * q["scale"]
    t = np.asarray(d["truth"], dtype=np.float64)
    e = np.abs(np.diff(x, axis=0) - np.diff(t, axis=0)).mean(axis=(1, 2, 3))
    window = r.info["window"]
    sp = spans(frames, window, overlap)
    seam = seam_pairs(sp)
    inner = [f for f in range(frames - 1) if f not in seam]
    if keep:
        os.makedirs(keep, exist_ok=True)
        tag = f"{scene}{seed}_{photons}_k{overlap}"
        for f in range(frames):
            np.save(f"{keep}/{tag}_f{f:02d}.npy", x[f, :, :, 0].astype(np.float32))
            np.save(f"{keep}/truth_{scene}{seed}_{photons}_f{f:02d}.npy", t[f, :, :, 0].astype(np.float32))
        for f in range(frames - 1):
            np.save(f"{keep}/{tag}_d{f:02d}.npy", np.abs(x[f + 1, :, :, 0] - x[f, :, :, 0]).astype(np.float32))
    return {
        "case": case, "overlap": overlap, "windows": len(sp), "seconds": seconds,
        "seam_error": float(np.mean(e[seam])), "seam_max": float(np.max(e[seam])), "inner_error": float(np.mean(e[inner])),
        "psnr": q["psnr_mean"], "psnr_static": q["psnr_static"], "psnr_moving": q["psnr_moving"], "ssim": q["ssim_mean"],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", nargs="+", default=[], help="scene:seed:photons")
    ap.add_argument("--overlaps", nargs="+", type=int, default=[])
    ap.add_argument("--frames", type=int, default=64)
    ap.add_argument("--out", default="seams.json")
    ap.add_argument("--keep", default="")
    ap.add_argument("--table", default="", help="print the table of an earlier --out and stop")
    a = ap.parse_args()
    if a.table:
        table(json.load(open(a.table)))
        return
    rows = []
    for case in a.cases:
        for k in a.overlaps:
            row = run(case, k, a.frames, a.keep)
            rows.append(row)
            print(json.dumps(row), flush=True)
    with open(a.out, "w") as f:
        json.dump(rows, f, indent=1)
    table(rows)


def table(rows):
    f2 = lambda v: "-" if v is None else f"{v:.2f}"  # a region the scene does not have
    print("| case | overlap | windows | seam error (max) | inside | ratio | PSNR | still | moving | s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['case']} | {r['overlap']} | {r['windows']} | {r['seam_error']:.4f} ({r['seam_max']:.4f}) | "
              f"{r['inner_error']:.4f} | {r['seam_error'] / r['inner_error']:.2f} | {f2(r['psnr'])} | {f2(r['psnr_static'])} | "
              f"{f2(r['psnr_moving'])} | {r['seconds']:.0f} |")


if __name__ == "__main__":
    main()
