#!/usr/bin/env python3
"""Seconds per step of stinr's INR written plainly in PyTorch, for docs/benchmarks.md.

Optional and outside the build: nothing in stinr imports or runs it. On Debian 12:
    apt-get install python3-torch libopenblas0-pthread
    python3 tools/torch_reference/bench_inr_torch.py --size 128 --steps 5

The model is the one `stinr bench inr --preset paper` times: a Motion MLP (x, y, gamma(t)) ->
2 x 64 ReLU -> (dx, dy) with its last layer at zero, the warp, the encoding gamma(x') with 3
levels, an Object MLP 8 x 256 ReLU -> 1, the sigmoid-shaped output scale * (1/2 + z / (2
sqrt(1 + z^2))), the DiffuserCam forward model (zero-pad to 2N, FFT convolution with the PSF,
crop), the mean squared error against the measurements and one Adam step per MLP, with 2
frames per step. Float32 on the CPU; the measurements are random (only the time matters here).
"""
import argparse
import statistics
import time

import torch


def encode(p, levels):
    """[p, sin(2^k pi p), cos(2^k pi p)] for k < levels, per coordinate."""
    out = [p]
    for k in range(levels):
        a = (2.0 ** k) * torch.pi * p
        out += [torch.sin(a), torch.cos(a)]
    return torch.cat(out, dim=-1)


def mlp(sizes):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(torch.nn.Linear(sizes[i], sizes[i + 1]))
        if i + 2 < len(sizes):
            layers.append(torch.nn.ReLU())
    return torch.nn.Sequential(*layers)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--frames-per-step", type=int, default=2)
    ap.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    a = ap.parse_args()
    if a.threads > 0:
        torch.set_num_threads(a.threads)
    torch.manual_seed(1)
    n, frames, t_levels, levels = a.size, 4, 4, 3
    motion = mlp([2 + 1 + 2 * t_levels, 64, 64, 2])
    torch.nn.init.zeros_(motion[-1].weight)
    torch.nn.init.zeros_(motion[-1].bias)
    obj = mlp([2 * (1 + 2 * levels)] + [256] * 8 + [1])
    opt_m = torch.optim.Adam(motion.parameters(), lr=3e-3)
    opt_o = torch.optim.Adam(obj.parameters(), lr=3e-3)
    ys, xs = torch.meshgrid((2 * torch.arange(n) + 1) / n - 1, (2 * torch.arange(n) + 1) / n - 1, indexing="ij")
    grid = torch.stack([xs.reshape(-1), ys.reshape(-1)], dim=1)
    psf = torch.rand(n, n)
    psf /= psf.sum()
    H = torch.fft.rfft2(torch.nn.functional.pad(psf, (0, n, 0, n)))
    meas = torch.rand(frames, n, n)

    def frame_loss(f):
        t = torch.full((n * n, 1), 2.0 * f / (frames - 1) - 1.0)
        d = motion(torch.cat([grid, encode(t, t_levels)], dim=1))
        z = obj(encode(grid + d, levels)).reshape(n, n)
        img = 1.5 * (0.5 + 0.5 * z / torch.sqrt(1 + z * z))
        y = torch.fft.irfft2(torch.fft.rfft2(torch.nn.functional.pad(img, (0, n, 0, n))) * H, s=(2 * n, 2 * n))[:n, :n]
        return ((y - meas[f]) ** 2).mean()

    def step(k):
        opt_m.zero_grad()
        opt_o.zero_grad()
        loss = sum(frame_loss((k * a.frames_per_step + b) % frames) for b in range(a.frames_per_step))
        (loss / a.frames_per_step).backward()
        opt_m.step()
        opt_o.step()

    step(0)  # warm-up
    times = []
    for k in range(a.steps):
        t0 = time.perf_counter()
        step(k + 1)
        times.append(time.perf_counter() - t0)
    params = sum(p.numel() for p in list(motion.parameters()) + list(obj.parameters()))
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads, paper model at {n}x{n}, "
          f"{a.frames_per_step} frames per step, {params} parameters: "
          f"{statistics.median(times):.3f} s per step (median of {a.steps})")


if __name__ == "__main__":
    main()
