#!/usr/bin/python3
"""Peer comparison of the ANCF tether (hrov_tether) with MoorDyn v2 (issue 3, "Peer comparison").

Benchmark, not a test: it prints, in one run,
  1. the steady tension at the vehicle end from MoorDyn (24 segments, dt 1 ms, both ends fixed,
     integrated until the force is stationary) and from `tether_static --json`, for several
     geometries, with the default current U = [0, 0.2, 0] m/s NED and without current, and the
     difference in %;
  2. the force during a slow pull from slack to taut (tether_bench --pull) against MoorDyn on the
     same motion: RMS and worst difference, the 50 N crossing times, a figure (--pull-figure);
  3. the wall time per simulated second at the same dt (1 ms) of MoorDyn and of our cable
     (`tether_bench --dt`), same motion, same coupling step (20 ms), same simulated duration,
     both pinned to the same single core, repetitions interleaved (MoorDyn, ours, MoorDyn, ...)
     so both see the same machine load, medians. Both time only the stepping loop (not the
     start-up); MoorDyn's includes one Python-binding call per 20 ms coupling step.

Our discretisations are given as N[:G[:R]] (N elements, TetherParams::element_grading G and
sag_refinement R; omitted = the TetherParams default) and labelled N, N:gG:sR: the default
"6,6:1:1,24:1:1" compares the default model (6 elements 2/32/16/16/32/2 m), the thesis's 6
equal elements (6:g1:s1) and a converged reference (24 equal elements, 24:g1:s1).

Parameter mapping (thesis Table 5.1 / section 7.1.5 -> MoorDyn line type):
  Diam   = d_c = 0.004 m (volume-equivalent diameter: MoorDyn's buoyancy uses pi d^2/4 = A)
  Mass/m = rho_c A = 1273 * 1.2566e-5 kg/m
  EA     = E A = 0.16e9 * 1.2566e-5 N;  EI = E I = 0.16e9 * 6e-9 N m^2
  BA     = beta EA with our Kelvin-Voigt beta = 2e-4 s (TetherParams::axial_damping_s): the same
           internal damping law (force = BA * strain rate)
  Cd, CdAx (with current): fitted to our drag law (5.6)-(5.12) on MoorDyn's own steady cable
           (fitted_coefficients, moordyn_static_fitted): MoorDyn's law is Cd a + CdAx b per unit
           length (a = 1/2 rho d |W_n| W_n, b = 1/2 rho pi d |W_t| W_t, W = U - r_dot), ours
           1/2 rho C_d(Re_n) d |W|^2 (f_n(eta) n + f_t(eta) t) with Re_n = d |W_n| / nu and the
           loading functions (5.8) of the angle eta between the flow and the cable. No constant
           pair reproduces ours at every eta: ours is 0.70-0.93 of Cd(pi/2) sin^2(eta) in the normal
           direction at eta = 30-75 deg (f_n(eta) < sin^2(eta), partly offset by the larger
           C_d at the lower Re_n) and has more tangential drag at oblique flow. So Cd and CdAx are
           the least-squares fit of MoorDyn's force to ours along the cable, integrated over its
           arc length, on the shape MoorDyn itself settles to, iterated to a fixed point (start:
           the perpendicular mapping below; 2-3 rounds; printed per case). It is the same cable:
           same d, mass, EA, EI, BA, Ca and the same drag forces on that shape up to what two
           constants can represent. Without current the drag vanishes at rest, the coefficients
           play no role.
  Cd     = C_d(Re_n) f_n(pi/2), CdAx = C_d(Re_floor) f_t(0) / pi ("perpendicular mapping", printed
           as 'MD perp' and used for the speed runs): exact for flow perpendicular to the cable
           (Re_n = d |U| / nu) and for flow along it (Re_n at its floor of 30,
           TetherParams::reynolds_floor; MoorDyn's axial drag uses the area pi d), but it gives
           MoorDyn 8-40 % more normal drag than ours on the oblique legs of the steady cables
           (eta ~ 30-45 deg): with it the converged ANCF was 3.5-7.5 % below MoorDyn with current,
           with the fit -0.4..+3.7 %.
  Ca = C_a = 1 (normal), CaAx = 0 (ours has no tangential added mass, (5.14)-(5.16))
  rho_w = 1023, g = 9.81, current [0, 0.2, 0] NED.
Frames: MoorDyn is z-up with the free surface at z = 0; NED (x north, y east, z down) maps to
MoorDyn as (x, -y, -z - DEPTH_OFFSET): a rotation by pi about x, and the whole cable moved
DEPTH_OFFSET m deeper so that no node reaches MoorDyn's free surface (the anchor of the examples
is at NED z = 0; ours has no free surface). The current enters through MoorDyn's "Currents 1"
option (steady profile read from current_profile.txt next to the input file), uniform in depth.
The vehicle end of the cable is our attachment point r_c (5.24) as reported by tether_static.

Same physics (issue 15, --same-drag CD,CDAX): MoorDyn with the constants CD, CdAx (no fit) and ours
with cable.drag_law constant_coefficients (MoorDyn's law: tether_static --drag-law
constant_coefficients --cd-normal CD --cd-axial CDAX); the remaining difference is then the two
discretisations (README "Downstream of the ship", item 6). --fit-mapping chooses what the fit
matches (pointwise, magnitude, resultant, end_forces; fitted_coefficients, README item 7).

Known modelling differences: our drag uses the loading functions f_n(eta), f_t(eta) of (5.8)
and a Reynolds-dependent C_d (5.11) along the cable, MoorDyn a constant Cd on |v_n|^2 and CdAx
on |v_t|^2 (hence the fit above); our ends are pinned by default like MoorDyn's points (the
thesis's clamped (5.22): tether_static --ends clamped); ours is 6 (or N) ANCF elements, MoorDyn
24 lumped-mass segments. Since issue 15 (pinned ends, engineering strain) the default model agrees
with MoorDyn to 0.0-0.2 % near taut without current (README "Near taut").

Exit status: 0 ok, 1 a run failed, 2 MoorDyn cannot be installed/imported or bad arguments.
"""

import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

# ---------------------------------------------------------------------------------------------
# Cable and environment (thesis Table 5.1, section 7.1.5; /work/shared/spec/thesis_tables.yaml)
LENGTH_M = 100.0
DIAMETER_M = 0.004
DENSITY_KG_M3 = 1273.0
YOUNGS_PA = 0.16e9
AREA_M2 = 1.2566e-5
AREA_MOMENT_M4 = 6.0e-9
WATER_DENSITY = 1023.0
GRAVITY = 9.81
NU_M2_S = 9.1e-7            # 0.0091 cm^2/s (see TetherParams::kinematic_viscosity_m2_s)
CURRENT_NED = (0.0, 0.2, 0.0)
AXIAL_DAMPING_S = 2.0e-4    # TetherParams::axial_damping_s
REYNOLDS_FLOOR = 30.0       # TetherParams::reynolds_floor
ADDED_MASS_CA = 1.0
DEPTH_OFFSET = 50.0         # m, MoorDyn z = -z_ned - DEPTH_OFFSET
WATER_DEPTH = 2000.0        # MoorDyn seabed far below everything
# MoorDyn counts as settled when |F| at the vehicle end varies by < --tol over this window. 20 s
# (before issue 15's downstream cases) was fooled by the slack cable downstream of the ship, which
# creeps for 1500-2200 s with plateaus: it "settled" at 606 s on 0.7249 N against 0.5853 N.
SETTLE_WINDOW_S = 200.0

DEVEL_LIB = os.environ.get("HROV_TETHER_BIN", "/work/main/devel/lib/hrov_tether")


def ensure_moordyn():
    """Imports moordyn, installing it from PyPI into /usr/bin/python3 if missing."""
    try:
        import moordyn  # noqa: F401
        return moordyn
    except ImportError:
        pass
    cmd = ["/usr/bin/python3", "-m", "pip", "install", "--break-system-packages", "moordyn"]
    print("moordyn not importable; running: " + " ".join(cmd), file=sys.stderr)
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    except (OSError, subprocess.TimeoutExpired) as e:
        print("moordyn_compare: cannot install moordyn from PyPI: %s" % e, file=sys.stderr)
        sys.exit(2)
    if res.returncode != 0:
        tail = "\n".join((res.stdout + res.stderr).strip().splitlines()[-15:])
        print("moordyn_compare: 'pip install moordyn' failed (exit %d):\n%s" % (res.returncode, tail),
              file=sys.stderr)
        sys.exit(2)
    try:
        import importlib
        importlib.invalidate_caches()
        import moordyn
        return moordyn
    except ImportError as e:
        print("moordyn_compare: moordyn installed but not importable with %s: %s" % (sys.executable, e),
              file=sys.stderr)
        sys.exit(2)


# ---------------------------------------------------------------------------------------------
# Our drag law, re-evaluated here (same formulas as src/core/hydrodynamics.cpp) to derive
# MoorDyn's constant coefficients.
def drag_coefficient(re):
    """Eq. (5.11)-(5.12)."""
    if re <= 1.0:
        s = -0.077215665 + math.log(8.0 / re)
        return 8.0 * math.pi / (re * s) * (1.0 - 0.87 / (s * s))
    if re <= 30.0:
        return 1.45 + 8.55 / re ** 0.90
    return 1.1 + 4.0 / math.sqrt(re)


def loading_tangential(eta):
    """Eq. (5.8), f_t."""
    return 0.01 * (2.008 - 0.385 * eta + 1.9159 * eta ** 2 - 4.1615 * eta ** 3 + 3.5064 * eta ** 4
                   - 1.1873 * eta ** 5)


def loading_normal(eta):
    """Eq. (5.8), f_n."""
    return (0.5 + 0.1 * (math.sin(eta) - math.cos(eta)) - 0.4 * math.cos(2 * eta)
            - 0.11 * math.sin(2 * eta))


def moordyn_coefficients(current_speed):
    re_n = max(DIAMETER_M * current_speed / NU_M2_S, REYNOLDS_FLOOR) if current_speed > 0 else REYNOLDS_FLOOR
    cdn = drag_coefficient(re_n) * loading_normal(math.pi / 2)
    cdt = drag_coefficient(REYNOLDS_FLOOR) * loading_tangential(0.0) / math.pi
    return {
        "diam": DIAMETER_M,
        "mass_per_m": DENSITY_KG_M3 * AREA_M2,
        "EA": YOUNGS_PA * AREA_M2,
        "BA": AXIAL_DAMPING_S * YOUNGS_PA * AREA_M2,
        "EI": YOUNGS_PA * AREA_MOMENT_M4,
        "Cd": cdn,
        "Ca": ADDED_MASS_CA,
        "CdAx": cdt,
        "CaAx": 0.0,
        "Re_n": re_n,
    }


FIT_MAPPINGS = ("pointwise", "magnitude", "resultant", "end_forces")


def fitted_coefficients(nodes_ned, current_ned, mapping="pointwise"):
    """MoorDyn's constant Cd, CdAx that reproduce our drag law (5.6)-(5.12) best on a cable at rest
    with the given node positions (NED) in the current U: per segment (length l, tangent t, water
    velocity relative to the cable W = U), ours is
        f_n = 1/2 rho C_d(Re_n) d |W|^2 f_n(eta) along W_n,  f_t = 1/2 rho C_d(Re_n) d |W|^2 f_t(eta) along W_t
    (Re_n = d |W_n| / nu floored at REYNOLDS_FLOOR, eta = angle between W and t), MoorDyn's
        Cd * a, a = 1/2 rho d |W_n| W_n;    CdAx * b, b = 1/2 rho pi d |W_t| W_t.
    Both laws are linear in MoorDyn's two coefficients and a is parallel to f_n, b to f_t, so the
    least-squares fit of the force along the cable, min sum_seg l |Cd a + CdAx b - f|^2, is
        Cd = sum l |f_n| |a| / sum l |a|^2,    CdAx = sum l |f_t| |b| / sum l |b|^2.
    mapping (issue 15, which mapping; README "Downstream of the ship"):
      "pointwise" (default): the fit above, every metre of cable weighted alike;
      "magnitude": the same fit weighted by |f| of our law (where the drag is large counts more);
      "resultant": the two constants whose drag resultant sum l (Cd a + CdAx b) (vectors) is
          closest (least squares, 3 equations) to ours, sum l f;
      "end_forces": the resultant and the moment about the ship end (first node) together, the
          moment divided by the ship-to-vehicle distance |r_v| (6 equations, least squares): on a
          given shape these fix the two end forces (force balance: their sum; moment balance:
          the vehicle force across the chord, r_v x F_v = -(moment of the loads)). (The moment
          alone is one equation for a cable in a vertical plane containing the current.)"""
    if mapping not in FIT_MAPPINGS:
        raise ValueError("unknown fit mapping '%s' (one of %s)" % (mapping, ", ".join(FIT_MAPPINGS)))
    u = current_ned
    saa = sfa = sbb = sfb = 0.0
    res_a, res_b, res_f = [0.0] * 3, [0.0] * 3, [0.0] * 3   # resultants (vectors)
    mom_a, mom_b, mom_f = [0.0] * 3, [0.0] * 3, [0.0] * 3   # moments about the ship end
    ship = nodes_ned[0]
    r_v = norm([nodes_ned[-1][k] - ship[k] for k in range(3)])
    for p, q in zip(nodes_ned[:-1], nodes_ned[1:]):
        seg = [q[k] - p[k] for k in range(3)]
        l = norm(seg)
        if l <= 0.0:
            continue
        t = [c / l for c in seg]
        wt = sum(u[k] * t[k] for k in range(3))
        wn_vec = [u[k] - wt * t[k] for k in range(3)]
        wn, wt = norm(wn_vec), abs(wt)
        w2 = wn * wn + wt * wt
        eta = math.atan2(wn, wt)                                     # (5.9)
        re = max(DIAMETER_M * wn / NU_M2_S, REYNOLDS_FLOOR)          # (5.12) with the floor
        half_rho_cd_d_w2 = 0.5 * WATER_DENSITY * drag_coefficient(re) * DIAMETER_M * w2  # (5.10)
        fn = half_rho_cd_d_w2 * loading_normal(eta)                  # (5.7), (5.8)
        ft = half_rho_cd_d_w2 * loading_tangential(eta)
        a = 0.5 * WATER_DENSITY * DIAMETER_M * wn * wn
        b = 0.5 * WATER_DENSITY * math.pi * DIAMETER_M * wt * wt
        wgt = l * (math.hypot(fn, ft) if mapping == "magnitude" else 1.0)
        saa += wgt * a * a
        sfa += wgt * fn * a
        sbb += wgt * b * b
        sfb += wgt * ft * b
        if mapping in ("resultant", "end_forces"):
            # Vectors per segment: MoorDyn's unit-coefficient loads along W_n and W_t (drag acts
            # along the water's velocity relative to the cable), ours f_n W_n/|W_n| + f_t W_t/|W_t|.
            nh = [c / wn for c in wn_vec] if wn > 0.0 else [0.0] * 3
            sgn = 1.0 if sum(u[k] * t[k] for k in range(3)) >= 0.0 else -1.0
            th = [sgn * c for c in t] if wt > 0.0 else [0.0] * 3
            va = [l * a * nh[k] for k in range(3)]
            vb = [l * b * th[k] for k in range(3)]
            vf = [l * (fn * nh[k] + ft * th[k]) for k in range(3)]
            r = [0.5 * (p[k] + q[k]) - ship[k] for k in range(3)]
            ma, mb, mf = cross(r, va), cross(r, vb), cross(r, vf)
            for k in range(3):
                res_a[k] += va[k]
                res_b[k] += vb[k]
                res_f[k] += vf[k]
                mom_a[k] += ma[k] / r_v
                mom_b[k] += mb[k] / r_v
                mom_f[k] += mf[k] / r_v
    if saa <= 0.0 or sbb <= 0.0:
        raise RuntimeError("cannot fit the drag coefficients: no segment across / along the current")
    if mapping in ("resultant", "end_forces"):
        if mapping == "end_forces":   # stack [resultant; moment / |r_v|]
            res_a, res_b, res_f = res_a + mom_a, res_b + mom_b, res_f + mom_f
        # min |Cd A + CdAx B - F|^2: 2 x 2 normal equations.
        aa, bb, ab = dot(res_a, res_a), dot(res_b, res_b), dot(res_a, res_b)
        fa, fb = dot(res_f, res_a), dot(res_f, res_b)
        det = aa * bb - ab * ab
        if det <= 1e-12 * aa * bb:
            raise RuntimeError("cannot fit the drag coefficients (%s): normal and tangential loads "
                               "are parallel" % mapping)
        return (fa * bb - fb * ab) / det, (fb * aa - fa * ab) / det
    return sfa / saa, sfb / sbb


def dot(x, y):
    return sum(a * b for a, b in zip(x, y))


def cross(x, y):
    return [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]


def moordyn_static_fitted(md, anchor_ned, vehicle_ned, current_ned, segments, dt, settle_max, tol,
                          max_iter=6, rel_tol=1e-3, mapping="pointwise"):
    """moordyn_static with the drag coefficients fitted (fitted_coefficients) to MoorDyn's own
    steady shape, iterated to a fixed point: start from the perpendicular mapping
    (moordyn_coefficients), settle, fit Cd and CdAx on the settled nodes, settle again with them,
    ... until both change by < rel_tol (2-3 rounds). Returns (result of the perpendicular mapping,
    result of the fitted one, fitted coefficients)."""
    c = dict(moordyn_coefficients(norm(current_ned)))
    first = res = moordyn_static(md, anchor_ned, vehicle_ned, current_ned, segments, dt, settle_max, tol, c)
    if norm(current_ned) == 0.0:
        return first, first, c   # no drag at rest in still water: the coefficients do not matter
    for _ in range(max_iter):
        cd, cdax = fitted_coefficients(res[4], current_ned, mapping)
        done = abs(cd - c["Cd"]) < rel_tol * c["Cd"] and abs(cdax - c["CdAx"]) < rel_tol * c["CdAx"]
        if done:
            return first, res, c
        c["Cd"], c["CdAx"] = cd, cdax
        res = moordyn_static(md, anchor_ned, vehicle_ned, current_ned, segments, dt, settle_max, tol, c)
    raise RuntimeError("drag-coefficient fit did not settle in %d rounds (Cd %.4f, CdAx %.5f)"
                       % (max_iter, c["Cd"], c["CdAx"]))


# ---------------------------------------------------------------------------------------------
class quiet_stdout:
    """MoorDyn-C prints its set-up log on the C stdout; keep our table readable (fd-level)."""
    def __enter__(self):
        sys.stdout.flush()
        self.saved = os.dup(1)
        self.null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(self.null, 1)

    def __exit__(self, *exc):
        os.dup2(self.saved, 1)
        os.close(self.saved)
        os.close(self.null)
        return False


def ned_to_md(p):
    return (p[0], -p[1], -p[2] - DEPTH_OFFSET)


def md_force_to_ned(f):
    return (f[0], -f[1], -f[2])


def md_to_ned(p):
    """MoorDyn position -> NED (ned_to_md is its own inverse)."""
    return ned_to_md(p)


def norm(v):
    return math.sqrt(sum(c * c for c in v))


def write_moordyn_case(folder, anchor_ned, vehicle_ned, current_ned, segments, dt, coupled, coefs=None):
    """Writes a MoorDyn v2 input file (and current_profile.txt) into folder; returns its path.
    coefs: line-type coefficients (default moordyn_coefficients(|U|), the perpendicular mapping)."""
    c = coefs if coefs is not None else moordyn_coefficients(norm(current_ned))
    a = ned_to_md(anchor_ned)
    b = ned_to_md(vehicle_ned)
    u = (current_ned[0], -current_ned[1], -current_ned[2])
    use_current = norm(current_ned) > 0.0
    lines = [
        "--------------------- MoorDyn Input File ------------------------------------",
        "hrov_tether peer comparison: 100 m tether, Table 5.1 properties",
        "---------------------- LINE TYPES ----------------------------------",
        "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx",
        "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)",
        "tether %.6g %.8g %.8g %.8g %.8g %.8g %.6g %.8g %.6g" % (
            c["diam"], c["mass_per_m"], c["EA"], c["BA"], c["EI"], c["Cd"], c["Ca"], c["CdAx"], c["CaAx"]),
        "---------------------- POINTS --------------------------------",
        "ID Attachment X Y Z Mass Volume CdA Ca",
        "(#) (-) (m) (m) (m) (kg) (m^3) (m^2) (-)",
        "1 Fixed %.6f %.6f %.6f 0 0 0 0" % tuple(a),
        "2 %s %.6f %.6f %.6f 0 0 0 0" % (("Coupled" if coupled else "Fixed",) + tuple(b)),
        "---------------------- LINES --------------------------------------",
        "ID LineType AttachA AttachB UnstrLen NumSegs Outputs",
        "(#) (name) (#) (#) (m) (-) (-)",
        "1 tether 1 2 %.6f %d -" % (LENGTH_M, segments),
        "---------------------- OPTIONS -----------------------------------",
        "0 writeLog",
        "%.6g dtM" % dt,
        "RK2 tScheme",
        "%.6g g" % GRAVITY,
        "%.6g rho" % WATER_DENSITY,
        "%.6g WtrDpth" % WATER_DEPTH,
        "%d Currents" % (1 if use_current else 0),
        "1 disableOutput",
        "1 disableOutTime",
        "--------------------- need this line ------------------",
    ]
    path = os.path.join(folder, "tether.txt")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    if use_current:
        with open(os.path.join(folder, "current_profile.txt"), "w") as fh:
            fh.write("--------------------- MoorDyn steady currents File ---------------\n")
            fh.write("uniform current, MoorDyn frame (z up)\n")
            fh.write("z (m), ux (m/s), uy (m/s), uz (m/s)\n")
            for z in (-WATER_DEPTH, 0.0):
                fh.write("%.3f %.6f %.6f %.6f\n" % ((z,) + u))
    return path


def moordyn_settle(md, system, x, settle_max, tol, window_s=SETTLE_WINDOW_S):
    """Holds the coupled point at x (MoorDyn frame) and steps in 1 s chunks until |F| changes by
    < tol (relative) over window_s (at least 2 x that). Returns (force NED, settled time,
    converged)."""
    t, chunk = 0.0, 1.0
    history = []
    while t < settle_max:
        f = md_force_to_ned(md.Step(system, x, [0.0, 0.0, 0.0], t, chunk))
        t += chunk
        if not all(math.isfinite(c) for c in f):
            raise RuntimeError("MoorDyn force became non-finite at t = %.1f s" % t)
        history.append((t, f))
        if t >= 2.0 * window_s:
            window = [norm(h[1]) for h in history if h[0] >= t - window_s]
            if (max(window) - min(window)) < tol * max(window[-1], 1e-9):
                return f, t, True
    return history[-1][1], t, False


PULL_RAMP_S = 5.0   # tether_bench.cpp kRamp


def pull_distance(t, speed):
    """Distance travelled at t by the slow pull and its rate: speed after a (1 - cos) ramp of
    PULL_RAMP_S (the same function as tether_bench.cpp pullKinematics)."""
    if t < PULL_RAMP_S:
        return (speed * (0.5 * t - PULL_RAMP_S / (2 * math.pi) * math.sin(math.pi * t / PULL_RAMP_S)),
                speed * 0.5 * (1 - math.cos(math.pi * t / PULL_RAMP_S)))
    return speed * (t - 0.5 * PULL_RAMP_S), speed


def attachment_ned(cg_ned):
    """Attachment point r_c = [-0.228, 0, 0] (body) of a level vehicle yawed along the bearing
    from the ship (origin) to cg (tether_bench --pull's yaw)."""
    yaw = math.atan2(cg_ned[1], cg_ned[0])
    return (cg_ned[0] - 0.228 * math.cos(yaw), cg_ned[1] - 0.228 * math.sin(yaw), cg_ned[2])


def moordyn_pull(md, cg_from, cg_to, speed, segments, dt, settle_max, tol):
    """The slow pull of tether_bench --pull with MoorDyn: settle with the vehicle end at the start,
    then move it along the same straight line with the same speed law, 20 ms coupling steps.
    Returns [(t, |F|)] every 0.1 s. Still water; Cd, CdAx of the perpendicular mapping at the
    pull speed (moordyn_coefficients)."""
    a0, a1 = attachment_ned(cg_from), attachment_ned(cg_to)
    dist = norm([a1[k] - a0[k] for k in range(3)])
    u = [(a1[k] - a0[k]) / dist for k in range(3)]
    folder = tempfile.mkdtemp(prefix="md_pull_")
    try:
        path = write_moordyn_case(folder, (0.0, 0.0, 0.0), a0, (0.0, 0.0, 0.0), segments, dt, True,
                                  moordyn_coefficients(speed))
        x0 = list(ned_to_md(a0))
        with quiet_stdout():
            system = md.Create(path)
            md.Init(system, x0, [0.0, 0.0, 0.0])
        # The start (chord/L 0.90, still water) settles within a minute; the 20 s window of the
        # measured slow-pull results is kept.
        moordyn_settle(md, system, x0, settle_max, tol, window_s=20.0)
        T = 0.02
        n = int(math.ceil((dist / speed + 0.5 * PULL_RAMP_S) / T))
        out = []
        f = md_force_to_ned(md.Step(system, x0, [0.0, 0.0, 0.0], 0.0, 1e-9 + dt))  # force at rest
        out.append((0.0, norm(f)))
        for k in range(n):
            # MoorDyn moves a coupled point from x at the start of the step with velocity v.
            s, v = pull_distance(k * T, speed)
            s, v = (s, v) if s < dist else (dist, 0.0)
            x = list(ned_to_md([a0[j] + s * u[j] for j in range(3)]))
            vel = [v * u[0], -v * u[1], -v * u[2]]
            f = md_force_to_ned(md.Step(system, x, vel, k * T, T))
            if (k + 1) % 5 == 0:
                out.append(((k + 1) * T, norm(f)))
        md.Close(system)
        return out
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def slow_pull(md, args):
    """Dynamic comparison (issue 15): |F| at the vehicle during a slow pull from slack to taut,
    ours (tether_bench --pull) against MoorDyn on the same motion; prints the numbers and writes
    a figure. Returns True if it ran."""
    cg_from, cg_to = args.pull_from, args.pull_to
    res = subprocess.run([os.path.join(DEVEL_LIB, "tether_bench"), "--pull", "%g,%g,%g" % cg_from,
                          "--to", "%g,%g,%g" % cg_to, "--speed", "%g" % args.pull_speed],
                         capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError("tether_bench --pull failed (exit %d): %s" % (res.returncode, res.stderr.strip()))
    ours = {}
    for row in res.stdout.strip().splitlines()[1:]:
        t, fx, fy, fz = (float(c) for c in row.split(","))
        ours[round(t, 2)] = math.sqrt(fx * fx + fy * fy + fz * fz)
    mdv = moordyn_pull(md, cg_from, cg_to, args.pull_speed, args.segments, args.dt, args.settle_max, args.tol)
    a0, a1 = attachment_ned(cg_from), attachment_ned(cg_to)
    dist = norm([a1[k] - a0[k] for k in range(3)])
    rows = []
    for t, f_md in mdv:
        key = round(t, 2)
        if key in ours:
            s = min(pull_distance(t, args.pull_speed)[0], dist)
            chord = norm([a0[k] + s * (a1[k] - a0[k]) / dist for k in range(3)])
            rows.append((t, chord / LENGTH_M, ours[key], f_md))
    if len(rows) < 10:
        raise RuntimeError("slow pull: too few common samples (%d)" % len(rows))

    def crossing(col, level):
        for i in range(1, len(rows)):
            f0, f1 = rows[i - 1][col], rows[i][col]
            if f0 < level <= f1:
                return rows[i - 1][0] + (level - f0) / (f1 - f0) * (rows[i][0] - rows[i - 1][0])
        return None

    taut = [r for r in rows if r[3] >= 5.0]
    rel = [100.0 * (r[2] - r[3]) / r[3] for r in taut]
    rms_n = math.sqrt(sum((r[2] - r[3]) ** 2 for r in rows) / len(rows))
    t50_o, t50_m = crossing(2, 50.0), crossing(3, 50.0)
    print("\n== slow pull, slack to taut: vehicle %s -> %s m NED at %g m/s (chord / length %.3f -> %.3f), "
          "still water, 20 ms coupling steps ==" % ("%g,%g,%g" % cg_from, "%g,%g,%g" % cg_to, args.pull_speed,
                                                    rows[0][1], rows[-1][1]))
    for frac in (0.90, 0.95, 0.98, 1.00, 1.01, 1.02, 1.03):
        near = min(rows, key=lambda r: abs(r[1] - frac))
        if abs(near[1] - frac) < 0.002:
            print("  chord/L %.3f  t %6.1f s  ours %8.3f N  MoorDyn %8.3f N  %+6.2f %%" % (
                near[1], near[0], near[2], near[3], 100.0 * (near[2] - near[3]) / max(near[3], 1e-9)))
    print("  |F| difference: RMS %.3f N over the pull; where MoorDyn >= 5 N (%d samples): worst %+.2f %%, "
          "RMS %.2f %%" % (rms_n, len(taut), max(rel, key=abs) if rel else float("nan"),
                           math.sqrt(sum(e * e for e in rel) / len(rel)) if rel else float("nan")))
    if t50_o is not None and t50_m is not None:
        print("  50 N crossing (the emergency threshold): ours t = %.2f s, MoorDyn t = %.2f s, ours %+.2f s "
              "(%+.3f m of pull)" % (t50_o, t50_m, t50_o - t50_m, (t50_o - t50_m) * args.pull_speed))
    if args.pull_figure:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError as e:
            print("  (no figure: matplotlib not importable: %s)" % e)
            return True
        os.makedirs(os.path.dirname(os.path.abspath(args.pull_figure)), exist_ok=True)
        fig, (ax, bx) = plt.subplots(2, 1, figsize=(7, 6), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
        ax.plot([r[1] for r in rows], [r[3] for r in rows], "k-", lw=2, label="MoorDyn %s, %d segments" % (
            md_version(), args.segments))
        ax.plot([r[1] for r in rows], [r[2] for r in rows], "r--", lw=1.5, label="hrov_tether ANCF (default)")
        ax.axhline(50.0, color="grey", lw=0.8, ls=":")
        ax.text(rows[0][1], 51.0, "50 N emergency threshold", color="grey", fontsize=8)
        ax.set_ylabel("|F| at the vehicle (N)")
        ax.set_title("Slow pull from slack to taut at %g m/s (still water)" % args.pull_speed)
        ax.legend()
        ax.grid(alpha=0.3)
        bx.plot([r[1] for r in taut], rel, "b-")
        bx.axhline(0.0, color="k", lw=0.5)
        bx.set_ylabel("ours - MD (%)\n(MD >= 5 N)")
        bx.set_xlabel("chord / cable length")
        bx.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.pull_figure, dpi=110)
        plt.close(fig)
        print("  figure: %s" % args.pull_figure)
    return True


def moordyn_static(md, anchor_ned, vehicle_ned, current_ned, segments, dt, settle_max, tol, coefs=None):
    """Both ends fixed; integrates until |F| at the vehicle end changes by < tol (relative) over
    SETTLE_WINDOW_S. Returns (force on the vehicle in NED, settled time, converged flag, seconds wall, node
    positions NED)."""
    folder = tempfile.mkdtemp(prefix="md_static_")
    try:
        # The vehicle end is a "Coupled" point held still (zero velocity): MoorDyn then returns the
        # force on it from Step() (the end node's net force: segment tension + its lumped weight
        # and drag, the same quantity as our support reaction). A "Fixed" point reports 0.
        path = write_moordyn_case(folder, anchor_ned, vehicle_ned, current_ned, segments, dt, True, coefs)
        x = list(ned_to_md(vehicle_ned))
        with quiet_stdout():
            system = md.Create(path)
            md.Init(system, x, [0.0, 0.0, 0.0])
        t0 = time.perf_counter()
        f, t, converged = moordyn_settle(md, system, x, settle_max, tol)
        wall = time.perf_counter() - t0
        line = md.GetLine(system, 1)
        nodes = [md_to_ned(md.GetLineNodePos(line, i))
                 for i in range(md.GetLineN(line) + 1)]
        md.Close(system)
        return f, t, converged, wall, nodes
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def moordyn_bench(md, segments, dt, seconds):
    """Same motion as tether_bench: vehicle on a circle (R 5 m, 0.5 m/s) around a point 40 m from
    the ship, coupling step 20 ms, MoorDyn sub-steps at dtM internally. Returns (wall s, thread CPU
    s) per simulated s."""
    T, R, speed = 0.02, 5.0, 0.5
    w = speed / R
    centre = (0.0, 34.64, 20.0)

    def veh(t):
        p = (centre[0] + R * math.cos(w * t), centre[1] + R * math.sin(w * t), centre[2])
        v = (-speed * math.sin(w * t), speed * math.cos(w * t), 0.0)
        return list(ned_to_md(p)), [v[0], -v[1], -v[2]]

    folder = tempfile.mkdtemp(prefix="md_bench_")
    try:
        x0, _ = veh(0.0)
        x0_ned = (x0[0], -x0[1], -(x0[2] + DEPTH_OFFSET))
        path = write_moordyn_case(folder, (0.0, 0.0, 0.0), x0_ned, CURRENT_NED, segments, dt, True)
        x, v = veh(0.0)
        with quiet_stdout():
            system = md.Create(path)
            md.Init(system, x, v)
        n = int(round(seconds / T))
        t0 = time.perf_counter()
        c0 = time.thread_time()
        for k in range(n):
            x, v = veh((k + 1) * T)
            f = md.Step(system, x, v, k * T, T)
        cpu = time.thread_time() - c0
        wall = time.perf_counter() - t0
        if not all(math.isfinite(c) for c in f):
            raise RuntimeError("MoorDyn bench force became non-finite")
        md.Close(system)
        return wall / (n * T), cpu / (n * T)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def run_json(cmd):
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError("%s failed (exit %d): %s" % (" ".join(cmd), res.returncode, res.stderr.strip()))
    return json.loads(res.stdout.strip().splitlines()[-1])


def disc_args(disc):
    """(N, G, R) -> tether_static/tether_bench arguments (None: the TetherParams default)."""
    n, g, r = disc
    return (["--elements", str(n)] + ([] if g is None else ["--grading", "%g" % g])
            + ([] if r is None else ["--sag", "%g" % r]))


def disc_label(disc):
    n, g, r = disc
    out = "%d" % n
    if g is not None:
        out += ":g%g" % g
    if r is not None:
        out += ":s%g" % r
    return out


def parse_discs(text):
    """'N[:G[:R]],...' -> [(N, G or None, R or None)]."""
    out = []
    for item in text.split(","):
        item = item.strip()
        if not item:
            continue
        parts = item.split(":")
        if len(parts) > 3:
            raise ValueError("discretisation '%s': expected N[:G[:R]]" % item)
        n = int(parts[0])
        g = float(parts[1]) if len(parts) > 1 and parts[1] else None
        r = float(parts[2]) if len(parts) > 2 and parts[2] else None
        out.append((n, g, r))
    if not out:
        raise ValueError("no element counts given")
    return out


def ours_static(anchor, vehicle, current, disc, same_drag=None):
    """tether_static --json; same_drag = (Cd, CdAx): MoorDyn's constant-coefficient drag law
    (cable.drag_law constant_coefficients) instead of the thesis's."""
    cmd = [os.path.join(DEVEL_LIB, "tether_static"), "--anchor", "%g,%g,%g" % anchor,
           "--vehicle", "%g,%g,%g" % vehicle, "--current", "%g,%g,%g" % current,
           "--json"] + disc_args(disc)
    if same_drag is not None:
        cmd += ["--drag-law", "constant_coefficients", "--cd-normal", "%.8g" % same_drag[0],
                "--cd-axial", "%.8g" % same_drag[1]]
    t0 = time.perf_counter()
    out = run_json(cmd)
    out["_wall_s"] = time.perf_counter() - t0
    return out


def md_version():
    try:
        import importlib.metadata
        return importlib.metadata.version("moordyn")
    except Exception:  # metadata missing: still MoorDyn-C v2 (the API used here is v2 only)
        return "2.x"


def parse_vec(s):
    v = [float(x) for x in s.split(",")]
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise argparse.ArgumentTypeError("need three finite comma-separated numbers, got '%s'" % s)
    return tuple(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--anchor", type=parse_vec, default=(0.0, 0.0, 0.0), help="ship end, NED m")
    ap.add_argument("--vehicles", default="40,0,20;70,0,30;90,0,10",
                    help="vehicle positions NED m, ';'-separated (default: slack, middle, near-taut)")
    ap.add_argument("--segments", type=int, default=24, help="MoorDyn segments (24)")
    ap.add_argument("--elements", default="6,6:1:1,24:1:1",
                    help="our discretisations N[:grading[:sag]] to compare (default 6,6:1:1,24:1:1; with the "
                         "pinned ends 24 graded 4:1 has 1.9 m end elements that RK2 at 1 ms refuses)")
    ap.add_argument("--bench-elements", default="6,6:12:2",
                    help="discretisations for tether_bench (default 6,6:12:2)")
    ap.add_argument("--dt", type=float, default=0.001)
    ap.add_argument("--settle-max", type=float, default=3000.0,
                    help="max MoorDyn settling time, s (3000: the slack cable downstream of the ship takes "
                         "1500-2200 s to settle)")
    ap.add_argument("--segments-check", default="0",
                    help="also run MoorDyn with these segment counts (comma-separated, e.g. 48,96; the "
                         "coefficients of the main run) and print their |F|: MoorDyn's own "
                         "discretisation error (0 = off)")
    ap.add_argument("--same-drag", default="",
                    help="CD,CDAX: the same physics in both codes: MoorDyn with these constants (no fit) and "
                         "ours with cable.drag_law constant_coefficients, cd_normal CD, cd_axial CDAX "
                         "(MoorDyn's law, tether_static --drag-law); '' = off (ours: the thesis's law, "
                         "MoorDyn: fitted)")
    ap.add_argument("--fit-mapping", default="pointwise", choices=FIT_MAPPINGS,
                    help="how MoorDyn's Cd, CdAx are fitted to our law on its shape (fitted_coefficients; "
                         "default pointwise)")
    ap.add_argument("--tol", type=float, default=2e-4, help="relative |F| change over SETTLE_WINDOW_S (200 s) to stop")
    ap.add_argument("--bench-seconds", type=float, default=20.0)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--cpu", type=int, default=None, help="core to pin to (default: the first allowed)")
    ap.add_argument("--no-current-case", action="store_true", help="skip the U = 0 comparison")
    ap.add_argument("--skip-bench", action="store_true")
    ap.add_argument("--skip-static", action="store_true", help="only the speed comparison")
    ap.add_argument("--skip-pull", action="store_true", help="skip the slow-pull (dynamic) comparison")
    ap.add_argument("--pull-from", type=parse_vec, default=(77.942, 45.0, 10.0),
                    help="slow pull: vehicle start, NED m (default chord/L 0.90 on bearing 30 deg, 10 m deep)")
    ap.add_argument("--pull-to", type=parse_vec, default=(88.83, 51.286, 10.0),
                    help="slow pull: vehicle end, NED m (default chord/L 1.03)")
    ap.add_argument("--pull-speed", type=float, default=0.1, help="slow pull speed, m/s (default 0.1)")
    ap.add_argument("--pull-figure", default="runs/bench/tether_slow_pull.png",
                    help="figure of the slow pull (PNG; '' = none)")
    args = ap.parse_args()
    try:
        vehicles = [parse_vec(s) for s in args.vehicles.split(";") if s.strip()]
        checks = [int(x) for x in args.segments_check.split(",") if x.strip() and int(x) != 0]
        same_drag = None
        if args.same_drag:
            same_drag = tuple(float(x) for x in args.same_drag.split(","))
            if len(same_drag) != 2 or not all(0.0 <= x <= 10.0 for x in same_drag):
                raise ValueError("--same-drag needs CD,CDAX, both in [0, 10], got '%s'" % args.same_drag)
        elements = parse_discs(args.elements)
        bench_elements = parse_discs(args.bench_elements)
    except (ValueError, argparse.ArgumentTypeError) as e:
        ap.error(str(e))
    if not (2 <= args.segments <= 1000 and all(2 <= n <= 1000 for n in checks) and 1e-5 <= args.dt <= 0.01 and 1 <= args.reps <= 100
            and 0 < args.bench_seconds <= 3600 and 0 < args.settle_max <= 1e4 and 0 < args.tol < 1
            and 1e-3 <= args.pull_speed <= 2.0):
        ap.error("bounds: --segments and --segments-check (0 = off) in [2, 1000], --dt in [1e-5, 0.01] s, --reps in [1, 100], --bench-seconds "
                 "in (0, 3600], --settle-max in (0, 1e4] s, --tol in (0, 1), --pull-speed in [1e-3, 2] m/s")
    for tool in ("tether_static", "tether_bench"):
        if not os.access(os.path.join(DEVEL_LIB, tool), os.X_OK):
            print("moordyn_compare: %s not found in %s (build hrov_tether or set HROV_TETHER_BIN)"
                  % (tool, DEVEL_LIB), file=sys.stderr)
            return 2

    md = ensure_moordyn()
    allowed = sorted(os.sched_getaffinity(0))
    cpu = allowed[0] if args.cpu is None else args.cpu
    os.sched_setaffinity(0, {cpu})   # children (tether_static, tether_bench) inherit it

    c = moordyn_coefficients(norm(CURRENT_NED))
    print("MoorDyn %s, %d segments, dt %g s, pinned to CPU %d" % (
        md_version(), args.segments, args.dt, cpu))
    print("line type: d %.4g m, m %.6g kg/m, EA %.2f N, BA %.4f N s, EI %.3f N m^2, Ca %.1f, CaAx 0;" % (
        c["diam"], c["mass_per_m"], c["EA"], c["BA"], c["EI"], c["Ca"]))
    print("  drag, perpendicular mapping ('MD perp'): Cd %.4f (= C_d(Re_n %.0f) f_n(pi/2)), CdAx %.5f "
          "(= C_d(Re floor) f_t(0) / pi)" % (c["Cd"], c["Re_n"], c["CdAx"]))
    if same_drag is not None:
        print("  drag, SAME law in both codes (--same-drag): MoorDyn Cd %.6g, CdAx %.6g; ours cable.drag_law "
              "constant_coefficients with the same constants ('MD fit' column = MoorDyn with them)" % same_drag)
    else:
        print("  drag, fitted mapping ('MD fit', compared): Cd, CdAx %s fit of our law (5.6)-(5.12) "
              "on MoorDyn's own steady shape, iterated to a fixed point (per case, printed below)"
              % args.fit_mapping)

    currents = [] if args.skip_static else [CURRENT_NED] + ([] if args.no_current_case else [(0.0, 0.0, 0.0)])
    rows = []
    failed = False
    if currents:
        print("\n== steady tension at the vehicle end (N); ours/N = default model with N elements, "
              "ours/N:gG:sR = element_grading G, sag_refinement R (g1:s1 = equal) ==")
        hdr = "%-12s %-12s %9s %-30s %9s %7s" % ("vehicle NED", "current", "MD perp", "MoorDyn (fit) F_ned",
                                                "|F| MD", "t_set")
        for e in elements:
            hdr += " %9s %8s" % ("ours/" + disc_label(e), "diff%")
        print(hdr)
    for U in currents:
        for veh in vehicles:
            try:
                ours = {e: ours_static(args.anchor, veh, U, e, same_drag) for e in elements}
                att = tuple(ours[elements[0]]["attachment_ned_m"])
                if same_drag is not None:
                    coefs = dict(moordyn_coefficients(norm(U)))
                    coefs["Cd"], coefs["CdAx"] = same_drag
                    perp = fitres = moordyn_static(md, args.anchor, att, U, args.segments, args.dt,
                                                   args.settle_max, args.tol, coefs)
                else:
                    perp, fitres, coefs = moordyn_static_fitted(md, args.anchor, att, U, args.segments, args.dt,
                                                                args.settle_max, args.tol,
                                                                mapping=args.fit_mapping)
                f_md, t_set, conv, wall = fitres[:4]
                conv = conv and perp[2]
                check = [(n, moordyn_static(md, args.anchor, att, U, n, args.dt, args.settle_max, args.tol, coefs))
                         for n in checks]
            except Exception as ex:  # report and go on with the other cases
                print("%-12s %-12s FAILED: %s" % ("%g,%g,%g" % veh, "%g,%g,%g" % U, ex))
                failed = True
                continue
            t_md = norm(f_md)
            line = "%-12s %-12s %9.4f [%8.4f %8.4f %8.4f] %9.4f %6.0f%s" % (
                "%g,%g,%g" % veh, "%g,%g,%g" % U, norm(perp[0]), f_md[0], f_md[1], f_md[2], t_md, t_set,
                "" if conv else "!")
            row = {"vehicle_ned": veh, "attachment_ned": att, "current_ned": U, "md_coefs": coefs,
                   "moordyn_perp_tension": norm(perp[0]),
                   "moordyn_force_ned": f_md, "moordyn_tension": t_md, "moordyn_settle_s": t_set,
                   "moordyn_converged": conv, "moordyn_wall_s": wall, "ours": {}}
            row["moordyn_check"] = [{"segments": n, "tension": norm(c[0]), "settle_s": c[1], "converged": c[2]}
                                    for n, c in check]
            for e in elements:
                t_o = ours[e]["vehicle_tension_N"]
                d = 100.0 * (t_o - t_md) / t_md
                line += " %9.4f %+7.2f%%" % (t_o, d)
                row["ours"][disc_label(e)] = {"force_ned": ours[e]["vehicle_force_N"], "tension": t_o,
                                              "diff_pct": d, "lowest_z": ours[e]["lowest_z_m"]}
            for n, c in check:
                line += "   MD/%d %.4f (%+.2f %%, %.0f s)%s" % (n, norm(c[0]), 100.0 * (norm(c[0]) - t_md) / t_md,
                                                             c[1], "" if c[2] else "!")
            print(line, flush=True)
            rows.append(row)
    if currents:
        print("(MoorDyn force: on the vehicle, NED; '!' = not stationary within --settle-max; diff% against"
              " 'MD fit'; 'MD perp' = |F| of MoorDyn with the perpendicular mapping, for reference)")
        print("fitted MoorDyn drag coefficients:")
        for r in rows:
            if norm(r["current_ned"]) > 0.0:
                print("  %-12s U %-10s Cd %.4f  CdAx %.5f" % ("%g,%g,%g" % r["vehicle_ned"],
                      "%g,%g,%g" % r["current_ned"], r["md_coefs"]["Cd"], r["md_coefs"]["CdAx"]))
        print("force vectors of ours (NED):")
    for r in rows:
        print("  %-12s U %-10s " % ("%g,%g,%g" % r["vehicle_ned"], "%g,%g,%g" % r["current_ned"]) +
              "  ".join("%s [%.4f %.4f %.4f]" % ((disc_label(e),) + tuple(r["ours"][disc_label(e)]["force_ned"]))
                        for e in elements))
    if rows:
        for e in elements:
            within = sum(1 for r in rows if abs(r["ours"][disc_label(e)]["diff_pct"]) <= 5.0)
            print("  ours/%s: %d of %d cases within 5 %% of MoorDyn" % (disc_label(e), within, len(rows)))

    if not args.skip_pull:
        try:
            slow_pull(md, args)
        except Exception as ex:  # report and go on with the speed comparison
            print("slow pull FAILED: %s" % ex)
            failed = True

    if not args.skip_bench:
        print("\n== wall time per simulated second: dt %g s both, 20 ms coupling steps, %.0f s simulated per "
              "run, one core (CPU %d) both, %d interleaved repetitions, medians ==" % (
                  args.dt, args.bench_seconds, cpu, args.reps))
        md_w, md_c = [], []
        ours_w, ours_c = {disc_label(e): [] for e in bench_elements}, {disc_label(e): [] for e in bench_elements}
        for rep in range(args.reps):   # interleaved so both see the same machine load
            w_md, c_md = moordyn_bench(md, args.segments, args.dt, args.bench_seconds)
            md_w.append(w_md)
            md_c.append(c_md)
            for e in bench_elements:
                try:
                    b = run_json([os.path.join(DEVEL_LIB, "tether_bench"), "--dt", "%g" % args.dt,
                                  "--seconds", "%g" % args.bench_seconds, "--repetitions", "1", "--json"]
                                 + disc_args(e))
                    if abs(b["dt_s"] - args.dt) > 1e-12:
                        raise RuntimeError("tether_bench ran at dt %g, not %g" % (b["dt_s"], args.dt))
                    ours_w[disc_label(e)].append(b["wall_s_per_sim_s"])
                    ours_c[disc_label(e)].append(b["cpu_s_per_sim_s"])
                except RuntimeError as ex:
                    if rep == 0:
                        print("  ours %s elements: FAILED: %s" % (disc_label(e), ex))
                    failed = True
        # Thread CPU time is the primary measure (the machine may be shared: wall time also counts
        # the time either side was descheduled); wall time is printed next to it.
        m, mw = statistics.median(md_c), statistics.median(md_w)
        print("  %-22s %12s %12s %8s %22s" % ("", "CPU ms/sim s", "wall ms/sim s", "RTF(CPU)", "ratio to MoorDyn (CPU, wall)"))
        print("  %-22s %12.3f %12.3f %8.1f   (CPU min %.3f max %.3f)" % (
            "MoorDyn %d segments" % args.segments, 1e3 * m, 1e3 * mw, 1.0 / m, 1e3 * min(md_c), 1e3 * max(md_c)))
        for e in bench_elements:
            c, w = ours_c[disc_label(e)], ours_w[disc_label(e)]
            if not c:
                continue
            o, ow = statistics.median(c), statistics.median(w)
            print("  %-22s %12.3f %12.3f %8.1f   %.2f x, %.2f x   (CPU min %.3f max %.3f)" % (
                "ours %s elements" % disc_label(e), 1e3 * o, 1e3 * ow, 1.0 / o, m / o, mw / ow,
                1e3 * min(c), 1e3 * max(c)))
    print("\nTargets (issue 3): |diff| <= 5 % on static tension; our RTF >= 2 x MoorDyn's.")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
