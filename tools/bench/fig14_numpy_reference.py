#!/usr/bin/env python3
"""Figures 13-14 by NumPy, independently of flexdyn (docs/validation.md, "Figures 13-14").

The report's free-free beam (20 ft, 10 slug, EI of a 10 ft, 2 Hz cantilever), lumped mass, no
rotary inertia, under a unit step at mid-span; the quarter-span shear V(t) = sum over the grids
at x < 5 ft of m a, over two fundamental periods:
  * exact: every mode of the 40-element mesh (rotations condensed), superposed in closed form;
  * synthesis: each half as a rigid translation plus its first N clamped modes (the symmetric
    half of two cantilevers on a massless centre), also in closed form;
  * optionally a flexdyn results file (the section load of scenario fig14_free_beam_shear.toml).
Prints peak difference and RMS difference / exact peak for each.

Usage: fig14_numpy_reference.py [--modes 1,5,8,12,20] [--results sim.h5]
"""
import argparse

import numpy as np
import scipy.linalg as sl

EI = 6.3868722232e04  # lbf ft^2: (2 pi 2 / 1.8751040687^2)^2 (M/L) L^4 of the 10 ft half
MASS_PER_LENGTH = 0.5  # slug/ft
WINDOW = 2.0 / 3.1755  # two periods of the mesh's free-free fundamental [s]
DT = 0.00025  # output interval of the scenario [s]


def lumped_beam(elements, length):
    """K, M of a planar Euler-Bernoulli beam, DOFs (w, theta) per node, lumped translations."""
    le = length / elements
    n = 2 * (elements + 1)
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    k = EI / le**3 * np.array([[12, 6 * le, -12, 6 * le],
                               [6 * le, 4 * le**2, -6 * le, 2 * le**2],
                               [-12, -6 * le, 12, -6 * le],
                               [6 * le, 2 * le**2, -6 * le, 4 * le**2]])
    for e in range(elements):
        d = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]
        K[np.ix_(d, d)] += k
        M[2 * e, 2 * e] += 0.5 * MASS_PER_LENGTH * le
        M[2 * e + 2, 2 * e + 2] += 0.5 * MASS_PER_LENGTH * le
    return K, M


def modes(K, M):
    """Every finite mode, massless DOFs condensed statically; shapes on all DOFs."""
    mass = np.flatnonzero(np.diag(M) > 0)
    zero = np.flatnonzero(np.diag(M) == 0)
    Kzz_inv_Kzm = np.linalg.solve(K[np.ix_(zero, zero)], K[np.ix_(zero, mass)])
    Kc = K[np.ix_(mass, mass)] - K[np.ix_(mass, zero)] @ Kzz_inv_Kzm
    w2, phi = sl.eigh(0.5 * (Kc + Kc.T), M[np.ix_(mass, mass)])
    shapes = np.zeros((len(M), len(w2)))
    shapes[mass] = phi
    shapes[zero] = -Kzz_inv_Kzm @ phi
    return w2, shapes


def step_response(M, w2, shapes, force, cut, time):
    """s^T M a(t) for a unit step: sum_k (s^T M phi_k)(phi_k^T f) cos(w_k t), rigid w_k = 0."""
    w = np.sqrt(np.where(w2 < 1e-9 * w2.max(), 0.0, w2))
    c = (cut @ M @ shapes) * (shapes.T @ force)
    return np.cos(np.outer(time, w)) @ c


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--modes", default="1,5,8,12,20", help="cantilever modes per side to try")
    ap.add_argument("--results", help="flexdyn simulate results of the Figure 14 scenario")
    args = ap.parse_args()
    time = np.arange(0.0, 0.64 + 1e-9, DT)
    n = np.searchsorted(time, WINDOW, side="right")

    K, M = lumped_beam(40, 20.0)  # grids 1..41 at x = 0 .. 20 ft, mid-span grid 21
    w2, shapes = modes(K, M)
    force = np.zeros(len(M))
    force[40] = 1.0
    cut = np.zeros(len(M))
    cut[0:20:2] = 1.0  # w of grids 1..10 (x < 5 ft)
    exact = step_response(M, w2, shapes, force, cut, time)
    peak = np.abs(exact[:n]).max()
    print(f"exact 40-element mesh: peak {peak:.5f} lbf over {n} outputs")

    def report(name, v):
        rms = np.sqrt(np.mean((v[:n] - exact[:n]) ** 2)) / peak
        print(f"  {name:38s} peak {100 * (np.abs(v[:n]).max() / peak - 1):+6.2f} %, "
              f"RMS {100 * rms:6.2f} %")
        return v

    Kh, Mh = lumped_beam(20, 10.0)  # one half, node 0 at the tip (x = 0), node 20 at the root
    free = [i for i in range(len(Mh)) if i not in (40, 41)]
    w2c, phic = modes(Kh[np.ix_(free, free)], Mh[np.ix_(free, free)])
    synthesis = {}
    for count in [int(x) for x in args.modes.split(",")]:
        basis = np.zeros((len(Mh), count + 1))
        basis[0::2, 0] = 1.0  # rigid translation (symmetric: the centre does not rotate)
        basis[free, 1:] = phic[:, :count]
        Mr, Kr = basis.T @ Mh @ basis, basis.T @ Kh @ basis
        half = np.zeros(len(Mh))
        half[40] = 0.5  # half the step on each half
        w2r, pr = sl.eigh(Kr, Mr)
        cut_h = np.zeros(len(Mh))
        cut_h[0:20:2] = 1.0
        v = step_response(Mh, w2r, basis @ pr, half, cut_h, time)
        synthesis[count] = report(f"synthesis, {count} cantilever modes per side", v)
    if args.results:
        import h5py
        with h5py.File(args.results, "r") as f:
            v = np.asarray(f["/loads/left/sections/quarter_span/force"])[:, 1]
        report("flexdyn simulate (" + args.results + ")", v)
        for count, s in synthesis.items():
            print(f"    against the NumPy synthesis with {count} modes: max difference "
                  f"{np.abs(v - s).max():.2e} lbf")


if __name__ == "__main__":
    main()
