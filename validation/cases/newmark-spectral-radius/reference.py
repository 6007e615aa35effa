#!/usr/bin/env python3
"""Documented spectral radii at omega*dt -> infinity (physics.md §11):
HHT-alpha (Hilber, Hughes & Taylor 1977): rho_inf = (1 + alpha) / (1 - alpha);
generalized-alpha (Chung & Hulbert 1993): rho_inf is the parameter itself;
average acceleration: 1 (non-dissipative). Prints the values stored in case.toml."""
for a in (-0.05, -0.1, -0.2):
    print(f"HHT alpha = {a}: rho_inf = {(1 + a) / (1 - a):.15f}")
for r in (0.0, 0.5, 0.8):
    print(f"generalized-alpha: rho_inf = {r}")
print("average acceleration: rho = 1 at every omega*dt")
