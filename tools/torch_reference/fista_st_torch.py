#!/usr/bin/env python3
"""stinr's fista-st written plainly in PyTorch: a cross-check of its result and a time to compare
with, for docs/baselines.md and docs/benchmarks.md.

Optional and outside the build: nothing in stinr imports or runs it. On Debian 12:
    apt-get install python3-torch libopenblas0-pthread
    python3 tools/torch_reference/fista_st_torch.py --case DIR --tv 1e-3 --tv-time 0.5 [--repeats 3]
with DIR a case as `stinr bench scenes --export` writes it (psf.png, meas/, gt/; needs the built
Python module for loading, PYTHONPATH=build/python), or --random H W F for random data of that
size (time only).

The algorithm is the one `stinr reconstruct --method fista-st --tv L --tv-time M` runs: the
measurements scaled to a maximum of 1 and the PSF to sum 1; the forward model y = crop(h * pad(x))
on a grid of fft_size(2N - 1) a side, the PSF's centre pixel at the origin; FISTA with step
1 / (1.02 ||A||^2) from 50 power iterations, 200 iterations; its prox by 20 FGP iterations
(Beck & Teboulle) of isotropic space-time TV, lambda sum sqrt(dy^2 + dx^2 + (mu dt)^2), forward
differences, zero past the last row, column and frame, x >= 0, the dual started from zero each
time. float32 on the CPU. It prints the seconds (median of the repeats) and, with a case, the
PSNR after the least-squares scale (stinr eval's).
"""
import argparse
import statistics
import sys
import time

import numpy as np
import torch


def fft_size(n):
    m = n + (n % 2)
    while True:
        k = m
        for p in (2, 3, 5, 7):
            while k % p == 0:
                k //= p
        if k == 1:
            return m
        m += 2


class Diffuser:
    """y = crop(h * pad(x)) for frames x channels x H x W, and its adjoint."""

    def __init__(self, psf):  # psf: C x H x W, each channel summing to 1
        c, h, w = psf.shape
        self.h, self.w = h, w
        self.ny, self.nx = fft_size(2 * h - 1), fft_size(2 * w - 1)
        k = torch.zeros(c, self.ny, self.nx)
        ys = (torch.arange(h) - h // 2) % self.ny
        xs = (torch.arange(w) - w // 2) % self.nx
        k[:, ys[:, None], xs[None, :]] = psf
        self.K = torch.fft.rfft2(k)

    def _conv(self, v, conj):
        p = torch.zeros(v.shape[0], v.shape[1], self.ny, self.nx)
        p[:, :, :self.h, :self.w] = v
        s = torch.fft.rfft2(p) * (self.K.conj() if conj else self.K)
        return torch.fft.irfft2(s, s=(self.ny, self.nx))[:, :, :self.h, :self.w]

    def apply(self, x):
        return self._conv(x, False)

    def adjoint(self, y):
        return self._conv(y, True)


def grad(x, mu):  # L^T(x): (x - x[i+1], x - x[j+1], mu (x - x[f+1])), zero past the ends
    gy = torch.zeros_like(x)
    gx = torch.zeros_like(x)
    gt = torch.zeros_like(x)
    gy[:, :, :-1] = x[:, :, :-1] - x[:, :, 1:]
    gx[:, :, :, :-1] = x[:, :, :, :-1] - x[:, :, :, 1:]
    gt[:-1] = mu * (x[:-1] - x[1:])
    return gy, gx, gt


def div(p, q, r, mu):  # L(p, q, r), the adjoint of grad
    out = torch.zeros_like(p)
    out[:, :, :-1] += p[:, :, :-1]
    out[:, :, 1:] -= p[:, :, :-1]
    out[:, :, :, :-1] += q[:, :, :, :-1]
    out[:, :, :, 1:] -= q[:, :, :, :-1]
    out[:-1] += mu * r[:-1]
    out[1:] -= mu * r[:-1]
    return out


def tv_prox(b, lam, mu, iters=20):
    """argmin 1/2 ||x - b||^2 + lam TV_st(x), x >= 0, by FGP."""
    step = 1.0 / ((8 + 4 * mu * mu) * lam)
    p_prev = [torch.zeros_like(b) for _ in range(3)]
    r = [torch.zeros_like(b) for _ in range(3)]
    t = 1.0
    for _ in range(iters):
        x = torch.clamp(b - lam * div(*r, mu), min=0)
        g = grad(x, mu)
        a = [r[i] + step * g[i] for i in range(3)]
        n = torch.clamp(torch.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2), min=1.0)
        p = [a[i] / n for i in range(3)]
        t_next = (1 + (1 + 4 * t * t) ** 0.5) / 2
        beta = (t - 1) / t_next
        r = [p[i] + beta * (p[i] - p_prev[i]) for i in range(3)]
        p_prev, t = p, t_next
    return torch.clamp(b - lam * div(*p_prev, mu), min=0)


def fista_st(A, y, lam, mu, iters=200):
    torch.manual_seed(1)
    v = torch.rand_like(y) - 0.5
    for _ in range(50):  # ||A||^2 by power iteration
        v = A.adjoint(A.apply(v))
        v = v / v.norm()
    L = 1.02 * float((A.adjoint(A.apply(v)) * v).sum())
    tau = 1.0 / L
    x = torch.zeros_like(y)
    z = x.clone()
    t = 1.0
    for _ in range(iters):
        g = z - tau * A.adjoint(A.apply(z) - y)
        x_new = tv_prox(g, tau * lam, mu)
        t_next = (1 + (1 + 4 * t * t) ** 0.5) / 2
        z = x_new + ((t - 1) / t_next) * (x_new - x)
        x, t = x_new, t_next
    return x


def psnr_fit(truth, rec):  # stinr eval's: the least-squares scale, then PSNR over all frames (peak 1)
    s = float((truth * rec).sum() / max(float((rec * rec).sum()), 1e-30))
    mse = float(((truth - s * rec) ** 2).mean(axis=(1, 2, 3)).mean())
    per_frame = ((truth - s * rec) ** 2).reshape(truth.shape[0], -1).mean(axis=1)
    return float(np.mean(10 * np.log10(1.0 / np.maximum(per_frame, 1e-30)))), mse


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", help="a folder as `stinr bench scenes --export` writes a case")
    ap.add_argument("--random", type=int, nargs=3, metavar=("H", "W", "F"), help="random data of this size (time only)")
    ap.add_argument("--tv", type=float, default=1e-3)
    ap.add_argument("--tv-time", type=float, default=0.5)
    ap.add_argument("--iters", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--threads", type=int, default=torch.get_num_threads())
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    truth = None
    if a.case:
        import stinr
        d = stinr.load(a.case + "/psf.png", a.case + "/meas")
        truth = np.transpose(stinr.load(a.case + "/psf.png", a.case + "/gt")["meas"] / 255.0, (0, 3, 1, 2))
        meas = np.transpose(d["meas"], (0, 3, 1, 2)).astype(np.float32)
        psf = d["psf"].astype(np.float32)
        psf = psf[None] if psf.ndim == 2 else np.transpose(psf, (2, 0, 1))
        if psf.shape[0] != meas.shape[1]:
            psf = np.repeat(psf[:1], meas.shape[1], axis=0)
    elif a.random:
        h, w, f = a.random
        rng = np.random.default_rng(1)
        meas = rng.random((f, 1, h, w)).astype(np.float32)
        psf = rng.random((1, h, w)).astype(np.float32)
    else:
        sys.exit("give --case DIR or --random H W F")
    psf = psf / psf.reshape(psf.shape[0], -1).sum(axis=1)[:, None, None]
    ymax = float(meas.max())
    y = torch.from_numpy(meas / ymax)
    A = Diffuser(torch.from_numpy(psf))
    times = []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        x = fista_st(A, y, a.tv, a.tv_time, a.iters)
        times.append(time.perf_counter() - t0)
    line = "fista-st in PyTorch %s: %d x %d x %d frames x %d channel(s), %d threads, median %.2f s of %d" % (
        torch.__version__, meas.shape[2], meas.shape[3], meas.shape[0], meas.shape[1], a.threads, statistics.median(times), a.repeats)
    if truth is not None:
        p, _ = psnr_fit(truth, x.numpy() * ymax)
        line += ", PSNR %.2f dB" % p
    print(line)


if __name__ == "__main__":
    main()
