#!/usr/bin/python3
"""The Python method of lines that issue 18 measures silofill against, written again independently.

The one-species thin-flow problem of `BM_IssueTransient` (L = 200, Q = 0.3, v0 = 0.9, gamma = 0.05,
theta_rep = 1 rad, N = 400 cells, theta = dh/dx, v = v0 + lambda (theta - theta_rep)), with silofill's
upwind finite volumes in the co-moving frame (physics.md section 2.1, continuum/pde/src/advection.cpp and
exchange.cpp): the same right-hand side to the bit (checked against `pde::evaluate` on a mid-transient
state, 2026-12-21). From an empty silo to the first step whose largest |dy/dt| is at most steady_tol Q/L,
then the largest error against the closed form at the faces x >= 1. Jacobians by scipy's finite
differences on the banded pattern (lower 3, upper 2 in the interleaved h, R layout).

Needs Debian's python3-scipy (1.10.1 on Debian 12), which silofill itself does not use:

    /usr/bin/python3 bench/continuum/scipy_mol.py --method BDF --lambda 0.1

Prints one line per repetition and the best wall time; docs/performance.md holds the figures.
"""
import argparse
import time

import numpy as np
from scipy.integrate import BDF, LSODA
from scipy.sparse import diags

L, Q, V0, GAMMA, THETA_REP, N = 200.0, 0.3, 0.9, 0.05, 1.0, 400
DX = L / N


def rhs(lam):
    def f(t, y):
        h, R = y[0::2], y[1::2]
        Rp = np.maximum(R, 0.0)
        slope = (h[1:] - h[:-1]) / DX  # face i-1/2 (i = 1..N-1), also cell i's upwind angle
        J = np.empty(N + 1)
        J[0] = 0.0  # the far wall
        J[1:N] = np.maximum(V0 + lam * (slope - THETA_REP), 0.0) * Rp[1:]
        J[N] = Q  # the feed
        G = np.empty(N)
        G[0] = V0 * Rp[0] / DX  # the wall cell deposits what reaches it
        G[1:] = GAMMA * (THETA_REP - slope) * Rp[1:]
        out = np.empty(2 * N)
        out[0::2] = G - Q / L
        out[1::2] = (J[1:] - J[:-1]) / DX - G
        return out

    return f


def closed_form_errors(y, lam):
    h, R = y[0::2], y[1::2]
    x = np.arange(1, N) * DX
    slope = (h[1:] - h[:-1]) / DX
    R_exact = Q * (x + lam / GAMMA) / (V0 * L)
    theta_exact = THETA_REP - V0 / (GAMMA * x + lam)
    far = x >= 1.0
    return (np.max(np.abs(R[1:][far] / R_exact[far] - 1)), np.max(np.abs(slope[far] - theta_exact[far])))


def solve(args):
    f = rhs(args.lam)
    y0 = np.zeros(2 * N)
    tolerances = dict(rtol=args.rtol, atol=args.atol)
    if args.method == "BDF":
        pattern = diags([1] * 6, [-3, -2, -1, 0, 1, 2], shape=(2 * N, 2 * N))
        solver = BDF(f, 0.0, y0, 1e8, jac_sparsity=pattern, **tolerances)
    else:
        solver = LSODA(f, 0.0, y0, 1e8, lband=3, uband=2, **tolerances)
    steps = 0
    while solver.status == "running":
        solver.step()
        steps += 1
        if steps % args.check_every == 0 and np.max(np.abs(f(solver.t, solver.y))) <= args.steady_tol * Q / L:
            return solver, steps, True
    return solver, steps, False


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--method", choices=["BDF", "LSODA"], default="BDF")
    p.add_argument("--lambda", dest="lam", type=float, default=0.0)
    p.add_argument("--rtol", type=float, default=1e-6)
    p.add_argument("--atol", type=float, default=1e-9)
    p.add_argument("--steady-tol", type=float, default=1e-8)
    p.add_argument("--check-every", type=int, default=1, help="steps between steady-state tests")
    p.add_argument("--repetitions", type=int, default=3)
    args = p.parse_args()
    walls = []
    for _ in range(args.repetitions):
        start = time.perf_counter()
        solver, steps, steady = solve(args)
        walls.append(time.perf_counter() - start)
        e_R, e_theta = closed_form_errors(solver.y, args.lam)
        print(f"{args.method} lambda {args.lam} rtol {args.rtol} atol {args.atol} steady_tol {args.steady_tol}: "
              f"steps {steps} steady {steady} t {solver.t:.3g} nfev {solver.nfev} njev {solver.njev} "
              f"wall {walls[-1] * 1e3:.1f} ms, error R {e_R:.1e} theta {e_theta:.1e}")
    print(f"best of {len(walls)}: {min(walls) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
