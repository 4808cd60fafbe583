#!/usr/bin/env python3
"""The reference peer of hinfgen's speed: python-control with slycot on the same problem.

Usage: peer_python_control.py SPEC.toml REPORT.json ORDER

Builds the paper's model-matching plant (eqs 21-23) from the spec, in the same coordinates as
codegen/synth/model_matching.cpp (inputs [d_x; d_f; u], outputs [W1x g; W1f (d_x - E g);
z_tau; y = d_x]), with J and Lambda read from hinfgen's report.json, then does what a control
engineer would script: the H-infinity synthesis (SLICOT SB10AD, its own gamma iteration), the
compensator H = Q (I - E G^-1 Q)^-1 (eq 10), balanced truncation to ORDER (SLICOT AB09AD) and c2d
(Tustin) at the spec's ts_s. It prints gamma and the reduced discrete compensator's size; the
benchmark times the whole process, imports included, as it times hinfgen's.

OpenBLAS runs single-threaded (OPENBLAS_NUM_THREADS=1, set before numpy loads): on these 6 to 10
state problems its threads only spin, and on a loaded 2-core machine they made hinfsyn take 2-16
s instead of 0.2 s. The peer is then as fast as SLICOT is, not as slow as that default.
"""
import json
import os
import sys
import tomllib

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import control  # noqa: E402 (after the thread setting)
import numpy as np  # noqa: E402


def weight(tf):
    if all(c == 0.0 for c in tf["num"]):
        return control.ss([], [], [], [[0.0]])
    return control.tf2ss(tf["num"], tf["den"])


def diag(systems):
    return control.append(*systems)


def core(spec, n):
    """Inputs u (n); states [g_i; g_i'] per axis; outputs [g; E g; s^2 g] (3n)."""
    env, tgt = spec["environment"], spec["target"]
    A = np.zeros((2 * n, 2 * n)); B = np.zeros((2 * n, n))
    C = np.zeros((3 * n, 2 * n)); D = np.zeros((3 * n, n))
    for i in range(n):
        kp, kv = tgt["kp"][i], tgt["kv"][i]
        m, c, k = env["mass_kg"][i], env["damping_n_s_per_m"][i], env["stiffness_n_per_m"][i]
        p, v = 2 * i, 2 * i + 1
        A[p, v] = 1.0; A[v, p] = -kp; A[v, v] = -kv; B[v, i] = 1.0
        C[i, p] = 1.0
        C[n + i, p] = k - m * kp; C[n + i, v] = c - m * kv; D[n + i, i] = m
        C[2 * n + i, p] = -kp; C[2 * n + i, v] = -kv; D[2 * n + i, i] = 1.0
    return A, B, C, D


def plant(spec, J, Lam):
    n = len(spec["environment"]["stiffness_n_per_m"])
    A, B, C, D = core(spec, n)
    B6 = np.hstack([np.zeros((2 * n, 2 * n)), B])
    C6 = np.vstack([C, np.zeros((3 * n, 2 * n))])
    D6 = np.vstack([np.hstack([np.zeros((3 * n, 2 * n)), D]), np.eye(3 * n)])
    I = np.eye(n); rJt = spec["weights"]["rho"] * J.T
    M = np.zeros((4 * n, 6 * n))
    M[0:n, 0:n] = I
    M[n:2 * n, n:2 * n] = -I; M[n:2 * n, 3 * n:4 * n] = I
    M[2 * n:3 * n, n:2 * n] = -rJt; M[2 * n:3 * n, 2 * n:3 * n] = rJt @ Lam
    M[2 * n:3 * n, 3 * n:4 * n] = rJt; M[2 * n:3 * n, 4 * n:5 * n] = rJt
    M[2 * n:3 * n, 5 * n:6 * n] = -2.0 * rJt @ Lam
    M[3 * n:4 * n, 3 * n:4 * n] = I
    w = spec["weights"]
    W = diag([weight(t) for t in w["w1x"]] + [weight(t) for t in w["w1f"]] + [control.ss([], [], [], np.eye(2 * n))])
    P = W * control.ss([], [], [], M) * control.ss(A, B6, C6, D6)
    EGinv = control.ss(A, B, C[n:2 * n], D[n:2 * n])
    return P, EGinv, n


def main():
    spec_path, report_path, order = sys.argv[1], sys.argv[2], int(sys.argv[3])
    with open(spec_path, "rb") as f:
        spec = tomllib.load(f)
    with open(report_path) as f:
        rep = json.load(f)
    P, EGinv, n = plant(spec, np.array(rep["jacobian"]), np.array(rep["lambda"]))
    Q, _, gamma, _ = control.hinfsyn(control.minreal(P, verbose=False), n, n)
    H = control.feedback(Q, EGinv, sign=+1)
    Hr = control.balred(control.minreal(H, verbose=False), order, method="truncate")
    Hd = control.c2d(Hr, spec.get("implementation", {}).get("ts_s", 1e-3), method="tustin")
    print(f"peer: gamma {gamma:.7g}, compensator order {H.nstates} -> {Hd.nstates} (discrete)")


if __name__ == "__main__":
    main()
