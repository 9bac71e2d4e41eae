#!/usr/bin/env python3
"""Independent test-data generator for `fender diagnose` (1-D low-speed rear impacts).

python gen.py --seed S --out DIR [--deformation with|without|mixed]

Writes DIR/<id>/{case.toml,curve.csv,rec.csv} and a hidden DIR/truth.json.
Physics: see README.md.  Everything is deterministic from the seed.
"""
import argparse
import json
import math
import os
import sys

import numpy as np
from scipy.signal import lfilter, lfilter_zi

G = 9.80665
FS_SIM = 100_000          # Hz, truth integration rate (RK4)
DT = 1.0 / FS_SIM
GUARD = 0.05              # s of extra record the DAQ filters on both sides before the cut
EFFECTS = ["sprung_mass", "rate_dependence", "tire_forces", "fracture", "mass_error", "sensor_bias"]
VEHICLE_EFFECTS = {"sprung_mass", "tire_forces", "mass_error", "sensor_bias"}


# ----------------------------------------------------------------------------- filters
def cfc_coeffs(fs, cfc):
    """SAE J211-1 Appendix C: 2-pole Butterworth, pre-warped, run forward and backward."""
    T = 1.0 / fs
    wd = 2.0 * math.pi * cfc * 2.0775
    wa = math.sin(wd * T / 2.0) / math.cos(wd * T / 2.0)
    den = 1.0 + math.sqrt(2.0) * wa + wa * wa
    a0 = wa * wa / den
    b1 = -2.0 * (wa * wa - 1.0) / den
    b2 = (-1.0 + math.sqrt(2.0) * wa - wa * wa) / den
    return np.array([a0, 2 * a0, a0]), np.array([1.0, -b1, -b2])


def cfc_filter(x, fs, cfc=60):
    b, a = cfc_coeffs(fs, cfc)
    npad = max(10, int(0.05 * fs))
    m = max(1, min(len(x) // 4, int(0.005 * fs)))      # pad with the mean of the first/last 5 ms
    xp = np.concatenate([np.full(npad, np.mean(x[:m])), x, np.full(npad, np.mean(x[-m:]))])
    zi = lfilter_zi(b, a)
    y, _ = lfilter(b, a, xp, zi=zi * xp[0])
    y = y[::-1]
    y, _ = lfilter(b, a, y, zi=zi * y[0])
    return y[::-1][npad:-npad]


_NOISE_GAIN = {}


def cfc_noise_gain(fs):
    """std of CFC60-filtered unit white noise at rate fs (for scaling raw noise)."""
    if fs not in _NOISE_GAIN:
        r = np.random.default_rng(12345)
        _NOISE_GAIN[fs] = float(np.std(cfc_filter(r.standard_normal(200_000), fs)[1000:-1000]))
    return _NOISE_GAIN[fs]


# ----------------------------------------------------------------------------- curves
class Curve:
    """Tabulated F(chi) on a fine grid, linear interpolation, linear extrapolation."""

    def __init__(self, x, f):
        self.dx = 2e-5
        self.xmax = float(x[-1])
        self.grid = np.arange(0.0, self.xmax + self.dx, self.dx)
        self.f = np.interp(self.grid, x, f)
        self.slope_end = (self.f[-1] - self.f[-40]) / (self.grid[-1] - self.grid[-40])
        self.n = len(self.grid)
        self.fl = self.f.tolist()

    def __call__(self, chi):
        if chi <= 0.0:
            return 0.0
        u = chi / self.dx
        i = int(u)
        if i >= self.n - 1:
            return self.fl[-1] + self.slope_end * (chi - self.grid[-1])
        w = u - i
        return self.fl[i] * (1.0 - w) + self.fl[i + 1] * w

    def vec(self, chi):
        chi = np.asarray(chi, float)
        out = np.interp(chi, self.grid, self.f)
        hi = chi > self.grid[-1]
        out[hi] = self.f[-1] + self.slope_end * (chi[hi] - self.grid[-1])
        out[chi <= 0] = 0.0
        return out

    def energy(self, chi):
        g = np.linspace(0.0, chi, 2001)
        return float(np.trapezoid(self.vec(g), g))


def smooth_pl(rng, pts, D, sigma_m):
    """Piecewise-linear through pts (u, F/Fr) smoothed by a Gaussian of sigma_m (odd about 0)."""
    u = np.array([p[0] for p in pts]) * D
    fv = np.array([p[1] for p in pts])
    dx = 2e-5
    x = np.arange(-0.02, u[-1] + 0.02, dx)
    f = np.interp(x, u, fv, left=0.0)
    hi = x > u[-1]
    s = (fv[-1] - fv[-2]) / (u[-1] - u[-2])
    f[hi] = fv[-1] + s * (x[hi] - u[-1])
    neg = x < 0
    f[neg] = -np.interp(-x[neg], u, fv)
    k = np.arange(-int(4 * sigma_m / dx), int(4 * sigma_m / dx) + 1) * dx
    ker = np.exp(-0.5 * (k / sigma_m) ** 2)
    ker /= ker.sum()
    fs = np.convolve(f, ker, mode="same")
    keep = (x >= 0) & (x <= u[-1])
    return x[keep], np.maximum(fs[keep], 0.0)


def make_true_curve(rng):
    """Own family of quasi-static bumper-system curves. Returns (Curve, info)."""
    fam = rng.choice(["poly", "plateau", "exp", "bilinear"])
    D = rng.uniform(0.03, 0.10)              # characteristic deformation (m)
    Fr = rng.uniform(10e3, 55e3)             # force at D (N)
    umax = 2.2
    if fam == "poly":
        a = rng.uniform(0.05, 0.4)
        b = rng.uniform(0.0, 0.5)
        c = max(0.1, 1 - a - b)
        s = a + b + c
        a, b, c = a / s, b / s, c / s
        x = np.linspace(0, umax * D, 4000)
        u = x / D
        f = Fr * (a * u + b * u ** 2 + c * u ** 3)
        # beyond u=1.3 the cubic would run away: continue linearly
        u1 = 1.3
        f1 = Fr * (a * u1 + b * u1 ** 2 + c * u1 ** 3)
        s1 = Fr * (a + 2 * b * u1 + 3 * c * u1 ** 2) / D * 0.5
        f = np.where(u > u1, f1 + s1 * (x - u1 * D), f)
        par = dict(a=a, b=b, c=c)
    elif fam == "plateau":
        u1, f1 = rng.uniform(0.12, 0.3), rng.uniform(0.04, 0.15)
        u2, f2 = rng.uniform(0.5, 0.7), rng.uniform(0.85, 1.0)
        f3 = rng.uniform(0.9, 1.1)
        f4 = f3 + rng.uniform(0.3, 0.8)
        pts = [(0, 0), (u1, f1), (u2, f2), (1.0, f3), (1.6, f4), (umax, f4 + (f4 - f3) * (umax - 1.6) / 0.6)]
        x, fn = smooth_pl(rng, pts, D, rng.uniform(0.001, 0.003))
        f = Fr * fn
        par = dict(knots=[list(map(float, p)) for p in pts])
    elif fam == "exp":
        bb = rng.uniform(1.0, 3.5)
        lin = rng.uniform(0.0, 0.25)
        x = np.linspace(0, umax * D, 4000)
        u = np.minimum(x / D, 1.5)
        f = Fr * ((1 - lin) * (np.exp(bb * u) - 1) / (np.exp(bb) - 1) + lin * u)
        fe = Fr * ((1 - lin) * (np.exp(bb * 1.5) - 1) / (np.exp(bb) - 1) + lin * 1.5)
        f = np.where(x / D > 1.5, fe + 0.3 * fe / D * (x / D - 1.5), f)
        par = dict(b=bb, linear_share=lin)
    else:
        uy, fy = rng.uniform(0.3, 0.6), rng.uniform(0.55, 0.8)
        pts = [(0, 0), (uy, fy), (1.0, 1.0), (umax, 1.0 + (umax - 1) * (1 - fy) / (1 - uy) * rng.uniform(0.5, 1.2))]
        x, fn = smooth_pl(rng, pts, D, rng.uniform(0.0015, 0.004))
        f = Fr * fn
        par = dict(knots=[list(map(float, p)) for p in pts])
    # a bumper's own small waviness (foam cells, brackets); part of the real QS behaviour
    amp = rng.uniform(0.0, 0.012) * Fr
    lam = rng.uniform(0.005, 0.015)
    f = f + amp * np.sin(2 * np.pi * x / lam + rng.uniform(0, 6.28)) * np.minimum(1, x / (0.3 * D))
    f = np.maximum(f, 0.0)
    f[0] = 0.0
    info = dict(family=str(fam), D_m=D, F_ref_n=Fr, ripple_n=amp, ripple_wavelength_m=lam, **par)
    return Curve(x, f), info


def lab_curve(rng, curve, chi_end, Fr, style, tol_frac):
    """What the bumper crusher lab reports. Returns (rows, Curve-as-the-model-would-read-it, info)."""
    rows = []
    if style == "raw":
        n = int(rng.integers(1500, 5000))
        step = chi_end / n
        xs = np.linspace(0, chi_end, n) + rng.normal(0, 0.25 * step, n)
        xs[0] = 0.0
        xs = np.maximum(xs, 0.0)
        noise = rng.uniform(0.004, 0.015) * Fr
        fv = curve.vec(xs) + rng.normal(0, noise, n)
        # a few small dips (a clip letting go and re-seating)
        for _ in range(int(rng.integers(1, 5))):
            c0 = rng.uniform(0.1, 0.95) * chi_end
            w = rng.uniform(0.0005, 0.0015)
            fv -= rng.uniform(0.02, 0.05) * curve(c0) * np.exp(-0.5 * ((xs - c0) / w) ** 2)
        fv[0] = 0.0
        rows = list(zip(xs, fv))
        # the model reads a locally-averaged version
        order = np.argsort(xs)
        k = 41
        xm = np.convolve(xs[order], np.ones(k) / k, mode="valid")
        fm = np.convolve(fv[order], np.ones(k) / k, mode="valid")
        model = Curve(np.concatenate([[0], xm]), np.concatenate([[0], np.maximum(fm, 0)]))
        info = dict(style="raw", points=n, noise_n=noise)
    else:
        xg = np.linspace(0, chi_end, 3000)
        fg = curve.vec(xg)
        idx = [0, len(xg) - 1]
        while True:
            xi = xg[sorted(idx)]
            fi = fg[sorted(idx)]
            err = np.abs(np.interp(xg, xi, fi) - fg)
            j = int(np.argmax(err))
            if err[j] <= tol_frac * Fr or len(idx) >= 45:
                break
            idx.append(j)
        idx = sorted(idx)
        xi = np.round(xg[idx], 4)
        fi = np.round(fg[idx], -1)
        fi[0] = 0.0
        xi[0] = 0.0
        keep = np.concatenate([[True], np.diff(xi) > 0])
        xi, fi = xi[keep], fi[keep]
        rows = list(zip(xi, fi))
        model = Curve(xi, fi)
        info = dict(style="table", points=len(idx), tol_n=tol_frac * Fr)
    return rows, model, info


def qs_rebound_rows(rng, chi_end, f_end, style):
    """Optional crusher rebound phase (not used by the crash physics)."""
    chi_set = chi_end * rng.uniform(0.35, 0.7)
    p = rng.uniform(1.5, 3.0)
    n = 6 if style == "table" else int(rng.integers(300, 900))
    xs = np.linspace(chi_end, chi_set, n)[1:]
    fv = f_end * ((xs - chi_set) / (chi_end - chi_set)) ** p
    if style == "raw":
        fv = fv + rng.normal(0, 0.005 * f_end, len(fv))
        fv[-1] = 0.0
        return list(zip(xs, fv))
    return list(zip(np.round(xs, 4), np.round(fv, -1)))


# ----------------------------------------------------------------------------- simulation
def simulate(p, dt=DT, post=0.1, t_max=1.5):
    """1-D two-vehicle (or barrier) impact, RK4, hysteretic bumper law.

    p keys: Mb, Mt (None = rigid barrier), v0, curve, e (law restitution),
            rate None|('kelvin', c, chi_e)|('power', Dr, q), fracture None|(chi_f, dF, delta),
            sprung None|(veh, m_s, k, c), brake None|(veh, mu, t_on, ramp, v_reg),
            extra None|element: physics outside the effects above, an object with
              reset(); forces(t, chi, chid, f_law, xb, vb, xt, vt) -> (f_bumpers, f_bullet, f_target)
              (f_bumpers + pushes the bumpers apart, the others + along x; the bumper total is
              kept >= 0); advance(t, dt, s_old, s_new) after each step; carried_mass(veh) (mass
              the element moves itself, taken off that rigid vehicle); log() once per output
              sample; momentum(veh, i) of its carried mass at sample i.
    Returns dict of arrays (t >= 0) and scalars; F is the whole bumper force, F_law the law's part.
    """
    Mb, Mt, v0, curve, e = p["Mb"], p["Mt"], p["v0"], p["curve"], p["e"]
    barrier = Mt is None
    rate, frac, sprung, brake = p.get("rate"), p.get("fracture"), p.get("sprung"), p.get("brake")
    sv = sprung[0] if sprung else None
    ms = sprung[1] if sprung else 0.0
    ks = sprung[2] if sprung else 0.0
    cs = sprung[3] if sprung else 0.0
    mbc = Mb - (ms if sv == "bullet" else 0.0)
    mtc = (Mt - (ms if sv == "target" else 0.0)) if not barrier else 1.0
    extra = p.get("extra")
    if extra:
        extra.reset()
        mbc -= extra.carried_mass("bullet")
        if not barrier:
            mtc -= extra.carried_mass("target")
    if brake:
        bveh, bmu, bton, bramp, bvreg = brake
        bM = Mb if bveh == "bullet" else Mt
    hist = [0.0, 0.0, 0.0, 0.0]   # chi_max, W (loading work), F_m, k_unload

    if frac:
        chi_f, dF, delta = frac

    def f_load_el(chi):
        f = curve(chi)
        if frac and chi > chi_f:
            s = min(1.0, (chi - chi_f) / delta)
            f -= dF * s * s * (3 - 2 * s)
        return f if f > 0 else 0.0

    def bumper(chi, chid):
        """returns (force, loading_flag, elastic_loading_force)"""
        if chi <= 0.0:
            return 0.0, False, 0.0
        cmax = hist[0]
        if chi >= cmax:
            fe = f_load_el(chi)
            F = fe
            if rate:
                if rate[0] == "power":
                    if chid > 0:
                        F = fe * (1.0 + (chid / rate[1]) ** (1.0 / rate[2]))
                else:
                    F = fe + rate[1] * min(1.0, chi / rate[2]) * chid
            return (F if F > 0 else 0.0), True, F if (rate and rate[0] == "power") else fe
        fe = hist[2] - hist[3] * (cmax - chi)
        if fe <= 0.0:
            return 0.0, False, 0.0
        F = fe
        if rate and rate[0] == "kelvin":
            F = fe + rate[1] * min(1.0, chi / rate[2]) * chid
        return (F if F > 0 else 0.0), False, fe

    def deriv(t, s):
        xb, vb, xt, vt, xs_, vs_ = s
        chi = xb - xt
        F, _, _ = bumper(chi, vb - vt)
        f_law = F
        if extra:
            f_add, fx_b, fx_t = extra.forces(t, chi, vb - vt, f_law, xb, vb, xt, vt)
            F = max(0.0, F + f_add)
        ab_f = -F
        at_f = F
        if extra:
            ab_f += fx_b
            at_f += fx_t
        as_ = 0.0
        if sv:
            xc, vc = (xb, vb) if sv == "bullet" else (xt, vt)
            fsp = ks * (xs_ - xc) + cs * (vs_ - vc)
            as_ = -fsp / ms
            if sv == "bullet":
                ab_f += fsp
            else:
                at_f += fsp
        if brake:
            mu = bmu
            if bramp > 0:
                u = (t - bton) / bramp
                mu = 0.0 if u <= 0 else (bmu if u >= 1 else bmu * u * u * (3 - 2 * u))
            vv = vb if bveh == "bullet" else vt
            fb = -mu * bM * G * math.tanh(vv / bvreg)
            if bveh == "bullet":
                ab_f += fb
            else:
                at_f += fb
        ab = ab_f / mbc
        at = 0.0 if barrier else at_f / mtc
        return (vb, ab, vt, at, vs_, as_), F, ab, at, f_law

    s = (0.0, v0, 0.0, 0.0, 0.0, v0 if sv == "bullet" else 0.0)
    t = 0.0
    T, AB, AT, FF, CH, VB, VT, VS, FL = [], [], [], [], [], [], [], [], []
    t_sep = None
    started = False
    e2 = e * e
    h2 = dt / 2
    while True:
        d1, F, ab, at, f_law = deriv(t, s)
        T.append(t); AB.append(ab); AT.append(at); FF.append(F); FL.append(f_law)
        if extra:
            extra.log()
        CH.append(s[0] - s[2]); VB.append(s[1]); VT.append(s[3]); VS.append(s[5])
        if F > 0:
            started = True
        if started and t_sep is None and F == 0.0 and s[1] - s[3] < 0:
            t_sep = t
        if t_sep is not None and t >= t_sep + post:
            break
        if t > t_max:
            if t_sep is None:
                t_sep = t
            break
        s2 = tuple(si + h2 * di for si, di in zip(s, d1))
        d2 = deriv(t + h2, s2)[0]
        s3 = tuple(si + h2 * di for si, di in zip(s, d2))
        d3 = deriv(t + h2, s3)[0]
        s4 = tuple(si + dt * di for si, di in zip(s, d3))
        d4 = deriv(t + dt, s4)[0]
        sn = tuple(si + dt / 6 * (a + 2 * b + 2 * c + d) for si, a, b, c, d in zip(s, d1, d2, d3, d4))
        # history update (loading path)
        chi_o, chi_n = s[0] - s[2], sn[0] - sn[2]
        if chi_n > hist[0]:
            _, _, fe_n = bumper(chi_n, sn[1] - sn[3])
            _, _, fe_o = bumper(max(chi_o, hist[0]), s[1] - s[3]) if chi_o >= hist[0] else (0, 0, hist[2])
            hist[1] += 0.5 * (fe_o + fe_n) * (chi_n - max(chi_o, hist[0]))
            hist[0] = chi_n
            hist[2] = f_load_el(chi_n) if not (rate and rate[0] == "power") else fe_n
            if hist[1] > 0 and e2 > 0:
                hist[3] = hist[2] ** 2 / (2 * e2 * hist[1])
        if extra:
            extra.advance(t + dt, dt, s, sn)
        s = sn
        t += dt
    r = dict(t=np.array(T), ab=np.array(AB), at=np.array(AT), F=np.array(FF), F_law=np.array(FL),
             chi=np.array(CH),
             vb=np.array(VB), vt=np.array(VT), vs=np.array(VS), t_sep=t_sep, chi_max=hist[0],
             W=hist[1], F_m=hist[2])
    i = min(int(round(t_sep / dt)), len(T) - 1)
    vbc, vtc = VB[i], VT[i]
    if sv == "bullet":
        vbc = (mbc * VB[i] + ms * VS[i]) / Mb
    if sv == "target":
        vtc = (mtc * VT[i] + ms * VS[i]) / Mt
    if extra:
        vbc += (extra.momentum("bullet", i) - extra.carried_mass("bullet") * VB[i]) / Mb
        if not barrier:
            vtc += (extra.momentum("target", i) - extra.carried_mass("target") * VT[i]) / Mt
    r["vb_sep"], r["vt_sep"] = vbc, vtc
    r["e_kin"] = ((0.0 if barrier else vtc) - vbc) / v0
    r["chi_p"] = hist[0] - (hist[2] / hist[3] if hist[3] > 0 else 0.0)
    return r


def extend_uniform(r, t_end, dt):
    """Baseline (rigid, free) motion after separation: constant velocities."""
    t = r["t"]
    if t[-1] >= t_end:
        return r
    n = int(math.ceil((t_end - t[-1]) / dt))
    tt = t[-1] + dt * np.arange(1, n + 1)
    dchi = (r["vb"][-1] - r["vt"][-1]) * (tt - t[-1])
    out = dict(r)
    out["t"] = np.concatenate([t, tt])
    for k in ("ab", "at", "F"):
        out[k] = np.concatenate([r[k], np.zeros(n)])
    out["chi"] = np.concatenate([r["chi"], r["chi"][-1] + dchi])
    return out


# ----------------------------------------------------------------------------- measurement
def pre_impact(p, tpre_fine):
    """Truth before first contact (t < 0): bullet accel and the approach gap."""
    n = len(tpre_fine)
    ab = np.zeros(n)
    gap = -p["v0"] * tpre_fine          # positive gap (tpre negative)
    br = p.get("brake")
    if br and br[0] == "bullet":
        _, mu, ton, ramp, _ = br
        u = np.clip((tpre_fine - ton) / ramp, 0, 1) if ramp > 0 else (tpre_fine >= ton).astype(float)
        muv = mu * u * u * (3 - 2 * u)
        ab = -muv * G
        # integrate backwards from t=0: v(t) = v0 - int_t^0 a ds
        dt = DT
        v = np.empty(n)
        x = np.empty(n)
        vcur, xcur = p["v0"], 0.0
        for j in range(n - 1, -1, -1):
            vcur -= ab[j] * dt
            xcur -= vcur * dt
            v[j], x[j] = vcur, xcur
        gap = -x
    return ab, gap


def sensor_chain(rng, y_fine, t_fine, fs, spec, keep=None):
    """timing -> lag -> bias -> ADC block average -> noise -> quantise -> CFC60 -> cut to keep=(t0, t1).

    spec["timing"] (s, optional) shifts the whole record: + runs late, as a channel whose
    trigger or recorder clock is off.

    The chain runs over a record longer than the one written (as a DAQ filters its whole
    pre-trigger buffer), so the written record has no filter start-up artefacts.
    Returns (t_s, clean, noisy)."""
    y = y_fine.copy()
    shift = spec.get("timing")
    if shift:
        y = np.interp(t_fine - shift, t_fine, y)
    lag = spec.get("lag")
    if lag:
        kind, tau = lag
        if kind == "delay":
            y = np.interp(t_fine - tau, t_fine, y, left=y[0])
        else:   # first-order transducer/amplifier response
            a = math.exp(-DT / tau)
            y, _ = lfilter([1 - a], [1, -a], y, zi=[y[0] * a])
    y = y + spec.get("bias", 0.0)
    dec = FS_SIM // fs
    i0 = int(round(-t_fine[0] * FS_SIM))     # index of t=0
    # sample indices k*dec relative to t=0, block average centred on the sample
    k_lo = -(i0 // dec)
    k_hi = (len(t_fine) - 1 - i0) // dec
    ks = np.arange(k_lo, k_hi + 1)
    cs = np.concatenate([[0.0], np.cumsum(y)])
    half = dec // 2
    lo = np.clip(i0 + ks * dec - half, 0, len(y))
    hi = np.clip(i0 + ks * dec - half + dec, 0, len(y))
    samp = (cs[hi] - cs[lo]) / np.maximum(hi - lo, 1)
    ts = ks / fs
    clean = cfc_filter(samp, fs)
    n = len(samp)
    sig = spec["noise"]
    noise = rng.standard_normal(n) * sig / cfc_noise_gain(fs)
    for _ in range(2):
        noise += spec["lf_frac"] * sig * math.sqrt(2) / 2 * np.sin(
            2 * math.pi * rng.uniform(0.3, 4.0) * ts + rng.uniform(0, 6.3))
    raw = samp + noise
    lsb = spec["lsb"]
    raw = np.round(raw / lsb) * lsb
    noisy = cfc_filter(raw, fs)
    if keep is not None:
        m = (ts >= keep[0] - 0.5 / fs) & (ts <= keep[1] + 0.5 / fs)
        return ts[m], clean[m], noisy[m]
    return ts, clean, noisy


def deformation_truth(conv, t_fine, chi_full, t_sep, chi_sep):
    d = chi_full.copy()
    pre = t_fine < 0
    post = t_fine > t_sep
    if conv == "zero":
        d[pre] = 0.0
        d[post] = 0.0
    elif conv == "hold":
        d[pre] = 0.0
        d[post] = chi_sep
    elif conv == "signed_gap":
        d[post] = chi_full[post] - chi_sep       # face gap, negative
    # "signed_raw": the string pot reads x_b - x_t throughout (pre-contact: minus the gap)
    return d


def channels_truth(p, sim, tpre, t_end, inst, conv):
    """Fine-grid truth of every possible channel over [-tpre, t_end]."""
    npre = int(round(tpre * FS_SIM))
    nfine = int(round(t_end * FS_SIM)) + 1
    if len(sim["t"]) < nfine:
        raise RuntimeError("simulation shorter than record")
    tpos = sim["t"][:nfine]
    tneg = -np.arange(npre, 0, -1) / FS_SIM
    ab_pre, gap_pre = pre_impact(p, tneg)
    t = np.concatenate([tneg, tpos])
    ab = np.concatenate([ab_pre, sim["ab"][:nfine]])
    at = np.concatenate([np.zeros(npre), sim["at"][:nfine]])
    F = np.concatenate([np.zeros(npre), sim["F"][:nfine]])
    chi = np.concatenate([-gap_pre, sim["chi"][:nfine]])
    i_sep = int(round(sim["t_sep"] * FS_SIM))
    chi_sep = sim["chi"][min(i_sep, len(sim["chi"]) - 1)]
    out = dict(bullet_accel_mps2=ab, target_accel_mps2=at, contact_force_n=F,
               loadcell_force_n=F + inst.get("plate_mass_kg", 0.0) * ab,
               deformation_m=deformation_truth(conv, t, chi, sim["t_sep"], chi_sep))
    return t, out


# ----------------------------------------------------------------------------- case builder
def loguni(rng, a, b):
    return float(math.exp(rng.uniform(math.log(a), math.log(b))))


def build_case(rng, cid, effect, strength, vehicle, barrier, defmode, family=None):
    for attempt in range(40):
        res = try_case(rng, cid, effect, strength, vehicle, barrier, defmode, attempt, family)
        if res is not None:
            return res
    raise RuntimeError(f"could not build {cid} {effect} {strength}")


def try_case(rng, cid, effect, strength, vehicle, barrier, defmode, attempt, family=None):
    """One draw of a case; None when the draw is redone.

    family (optional) adds physics or sensor findings outside EFFECTS, through three calls:
    physics(rng, p, strong, vehicle, chi_target) -> truth parameters or None (redraw), after the
    crash inputs are drawn; instrument(rng, specs, chans, truth_par) -> False to redraw, after the
    sensors are drawn; finish(truth, sim, p, rec_t, fs) adds to truth.json.
    """
    curve, cinfo = make_true_curve(rng)
    Mb = rng.uniform(1000, 2500)
    Mt = None if barrier else rng.uniform(900, 2000)
    mu_red = Mb if barrier else Mb * Mt / (Mb + Mt)
    D = cinfo["D_m"]
    chi_target = rng.uniform(0.4, 1.1) * D
    E = curve.energy(chi_target)
    v0 = math.sqrt(2 * E / mu_red)
    if not (1.0 <= v0 <= 4.5):
        return None
    v0 = round(v0, 3)
    e = rng.uniform(0.2, 0.6)
    p = dict(Mb=Mb, Mt=Mt, v0=v0, curve=curve, e=e)
    truth_par = {}
    strong = strength == "strong"
    # ------------------------------------------------------------ the effect's physics
    m_true = dict(bullet=Mb, target=Mt)
    m_stated = dict(m_true)
    bias = {}
    if effect == "sprung_mass":
        M = m_true[vehicle]
        fr = rng.uniform(0.25, 0.4) if strong else rng.uniform(0.1, 0.17)
        fhz = rng.uniform(5, 18) if strong else rng.uniform(10, 30)
        zeta = rng.uniform(0.05, 0.2) if strong else rng.uniform(0.1, 0.3)
        ms = fr * M
        mred = ms * (M - ms) / M
        k = mred * (2 * math.pi * fhz) ** 2
        c = 2 * zeta * math.sqrt(k * mred)
        p["sprung"] = (vehicle, ms, k, c)
        truth_par = dict(part_fraction=fr, frequency_hz=fhz, damping_ratio=zeta, part_mass_kg=ms,
                         spring_n_per_m=k, damper_ns_per_m=c,
                         note="frequency is the free-free 2-DOF one; accelerometer on the non-sprung part")
    elif effect == "rate_dependence":
        r = rng.uniform(0.25, 0.5) if strong else rng.uniform(0.08, 0.15)
        f_ref = curve(chi_target)
        if rng.random() < 0.5:
            chi_e = rng.uniform(0.003, 0.01)
            c = r * f_ref / v0
            p["rate"] = ("kelvin", c, chi_e)
            truth_par = dict(form="kelvin_parallel_damper", damper_ns_per_m=c, engage_m=chi_e,
                             damper_over_qs_at_v0=r)
        else:
            q = rng.uniform(2, 5)
            Dr = v0 / r ** q
            p["rate"] = ("power", Dr, q)
            truth_par = dict(form="cowper_symonds_factor", D_mps=Dr, q=q, factor_minus_1_at_v0=r)
    elif effect == "tire_forces":
        mu = rng.uniform(0.55, 0.8) if strong else rng.uniform(0.3, 0.45)
        vreg = rng.uniform(0.005, 0.03)
        if vehicle == "target":
            ton, ramp = -1.0, 0.0
        else:
            ton = rng.uniform(-0.3, 0.02)
            ramp = rng.uniform(0.03, 0.2)
        p["brake"] = (vehicle, mu, ton, ramp, vreg)
        truth_par = dict(mu=mu, onset_s=ton if ramp > 0 else None, ramp_s=ramp, v_regularisation_mps=vreg,
                         note="Coulomb mu*M*g*tanh(v/v_reg) on the braked vehicle")
    elif effect == "fracture":
        pass   # needs chi_max of an intact run, below
    elif effect == "mass_error":
        rel = rng.uniform(0.05, 0.25) if strong else rng.uniform(0.025, 0.05)
        rel *= rng.choice([-1, 1])
        m_stated[vehicle] = m_true[vehicle] * (1 + rel)
        truth_par = dict(true_mass_kg=m_true[vehicle], stated_mass_kg=round(m_stated[vehicle], 1), rel_error=rel)
    elif effect == "sensor_bias":
        bg = rng.uniform(0.25, 1.5) if strong else rng.uniform(0.06, 0.18)
        bg *= rng.choice([-1, 1])
        bias[vehicle] = bg * G
        truth_par = dict(bias_mps2=bg * G, bias_g=bg)

    post_len = rng.uniform(0.02, 0.2)
    if effect == "fracture":
        r0 = simulate(dict(p), dt=2e-5, post=0.0)
        chi_f = rng.uniform(0.45, 0.8) * r0["chi_max"]
        d = rng.uniform(0.3, 0.5) if strong else rng.uniform(0.15, 0.22)
        dF = d * curve(chi_f)
        delta = rng.uniform(0.001, 0.003)
        p["fracture"] = (chi_f, dF, delta)
        truth_par = dict(chi_fail_m=chi_f, drop_fraction=d, drop_n=dF, over_m=delta,
                         note="a component carrying drop_n lets go; force = QS - drop_n beyond chi_fail")
    if family is not None:
        truth_par = family.physics(rng, p, strong, vehicle, chi_target)
        if truth_par is None:
            return None
    sim = simulate(p, post=post_len + GUARD + 0.002)
    if sim["t_sep"] is None or sim["chi_p"] < 0 or sim["t_sep"] > 1.0:
        return None
    e_kin = sim["e_kin"]
    if not (0.05 < e_kin <= 1.0):
        return None
    # ------------------------------------------------------------ instrumentation
    fs = int(rng.choice([1000, 2000, 2500, 5000, 10000, 12500, 20000]))
    tpre = 0.0 if rng.random() < 0.2 else float(rng.uniform(0.002, 0.05))
    tpre = round(tpre * fs) / fs
    force_kind = rng.choice(["loadcell", "contact", "none"], p=[0.25, 0.45, 0.3] if barrier else [0.4, 0.25, 0.35])
    inst = {}
    if force_kind == "loadcell":
        inst["plate_mass_kg"] = round(float(rng.uniform(100, 250)), 1)
    with_def = {"with": True, "without": False}.get(defmode, rng.random() < 0.5)
    conv = str(rng.choice(["zero", "hold", "signed_raw", "signed_gap"]))
    chans = ["bullet_accel_mps2"]
    if not barrier:
        chans.append("target_accel_mps2")
    if force_kind != "none":
        chans.append(f"{force_kind}_force_n")
        if not barrier and rng.random() < 0.15:
            keep = vehicle if effect in VEHICLE_EFFECTS else None
            drop = rng.choice(["bullet", "target"])
            if drop != keep:
                chans.remove(f"{drop}_accel_mps2")
    if with_def:
        chans.append("deformation_m")
    specs = {}
    for ch in chans:
        if ch.endswith("accel_mps2"):
            rngg = float(rng.choice([50, 100, 200])) * G
            sp = dict(noise=loguni(rng, 0.08, 0.4), lsb=2 * rngg / 2 ** int(rng.choice([14, 16])))
            veh = ch.split("_")[0]
            if veh in bias:
                sp["bias"] = bias[veh]
        elif ch.endswith("force_n"):
            sp = dict(noise=loguni(rng, 40, 250), lsb=2 * float(rng.choice([100e3, 200e3, 250e3])) / 2 ** 16)
        else:
            sp = dict(noise=loguni(rng, 3e-5, 2e-4), lsb=float(rng.choice([0.25, 0.5, 1.0])) / 2 ** 16)
        sp["lf_frac"] = float(rng.uniform(0.05, 0.4))
        if rng.random() < 0.3:
            sp["lag"] = (str(rng.choice(["delay", "first_order"])), float(rng.uniform(1e-4, 1e-3)))
        specs[ch] = sp
    if family is not None and not family.instrument(rng, specs, chans, truth_par):
        return None
    # ------------------------------------------------------------ QS curve as the lab measured it
    chi_need = sim["chi_max"]
    stated = dict(Mb=round(m_stated["bullet"], 1), Mt=None if barrier else round(m_stated["target"], 1))
    base_p = dict(Mb=stated["Mb"], Mt=stated["Mt"], v0=v0, curve=curve, e=e_kin)
    base = simulate(base_p, dt=2e-5, post=0.0)
    chi_need = max(chi_need, base["chi_max"])
    chi_end = chi_need * rng.uniform(1.15, 1.5)
    style = "raw" if rng.random() < 0.45 else "table"
    tol = rng.uniform(0.004, 0.01)
    state_e = rng.random() < 0.5
    # ------------------------------------------------------------ detectability / misfit
    post_base = post_len
    t_end = sim["t_sep"] + post_len

    def measured(simr, pp, conv_, seed, spec_over=None):
        tf, tr = channels_truth(pp, simr, tpre + GUARD, t_end + GUARD, inst, conv_)
        out = {}
        for ch in chans:
            sp = dict(specs[ch])
            if spec_over is not None:
                sp.pop("bias", None)
                sp.pop("timing", None)
            out[ch] = sensor_chain(np.random.default_rng(seed), tr[ch], tf, fs, sp, keep=(-tpre, t_end))
        return out

    def base_sim(curve_m):
        bp = dict(base_p, curve=curve_m)
        b = simulate(bp, dt=DT, post=0.0)
        return extend_uniform(b, t_end + GUARD + 2e-3, DT), bp

    b_sim, b_p = base_sim(curve)
    truth_meas = measured(sim, p, conv, 7)
    base_meas = measured(b_sim, b_p, conv, 7, spec_over=True)
    win = None
    snr = {}
    for ch in chans:
        ts, ct, _ = truth_meas[ch]
        _, cb, _ = base_meas[ch]
        if ch == "deformation_m":
            m = (ts >= 0) & (ts <= sim["t_sep"])    # outside contact is not crash physics
        else:
            m = (ts >= 0) & (ts <= min(t_end, 1.2 * sim["t_sep"] + 0.01))
        snr[ch] = float(np.sqrt(np.mean((ct[m] - cb[m]) ** 2)) / specs[ch]["noise"])
    eff_snr = max(snr.values())
    if effect != "none" and eff_snr < 2.0:
        return None
    # misfit of the paper's model with everything as stated (lab curve included)
    for it in range(6):
        rows, model_curve, linfo = lab_curve(np.random.default_rng(int(rng.integers(1 << 30))), curve,
                                             chi_end, cinfo["F_ref_n"], style, tol)
        m_sim, m_p = base_sim(model_curve)
        mm = measured(m_sim, m_p, conv, 7, spec_over=True)
        mis = {}
        for ch in chans:
            ts, ct, _ = truth_meas[ch]
            _, cb, _ = mm[ch]
            if ch == "deformation_m":
                m = (ts >= 0) & (ts <= sim["t_sep"])
            else:
                m = (ts >= 0) & (ts <= min(t_end, 1.2 * sim["t_sep"] + 0.01))
            mis[ch] = float(np.sqrt(np.mean((ct[m] - cb[m]) ** 2)) / specs[ch]["noise"])
        if effect != "none" or max(mis.values()) <= 1.0:
            break
        if style == "raw" and it >= 2:
            style = "table"
        tol *= 0.5
    if effect == "none" and max(mis.values()) > 1.0:
        return None
    # ------------------------------------------------------------ write
    crng = np.random.default_rng(int(rng.integers(1 << 30)))
    rec_t = None
    cols = {}
    tf, tr = channels_truth(p, sim, tpre + GUARD, t_end + GUARD, inst, conv)
    for ch in chans:
        ts, _, noisy = sensor_chain(crng, tr[ch], tf, fs, specs[ch], keep=(-tpre, t_end))
        rec_t = ts
        cols[ch] = noisy
    extra = None
    if rng.random() < 0.2:
        extra = str(rng.choice(["bullet_accel_y_mps2", "target_accel_z_mps2", "trigger_v"]))
        cols[extra] = (crng.standard_normal(len(rec_t)) * 0.1 if extra != "trigger_v"
                       else np.where(rec_t >= 0, 5.0, 0.0))
    order = list(cols.keys())
    rng.shuffle(order)
    files = {}
    sci = rng.random() < 0.15
    fmt = {"bullet_accel_mps2": "%.4f", "target_accel_mps2": "%.4f", "loadcell_force_n": "%.1f",
           "contact_force_n": "%.1f", "deformation_m": "%.6f"}
    lines = ["time_s," + ",".join(order)]
    for i, tt in enumerate(rec_t):
        vals = []
        for ch in order:
            f = "%.6e" if sci else fmt.get(ch, "%.3f")
            vals.append(f % cols[ch][i])
        lines.append("%.6f," % tt + ",".join(vals))
    files["rec.csv"] = "\n".join(lines) + "\n"
    with_rebound = rng.random() < 0.4
    crow = list(rows)
    if with_rebound:
        crow += qs_rebound_rows(rng, float(rows[-1][0]), float(curve(rows[-1][0])), linfo["style"])
    if linfo["style"] == "raw":
        cl = ["%.6f,%.1f" % (x, f) for x, f in crow]
    else:
        cl = ["%.4f,%.0f" % (x, f) for x, f in crow]
    files["curve.csv"] = "deformation_m,force_n\n" + "\n".join(cl) + "\n"
    toml = [f'# independent generator case {cid}', f'name = "{cid}"', "", "[bullet]",
            f"mass_kg = {stated['Mb']:.1f}", f"impact_speed_mps = {v0:.3f}", "", "[target]"]
    if barrier:
        toml.append("rigid_barrier = true")
    else:
        toml.append(f"mass_kg = {stated['Mt']:.1f}")
    toml += ["", "[bumper_system]", 'curve = "curve.csv"']
    if state_e:
        toml.append(f"restitution = {e_kin:.3f}")
    if inst:
        toml += ["", "[instrumentation]", f"plate_mass_kg = {inst['plate_mass_kg']:.1f}"]
    toml += ["", "[recording]", 'file = "rec.csv"', ""]
    files["case.toml"] = "\n".join(toml)
    truth = dict(effect=effect, vehicle=vehicle, strength=strength, parameters=truth_par,
                 case=dict(barrier=barrier, bullet_mass_true=Mb, target_mass_true=Mt, v0=v0,
                           law_restitution=e, kinematic_restitution=e_kin, restitution_stated=state_e,
                           chi_max_m=sim["chi_max"], permanent_set_m=sim["chi_p"], t_sep_s=sim["t_sep"],
                           peak_force_n=float(sim["F"].max()), curve=cinfo, lab_curve=linfo,
                           qs_rebound_rows=with_rebound, fs_hz=fs, pre_s=tpre, post_s=post_len,
                           channels=chans, deformation_outside_contact=conv if with_def else None,
                           force_channel=str(force_kind), cfc=60,
                           sensors={k: {kk: vv for kk, vv in v.items()} for k, v in specs.items()},
                           extra_column=extra, effect_snr=snr, baseline_misfit_snr=mis,
                           attempt=attempt))
    if family is not None:
        family.finish(truth, sim, p, rec_t, fs)
    return files, truth


def write_case(out, cid, files):
    """Write one case's files to out/cid/."""
    d = os.path.join(out, cid)
    os.makedirs(d, exist_ok=True)
    for fn, txt in files.items():
        with open(os.path.join(d, fn), "w") as fh:
            fh.write(txt)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--deformation", choices=["with", "without", "mixed"], default="mixed")
    ap.add_argument("--per", type=int, default=3, help="cases per effect and strength")
    ap.add_argument("--none", type=int, default=12)
    a = ap.parse_args()
    rng = np.random.default_rng([a.seed, 4242])
    plan = []
    for eff in EFFECTS:
        for st in ("strong", "subtle"):
            for j in range(a.per):
                if eff in VEHICLE_EFFECTS:
                    veh = ["bullet", "target"][j % 2] if j < 2 else str(rng.choice(["bullet", "target"]))
                else:
                    veh = None
                plan.append((eff, st, veh))
    plan += [("none", "none", None)] * a.none
    order = rng.permutation(len(plan))
    os.makedirs(a.out, exist_ok=True)
    truth = {}
    for n, k in enumerate(order):
        eff, st, veh = plan[k]
        cid = f"c{n + 1:02d}"
        barrier = (veh in (None, "bullet")) and rng.random() < 0.25
        crng = np.random.default_rng([a.seed, int(k), 99])
        files, tr = build_case(crng, cid, eff, st, veh, barrier, a.deformation if a.deformation != "mixed" else "mixed")
        write_case(a.out, cid, files)
        truth[cid] = tr
        print(f"{cid} {eff:16s} {st:7s} {str(veh):7s} barrier={barrier} snr={max(tr['case']['effect_snr'].values()):.1f} "
              f"misfit={max(tr['case']['baseline_misfit_snr'].values()):.2f} try={tr['case']['attempt']}",
              file=sys.stderr, flush=True)
    with open(os.path.join(a.out, "truth.json"), "w") as fh:
        json.dump(truth, fh, indent=1, default=float)


if __name__ == "__main__":
    main()
