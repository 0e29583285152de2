"""The `trackprep build` job written as vectorized numpy + pandas: the baseline
a user would otherwise write. Same mesh rules and formulas (SPEC sections 2-4),
positions by 6-point Gauss-Legendre per node interval and a cumulative sum.

    python3 bench/numpy_baseline.py TABLE.csv --spacing 0.1 --out nodes.csv
    python3 bench/numpy_baseline.py TABLE.csv --spacing 0.1 --out nodes.parquet --writer polars-parquet

Prints the wall time of the whole job (read, compute, write, and an fsync of
the file, as trackprep syncs its outputs). `--writer polars-csv` and
`polars-parquet` write with polars' multi-threaded writers instead of
pandas (the strongest Python peer).
"""
import argparse
import math
import os
import time

import numpy as np
import pandas as pd

GL_X = np.array([-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                 0.2386191860831969, 0.6612093864662645, 0.9324695142031521])
GL_W = np.array([0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                 0.4679139345726910, 0.3607615730481386, 0.1713244923791704])


def heading_change(a, b, c, t0, u):
    """psi(u) - psi(0) = integral of (a + b v) cos(t0 + c v) dv, stable for small c."""
    h = u / 2.0
    m = t0 + c * h
    x = c * h
    with np.errstate(invalid="ignore", divide="ignore"):
        sinc = np.where(np.abs(x) < 1e-4, 1.0 - x * x / 6.0, np.sin(x) / x)
        x2 = x * x
        series = x * (1/3 - x2 * (1/30 - x2 * (1/840 - x2 * (1/45360 - x2 / 3991680))))
        g = np.where(np.abs(x) < 0.2, series, (np.sin(x) - x * np.cos(x)) / x2)
    return (a + b * h) * 2.0 * h * np.cos(m) * sinc - b * 2.0 * h * h * np.sin(m) * g


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("table")
    ap.add_argument("--spacing", type=float, default=1.0)
    ap.add_argument("--cant-base", type=float, default=1.5)
    ap.add_argument("--gravity", type=float, default=9.81)
    ap.add_argument("--out", required=True)
    ap.add_argument("--writer", choices=["pandas", "polars-csv", "polars-parquet"], default="pandas")
    args = ap.parse_args()
    start = time.perf_counter()
    g = args.gravity

    t = pd.read_csv(args.table, comment="#")
    s_pt = t["s"].to_numpy(float)
    ch_pt = t["curvature"].to_numpy(float)
    th_pt = t["theta"].to_numpy(float) if "theta" in t else np.zeros_like(s_pt)
    phit_pt = np.arcsin(t["superelevation"].to_numpy(float) / args.cant_base)

    L = np.diff(s_pt)
    q = L / args.spacing
    n = np.ceil(q)
    n = np.where((n > 1) & (q <= (n - 1) * (1 + 1e-12)), n - 1, n).astype(np.int64)
    nseg = len(L)
    a = ch_pt[:-1]
    b = np.diff(ch_pt) / L
    c = np.diff(th_pt) / L
    t0 = th_pt[:-1]
    dphit = np.diff(phit_pt) / L
    kind = np.where((ch_pt[:-1] == 0) & (ch_pt[1:] == 0), "tangent",
                    np.where(ch_pt[:-1] == ch_pt[1:], "curve", "spiral"))

    # Heading at segment starts.
    dpsi_seg = heading_change(a, b, c, t0, L)
    psi0 = np.concatenate([[0.0], np.cumsum(dpsi_seg)[:-1]])

    # Nodes: segment index and distance u from the segment start; the last node is the end of the last segment.
    seg = np.repeat(np.arange(nseg), n)
    first = np.concatenate([[0], np.cumsum(n)[:-1]])
    j = np.arange(len(seg)) - np.repeat(first, n)
    u = j * (L / n)[seg]
    seg = np.append(seg, nseg - 1)
    u = np.append(u, L[-1])
    is_end = np.zeros(len(u), bool)
    is_end[-1] = True

    A, B, C, T0, LL = a[seg], b[seg], c[seg], t0[seg], L[seg]
    frac = np.where(is_end, 1.0, u / LL)
    s = np.where(is_end, s_pt[seg + 1], s_pt[seg] + u)
    ch = ch_pt[seg] + (ch_pt[seg + 1] - ch_pt[seg]) * frac
    theta = th_pt[seg] + (th_pt[seg + 1] - th_pt[seg]) * frac
    psi = psi0[seg] + heading_change(A, B, C, T0, u)
    phi_lin = phit_pt[seg] + (phit_pt[seg + 1] - phit_pt[seg]) * frac

    # Positions: Gauss-Legendre over each node interval, then a cumulative sum.
    lo, hi = u[:-1], u[1:]
    same = seg[:-1] == seg[1:]
    hi = np.where(same, hi, L[seg[:-1]])  # an interval ending at a joint ends at its segment's end
    sg = seg[:-1]
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    v = mid[:, None] + half[:, None] * GL_X[None, :]
    pv = psi0[sg][:, None] + heading_change(a[sg][:, None], b[sg][:, None], c[sg][:, None], t0[sg][:, None], v)
    tv = t0[sg][:, None] + c[sg][:, None] * v
    ctv = np.cos(tv)
    dx = (np.cos(pv) * ctv) @ GL_W * half
    dy = (np.sin(pv) * ctv) @ GL_W * half
    dz = np.sin(tv) @ GL_W * half
    x = np.concatenate([[0.0], np.cumsum(dx)])
    y = np.concatenate([[0.0], np.cumsum(dy)])
    z = np.concatenate([[0.0], np.cumsum(dz)])

    cv = C
    st, ct = np.sin(theta), np.cos(theta)
    hor = ch * ct * ct
    sigma = np.where(B == 0, 1.0, np.where(is_end, -np.sign(B), np.sign(B)))
    with np.errstate(divide="ignore", invalid="ignore"):
        phi = np.where(ch != 0, np.arctan(-cv / hor),
                       np.where(cv == 0, 0.0, -np.sign(cv) * sigma * math.pi / 2))
        sf, cf = np.sin(phi), np.cos(phi)
        kappa = hor * cf - cv * sf
        psi_p = ch * ct
        den = ch * ch * ct ** 4 + cv * cv
        phi_p = np.where(den == 0, 0.0, cv * (B * ct * ct - 2 * ch * cv * st * ct) / den)
        tau = psi_p * st - phi_p
        tau_lin = psi_p * st - dphit[seg]
        sp, cp = np.sin(psi), np.cos(psi)
        n_x = -sp * cf + cp * st * sf
        n_y = cp * cf + sp * st * sf
        n_z = -ct * sf
        sl = np.sin(phi_lin)
        n_z_lin = -ct * sl

        def signed_sqrt(v2, den):
            out = np.sign(v2) * np.sqrt(np.abs(v2))
            return np.where(den == 0, np.nan, out)

        bs_f = signed_sqrt(g * ct * sf / kappa, kappa)
        bs_l = signed_sqrt(g * ct * sl / kappa, kappa)
        bs_t = signed_sqrt(g * np.tan(phi_lin) / ch, ch)
    # Quaternion of Rz(psi) Ry(-theta) Rx(-phi_lin), w >= 0.
    cz, sz = np.cos(psi / 2), np.sin(psi / 2)
    cy, sy = np.cos(-theta / 2), np.sin(-theta / 2)
    cx, sx = np.cos(-phi_lin / 2), np.sin(-phi_lin / 2)
    qw = cz * cy * cx + sz * sy * sx
    qx = cz * cy * sx - sz * sy * cx
    qy = cz * sy * cx + sz * cy * sx
    qz = sz * cy * cx - cz * sy * sx
    flip = np.where(qw < 0, -1.0, 1.0)

    columns = {
        "s": s, "x": x, "y": y, "z": z, "psi": psi, "theta": theta, "phi_frenet": phi,
        "phi_linear": phi_lin, "c_h": ch, "c_v": cv, "kappa": kappa, "tau_frenet": tau,
        "tau_linear": tau_lin, "n_x": n_x, "n_y": n_y, "n_z": n_z, "n_z_linear": n_z_lin,
        "balance_speed_frenet": bs_f, "balance_speed_linear": bs_l, "balance_speed_track": bs_t,
        "q_w": qw * flip, "q_x": qx * flip, "q_y": qy * flip, "q_z": qz * flip,
        "segment": seg, "kind": kind[seg],
    }
    if args.writer == "pandas":
        pd.DataFrame(columns).to_csv(args.out, index=False)
    else:
        import polars as pl

        frame = pl.DataFrame(columns)
        if args.writer == "polars-csv":
            frame.write_csv(args.out)
        else:
            frame.write_parquet(args.out)
    with open(args.out, "rb+") as f:
        os.fsync(f.fileno())
    print(f"{len(seg)} nodes in {time.perf_counter() - start:.3f} s")


if __name__ == "__main__":
    main()
