#!/usr/bin/python3
"""Dense NumPy/SciPy reference for the time-domain benchmark (issue "Time-domain dynamics").

The spin-up manoeuvre of Kane, Ryan & Banerjee (J. Guid. Control Dyn. 10, 1987): a uniform
cantilever on a hub whose speed is prescribed, integrated over 20 s with
scipy.integrate.solve_ivp(method="Radau"). It is written the way a competent SciPy user would
write it from docs/equations.md (with the errata of shared/paper/NOTES.md), independently of the
C code, so the two can be cross-checked and timed against each other.

System: L = 10 m, rhoA = 1.2 kg/m, EI = 1.4e4 N m^2, EA = 2.8e7 N, R = 0, root clamped.
Hub speed  a'(t) = (Os/T) [t - (T/2pi) sin(2 pi t/T)]  for t < T, Os afterwards,
hub accel. a"(t) = (Os/T) [1 - cos(2 pi t/T)]            for t < T, 0 afterwards.

Equations of motion (full model, q = [u; v], v = [v1, th1, ..., vn, thn]):
    Mu u'' - 2a' Cuv v' + (Ku - a'^2 Mu) u - a" Cuv v = a'^2 Ku2^T
    Mv v'' + 2a' Cvu u' + (Kv - a'^2 Mv + a'^2 Kv2) v + a" Cvu u = -a" Cv^T
--model simplified: u = 0 (second equation without the u terms);
--model linear:     simplified with Kv2 = 0 (no centrifugal stiffening; diverges for Os = 6).

First-order form y = [q, q'], y' = A(t) y + b(t): the system is linear in y, so the Jacobian
is A(t) itself and is handed to Radau as a dense array (jac=).

Mass matrix: M is constant, so it is inverted once (np.linalg.inv, as a typical user writes)
and the inverse is applied to the force vector at every call: each right-hand side costs a few
dense mat-vecs. The Jacobian uses M^-1 K0, M^-1 K1, ... formed once (dense additions per call).

Round-off floor: with a scalar atol the velocity components near the peak deflection (v' -> 0)
are held to atol in absolute terms, while the accelerations carry round-off of order
eps*|M^-1||K||q|, which grows like n^4. At atol = 1e-9 Radau's Newton iteration stalls there
(h -> 1e-7, thousands of steps) from about n = 128 (n = 64 if the right-hand side is written
as (M^-1 K) @ q). Loosen atol (1e-7) for fine meshes.

Usage:
    /usr/bin/python3 bench/scipy_reference.py --elements 8 --duration 20 --rtol 1e-6 --atol 1e-9 \
        [--model full|simplified|linear] [--out tip.csv] [--speed 6] [--spinup-time 15]
Prints one line
    elements=N wall_s=... nfev=... njev=... nlu=... steps=... tip_deflection_end=... tip_axial_end=...
wall_s is the time of matrix assembly + the solve_ivp call (not the CSV output).
The CSV has columns t,tip_deflection,tip_axial every 0.1 s (from Radau's dense output; the
last row is the step end point itself). Requires SciPy >= 1.10 / NumPy >= 1.24 (Debian 12).
"""

import argparse
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

# Kane, Ryan & Banerjee beam (NOTES.md)
LENGTH = 10.0    # L [m]
RHO_A = 1.2      # rho A [kg/m]
EI = 1.4e4       # [N m^2]
EA = 2.8e7       # [N]
RADIUS = 0.0     # R [m]

# 5-point Gauss-Legendre on [0, 1]: exact for polynomials up to degree 9 (all integrands below
# have degree <= 6).
_GX, _GW = np.polynomial.legendre.leggauss(5)
GAUSS_XI = 0.5 * (_GX + 1.0)
GAUSS_W = 0.5 * _GW


def shape_u(xi):
    """Linear axial shape functions N_u and d/dxi at xi = s/l."""
    return np.array([1.0 - xi, xi]), np.array([-1.0, 1.0])


def shape_v(xi, l):
    """Cubic Hermite N_v (Eq. 19 with the erratum), first and second derivatives in s."""
    n = np.array([1 - 3 * xi**2 + 2 * xi**3,
                  l * (xi - 2 * xi**2 + xi**3),
                  3 * xi**2 - 2 * xi**3,
                  l * (-xi**2 + xi**3)])
    d1 = np.array([(-6 * xi + 6 * xi**2) / l,
                   1 - 4 * xi + 3 * xi**2,
                   (6 * xi - 6 * xi**2) / l,
                   -2 * xi + 3 * xi**2])
    d2 = np.array([(-6 + 12 * xi) / l**2,
                   (-4 + 6 * xi) / l,
                   (6 - 12 * xi) / l**2,
                   (-2 + 6 * xi) / l])
    return n, d1, d2


def element_matrices(x0, l, L=LENGTH, R=RADIUS, rhoA=RHO_A, ei=EI, ea=EA):
    """All element matrices of Eqs. 24-34 by Gauss quadrature over s in [0, l]."""
    mu = np.zeros((2, 2)); ku = np.zeros((2, 2)); ku2 = np.zeros(2)
    mv = np.zeros((4, 4)); kv = np.zeros((4, 4)); kv2 = np.zeros((4, 4))
    cuv = np.zeros((2, 4)); cv = np.zeros(4)
    for xi, w in zip(GAUSS_XI, GAUSS_W):
        x = x0 + xi * l
        wl = w * l                       # ds = l dxi
        nu, dnu = shape_u(xi)
        dnu = dnu / l
        nv, dnv, ddnv = shape_v(xi, l)
        mu += wl * rhoA * np.outer(nu, nu)                       # Eq. 24 (= k_u1, Eq. 28)
        ku += wl * ea * np.outer(dnu, dnu)                       # Eq. 26
        ku2 += wl * rhoA * (R + x) * nu                          # Eq. 30
        mv += wl * rhoA * np.outer(nv, nv)                       # Eq. 25 (= k_v1, Eq. 29)
        kv += wl * ei * np.outer(ddnv, ddnv)                     # Eq. 27
        f = rhoA * (R * (L - x) + 0.5 * (L**2 - x**2))           # F / a'^2, Eq. 5
        kv2 += wl * f * np.outer(dnv, dnv)                       # Eq. 31 (erratum N_v'^T N_v')
        cuv += wl * rhoA * np.outer(nu, nv)                      # Eq. 32
        cv += wl * rhoA * (R + x) * nv                           # Eq. 34
    return dict(mu=mu, ku=ku, ku2=ku2, mv=mv, kv=kv, kv2=kv2, cuv=cuv, cv=cv)


def assemble(n, L=LENGTH, R=RADIUS, rhoA=RHO_A, ei=EI, ea=EA):
    """Dense global matrices with the root node removed (clamp).

    Axial DOFs u_1..u_n (node j -> j-1), transverse DOFs [v_1, th_1, ..., v_n, th_n]
    (node j -> 2(j-1), 2(j-1)+1). Returns a dict of dense arrays.
    """
    l = L / n
    nu, nv = n + 1, 2 * (n + 1)          # with the root node; removed at the end
    G = dict(Mu=np.zeros((nu, nu)), Ku=np.zeros((nu, nu)), Ku2=np.zeros(nu),
             Mv=np.zeros((nv, nv)), Kv=np.zeros((nv, nv)), Kv2=np.zeros((nv, nv)),
             Cuv=np.zeros((nu, nv)), Cv=np.zeros(nv))
    for i in range(n):
        e = element_matrices(i * l, l, L, R, rhoA, ei, ea)
        iu = np.array([i, i + 1])
        iv = np.array([2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3])
        G["Mu"][np.ix_(iu, iu)] += e["mu"]
        G["Ku"][np.ix_(iu, iu)] += e["ku"]
        G["Ku2"][iu] += e["ku2"]
        G["Mv"][np.ix_(iv, iv)] += e["mv"]
        G["Kv"][np.ix_(iv, iv)] += e["kv"]
        G["Kv2"][np.ix_(iv, iv)] += e["kv2"]
        G["Cuv"][np.ix_(iu, iv)] += e["cuv"]
        G["Cv"][iv] += e["cv"]
    # clamp: u(0) = v(0) = v'(0) = 0
    for k in ("Mu", "Ku"):
        G[k] = G[k][1:, 1:]
    G["Ku2"] = G["Ku2"][1:]
    for k in ("Mv", "Kv", "Kv2"):
        G[k] = G[k][2:, 2:]
    G["Cuv"] = G["Cuv"][1:, 2:]
    G["Cv"] = G["Cv"][2:]
    return G


def hub_motion(t, speed, T):
    """Prescribed hub speed a'(t) and acceleration a"(t) of the Kane spin-up."""
    if t < T:
        c = 2.0 * math.pi / T
        return (speed / T) * (t - math.sin(c * t) / c), (speed / T) * (1.0 - math.cos(c * t))
    return speed, 0.0


class SpinUp:
    """y' = [q'; M^-1 f(t, q, q')],  f = a'^2 f1 + a" f2 - (K0 + a'^2 K1 + a" K2) q - a' G1 q'.

    Jacobian  A(t) = [[0, I], [-M^-1 (K0 + a'^2 K1 + a" K2), -a' M^-1 G1]].
    """

    def __init__(self, n, model="full", speed=6.0, spinup_time=15.0):
        self.n, self.model, self.speed, self.T = n, model, speed, spinup_time
        g = assemble(n)
        self.mats = g
        nu, nv = g["Mu"].shape[0], g["Mv"].shape[0]
        kv2 = np.zeros_like(g["Kv2"]) if model == "linear" else g["Kv2"]
        if model == "full":
            N = nu + nv
            self.iu, self.iv = slice(0, nu), slice(nu, N)
            Z = np.zeros
            M = np.block([[g["Mu"], Z((nu, nv))], [Z((nv, nu)), g["Mv"]]])
            K0 = np.block([[g["Ku"], Z((nu, nv))], [Z((nv, nu)), g["Kv"]]])
            K1 = np.block([[-g["Mu"], Z((nu, nv))], [Z((nv, nu)), kv2 - g["Mv"]]])
            K2 = np.block([[Z((nu, nu)), -g["Cuv"]], [g["Cuv"].T, Z((nv, nv))]])
            G1 = 2.0 * K2                                   # [[0, -2 Cuv], [2 Cvu, 0]]
            f1 = np.concatenate([g["Ku2"], np.zeros(nv)])
            f2 = np.concatenate([np.zeros(nu), -g["Cv"]])
        elif model in ("simplified", "linear"):
            N = nv
            self.iu, self.iv = slice(0, 0), slice(0, N)
            M, K0, K1, f2 = g["Mv"], g["Kv"], kv2 - g["Mv"], -g["Cv"]
            K2 = G1 = None
            f1 = np.zeros(N)
        else:
            raise ValueError(model)
        self.N = N
        self.K0, self.K1, self.K2, self.G1, self.f1, self.f2 = K0, K1, K2, G1, f1, f2
        # M is constant: invert it once (what a typical user writes) and apply the inverse to
        # the force vector at every call. Do NOT pre-multiply the stiffness by M^-1 for the
        # right-hand side: (M^-1 K0) @ q cancels far more digits than M^-1 @ (K0 @ q), and that
        # round-off makes Radau's Newton iteration stall (seen at n = 64: h -> 1e-7 near the
        # peak deflection, t ~ 6.6 s). For the Jacobian the products are harmless.
        self.Minv = np.linalg.inv(M)
        self.J0 = np.zeros((2 * N, 2 * N))
        self.J0[:N, N:] = np.eye(N)
        self.J0[N:, :N] = -self.Minv @ K0
        self.JK1 = -self.Minv @ K1                          # times a'^2
        self.JK2 = None if K2 is None else -self.Minv @ K2  # times a"
        self.JG1 = None if G1 is None else -self.Minv @ G1  # times a'

    def jac(self, t, y):
        w, a = hub_motion(t, self.speed, self.T)
        N = self.N
        J = self.J0.copy()
        J[N:, :N] += (w * w) * self.JK1
        if self.JK2 is not None:
            J[N:, :N] += a * self.JK2
            J[N:, N:] = w * self.JG1
        return J

    def rhs(self, t, y):
        w, a = hub_motion(t, self.speed, self.T)
        N = self.N
        q, qd = y[:N], y[N:]
        f = (w * w) * self.f1 + a * self.f2 - self.K0 @ q - (w * w) * (self.K1 @ q)
        if self.K2 is not None:
            f -= a * (self.K2 @ q) + w * (self.G1 @ qd)
        return np.concatenate([qd, self.Minv @ f])

    def tip(self, y):
        """Tip deflection v(L) and tip axial displacement u(L) from states (rows = DOFs)."""
        v_tip = y[self.iv][-2]                  # last transverse node: [v_n, th_n]
        u_tip = y[self.iu][-1] if self.model == "full" else np.zeros_like(v_tip)
        return v_tip, u_tip


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--elements", type=int, required=True)
    p.add_argument("--duration", type=float, default=20.0)
    p.add_argument("--rtol", type=float, default=1e-6)
    p.add_argument("--atol", type=float, default=1e-9)
    p.add_argument("--model", choices=("full", "simplified", "linear"), default="full")
    p.add_argument("--out", help="CSV file t,tip_deflection,tip_axial every 0.1 s")
    p.add_argument("--speed", type=float, default=6.0, help="final hub speed Omega_s [rad/s]")
    p.add_argument("--spinup-time", type=float, default=15.0, help="spin-up time T [s]")
    args = p.parse_args(argv)
    if args.elements < 1 or args.duration <= 0 or args.spinup_time <= 0:
        p.error("need --elements >= 1, --duration > 0, --spinup-time > 0")

    t0 = time.perf_counter()
    sys_ = SpinUp(args.elements, args.model, args.speed, args.spinup_time)
    y0 = np.zeros(2 * sys_.N)                   # at rest, undeformed
    sol = solve_ivp(sys_.rhs, (0.0, args.duration), y0, method="Radau", jac=sys_.jac,
                    rtol=args.rtol, atol=args.atol, dense_output=args.out is not None)
    wall = time.perf_counter() - t0
    if sol.status != 0:
        print(f"solve_ivp failed: {sol.message}", file=sys.stderr)
    v_end, u_end = sys_.tip(sol.y[:, -1])
    print(f"elements={args.elements} wall_s={wall:.3f} nfev={sol.nfev} njev={sol.njev} "
          f"nlu={sol.nlu} steps={len(sol.t) - 1} tip_deflection_end={v_end:.10e} "
          f"tip_axial_end={u_end:.10e}")

    if args.out:
        k = int(math.floor(args.duration / 0.1 + 1e-9))
        ts = np.round(np.arange(k + 1) * 0.1, 10)
        ts = ts[ts <= sol.t[-1]]
        Y = sol.sol(ts)
        if ts[-1] == sol.t[-1]:
            Y[:, -1] = sol.y[:, -1]            # end point exactly, not interpolated
        v, u = sys_.tip(Y)
        with open(args.out, "w") as fh:
            fh.write("t,tip_deflection,tip_axial\n")
            for ti, vi, ui in zip(ts, v, u):
                fh.write(f"{ti:.1f},{vi:.10e},{ui:.10e}\n")
    return 0 if sol.status == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
