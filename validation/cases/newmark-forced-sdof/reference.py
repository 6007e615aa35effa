#!/usr/bin/env python3
"""Closed-form response of m x'' + c x' + k x = F0 sin(W t), x(0) = x'(0) = 0.

x(t) = X sin(W t - phi) + exp(-z w t) (A cos(wd t) + B sin(wd t)),
X = (F0/k) / sqrt((1 - r^2)^2 + (2 z r)^2), phi = atan2(2 z r, 1 - r^2), r = W/w,
A = X sin(phi), B = (z w A - X W cos(phi)) / wd   (from x(0) = 0, x'(0) = 0).
Prints the values stored in case.toml (standard library only).
"""
import math

m, k, zeta, f0, W, t_end = 2.0, 800.0, 0.03, 10.0, 13.0, 3.0
w = math.sqrt(k / m)
wd = w * math.sqrt(1 - zeta**2)
r = W / w
X = (f0 / k) / math.sqrt((1 - r * r) ** 2 + (2 * zeta * r) ** 2)
phi = math.atan2(2 * zeta * r, 1 - r * r)
A = X * math.sin(phi)
B = (zeta * w * A - X * W * math.cos(phi)) / wd


def x(t):
    return X * math.sin(W * t - phi) + math.exp(-zeta * w * t) * (A * math.cos(wd * t) + B * math.sin(wd * t))


def v(t):
    e = math.exp(-zeta * w * t)
    return (X * W * math.cos(W * t - phi)
            - zeta * w * e * (A * math.cos(wd * t) + B * math.sin(wd * t))
            + e * wd * (-A * math.sin(wd * t) + B * math.cos(wd * t)))


n = 300000
peak = max(abs(x(t_end * i / n)) for i in range(n + 1))
print(f"x_end_m = {x(t_end):.15e}")
print(f"v_end_m_per_s = {v(t_end):.15e}")
print(f"peak_abs_x_m = {peak:.15e}")
