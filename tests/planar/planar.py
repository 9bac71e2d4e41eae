"""Planar two-vehicle crash physics: each vehicle a rigid body with x, y and yaw.

World frame: x forward along the bullet's heading at first contact, y to the bullet's right,
z down (SAE J211), so a positive yaw angle or rate turns a vehicle's nose to the right.
A vehicle's body frame has x forward, y right. Units are SI.

The contact is one point pair: a material point on each vehicle's face, coincident at first
contact. Their separation d = P_B - P_T gives the crush delta = d.n along the contact normal n
and the face slip s = d.t along the face (t = n turned 90 degrees to the right).
  * Normal force: the loading curve F(delta) while delta exceeds its previous maximum, the
    restitution line of SAE 2012-01-0598 Eqs. 8-10 below it (returned energy = e^2 x absorbed),
    scaled by the share of the faces' overlap that is still engaged (the vehicles slide past
    each other when it reaches zero).
  * Face force: Coulomb friction mu.F_n with a stick spring and damper (a spring-slider), so the
    contact can stick (common velocity at the contact point) or slide.
  * Both forces act, equal and opposite, at the midpoint of the two material points, so linear
    and angular momentum are conserved exactly by the physics.
There are no tyre forces (free-rolling vehicles; a crash pulse is 20-60 g, tyre forces < 1 g).
Integration: classical RK4 at a fixed step (default 10 us, 100 kHz); the law's hysteresis and the
friction anchor are updated between steps. The work of each contact force is integrated with the
state, so the energy ledger is an independent check of the integrator.
"""
import bisect
import math
from dataclasses import dataclass

import numpy as np

G = 9.80665


@dataclass
class Vehicle:
    """A vehicle as a rigid body in the plane."""
    label: str
    mass: float          # kg
    izz: float           # yaw inertia about the CG, kg m^2
    length: float        # m
    width: float         # m
    cg_to_front: float   # m, CG to the front face

    @property
    def cg_to_rear(self):
        return self.length - self.cg_to_front


class CrushLaw:
    """Loading curve as a table (linear between points, last slope beyond), restitution-line
    unloading with law restitution e, reloading along that line."""

    def __init__(self, d, f, restitution):
        self.d = [float(x) for x in d]
        self.f = [float(x) for x in f]
        if self.d[0] != 0.0 or self.f[0] != 0.0:
            raise ValueError("curve must start at (0, 0)")
        self.e = float(restitution)
        self.cum = [0.0]
        for i in range(1, len(self.d)):
            self.cum.append(self.cum[-1] + 0.5 * (self.f[i] + self.f[i - 1]) * (self.d[i] - self.d[i - 1]))
        self.last_slope = (self.f[-1] - self.f[-2]) / (self.d[-1] - self.d[-2])

    def load(self, x):
        if x <= 0.0:
            return 0.0
        d = self.d
        if x >= d[-1]:
            return self.f[-1] + self.last_slope * (x - d[-1])
        i = bisect.bisect_right(d, x) - 1
        return self.f[i] + (self.f[i + 1] - self.f[i]) * (x - d[i]) / (d[i + 1] - d[i])

    def energy(self, x):
        """Loading work from 0 to x, J."""
        if x <= 0.0:
            return 0.0
        d = self.d
        if x >= d[-1]:
            fx = self.load(x)
            return self.cum[-1] + 0.5 * (self.f[-1] + fx) * (x - d[-1])
        i = bisect.bisect_right(d, x) - 1
        fx = self.load(x)
        return self.cum[i] + 0.5 * (self.f[i] + fx) * (x - d[i])

    def unload_slope(self, dmax):
        fm = self.load(dmax)
        w = self.energy(dmax)
        if fm <= 0.0 or w <= 0.0:
            return 1e12
        return fm * fm / (2.0 * self.e * self.e * w)


@dataclass
class Contact:
    """Where and how the two vehicles meet."""
    p_bullet: tuple       # material point on the bullet, bullet body frame (m)
    p_target: tuple       # material point on the target, target body frame (m)
    normal_angle: float   # world angle of the contact normal at first contact (rad)
    law: CrushLaw
    mu: float             # face friction coefficient
    k_t: float            # stick-spring stiffness along the face, N/m
    c_t: float            # stick damper, N s/m
    overlap_m: float      # engaged overlap of the faces at first contact (m)
    u_bullet: float       # bullet face centre on the target face's lateral axis (m)
    half_bullet: float    # half the bullet face's extent projected on that axis (m)
    half_target: float    # half the target face's width (m)
    sigma: float          # +1/-1: the face slip s in the target face's lateral axis


def _rot(a, x, y):
    c, s = math.cos(a), math.sin(a)
    return c * x - s * y, s * x + c * y


class Crash:
    """One planar crash: two vehicles, an initial state at first contact and a contact."""

    def __init__(self, bullet, target, state0, contact):
        self.vb, self.vt = bullet, target
        self.y0 = list(map(float, state0))  # xB yB psiB vxB vyB wB xT yT psiT vxT vyT wT
        self.c = contact
        self.psi0 = (self.y0[2], self.y0[8])

    # ------------------------------------------------------------------ forces
    def forces(self, y, st):
        """Contact forces for state y with the frozen law/friction state st.

        Returns (FBx, FBy, MB, MT, p_n, p_t, aux) where FB is the force on the bullet (the
        target gets -FB), M the yaw moments, p_n and p_t the power taken out of the bodies by
        the normal and the face force, aux the contact quantities."""
        c = self.c
        xB, yB, pB, vxB, vyB, wB, xT, yT, pT, vxT, vyT, wT = y[:12]
        rBx, rBy = _rot(pB, *c.p_bullet)
        rTx, rTy = _rot(pT, *c.p_target)
        PBx, PBy = xB + rBx, yB + rBy
        PTx, PTy = xT + rTx, yT + rTy
        ang = c.normal_angle + 0.5 * ((pB - self.psi0[0]) + (pT - self.psi0[1]))
        nx, ny = math.cos(ang), math.sin(ang)
        tx, ty = -ny, nx
        dx, dy = PBx - PTx, PBy - PTy
        delta = dx * nx + dy * ny
        s = dx * tx + dy * ty
        if not st["engaged"]:
            return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, (delta, s, 0.0, 0.0, float("nan"), nx, ny)
        # overlap still engaged
        u = c.u_bullet + c.sigma * s
        w = min(u + c.half_bullet, c.half_target) - max(u - c.half_bullet, -c.half_target)
        g = min(1.0, max(0.0, w / c.overlap_m))
        law = c.law
        if delta >= st["dmax"]:
            fl = law.load(delta)
        else:
            fl = max(0.0, st["fmax"] - st["kun"] * (st["dmax"] - delta))
        fn = g * fl
        # application point: midpoint of the material points
        Cx, Cy = 0.5 * (PBx + PTx), 0.5 * (PBy + PTy)
        aBx, aBy = Cx - xB, Cy - yB
        aTx, aTy = Cx - xT, Cy - yT
        vCBx, vCBy = vxB - wB * aBy, vyB + wB * aBx
        vCTx, vCTy = vxT - wT * aTy, vyT + wT * aTx
        rvx, rvy = vCBx - vCTx, vCBy - vCTy
        sdot = rvx * tx + rvy * ty
        trial = -c.k_t * (s - st["s_anchor"]) - c.c_t * sdot
        cap = c.mu * fn
        ft = min(cap, max(-cap, trial))
        FBx = -fn * nx + ft * tx
        FBy = -fn * ny + ft * ty
        MB = aBx * FBy - aBy * FBx
        MT = -(aTx * FBy - aTy * FBx)
        p_n = fn * (rvx * nx + rvy * ny)
        p_t = -ft * sdot
        return FBx, FBy, MB, MT, p_n, p_t, (delta, s, fn, ft, g, nx, ny, sdot, trial, fl)

    def deriv(self, y, st):
        FBx, FBy, MB, MT, p_n, p_t, aux = self.forces(y, st)
        mb, mt = self.vb.mass, self.vt.mass
        return [y[3], y[4], y[5], FBx / mb, FBy / mb, MB / self.vb.izz,
                y[9], y[10], y[11], -FBx / mt, -FBy / mt, MT / self.vt.izz,
                p_n, max(p_n, 0.0), p_t], aux

    # ------------------------------------------------------------------ integration
    def run(self, dt=1e-5, t_max=0.6, record=True):
        """Integrate from first contact to the end of contact (and no further: afterwards the
        vehicles move freely). Returns a dict of arrays at every step and the summary."""
        st = dict(dmax=0.0, fmax=0.0, kun=1e12, s_anchor=0.0, engaged=True)
        y = self.y0 + [0.0, 0.0, 0.0]   # + W_normal, W_normal_loading, W_face
        n_max = int(round(t_max / dt))
        law = self.c.law
        rec = {k: [] for k in ("t", "y", "acc", "delta", "s", "fn", "ft", "g", "sdot")}
        t = 0.0
        outcome = None
        peak = dict(delta=0.0, t=0.0, sdot=0.0, fn=0.0)
        fn_peak = 0.0
        for i in range(n_max + 1):
            k1, aux = self.deriv(y, st)
            if record:
                rec["t"].append(t)
                rec["y"].append(y[:12])
                rec["acc"].append((k1[3], k1[4], k1[5], k1[9], k1[10], k1[11]))
                rec["delta"].append(aux[0])
                rec["s"].append(aux[1])
                rec["fn"].append(aux[2])
                rec["ft"].append(aux[3])
                rec["g"].append(aux[4])
                rec["sdot"].append(aux[7] if len(aux) > 7 else 0.0)
            if not st["engaged"]:
                break
            fn_peak = max(fn_peak, aux[2])
            y2 = [a + 0.5 * dt * b for a, b in zip(y, k1)]
            k2, _ = self.deriv(y2, st)
            y3 = [a + 0.5 * dt * b for a, b in zip(y, k2)]
            k3, _ = self.deriv(y3, st)
            y4 = [a + dt * b for a, b in zip(y, k3)]
            k4, _ = self.deriv(y4, st)
            y = [a + dt / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4)
                 for a, b1, b2, b3, b4 in zip(y, k1, k2, k3, k4)]
            t = (i + 1) * dt
            # update the frozen state
            _, _, _, _, _, _, aux = self.forces(y, st)
            delta, s = aux[0], aux[1]
            if delta > st["dmax"]:
                st["dmax"] = delta
                st["fmax"] = law.load(delta)
                st["kun"] = law.unload_slope(delta)
                peak = dict(delta=delta, t=t, sdot=aux[7], fn=aux[2])
            fn, ft, g, sdot, trial = aux[2], aux[3], aux[4], aux[7], aux[8]
            if abs(trial) > self.c.mu * fn:
                st["s_anchor"] = s + (ft + self.c.c_t * sdot) / self.c.k_t
            if fn <= 0.0 and fn_peak > 0.0 and (delta < st["dmax"] or g <= 0.0):
                st["engaged"] = False
                outcome = "slid_past" if (g <= 0.0 and aux[9] > 0.0) else "separated"
        if outcome is None:
            outcome = "record_end"
        out = {k: np.asarray(v) for k, v in rec.items()}
        out["t_sep"] = t
        out["y_end"] = y
        out["outcome"] = outcome
        out["peak"] = peak
        out["law_state"] = dict(st)
        return out

    # ------------------------------------------------------------------ invariants
    def momentum(self, y):
        mb, mt = self.vb.mass, self.vt.mass
        px = mb * y[3] + mt * y[9]
        py = mb * y[4] + mt * y[10]
        lz = (mb * (y[0] * y[4] - y[1] * y[3]) + self.vb.izz * y[5]
              + mt * (y[6] * y[10] - y[7] * y[9]) + self.vt.izz * y[11])
        return px, py, lz

    def kinetic(self, y):
        mb, mt = self.vb.mass, self.vt.mass
        tr = 0.5 * mb * (y[3] ** 2 + y[4] ** 2) + 0.5 * mt * (y[9] ** 2 + y[10] ** 2)
        rot = 0.5 * self.vb.izz * y[5] ** 2 + 0.5 * self.vt.izz * y[11] ** 2
        return tr, rot


def effective_mass(bullet, target, r_b, r_t, n):
    """Effective mass of the pair along n at the contact (lever arms r_b, r_t from the CGs)."""
    cb = r_b[0] * n[1] - r_b[1] * n[0]
    ct = r_t[0] * n[1] - r_t[1] * n[0]
    inv = 1.0 / bullet.mass + 1.0 / target.mass + cb * cb / bullet.izz + ct * ct / target.izz
    return 1.0 / inv
