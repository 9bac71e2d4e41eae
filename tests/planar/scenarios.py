"""Vehicles, crush curves and crash geometry drawn from a random generator.

Every number drawn here is a physical parameter of a test; `build_crash` turns them into a
`planar.Crash` placed at first contact.
"""
import math

import numpy as np

from planar import Contact, Crash, CrushLaw, Vehicle, effective_mass

# class: (mass kg, length m, width m), ranges of production cars and light trucks
VEHICLE_CLASSES = {
    "small car": ((900, 1150), (3.60, 4.00), (1.62, 1.72)),
    "compact car": ((1150, 1450), (4.20, 4.60), (1.72, 1.80)),
    "midsize car": ((1450, 1800), (4.70, 4.95), (1.80, 1.86)),
    "SUV or pickup": ((1900, 3000), (4.80, 5.80), (1.90, 2.05)),
}


def draw_vehicle(rng, cls=None):
    if cls is None:
        cls = rng.choice(list(VEHICLE_CLASSES))
    (m0, m1), (l0, l1), (w0, w1) = VEHICLE_CLASSES[cls]
    u = rng.uniform()                       # size within the class: mass and length go together
    m = m0 + (m1 - m0) * u
    length = l0 + (l1 - l0) * min(1.0, max(0.0, u + rng.uniform(-0.2, 0.2)))
    width = rng.uniform(w0, w1)
    izz = rng.uniform(0.80, 1.00) * m * (length ** 2 + width ** 2) / 12.0
    a_front = rng.uniform(0.38, 0.46) * length
    return Vehicle(str(cls), float(round(m)), izz, length, width, a_front)


# ----------------------------------------------------------------------------- crush curves
def bumper_shape(rng):
    """A low-speed bumper-system loading shape f(u), u = crush / design crush (f(1) ~ 1)."""
    fam = rng.choice(["stiffening", "toe_plateau", "yielding"])
    if fam == "stiffening":
        b = rng.uniform(0.5, 3.0)
        return fam, lambda u: u + b * u ** 3
    if fam == "toe_plateau":
        u1, c = rng.uniform(0.2, 0.5), rng.uniform(0.0, 0.6)
        return fam, lambda u: np.tanh(u / u1) * (1 + c * u) + 8.0 * np.maximum(0.0, u - 1.3) ** 2
    uy, k2 = rng.uniform(0.3, 0.6), rng.uniform(0.1, 0.5)
    return fam, lambda u: (np.where(u < uy, u / uy, 1.0 + k2 * (u - uy) / (1 - uy))
                           + 6.0 * np.maximum(0.0, u - 1.4) ** 2)


def frontal_shape(rng):
    """A combined two-front-structure loading shape f(d), d in metres: bumper beam spike,
    rail crush plateau with fold ripple, stiffening when the engines meet."""
    spike_at, spike_w, spike = rng.uniform(0.04, 0.08), rng.uniform(0.02, 0.035), rng.uniform(0.3, 0.8)
    rise = rng.uniform(0.04, 0.09)
    ripple, lam = rng.uniform(0.0, 0.15), rng.uniform(0.08, 0.15)
    d_eng, k_eng = rng.uniform(0.35, 0.65), rng.uniform(2.0, 8.0)
    slope = rng.uniform(0.0, 0.6)

    def f(d):
        d = np.asarray(d, dtype=float)
        plateau = (1.0 - np.exp(-d / rise)) * (1.0 + slope * d)
        rip = ripple * np.sin(2 * math.pi * d / lam) * (1.0 - np.exp(-d / rise))
        sp = spike * np.exp(-((d - spike_at) / spike_w) ** 2)
        eng = k_eng * np.maximum(0.0, d - d_eng) ** 2
        return np.maximum(0.0, plateau + rip + sp + eng)
    return "frontal_structures", f


def scaled_law(shape, energy_j, d_target, d_end, restitution, n=200):
    """Tabulate shape on [0, d_end] and scale its force so that the loading work to d_target is
    energy_j."""
    d = np.linspace(0.0, d_end, n)
    f = shape(d)
    f[0] = 0.0
    w = np.trapezoid(np.interp(np.linspace(0, d_target, 2000), d, f), np.linspace(0, d_target, 2000))
    f = f * energy_j / w
    return CrushLaw(d, f, restitution)


# ----------------------------------------------------------------------------- geometry
def build_crash(kind, bullet, target, v_close, angle_deg, shift_m, target_share, law_maker, mu,
                tilt_deg=0.0):
    """Place two vehicles at first contact.

    kind: "rear" (bullet front into target rear, target at rest) or "frontal" (front to front,
    both moving; target_share = the target's share of the closing speed).
    angle_deg: the bullet's heading relative to the target's (rear) or to the target's reversed
    heading (frontal); + turns the bullet to the right.
    shift_m: the bullet face centre's offset along the target face's lateral axis.
    law_maker(energy_along_normal_J) -> CrushLaw.
    tilt_deg: the crushed faces' inclination (a corner, a wheel): the normal turns by this much
    so that the normal force pushes the bullet out towards the side it overhangs (small overlap:
    the vehicles are deflected sideways and may slide past each other).
    Returns (Crash, geometry dict)."""
    th = math.radians(angle_deg)
    if kind == "rear":
        phi = th                     # bullet heading in the target frame
        x_face = -target.cg_to_rear
        inward = (1.0, 0.0)
    else:
        phi = math.pi + th
        x_face = target.cg_to_front
        inward = (-1.0, 0.0)
    hb = 0.5 * bullet.width * abs(math.cos(phi))
    ht = 0.5 * target.width
    lo, hi = max(shift_m - hb, -ht), min(shift_m + hb, ht)
    overlap = hi - lo
    if overlap < 0.1:
        raise ValueError("faces overlap by less than 0.1 m")
    u_c = 0.5 * (lo + hi)
    y_b = (u_c - shift_m) / math.cos(phi)
    p_b = (bullet.cg_to_front, y_b)
    p_t = (x_face, u_c)
    psi_t = -phi
    c, s = math.cos(psi_t), math.sin(psi_t)
    c0 = p_b                                    # bullet CG at the origin, heading 0
    xt = c0[0] - (c * p_t[0] - s * p_t[1])
    yt = c0[1] - (s * p_t[0] + c * p_t[1])
    n_in = (c * inward[0] - s * inward[1], s * inward[0] + c * inward[1])
    nx, ny = 1.0 + n_in[0], 0.0 + n_in[1]
    nn = math.hypot(nx, ny)
    nx, ny = nx / nn, ny / nn
    if tilt_deg and shift_m:
        uw = (-s, c)                              # the target face's lateral axis, world
        side = 1.0 if shift_m > 0 else -1.0
        # turn n away from the overhang side: n . u_world . side < 0
        for sgn_rot in (1.0, -1.0):
            a = sgn_rot * math.radians(tilt_deg)
            mx, my = math.cos(a) * nx - math.sin(a) * ny, math.sin(a) * nx + math.cos(a) * ny
            if (mx * uw[0] + my * uw[1]) * side < 0:
                nx, ny = mx, my
                break
    heading_t = (c, s)
    if kind == "rear":
        vb, vt = (v_close, 0.0), (0.0, 0.0)
    else:
        q = target_share / (1.0 - target_share)     # V_target / V_bullet
        rel = math.hypot(1.0 - q * heading_t[0], -q * heading_t[1])
        v1 = v_close / rel
        vb, vt = (v1, 0.0), (q * v1 * heading_t[0], q * v1 * heading_t[1])
    # slip s (along t = n turned right) in the target face's lateral axis
    u_world = (-s, c)
    tx, ty = -ny, nx
    sigma = 1.0 if (tx * u_world[0] + ty * u_world[1]) >= 0 else -1.0
    r_b = (c0[0], c0[1])
    r_t = (c0[0] - xt, c0[1] - yt)
    m_eff = effective_mass(bullet, target, r_b, r_t, (nx, ny))
    v_n = (vb[0] - vt[0]) * nx + (vb[1] - vt[1]) * ny
    law = law_maker(0.5 * m_eff * v_n * v_n)
    f_ref = max(law.f)
    m_red = bullet.mass * target.mass / (bullet.mass + target.mass)
    k_t = max(mu, 0.2) * f_ref / 0.006
    c_t = 2.0 * 0.6 * math.sqrt(k_t * m_red)
    contact = Contact(p_b, p_t, math.atan2(ny, nx), law, mu, k_t, c_t, overlap, shift_m, hb, ht, sigma)
    state0 = [0.0, 0.0, 0.0, vb[0], vb[1], 0.0, xt, yt, psi_t, vt[0], vt[1], 0.0]
    arm_b = r_b[0] * ny - r_b[1] * nx
    arm_t = r_t[0] * ny - r_t[1] * nx
    geo = dict(kind=kind, angle_deg=angle_deg, shift_m=shift_m, overlap_m=overlap,
               contact_point_bullet_m=list(p_b), contact_point_target_m=list(p_t),
               normal_angle_deg=math.degrees(math.atan2(ny, nx)),
               moment_arm_bullet_m=arm_b, moment_arm_target_m=arm_t,
               effective_mass_kg=m_eff, reduced_mass_kg=m_red, closing_normal_mps=v_n,
               bullet_velocity_mps=list(vb), target_velocity_mps=list(vt),
               target_heading_deg=math.degrees(psi_t), k_t=k_t, c_t=c_t, normal_tilt_deg=tilt_deg)
    return Crash(bullet, target, state0, contact), geo
