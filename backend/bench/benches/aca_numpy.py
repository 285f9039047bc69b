"""The NumPy peer of `taog_speed.rs`: the same recurrences as
`learn::taog::dtak` and `learn::taog::aca`, written as a NumPy user would.

- The frame kernel κ_ij = exp(−‖x_i − y_j‖² / (2σ²)) by broadcasting (one
  n × m × dims array of differences, summed over the last axis).
- The DTAK table u_ij = max(u_{i−1,j} + κ_ij, u_{i−1,j−1} + 2κ_ij,
  u_{i,j−1} + κ_ij) vectorised over anti-diagonals: every cell of diagonal
  i + j = d depends only on diagonals d − 1 and d − 2, so one diagonal is
  three strided slices of the flattened (n + 1) × (m + 1) table (a border of
  −∞ with u_00 = 0 stands in for the first row and column) and one
  `np.maximum`. Each cell is computed with the same additions and maxima
  as the Rust row loop, so the tables agree exactly given the same kernel.
- ACA's segmentation DP with the clusters fixed (`segment` in aca.rs): for
  each member segment R, the DTAK tables of X_[i, i + n_max) against R for
  *every* start i at once (a batch axis over starts, the same anti-diagonal
  sweep), whose last columns give τ(X_[i, v], R) for all ends; the sums per
  cluster are added in the members' order as in Rust. The DP over segment
  ends then runs start by start (each start updates all its ends in one
  vector step), keeping the first minimum: the cluster with the lowest
  index among equals, and an end's earliest start among equal energies.
- `aca`: runs of the initial labels cut at n_max, then alternating
  segmentation and relabelling until the energy stops falling, as in Rust.

Reads a job (JSON) on stdin, writes the results and the best seconds of
`reps` runs of each case (JSON) on stdout. Needs NumPy (`make bench`
installs it in its virtualenv).
"""

import json
import sys
import time

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view


def frame_kernel(x, y, sigma):
    """κ between every frame of x (n × dims) and of y (m × dims)."""
    d2 = ((x[:, None, :] - y[None, :, :]) ** 2).sum(axis=-1)
    return np.exp(-d2 / (2.0 * sigma * sigma))


def diagonal_dp(kf, rows, cols):
    """The DTAK tables of a batch: kf is (batch, (rows + 1) * (cols + 1)),
    each row a kernel laid out with a first row and column of padding;
    returns u in the same layout (u[:, i * (cols + 1) + j] = u_ij)."""
    w = cols + 1
    u = np.full((kf.shape[0], (rows + 1) * w), -np.inf)
    u[:, 0] = 0.0  # so that u_11 = 2 κ_11
    for d in range(2, rows + cols + 1):
        # Cell (i, d − i) sits at i * w + d − i = i * cols + d.
        i0, i1 = max(1, d - cols), min(rows, d - 1)
        lo, hi = i0 * cols + d, i1 * cols + d + 1
        k = kf[:, lo:hi:cols]
        up = u[:, lo - w : hi - w : cols]
        diagonal = u[:, lo - w - 1 : hi - w - 1 : cols]
        left = u[:, lo - 1 : hi - 1 : cols]
        u[:, lo:hi:cols] = np.maximum(np.maximum(up + k, diagonal + 2.0 * k), left + k)
    return u


def dtak_kernel(k):
    """τ over a precomputed frame kernel (n × m); 0 when either is empty."""
    n, m = k.shape
    if n == 0 or m == 0:
        return 0.0
    kf = np.zeros((1, n + 1, m + 1))
    kf[0, 1:, 1:] = k
    u = diagonal_dp(kf.reshape(1, -1), n, m)
    return float(u[0, -1] / (n + m))


def dtak(x, y, sigma):
    return dtak_kernel(frame_kernel(x, y, sigma))


def segment(kernel, members, k, n_max):
    """Eq. 3 with the clusters that `members` ((start, end, label) each)
    span: the best segmentation and its energy."""
    n = kernel.shape[0]
    if n == 0:
        return [], 0.0
    sizes = [0] * k
    within = [0.0] * k
    for a0, a1, al in members:
        sizes[al] += 1
        for b0, b1, bl in members:
            if bl == al:
                within[al] += dtak_kernel(kernel[a0:a1, b0:b1])
    constant = np.array([w / (m * m) if m > 0 else 0.0 for w, m in zip(within, sizes)])

    ends = min(max(n_max, 1), n)
    sums = np.zeros((n, ends, k))
    lengths = np.arange(1, ends + 1)
    for r0, r1, rl in members:
        m = r1 - r0
        padded = np.zeros((n + ends, m))
        padded[:n] = kernel[:, r0:r1]
        # window[i, j, l] = κ(frame i + l, frame r0 + j); rows past n are padding.
        window = sliding_window_view(padded, ends, axis=0)[:n]
        kf = np.zeros((n, ends + 1, m + 1))
        kf[:, 1:, 1:] = window.transpose(0, 2, 1)
        u = diagonal_dp(kf.reshape(n, -1), ends, m).reshape(n, ends + 1, m + 1)
        sums[:, :, rl] += u[:, 1:, m] / (lengths + m)
    size = np.array(sizes, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        dist = 1.0 - 2.0 * sums / size + constant
    dist[:, :, size == 0] = np.inf
    labels = dist.argmin(axis=-1)
    costs = np.take_along_axis(dist, labels[:, :, None], axis=-1)[:, :, 0]

    best = np.full(n + 1, np.inf)
    best[0] = 0.0
    from_start = np.zeros(n + 1, dtype=np.int64)
    from_label = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        if best[i] == np.inf:
            continue
        e = min(ends, n - i)
        candidate = best[i] + costs[i, :e]
        better = candidate < best[i + 1 : i + 1 + e]
        best[i + 1 : i + 1 + e][better] = candidate[better]
        from_start[i + 1 : i + 1 + e][better] = i
        from_label[i + 1 : i + 1 + e][better] = labels[i, :e][better]
    out = []
    v = n
    while v > 0:
        start = int(from_start[v])
        out.append((start, v, int(from_label[v])))
        v = start
    out.reverse()
    return out, float(best[n])


def runs(labels, n_max):
    """Runs of equal labels as (start, end, label), cut at n_max frames."""
    out = []
    start = 0
    for i in range(1, len(labels) + 1):
        if i == len(labels) or labels[i] != labels[start] or i - start == max(n_max, 1):
            out.append((start, i, labels[start]))
            start = i
    return out


def aca(x, initial, k, n_max, sigma, iterations):
    kernel = frame_kernel(x, x, sigma)
    k = max(k, 1)
    current = [(s, e, min(label, k - 1)) for s, e, label in runs(initial, n_max)]
    energies = []
    for _ in range(max(iterations, 1)):
        following, energy = segment(kernel, current, k, n_max)
        stalled = bool(energies) and energy >= energies[-1] - 1e-12
        energies.append(energy)
        if stalled:
            break
        current = following
    return current, energies


def best_of(reps, run):
    seconds = float("inf")
    for _ in range(max(reps, 1)):
        start = time.perf_counter()
        result = run()
        seconds = min(seconds, time.perf_counter() - start)
    return result, seconds


def main():
    job = json.load(sys.stdin)
    out = {"numpy": np.__version__, "dtak": [], "segment": [], "aca": []}
    for case in job.get("dtak", []):
        x, y = np.array(case["x"], dtype=float), np.array(case["y"], dtype=float)
        tau, seconds = best_of(case["reps"], lambda: dtak(x, y, case["sigma"]))
        out["dtak"].append({"tau": tau, "seconds": seconds})
    for case in job.get("segment", []):
        x = np.array(case["x"], dtype=float)
        kernel = frame_kernel(x, x, case["sigma"])
        members = [tuple(s) for s in case["members"]]
        (segments, energy), seconds = best_of(
            case["reps"], lambda: segment(kernel, members, case["k"], case["n_max"])
        )
        out["segment"].append({"segments": segments, "energy": energy, "seconds": seconds})
    for case in job.get("aca", []):
        x = np.array(case["x"], dtype=float)
        (segments, energies), seconds = best_of(
            case["reps"],
            lambda: aca(x, case["initial"], case["k"], case["n_max"], case["sigma"], case["iterations"]),
        )
        out["aca"].append({"segments": segments, "energies": energies, "seconds": seconds})
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
