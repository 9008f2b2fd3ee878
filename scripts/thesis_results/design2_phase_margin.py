#!/usr/bin/env python3
"""Phase margin of Design 2's relative (formation) mode over a loop delay, linearised.

One axis of a relative mode e of N vehicles on a complete graph (Laplacian eigenvalue N) with
(7.50)-(7.51), Y = I: u = -N kappa e, xi = e' - Gamma u, theta_hat' = Lambda xi, so the force
on the mode is

    F = -[((k + m Gamma N kappa) s + Lambda) e_v + (N kappa (1 + k Gamma) + Lambda Gamma N kappa / s) e_p],

where e_v is what the velocity terms see (tau_v old) and e_p what the position terms see
(tau_p old), both after the attitude loop's low-frequency lag (1/4.5 s for ArduCopter's angle
P 4.5): L(s) = exp(-s tau_att) [C_v exp(-s tau_v) + C_p exp(-s tau_p)] / (m s^2). Usage:
  design2_phase_margin.py     the field trial's gains with the RTK velocity and with the
                              autopilot's, and the best phase margin over a grid of k, Gamma,
                              Lambda with the RTK velocity
"""
import numpy as np

N, KAPPA = 3, 0.65  # complete graph of three; link gain (SEED-NOTES: "about 0.65")
M = 2.2 + 1.0 / 3   # vehicle plus its share of the light load (kg)
ATT = 1 / 4.5       # attitude lag (s): ArduCopter's default angle P, 4.5 1/s


def phase_margin(k, gamma, lam, tau_v, tau_p, m=M, n=N, kappa=KAPPA):
    w = np.logspace(-2, 1.5, 200000)
    s = 1j * w
    c_v = (k + m * gamma * n * kappa) * s + lam
    c_p = n * kappa * (1 + k * gamma) + lam * gamma * n * kappa / s
    loop = np.exp(-s * ATT) * (c_v * np.exp(-s * tau_v) + c_p * np.exp(-s * tau_p)) / (m * s**2)
    i = np.where(np.abs(loop) >= 1)[0][-1]  # last crossing of |L| = 1
    return w[i], (180 + np.degrees(np.angle(loop[i])) + 180) % 360 - 180


# The ages: RTK 0.2 s + half its 0.1 s hold + half the 30 Hz control period (positions, and
# velocities on the RTK); telemetry 0.03 s + half its 0.04 s period + half the control period
# (the autopilot's velocity). The radio's 20-30 ms on the neighbours' half is left out.
TAU_RTK = 0.2 + 0.05 + 1 / 60
TAU_AP = 0.03 + 0.02 + 1 / 60
for name, tau_v in (("RTK velocity", TAU_RTK), ("autopilot velocity", TAU_AP)):
    wc, pm = phase_margin(4.0, 0.5, 1.0, tau_v, TAU_RTK)
    print(f"k 4, Gamma 0.5, Lambda 1, {name} (velocities {tau_v:.3f} s, positions {TAU_RTK:.3f} s "
          f"old, attitude lag {ATT:.3f} s): crossover {wc:.2f} rad/s ({wc / 2 / np.pi:.2f} Hz), "
          f"phase margin {pm:.1f} deg")
best = max((phase_margin(k, g, lam, TAU_RTK, TAU_RTK)[1], k, g, lam)
           for k in (1, 1.5, 2, 3, 4, 5, 6) for g in (0.02, 0.05, 0.1, 0.2, 0.3, 0.5)
           for lam in (0.05, 0.1, 0.2, 0.5, 1))
print(f"best over the grid with the RTK velocity: phase margin {best[0]:.1f} deg at k {best[1]}, "
      f"Gamma {best[2]}, Lambda {best[3]}")
