"""From the simulated motion to what crash-test transducers record.

An accelerometer fixed to a vehicle at body point r reads, on the vehicle's own axes (x forward,
y right, z down, SAE J211), the acceleration of that point:
    a_x = a_cg,x - alpha r_y - omega^2 r_x,    a_y = a_cg,y + alpha r_x - omega^2 r_y.
A yaw-rate sensor reads omega (+ nose right). The z accelerometer reads a small pitch response
correlated with the x pulse. The chain: structural ringing (a damped band-pass mode, no DC gain,
so it leaves the delta-V intact) -> the recorder's analogue anti-alias filter (4-pole
Butterworth, causal) -> sampling at 10 or 12.5 kHz -> zero offset + white noise -> quantisation.
The data is written unfiltered, as NHTSA ships it.
"""
import math

import numpy as np
from scipy.signal import bilinear, butter, lfilter, sosfilt

G = 9.80665


def body_signals(crash, run, fs_sim):
    """Per vehicle: time (from 0), CG acceleration on own axes, yaw rate, yaw acceleration, yaw.
    Zero-padded after the end of contact is the caller's job."""
    t = run["t"]
    y = run["y"]
    acc = run["acc"]
    out = {}
    for v, (ix, iacc) in (("bullet", (0, 0)), ("target", (6, 3))):
        psi = y[:, ix + 2]
        w = y[:, ix + 5]
        ax_w, ay_w, alpha = acc[:, iacc], acc[:, iacc + 1], acc[:, iacc + 2]
        c, s = np.cos(psi), np.sin(psi)
        ax = c * ax_w + s * ay_w
        ay = -s * ax_w + c * ay_w
        out[v] = dict(ax=ax, ay=ay, alpha=alpha, w=w, psi=psi)
    out["t"] = t
    return out


def point_accel(sig, r):
    """x and y acceleration at body point r = (rx, ry) of a vehicle's signal dict."""
    rx, ry = r
    ax = sig["ax"] - sig["alpha"] * ry - sig["w"] ** 2 * rx
    ay = sig["ay"] + sig["alpha"] * rx - sig["w"] ** 2 * ry
    return ax, ay


def extend(x, n_pre, n_post, after):
    """Pad a contact-phase signal with n_pre zeros (constant speed before contact) and n_post
    samples of `after` (its free-flight value after separation)."""
    return np.concatenate([np.zeros(n_pre), x, np.full(n_post, after)])


def ringing(x, fs, f_hz, zeta, gain):
    """Add a damped structural mode excited by the pulse: gain x band-pass(x)."""
    w0 = 2 * math.pi * f_hz
    b, a = bilinear([2 * zeta * w0, 0.0], [1.0, 2 * zeta * w0, w0 * w0], fs)
    return x + gain * lfilter(b, a, x)


def record(rng, x_fine, fs_sim, fs, n_pre_fine, spec):
    """The recorder: anti-alias filter, sample, offset, noise, quantise. x_fine starts
    n_pre_fine samples before t = 0 (a multiple of the decimation). Returns (t, values)."""
    sos = butter(4, spec["antialias_hz"], fs=fs_sim, output="sos")
    y = sosfilt(sos, x_fine)
    dec = int(round(fs_sim / fs))
    y = y[::dec]
    t = (np.arange(len(y)) - n_pre_fine // dec) / fs
    y = y + spec["offset"] + rng.standard_normal(len(y)) * spec["noise"]
    q = spec["lsb"]
    y = np.round(y / q) * q
    return t, y
