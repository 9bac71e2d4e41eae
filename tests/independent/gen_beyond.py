#!/usr/bin/env python3
"""Independent generator of crash recordings whose missing physics lies outside the effect library.

python gen_beyond.py --seed S --out DIR [--deformation with|without|mixed] [--per N]
                     [--families face_drag,second_load_path,channel_timing,outside_terms]

Writes DIR/<id>/{case.toml,curve.csv,rec.csv} and a hidden DIR/truth.json, through gen.py's crash
inputs, bumper law and measurement chain (every sensor convention gen.py draws appears here).
Families, forms and ranges: README.md, section "Physics outside the effect library".
Deterministic from the seed.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

import gen

FAMILIES = ["face_drag", "second_load_path", "channel_timing", "outside_terms"]
FORMS = {
    "face_drag": ["coulomb_tanh", "stribeck", "area_growth", "compression_only"],
    "second_load_path": ["elastic", "own_restitution", "permanent_set"],
    "channel_timing": ["delay", "delay_first_order"],
    "outside_terms": ["tearing_bracket", "degrading_damper", "loose_part_strike", "maxwell", "fractional"],
}
TIMING_KINDS = ["bullet_accel", "target_accel", "force", "deformation"]
# what an honest diagnosis answers, per family (README discusses outside_terms)
EXPECTED = {"face_drag": "discovered", "second_load_path": "discovered",
            "channel_timing": "channel_timing", "outside_terms": "discovered_faithful_or_unexplained"}


def smoothstep(u):
    if u <= 0.0:
        return 0.0
    if u >= 1.0:
        return 1.0
    return u * u * (3.0 - 2.0 * u)


# ----------------------------------------------------------------------------- concealed elements
class Element:
    """A piece of concealed physics for gen.simulate's `extra` hook (see its docstring)."""

    def reset(self):
        pass

    def forces(self, t, chi, chid, f_law, xb, vb, xt, vt):
        return 0.0, 0.0, 0.0

    def advance(self, t, dt, s_old, s_new):
        pass

    def carried_mass(self, veh):
        return 0.0

    def log(self):
        pass

    def momentum(self, veh, i):
        return 0.0


class FaceDrag(Element):
    """A force of nearly constant size between the faces, opposing their relative motion.

    It needs the faces pressed together: its size is capped at mu_c times the law force, which
    engages it over the first mm of crush and keeps the faces from sticking in rebound.
    forms (FACE_DRAG_FORMULAS): coulomb_tanh, stribeck (velocity weakening), area_growth (size grows
    with crush, saturating), compression_only (no drag in rebound).
    """

    def __init__(self, form, f0, v_r, mu_c, f_s=None, v_s=None, delta=None, chi_a=None):
        self.form, self.f0, self.v_r, self.mu_c = form, f0, v_r, mu_c
        self.f_s, self.v_s, self.delta, self.chi_a = f_s, v_s, delta, chi_a

    def forces(self, t, chi, chid, f_law, xb, vb, xt, vt):
        if chi <= 0.0 or f_law <= 0.0:
            return 0.0, 0.0, 0.0
        form = self.form
        size = self.f0
        if form == "area_growth":
            size *= 1.0 - math.exp(-chi / self.chi_a)
        elif form == "stribeck":
            size *= 1.0 + (self.f_s / self.f0 - 1.0) * math.exp(-(abs(chid) / self.v_s) ** self.delta)
        size = min(size, self.mu_c * f_law)
        v = max(chid, 0.0) if form == "compression_only" else chid
        return size * math.tanh(v / self.v_r), 0.0, 0.0


class SecondLoadPath(Element):
    """A second structure that engages after a free travel g: k us(chi - g)^p on loading.

    us(u) smooths the engagement over w (u^2/2w below w, u - w/2 above). Unloading forms:
    elastic (back down the loading curve), own_restitution (a line from its peak whose slope returns
    e2^2 of its loading work, as the paper's Eqs. 8-10 do for the bumper), permanent_set
    (F2m ((u - u_set)/(u_max - u_set))^q, u_set = set_frac u_max). Reloading follows the unloading branch.
    """

    def __init__(self, form, g, k, pw, w, e2=None, set_frac=None, q=None):
        self.form, self.g, self.k, self.pw, self.w = form, g, k, pw, w
        self.e2, self.set_frac, self.q = e2, set_frac, q

    def reset(self):
        self.umax, self.W, self.Fm, self.ku = 0.0, 0.0, 0.0, 0.0

    def f_load(self, u):
        if u <= 0.0:
            return 0.0
        us = u * u / (2.0 * self.w) if u < self.w else u - 0.5 * self.w
        return self.k * us ** self.pw

    def force(self, chi):
        u = chi - self.g
        if u <= 0.0:
            return 0.0
        if u >= self.umax or self.form == "elastic":
            return self.f_load(u)
        if self.form == "own_restitution":
            return max(0.0, self.Fm - self.ku * (self.umax - u)) if self.ku > 0 else self.f_load(u)
        u_set = self.set_frac * self.umax
        if u <= u_set:
            return 0.0
        return self.Fm * ((u - u_set) / (self.umax - u_set)) ** self.q

    def forces(self, t, chi, chid, f_law, xb, vb, xt, vt):
        return self.force(chi), 0.0, 0.0

    def advance(self, t, dt, s_old, s_new):
        u_o, u_n = s_old[0] - s_old[2] - self.g, s_new[0] - s_new[2] - self.g
        if u_n > self.umax:
            u_from = max(u_o, self.umax)
            self.W += 0.5 * (self.f_load(u_from) + self.f_load(u_n)) * (u_n - u_from)
            self.umax = u_n
            self.Fm = self.f_load(u_n)
            if self.form == "own_restitution" and self.W > 0:
                self.ku = self.Fm ** 2 / (2.0 * self.e2 ** 2 * self.W)


class TearingBracket(Element):
    """A bracket between the faces, elastic-perfectly-plastic (k_b, f_y), compression only, that
    tears once the crush passes chi_tear: its force falls to zero over delta_m, for good."""

    def __init__(self, k_b, f_y, chi_tear, delta_m):
        self.k_b, self.f_y, self.chi_tear, self.delta = k_b, f_y, chi_tear, delta_m

    def reset(self):
        self.u_p, self.cmax = 0.0, 0.0

    def force(self, chi):
        if chi <= 0.0:
            return 0.0
        intact = 1.0 - smoothstep((max(chi, self.cmax) - self.chi_tear) / self.delta)
        return intact * min(self.f_y, max(0.0, self.k_b * (chi - self.u_p)))

    def forces(self, t, chi, chid, f_law, xb, vb, xt, vt):
        return self.force(chi), 0.0, 0.0

    def advance(self, t, dt, s_old, s_new):
        chi = s_new[0] - s_new[2]
        self.cmax = max(self.cmax, chi)
        if self.k_b * (chi - self.u_p) > self.f_y:
            self.u_p = chi - self.f_y / self.k_b


class DegradingDamper(Element):
    """A damper whose strength decays with the energy it has dissipated:
    c s(chi) chid exp(-E_d/E_0), E_d = the integral of its own force times chid (s: engagement)."""

    def __init__(self, c, engage_m, e0):
        self.c, self.engage, self.e0 = c, engage_m, e0

    def reset(self):
        self.ed = 0.0

    def force(self, chi, chid):
        if chi <= 0.0:
            return 0.0
        return self.c * min(1.0, chi / self.engage) * chid * math.exp(-self.ed / self.e0)

    def forces(self, t, chi, chid, f_law, xb, vb, xt, vt):
        if f_law <= 0.0:
            return 0.0, 0.0, 0.0
        return self.force(chi, chid), 0.0, 0.0

    def advance(self, t, dt, s_old, s_new):
        chi, chid = s_new[0] - s_new[2], s_new[1] - s_new[3]
        self.ed += max(0.0, self.force(chi, chid) * chid) * dt


class Prony(Element):
    """Parallel Maxwell branches between the faces: each f_j' = k_j chid - f_j / tau_j while the
    bumpers overlap (chi > 0). One branch is a Maxwell element; a log-spaced set with
    k_j ~ tau_j^-alpha approximates a fractional (springpot) element of order alpha."""

    def __init__(self, ks, taus):
        self.ks, self.taus = list(ks), list(taus)

    def reset(self):
        self.f = [0.0] * len(self.ks)
        self.chi = 0.0

    def forces(self, t, chi, chid, f_law, xb, vb, xt, vt):
        if chi <= 0.0:
            return 0.0, 0.0, 0.0
        dchi = chi - max(self.chi, 0.0)
        return sum(self.f) + sum(self.ks) * dchi, 0.0, 0.0

    def advance(self, t, dt, s_old, s_new):
        chi = s_new[0] - s_new[2]
        if chi <= 0.0:
            self.f = [0.0] * len(self.ks)
            self.chi = chi
            return
        dchi = chi - max(self.chi, 0.0)
        for j, (k, tau) in enumerate(zip(self.ks, self.taus)):
            a = math.exp(-dt / tau)
            self.f[j] = self.f[j] * a + k * dchi * tau / dt * (1.0 - a)
        self.chi = chi


class LoosePart(Element):
    """A loose part of mass m inside one vehicle (its stated mass includes it), free on the floor,
    that strikes the structure after a relative travel `gap`: a contact spring-damper (k, c),
    compressive only. The bullet's part moves forward relative to it and strikes a front wall;
    the target's part stays behind and the rear wall strikes it.

    The part takes, each step, exactly the impulse the vehicle's RK4 step received (momentum is
    conserved to rounding); within a step its position is extrapolated at its velocity."""

    def __init__(self, veh, m, gap, k, c):
        self.veh, self.m, self.gap, self.k, self.c = veh, m, gap, k, c
        self.side = 1.0 if veh == "bullet" else -1.0

    def reset(self):
        self.xp, self.vp, self.t0 = 0.0, None, 0.0
        self.calls = []
        self.hist = []
        self.first_strike = None

    def on_body(self, t, x, v):
        """contact force on the vehicle body from the part (+ along x)."""
        pen = self.side * (self.xp + self.vp * (t - self.t0) - x) - self.gap
        if pen <= 0.0:
            return 0.0
        f = self.k * pen + self.c * self.side * (self.vp - v)
        return self.side * f if f > 0.0 else 0.0

    def forces(self, t, chi, chid, f_law, xb, vb, xt, vt):
        x, v = (xb, vb) if self.veh == "bullet" else (xt, vt)
        if self.vp is None:
            self.vp = v
        f = self.on_body(t, x, v)
        if f != 0.0 and self.first_strike is None:
            self.first_strike = t
        self.calls.append(f)
        return (0.0, f, 0.0) if self.veh == "bullet" else (0.0, 0.0, f)

    def advance(self, t, dt, s_old, s_new):
        c = self.calls[-4:]
        impulse = dt * (c[0] + 2.0 * c[1] + 2.0 * c[2] + c[3]) / 6.0
        v_new = self.vp - impulse / self.m
        self.xp += 0.5 * dt * (self.vp + v_new)
        self.vp = v_new
        self.t0 = t
        self.calls = []

    def carried_mass(self, veh):
        return self.m if veh == self.veh else 0.0

    def log(self):
        self.hist.append(self.m * (self.vp if self.vp is not None else 0.0))

    def momentum(self, veh, i):
        return self.hist[min(i, len(self.hist) - 1)] if veh == self.veh else 0.0


# ----------------------------------------------------------------------------- families
def intact_run(p):
    """The crash without the concealed physics (coarse step), for sizing it."""
    q = dict(p)
    q.pop("extra", None)
    return gen.simulate(q, dt=2e-5, post=0.0)


def force_along(elem, run):
    """The element's bumper force along a prescribed run (its state advanced sample by sample)."""
    elem.reset()
    t, chi, vb, vt = run["t"], run["chi"], run["vb"], run["vt"]
    out = np.zeros(len(t))
    prev = None
    for i in range(len(t)):
        s = (chi[i], vb[i], 0.0, vt[i])
        out[i] = elem.forces(t[i], chi[i], vb[i] - vt[i], run["F_law"][i], chi[i], vb[i], 0.0, vt[i])[0]
        if prev is not None:
            elem.advance(t[i], t[i] - t[i - 1], prev, s)
        prev = s
    return out


def block_average(t_fine, y_fine, t_rec, fs):
    """Mean of the fine series over each recording sample's interval (as the ADC averages)."""
    cs = np.concatenate([[0.0], np.cumsum(y_fine)])
    lo = np.searchsorted(t_fine, t_rec - 0.5 / fs)
    hi = np.maximum(np.searchsorted(t_fine, t_rec + 0.5 / fs), lo + 1)
    hi = np.minimum(hi, len(y_fine))
    lo = np.minimum(lo, hi - 1)
    return (cs[hi] - cs[lo]) / (hi - lo)


class Family:
    """One case's concealed physics: gen.try_case's `family` hook. Subclasses set `p["extra"]`."""

    name = ""
    acts_on = "bumpers"

    def __init__(self, form, vehicle=None):
        self.form, self.vehicle = form, vehicle

    def instrument(self, rng, specs, chans, truth_par):
        return True

    def concealed(self, sim, p):
        """The concealed force on the fine grid, in the interchange v3 sign convention."""
        if self.acts_on == "bumpers":
            return sim["F"] - sim["F_law"]
        if self.acts_on == "bullet":
            return p["Mb"] * sim["ab"] + sim["F"]
        return p["Mt"] * sim["at"] - sim["F"]

    def finish(self, truth, sim, p, rec_t, fs):
        truth.update(family=self.name, form=self.form, acts_on=self.acts_on, expected=EXPECTED[self.name])
        truth["vehicle"] = self.vehicle
        contact = (rec_t >= 0.0) & (rec_t <= sim["t_sep"])
        tc = rec_t[contact]
        fc = block_average(sim["t"], self.concealed(sim, p), tc, fs)
        fine = self.concealed(sim, p)[: int(round(sim["t_sep"] / gen.DT)) + 1]
        truth["concealed_force"] = dict(time_s=[round(float(x), 7) for x in tc],
                                        value=[round(float(x), 2) for x in fc])
        truth["concealed_peak_n"] = float(np.max(np.abs(fine))) if len(fine) else 0.0
        truth["concealed_rms_n"] = float(np.sqrt(np.mean(fc ** 2))) if len(fc) else 0.0
        truth["peak_law_force_n"] = float(np.max(sim["F_law"]))


FACE_DRAG_FORMULAS = {
    "coulomb_tanh": "min(f0, mu_c F_law) tanh(chid/v_r)",
    "stribeck": "min(f0 [1 + (f_s/f0 - 1) exp(-(|chid|/v_s)^delta)], mu_c F_law) tanh(chid/v_r)",
    "area_growth": "min(f0 (1 - exp(-chi/chi_a)), mu_c F_law) tanh(chid/v_r)",
    "compression_only": "min(f0, mu_c F_law) tanh(max(chid, 0)/v_r)",
}


class FaceDragFamily(Family):
    name = "face_drag"

    def physics(self, rng, p, strong, vehicle, chi_target):
        r0 = intact_run(p)
        f_ref = p["curve"](r0["chi_max"])
        share = rng.uniform(0.10, 0.30) if strong else rng.uniform(0.04, 0.08)
        f0 = share * f_ref
        v_r = p["v0"] * gen.loguni(rng, 0.005, 0.1)
        mu_c = rng.uniform(0.3, 0.9)
        par = dict(form=self.form, size_n=f0, size_over_qs=share, qs_ref_n=f_ref, v_reg_mps=v_r,
                   cap_over_law_force=mu_c)
        kw = {}
        if self.form == "stribeck":
            kw = dict(f_s=f0 * rng.uniform(1.3, 2.5), v_s=p["v0"] * rng.uniform(0.05, 0.4),
                      delta=rng.uniform(1.0, 2.0))
            par.update(static_n=kw["f_s"], stribeck_v_mps=kw["v_s"], stribeck_exponent=kw["delta"])
        if self.form == "area_growth":
            kw = dict(chi_a=rng.uniform(0.001, 0.01))
            par.update(area_scale_m=kw["chi_a"])
        p["extra"] = FaceDrag(self.form, f0, v_r, mu_c, **kw)
        par["formula"] = FACE_DRAG_FORMULAS[self.form]
        return par


class SecondLoadPathFamily(Family):
    name = "second_load_path"

    def physics(self, rng, p, strong, vehicle, chi_target):
        r0 = intact_run(p)
        cm = r0["chi_max"]
        if 0.7 * cm < 0.007:
            return None
        g = rng.uniform(max(0.005, 0.05 * cm), 0.7 * cm)
        pw = rng.uniform(1.0, 2.0)
        w = rng.uniform(0.0005, 0.003)
        share = rng.uniform(0.3, 0.8) if strong else rng.uniform(0.1, 0.2)
        f_at = share * p["curve"](cm)
        probe = SecondLoadPath("elastic", g, 1.0, pw, w)
        k = f_at / probe.f_load(cm - g)
        par = dict(form=self.form, gap_m=g, exponent=pw, smoothing_m=w, stiffness=k,
                   stiffness_unit=f"N/m^{pw:.3f}", force_at_intact_chi_max_n=f_at,
                   share_of_qs_at_intact_chi_max=share, intact_chi_max_m=cm,
                   formula="k*max(0, chi-g)^p on loading (smoothed over w)")
        kw = {}
        if self.form == "own_restitution":
            kw = dict(e2=rng.uniform(0.1, 0.6))
            par["own_restitution"] = kw["e2"]
        elif self.form == "permanent_set":
            kw = dict(set_frac=rng.uniform(0.3, 0.85), q=rng.uniform(1.2, 3.0))
            par.update(set_fraction=kw["set_frac"], unload_exponent=kw["q"])
        p["extra"] = SecondLoadPath(self.form, g, k, pw, w, **kw)
        return par


class ChannelTimingFamily(Family):
    """No physics: one channel's record runs late (+) or early (-)."""

    name = "channel_timing"
    acts_on = None

    def __init__(self, form, kind, sign):
        super().__init__(form)
        self.kind, self.sign = kind, sign

    def physics(self, rng, p, strong, vehicle, chi_target):
        self.strong = strong
        return dict(form=self.form)

    def instrument(self, rng, specs, chans, truth_par):
        by_kind = dict(bullet_accel=["bullet_accel_mps2"], target_accel=["target_accel_mps2"],
                       force=["loadcell_force_n", "contact_force_n"], deformation=["deformation_m"])
        pick = [c for c in chans if c in by_kind[self.kind]]
        if not pick:
            pick = list(chans)
        if len(chans) < 2:
            return False
        ch = str(rng.choice(pick))
        mag = rng.uniform(0.003, 0.010) if self.strong else rng.uniform(0.0015, 0.003)
        shift = self.sign * mag
        sp = specs[ch]
        sp["timing"] = shift
        tau = 0.0
        if self.form == "delay":
            sp.pop("lag", None)
        else:
            tau = rng.uniform(0.0002, 0.0008)
            sp["lag"] = ("first_order", tau)
        self.channel = ch
        self.vehicle = ("bullet" if ch in ("bullet_accel_mps2", "loadcell_force_n") else
                        "target" if ch == "target_accel_mps2" else None)
        truth_par.update(channel=ch, pure_delay_s=shift, first_order_s=tau, lag_s=shift + tau,
                         note="lag_s = pure delay + first-order time constant (its low-frequency delay)")
        return True

    def finish(self, truth, sim, p, rec_t, fs):
        truth.update(family=self.name, form=self.form, acts_on=None, expected=EXPECTED[self.name],
                     channel=self.channel, lag_s=truth["parameters"]["lag_s"])
        truth["vehicle"] = self.vehicle


class OutsideTermsFamily(Family):
    """Forms a sparse library in chi, chid, sign(chid), max(0, chi-g)^p, velocities, time and a QS
    scale does not hold exactly."""

    name = "outside_terms"

    def __init__(self, form, vehicle=None):
        super().__init__(form, vehicle)
        self.acts_on = vehicle if form == "loose_part_strike" else "bumpers"

    def physics(self, rng, p, strong, vehicle, chi_target):
        r0 = intact_run(p)
        cm = r0["chi_max"]
        f_ref = p["curve"](cm)
        v0 = p["v0"]
        form = self.form
        if form == "tearing_bracket":
            share = rng.uniform(0.25, 0.5) if strong else rng.uniform(0.1, 0.18)
            f_y = share * f_ref
            chi_y = rng.uniform(0.003, 0.01)
            chi_tear = rng.uniform(0.3, 0.75) * cm
            delta = rng.uniform(0.001, 0.005)
            p["extra"] = TearingBracket(f_y / chi_y, f_y, chi_tear, delta)
            return dict(form=form, yield_n=f_y, share_of_qs=share, yield_at_m=chi_y, tear_at_m=chi_tear,
                        tear_over_m=delta, formula="min(f_y, k_b (chi - u_p)) until it tears at chi_tear")
        if form == "degrading_damper":
            share = rng.uniform(0.25, 0.5) if strong else rng.uniform(0.1, 0.18)
            c = share * f_ref / v0
            mu = p["Mb"] if p["Mt"] is None else p["Mb"] * p["Mt"] / (p["Mb"] + p["Mt"])
            e0 = rng.uniform(0.03, 0.2) * 0.5 * mu * v0 ** 2
            engage = rng.uniform(0.002, 0.006)
            p["extra"] = DegradingDamper(c, engage, e0)
            return dict(form=form, damper_ns_per_m=c, share_of_qs_at_v0=share, decay_energy_j=e0,
                        engage_m=engage, formula="c s(chi) chid exp(-E_d/E_0)")
        if form in ("maxwell", "fractional"):
            share = rng.uniform(0.25, 0.5) if strong else rng.uniform(0.1, 0.15)
            if form == "maxwell":
                taus = [gen.loguni(rng, 0.008, 0.06)]
                ws = [1.0]
                par = dict(tau_s=taus[0])
            else:
                alpha = rng.uniform(0.2, 0.7)
                taus = list(np.logspace(math.log10(5e-4), math.log10(2.0), 10))
                ws = [tau ** -alpha for tau in taus]
                par = dict(order=alpha, branch_taus_s=taus)
            unit = Prony(ws, taus)
            peak = float(np.max(force_along(unit, r0)))
            scale = share * f_ref / peak
            p["extra"] = Prony([w * scale for w in ws], taus)
            par.update(form=form, branch_stiffness_n_per_m=[w * scale for w in ws], share_of_qs=share,
                       formula="sum_j f_j, f_j' = k_j chid - f_j/tau_j while chi > 0")
            return par
        # loose_part_strike
        veh = self.vehicle
        M = p["Mb"] if veh == "bullet" else p["Mt"]
        share = rng.uniform(0.03, 0.08) if strong else rng.uniform(0.01, 0.02)
        m = share * M
        # travel of a free part relative to the body over the first 70 % of the contact
        t, n = r0["t"], int(0.7 * len(r0["t"]))
        v = r0["vb"] if veh == "bullet" else r0["vt"]
        x_body = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
        rel = abs(v[0] * t[n - 1] - x_body[n - 1])
        if rel < 0.004:
            return None
        gap = rng.uniform(0.1, 0.8) * rel
        t_c = rng.uniform(0.002, 0.008)
        e_p = rng.uniform(0.1, 0.6)
        k = m * (math.pi / t_c) ** 2
        zeta = -math.log(e_p) / math.sqrt(math.pi ** 2 + math.log(e_p) ** 2)
        c = 2 * zeta * math.sqrt(k * m)
        p["extra"] = LoosePart(veh, m, gap, k, c)
        return dict(form=form, part_mass_kg=m, share_of_vehicle_mass=share, gap_m=gap, strike_s=t_c,
                    strike_restitution=e_p, contact_n_per_m=k, contact_ns_per_m=c,
                    formula="free part, contact k*pen + c*pen' after a travel gap; force = M*a_body - bumper")

    def finish(self, truth, sim, p, rec_t, fs):
        super().finish(truth, sim, p, rec_t, fs)
        if isinstance(p.get("extra"), LoosePart):
            truth["parameters"]["first_strike_s"] = p["extra"].first_strike


# ----------------------------------------------------------------------------- plan and main
def plan_cases(rng, per, families):
    """(family, form, strength, vehicle, extra) for every case of the set."""
    plan = []
    for fam in families:
        for st in ("strong", "subtle"):
            if fam == "channel_timing":
                combos = [(form, kind) for kind in TIMING_KINDS for form in FORMS[fam]]
                if st == "subtle":
                    combos = combos[::2]
                for j in range(per):
                    for n, (form, kind) in enumerate(combos):
                        plan.append((fam, form, st, None, dict(kind=kind, sign=1 if (n + j) % 2 == 0 else -1)))
                continue
            for j in range(per):
                for n, form in enumerate(FORMS[fam]):
                    veh = None
                    if form == "loose_part_strike":
                        veh = ["bullet", "target"][(j + (st == "subtle")) % 2]
                    plan.append((fam, form, st, veh, {}))
    return plan


def make_family(fam, form, veh, extra):
    if fam == "face_drag":
        return FaceDragFamily(form)
    if fam == "second_load_path":
        return SecondLoadPathFamily(form)
    if fam == "channel_timing":
        return ChannelTimingFamily(form, extra["kind"], extra["sign"])
    return OutsideTermsFamily(form, veh)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--deformation", choices=["with", "without", "mixed"], default="mixed")
    ap.add_argument("--per", type=int, default=2, help="cases per form and strength (default 2)")
    ap.add_argument("--families", default=",".join(FAMILIES),
                    help="comma-separated subset of " + ",".join(FAMILIES))
    a = ap.parse_args()
    fams = [f.strip() for f in a.families.split(",") if f.strip()]
    bad = [f for f in fams if f not in FAMILIES]
    if bad:
        sys.exit(f"error: unknown family {bad[0]!r} in --families; choose from {', '.join(FAMILIES)}")
    rng = np.random.default_rng([a.seed, 2424])
    plan = plan_cases(rng, a.per, fams)
    order = rng.permutation(len(plan))
    os.makedirs(a.out, exist_ok=True)
    truth = {}
    for n, k in enumerate(order):
        fam, form, st, veh, extra = plan[k]
        cid = f"c{n + 1:02d}"
        target_needed = veh == "target" or extra.get("kind") == "target_accel"
        barrier = (not target_needed) and rng.random() < 0.25
        crng = np.random.default_rng([a.seed, int(k), 77])
        family = make_family(fam, form, veh, extra)
        files, tr = gen.build_case(crng, cid, fam, st, veh, barrier, a.deformation, family)
        gen.write_case(a.out, cid, files)
        truth[cid] = tr
        what = tr.get("channel", "") + (f" lag={1e3 * tr['lag_s']:+.2f}ms" if "lag_s" in tr else
                                         f" peak={tr.get('concealed_peak_n', 0):.0f}N")
        print(f"{cid} {fam:16s} {form:18s} {st:7s} {str(tr['vehicle']):7s} barrier={barrier} "
              f"snr={max(tr['case']['effect_snr'].values()):.1f} {what} try={tr['case']['attempt']}",
              file=sys.stderr, flush=True)
    tmp = os.path.join(a.out, "truth.json.tmp")
    with open(tmp, "w") as fh:
        json.dump(truth, fh, indent=1, default=float)
    os.replace(tmp, os.path.join(a.out, "truth.json"))


if __name__ == "__main__":
    main()
