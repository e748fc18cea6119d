"""Derive the biped's terms with sympy and write them into ``prosim/model/_generated.py``.

Run from the project root (sympy is a development dependency, not a runtime one)::

    python tools/generate_model.py            # rewrite the module
    python tools/generate_model.py --check    # exit 1 if the committed module differs from a fresh derivation

The model is docs/model.md sections 3, 4 and 6: a planar chain pinned at the stance foot, shape coordinates
q = (q_sf, q_stk, q_hip, q_swk), absolute segment angles from the vertical (positive leaning forward),
u(a) = (sin a, cos a), x forward, z up. Four links (stance calf, stance thigh, swing thigh, swing calf), each
with a mass, a length, a centre of mass (fraction of the length from the link's proximal joint: the knee for a
calf, the hip for a thigh) and an inertia about its centre of mass, and a point mass at the hip.

The generated functions are plain Python on ``math`` and numpy arrays (the reference path evaluates them with
numpy), and the same statements are written as C for the compiled engine (``prosim/simulate/c/model.c``,
translated from the Python, statement by statement: ``render_c``).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "prosim" / "model" / "_generated.py"
C_TARGET = ROOT / "prosim" / "simulate" / "c" / "model.c"

# Layout of the parameter vector ``p`` (see prosim.model.parameters, which must agree).
LINKS = ("sc", "st", "wt", "wc")  # stance calf, stance thigh, swing thigh, swing calf
FOOT_FIELDS = ("on", "radius", "forward", "up", "heel", "toe")  # a roll-over arc fixed to the shank (section 3a)
N_PARAMS = 18 + 2 * len(FOOT_FIELDS)

q = sp.symbols("q0:4", real=True)
dq = sp.symbols("dq0:4", real=True)
pe = sp.symbols("px pz", real=True)  # stance-foot position (extended coordinates)
dpe = sp.symbols("dpx dpz", real=True)
P = sp.symbols(f"p0:{N_PARAMS}", real=True)
PSI = sp.Symbol("psi", real=True)  # a point of the swing arc: its angle in the shank's frame (rad)

m_hip = P[0]
link = {name: dict(m=P[1 + 4 * i], L=P[2 + 4 * i], c=P[3 + 4 * i], I=P[4 + 4 * i]) for i, name in enumerate(LINKS)}
g = P[17]
# each foot: on (1: a roll-over arc, 0: the point foot), the arc's radius R (m), its centre's offsets from the ankle
# forward (perpendicular to the shank) and up (along the shank) in the shank's frame (m), and the arc's heel and toe
# ends as angles in the shank's frame from the arc's bottom (rad; the contact with the shank at angle a is at a)
foot = {
    leg: {name: P[18 + len(FOOT_FIELDS) * i + k] for k, name in enumerate(FOOT_FIELDS)}
    for i, leg in enumerate(("stance", "swing"))
}


def u(a):
    return sp.Matrix([sp.sin(a), sp.cos(a)])


def chain(base):
    """Joint points, link COMs and link angles of the chain with its stance foot at ``base``."""
    a = {
        "sc": q[0],
        "st": q[0] + q[1],
        "wt": q[0] + q[1] + q[2] + sp.pi,
        "wc": q[0] + q[1] + q[2] + sp.pi - q[3],
    }
    sc, st, wt, wc = (link[k] for k in LINKS)
    knee = base + sc["L"] * u(a["sc"])
    hip = knee + st["L"] * u(a["st"])
    # a swing link's upper end is its proximal joint, so the chain runs down it: u(a - pi) = -u(a)
    nknee = hip - wt["L"] * u(a["wt"])
    nfoot = nknee - wc["L"] * u(a["wc"])
    com = {
        "sc": base + (1 - sc["c"]) * sc["L"] * u(a["sc"]),
        "st": knee + (1 - st["c"]) * st["L"] * u(a["st"]),
        "wt": hip - wt["c"] * wt["L"] * u(a["wt"]),
        "wc": nknee - wc["c"] * wc["L"] * u(a["wc"]),
    }
    return dict(knee=knee, hip=hip, nknee=nknee, nfoot=nfoot, com=com, angle=a)


def energies(ch, coords, speeds):
    """Kinetic and potential energy of a chain in the given coordinates."""

    def vel(r):
        return r.jacobian(coords) * sp.Matrix(speeds)

    T = sp.Rational(1, 2) * m_hip * (vel(ch["hip"]).T * vel(ch["hip"]))[0]
    V = m_hip * g * ch["hip"][1]
    for k in LINKS:
        v = vel(ch["com"][k])
        w = (sp.Matrix([ch["angle"][k]]).jacobian(coords) * sp.Matrix(speeds))[0]
        T += sp.Rational(1, 2) * link[k]["m"] * (v.T * v)[0] + sp.Rational(1, 2) * link[k]["I"] * w**2
        V += link[k]["m"] * g * ch["com"][k][1]
    return T, V


def centre_of_mass(ch):
    """The whole walker's centre of mass (2x1): the hip mass and the four links' masses at their centres of
    mass (inertias do not move it), over the total mass (prosim.model.parameters.total_mass: the same sum)."""
    total = m_hip + sum(link[k]["m"] for k in LINKS)
    moment = m_hip * ch["hip"] + sum((link[k]["m"] * ch["com"][k] for k in LINKS), sp.zeros(2, 1))
    return moment / total


def inertia_matrix(T, speeds):
    n = len(speeds)
    return sp.Matrix(n, n, lambda i, j: sp.diff(T, speeds[i], speeds[j]))


def curvature(f, coords, speeds):
    """dq^T Hess(f) dq: the velocity-quadratic part of f''."""
    grad = [sp.diff(f, c) for c in coords]
    n = len(coords)
    return sum(sp.diff(grad[i], coords[j]) * speeds[i] * speeds[j] for i in range(n) for j in range(n))


# The closed loop's terms in the links' absolute angles phi = S q (the swing links' angles less their pi) and
# rates omega = S dq. There the inertia matrix is M_phi[a, b] = K_ab cos(phi_a - phi_b) with constant K, and the
# bias is sum_b K_ab sin(phi_a - phi_b) omega_b^2 + dV/dphi_a: written with the links' sines and cosines s_k, c_k
# (four sincos in all), then M = S^T M_phi S and bias = S^T bias_phi, as sums. The same Lagrangian as
# ``mass_matrix`` and ``bias`` (derived in q), in about half the arithmetic (312 operators against 581).
S = sp.Matrix([[1, 0, 0, 0], [1, 1, 0, 0], [1, 1, 1, 0], [1, 1, 1, -1]])
PHI = sp.symbols("f0:4", real=True)
OMEGA = sp.symbols("w0:4", real=True)
SIN = sp.symbols("s0:4", real=True)
COS = sp.symbols("c0:4", real=True)
LINK_ANGLES = (
    "    f0 = q0",
    "    f1 = f0 + q1",
    "    f2 = f1 + q2",
    "    f3 = f2 - q3",
    "    s0, c0, s1, c1 = math.sin(f0), math.cos(f0), math.sin(f1), math.cos(f1)",
    "    s2, c2, s3, c3 = math.sin(f2), math.cos(f2), math.sin(f3), math.cos(f3)",
    "    w0 = dq0",
    "    w1 = w0 + dq1",
    "    w2 = w1 + dq2",
    "    w3 = w2 - dq3",
)
"""The generated code's link angles, sines, cosines and rates (the symbols PHI, SIN, COS, OMEGA)."""


def _in_sines(e):
    """An expression in PHI as a polynomial (or ratio) in the links' SIN and COS, its coefficients factored."""
    sines = {sp.sin(f): s for f, s in zip(PHI, SIN, strict=True)}
    cosines = {sp.cos(f): c for f, c in zip(PHI, COS, strict=True)}
    e = sp.expand_trig(e).subs({**sines, **cosines})
    num, den = sp.fraction(sp.together(e))
    if den != 1:
        return e
    terms = sp.collect(sp.expand(num), [*SIN, *COS, *OMEGA], evaluate=False, exact=False)
    return sp.Add(*(sp.factor(coef) * mono for mono, coef in terms.items()))


def closed_loop_in_link_angles():
    """(level one: name -> expression in SIN, COS, OMEGA, p; level two: the 32 outputs in level one's names)."""
    s_inv = S.inv()
    to_phi = dict(zip(q, s_inv * sp.Matrix(PHI), strict=True))
    to_omega = dict(zip(dq, s_inv * sp.Matrix(OMEGA), strict=True))
    ch = chain(sp.Matrix([0, 0]))
    T, V = energies(ch, q, dq)
    T = sp.expand(T.subs({**to_phi, **to_omega}))
    V = sp.expand(V.subs(to_phi))
    M = sp.Matrix(4, 4, lambda a, b: sp.trigsimp(sp.diff(T, OMEGA[a], OMEGA[b])))
    dT = [sp.diff(T, w) for w in OMEGA]
    bias = []  # Lagrange in phi: d/dt(dT/domega) - M phi'' - dT/dphi + dV/dphi
    for a in range(4):
        coriolis = sum(sp.diff(dT[a], PHI[b]) * OMEGA[b] for b in range(4)) - sp.diff(T, PHI[a])
        bias.append(sp.trigsimp(sp.expand(coriolis + sp.diff(V, PHI[a]))))
    hip_x = ch["hip"][0].subs(to_phi)
    leg = (ch["hip"] - ch["nfoot"]).subs(to_phi)
    slope = sp.simplify(leg[0] / leg[1])

    def grad(e):
        return [sp.diff(e, f) for f in PHI]

    def curv(e):
        g = grad(e)
        return sum(sp.diff(g[a], PHI[b]) * OMEGA[a] * OMEGA[b] for a in range(4) for b in range(4))

    first = {}
    A = sp.Matrix(4, 4, lambda a, b: sp.Symbol(f"M{min(a, b)}{max(a, b)}"))
    for a in range(4):
        for b in range(a, 4):
            first[A[a, b]] = M[a, b]
    B = sp.Matrix(sp.symbols("b0:4"))
    GH = sp.Matrix(sp.symbols("gh0:4"))
    GS = sp.Matrix(sp.symbols("gs0:4"))
    for a in range(4):
        first[B[a]], first[GH[a]], first[GS[a]] = bias[a], grad(hip_x)[a], grad(slope)[a]
    first = {k: _in_sines(v) for k, v in first.items()}
    trivial = {k: v for k, v in first.items() if v.is_Number}
    first = {k: v for k, v in first.items() if k not in trivial}
    second = [
        *(S.T * A * S),
        *(S.T * B),
        _in_sines(hip_x),
        *(S.T * GH),
        _in_sines(curv(hip_x)),
        _in_sines(slope),
        *(S.T * GS),
        _in_sines(curv(slope)),
    ]
    assert len(second) == sum(size for _, size in CLOSED_LOOP_TERMS)  # the layout emitted below
    return first, [sp.sympify(e).subs(trivial) for e in second]


def stance_ankle_position():
    """The stance ankle A(q0) (2x1) over flat ground, its foot a roll-over arc rolling without slipping.

    The arc's centre sits at (forward, up) from the ankle in the shank's frame, e_up = u(q0) and
    e_fwd = (cos q0, -sin q0), and stays R above the ground; rolling moves it forward by R dq0. The origin is
    where the arc's bottom touched the ground with the shank vertical: C = (R q0, R), A = C - up e_up - fwd e_fwd.
    A point foot (R = forward = up = 0) keeps the ankle at the origin (docs/model.md section 3a).
    """
    R, fwd, up = foot["stance"]["radius"], foot["stance"]["forward"], foot["stance"]["up"]
    th = q[0]
    return sp.Matrix([R * th - up * sp.sin(th) - fwd * sp.cos(th), R - up * sp.cos(th) + fwd * sp.sin(th)])


def swing_arc_point(ch):
    """The swing arc's material point at the shank-frame angle PSI (2x1), relative to the stance ankle."""
    R, fwd, up = foot["swing"]["radius"], foot["swing"]["forward"], foot["swing"]["up"]
    th = ch["angle"]["wc"]  # the swing shank's angle, its upper end (the knee) leaning forward positive
    centre = ch["nfoot"] + up * u(th) + fwd * sp.Matrix([sp.cos(th), -sp.sin(th)])
    return centre + R * sp.Matrix([sp.sin(PSI - th), -sp.cos(PSI - th)])


def derive_arc_feet(ch):
    """The roll-over feet's terms (docs/model.md section 3a), by generated function name.

    What a rolling stance foot adds to M and bias is not expanded here: with every point moving with the ankle,
    r = A(q0) + rho(q), the Lagrangian gains m A' dq0 . (J_com dq) + m |A'|^2 dq0^2 / 2 + m g A_z, whose
    Lagrange terms are m (e0 w^T + w e0^T + |A'|^2 e0 e0^T) with w = J_com^T A' for M and
    m (e0 (A' . c + A' . A'' dq0^2 + g A'_z) + dq0^2 J_com^T A'') for bias (c = J_com' dq; the terms in
    dq0 A' . (d J_com/dt - ...) cancel because J_com is a gradient). prosim.model.feet assembles them from
    ``com_jacobian``, ``com_curvature`` and ``stance_ankle_derivatives``: expanded in q they came to 720 lines,
    which made the numba engine of 0.1 compile 30 % longer."""
    A = stance_ankle_position()
    dA, ddA = A.diff(q[0]), A.diff(q[0], 2)
    point = swing_arc_point(ch)
    qe = (*pe, *q)
    return {
        "stance_ankle": (("q", "p"), A, "The stance ankle over the ground (x, z), shape (2,), m: 0 for a point foot."),
        "stance_ankle_derivatives": (
            ("q", "p"),
            sp.Matrix([*dA, *ddA]),
            "dA/dq0 (2,) and d^2A/dq0^2 (2,) of the stance ankle, shape (4,), m/rad and m/rad^2.",
        ),
        "swing_arc_point": (
            ("q", "p", "psi"),
            point,
            "The swing arc's point at shank-frame angle psi (x, z) relative to the stance ankle, shape (2,), m.",
        ),
        "stance_ankle_z": (("q", "p"), A[1], "The stance ankle's height over the ground (m): 0 for a point foot."),
        "swing_arc_height": (
            ("q", "p", "psi"),
            point[1],
            "The swing arc's point at shank-frame angle psi: its height over the stance ankle (m).",
        ),
        "swing_arc_height_jacobian": (
            ("q", "p", "psi"),
            sp.Matrix([point[1]]).jacobian(q).T,
            "d (swing arc point's height) / dq at psi held, shape (4,).",
        ),
        "swing_arc_jacobian_ext": (
            ("q", "p", "psi"),
            (point + sp.Matrix(pe)).jacobian(qe),
            "d (swing arc point at psi) / d q_e (psi held), shape (2, 6): the striking contact's Jacobian.",
        ),
    }


def derive():
    """All expressions, by generated function name: (arguments, expression or matrix, docstring)."""
    origin = sp.Matrix([0, 0])
    ch = chain(origin)
    T, V = energies(ch, q, dq)
    M = inertia_matrix(T, dq)
    # bias = C(q, dq) dq + G(q) = d/dt(dT/d dq) - M ddq - dT/dq + dV/dq (Christoffel form of eq. 4)
    dTddq = sp.Matrix([sp.diff(T, v) for v in dq])
    Mdot_dq = dTddq.jacobian(q) * sp.Matrix(dq)
    bias = sp.Matrix([Mdot_dq[k] - sp.diff(T, q[k]) + sp.diff(V, q[k]) for k in range(4)])
    G = sp.Matrix([sp.diff(V, c) for c in q])

    hip_x, hip_z = ch["hip"][0], ch["hip"][1]
    foot_x, foot_z = ch["nfoot"][0], ch["nfoot"][1]
    slope = (hip_x - foot_x) / (hip_z - foot_z)

    che = chain(sp.Matrix(pe))
    qe, dqe = (*pe, *q), (*dpe, *dq)
    Te, _ = energies(che, qe, dqe)
    Me = inertia_matrix(Te, dqe)
    Je = che["nfoot"].jacobian(qe)

    # Angular momentum about the swing foot (the next stance foot), extended coordinates, base at the origin.
    che0 = {k: (v.subs({pe[0]: 0, pe[1]: 0}) if hasattr(v, "subs") else v) for k, v in che.items() if k != "com"}
    r0 = che0["nfoot"]

    def vel_e(r):
        return r.jacobian(qe) * sp.Matrix(dqe)

    def cross(r, v):
        return (r[0] - r0[0]) * v[1] - (r[1] - r0[1]) * v[0]

    hip0 = che["hip"].subs({pe[0]: 0, pe[1]: 0})
    H = m_hip * cross(hip0, vel_e(che["hip"]))
    for k in LINKS:
        rk = che["com"][k].subs({pe[0]: 0, pe[1]: 0})
        H += link[k]["m"] * cross(rk, vel_e(che["com"][k]))
        w = (sp.Matrix([che["angle"][k]]).jacobian(qe) * sp.Matrix(dqe))[0]
        H += -link[k]["I"] * w  # angles grow clockwise in the x-z plane, angular momentum counter-clockwise
    points = sp.Matrix([[ch[k][0], ch[k][1]] for k in ("knee", "hip", "nknee", "nfoot")])
    com = centre_of_mass(ch)
    com_jac = com.jacobian(q)
    com_curv = sp.Matrix([curvature(com[i], q, dq) for i in range(2)])
    return {
        "mass_matrix": (("q", "p"), M, "Inertia matrix M(q) (the paper's D(q)), shape (4, 4)."),
        "bias": (("q", "dq", "p"), bias, "Bias vector C(q, dq) dq + G(q) (the paper's H), shape (4,)."),
        "gravity": (("q", "p"), G, "Gravity vector G(q) = dV/dq, shape (4,)."),
        "kinetic_energy": (("q", "dq", "p"), T, "Kinetic energy (J)."),
        "potential_energy": (("q", "p"), V, "Potential energy (J), zero at the ground."),
        "joint_points": (("q", "p"), points, "Stance knee, hip, swing knee, swing foot (x, z), shape (4, 2), m."),
        "closed_loop_terms": (
            ("q", "dq", "p"),
            closed_loop_in_link_angles(),
            "M (16, row-major), bias (4), p_hip, dp_hip/dq (4), its curvature, m_nsl, dm_nsl/dq (4), its curvature.",
        ),
        "swing_foot_height": (("q", "p"), foot_z, "Swing-foot height h(q) (m): the guard."),
        "swing_foot_height_jacobian": (("q", "p"), sp.Matrix([foot_z]).jacobian(q).T, "dh/dq, shape (4,)."),
        "swing_foot_x": (("q", "p"), foot_x, "Swing-foot forward position (m)."),
        "hip_x": (("q", "p"), hip_x, "Hip forward position p_hip(q) (m)."),
        "hip_z": (("q", "p"), hip_z, "Hip height (m)."),
        "hip_x_jacobian": (("q", "p"), sp.Matrix([hip_x]).jacobian(q).T, "dp_hip/dq, shape (4,)."),
        "hip_x_curvature": (("q", "dq", "p"), curvature(hip_x, q, dq), "dq^T Hess(p_hip) dq (m/s^2)."),
        "hip_x_rate": (
            ("q", "dq", "p"),
            (sp.Matrix([hip_x]).jacobian(q) * sp.Matrix(dq))[0, 0],
            "The hip's forward speed dp_hip/dt (m/s); a scalar, so the compiled engine's monitors allocate nothing.",
        ),
        "slope": (("q", "p"), slope, "Non-stance slope m_nsl(q) = (x_hip - x_nfoot) / (z_hip - z_nfoot)."),
        "slope_jacobian": (("q", "p"), sp.Matrix([slope]).jacobian(q).T, "dm_nsl/dq, shape (4,)."),
        "slope_curvature": (("q", "dq", "p"), curvature(slope, q, dq), "dq^T Hess(m_nsl) dq (1/s^2)."),
        "extended_mass_matrix": (("q", "p"), Me, "Inertia matrix of the unpinned model M_e(q), shape (6, 6)."),
        "swing_foot_jacobian_ext": (("q", "p"), Je, "J(q) = d nfoot / d q_e, shape (2, 6)."),
        "angular_momentum_about_swing_foot": (
            ("q", "dqe", "p"),
            H,
            "Angular momentum about the swing foot (kg m^2/s, counter-clockwise in x-z), extended velocities.",
        ),
        "com_position": (("q", "p"), com, "The whole walker's centre of mass (x, z), shape (2,), m."),
        "com_jacobian": (("q", "p"), com_jac, "d com / dq, shape (2, 4), m/rad: v_com = J dq."),
        "com_curvature": (
            ("q", "dq", "p"),
            com_curv,
            "d/dt(J) dq = dq^T Hess(com) dq, shape (2,), m/s^2: a_com = J ddq + this.",
        ),
        **derive_arc_feet(ch),
    }


class _Printer(PythonCodePrinter):
    def __init__(self):
        super().__init__({"fully_qualified_modules": True, "standard": "python3"})

    def _print_Pi(self, expr):
        return "math.pi"

    def _print_Pow(self, expr, rational=False):
        """Small integer powers as products: cheaper than pow() in Python and in compiled code."""
        base, exp = expr.as_base_exp()
        if exp.is_Integer and 2 <= abs(int(exp)) <= 4:
            b = self._print(base) if base.is_Atom else f"({self._print(base)})"
            prod = "*".join([b] * abs(int(exp)))
            return f"({prod})" if exp > 0 else f"(1/({prod}))"
        return super()._print_Pow(expr, rational=rational)


def _free_symbols(expr):
    """Every symbol an expression (or a matrix, or closed_loop_in_link_angles' two levels) uses."""
    if isinstance(expr, tuple):
        first, second = expr
        return set().union(*(_free_symbols(e) for e in (*first.values(), *second)))
    return set(sp.sympify(expr).free_symbols)


def emit(name, args, expr, doc):
    printer = _Printer()
    subs = {}
    for i, s in enumerate(q):
        subs[s] = sp.Symbol(f"q_{i}")
    argmap = {"q": q, "dq": dq, "dqe": (*dpe, *dq), "p": P}
    lines = [f"def {name}({', '.join(args)}):", f'    """{doc}"""']
    used = _free_symbols(expr)
    for a in args:
        if a not in argmap:  # a scalar argument (psi): its own symbol
            continue
        # the parameters a function uses (p has grown with the feet; the others are unpacked as always)
        syms = [s for s in argmap[a] if s in used] if a == "p" else argmap[a]
        lines.append(f"    {', '.join(str(s) for s in syms)} = {', '.join(f'{a}[{argmap[a].index(s)}]' for s in syms)}")
    if isinstance(expr, tuple):  # two levels (closed_loop_in_link_angles), in the link angles
        first, second = expr
        lines.extend(LINK_ANGLES)
        reps, reduced = sp.cse(list(first.values()), symbols=sp.numbered_symbols("t"), optimizations="basic")
        for s, e in reps:
            lines.append(f"    {s} = {printer.doprint(e)}")
        for s, e in zip(first, reduced, strict=True):
            lines.append(f"    {s} = {printer.doprint(e)}")
        expr, prefix = sp.Matrix(second), "u"
    else:
        prefix = "t"
    is_matrix = isinstance(expr, sp.MatrixBase)
    exprs = list(expr) if is_matrix else [expr]
    reps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols(prefix), optimizations="basic")
    for s, e in reps:
        lines.append(f"    {s} = {printer.doprint(e)}")
    if is_matrix:
        rows, cols = expr.shape
        shape = f"({rows},)" if cols == 1 else f"({rows}, {cols})"
        lines.append(f"    out = np.empty({shape})")
        for idx, e in enumerate(reduced):
            r, c = divmod(idx, cols)
            target = f"out[{r}]" if cols == 1 else f"out[{r}, {c}]"
            lines.append(f"    {target} = {printer.doprint(e)}")
        lines.append("    return out")
    else:
        lines.append(f"    return {printer.doprint(reduced[0])}")
    return "\n".join(lines)


HEADER = '''"""Generated by tools/generate_model.py from docs/model.md sections 3, 4 and 6. Do not edit by hand.

Arguments: ``q`` shape coordinates (4,), rad; ``dq`` their rates (4,), rad/s; ``dqe`` extended velocities
(dp_x, dp_z, dq0..dq3); ``psi`` an angle in a shank's frame (rad); ``p`` the parameter vector (30,) laid out
in prosim.model.parameters: p[0] hip mass, then (mass, length, com fraction, inertia) of the stance calf, stance
thigh, swing thigh and swing calf, p[17] gravity, then the stance and the swing foot (on, radius, forward, up,
heel, toe; docs/model.md section 3a).
"""

import math

import numpy as np
'''


CLOSED_LOOP_TERMS = (
    ("M", 16),  # the mass matrix M(q), row-major
    ("bias", 4),  # bias(q, dq) = C(q, dq) dq + G(q)
    ("hip_x", 1),  # the hip's forward position p_hip(q) (m)
    ("hip_x_jacobian", 4),  # dp_hip/dq
    ("hip_x_curvature", 1),  # dq^T Hess(p_hip) dq
    ("slope", 1),  # the swing slope m_nsl(q)
    ("slope_jacobian", 4),  # dm_nsl/dq
    ("slope_curvature", 1),  # dq^T Hess(m_nsl) dq
)
"""The terms of ``closed_loop_terms``' output, in order, with their sizes: the order of ``second`` in
``closed_loop_in_link_angles``."""


def layout_constants():
    """The packed arrays' layouts as named integers: the parameter vector ``p`` (``P_*``: the hip mass, each
    link's first entry, gravity; ``LINK_*``: the offsets of mass, length, centre of mass and inertia within a
    link) and ``closed_loop_terms``' output (``T_*``: each term's first entry)."""
    out = {"P_HIP_MASS": P.index(m_hip)}
    for name, long in zip(LINKS, ("STANCE_CALF", "STANCE_THIGH", "SWING_THIGH", "SWING_CALF"), strict=True):
        out[f"P_{long}"] = P.index(link[name]["m"])
    out["P_GRAVITY"] = P.index(g)
    out["P_STANCE_FOOT"], out["P_SWING_FOOT"] = P.index(foot["stance"]["on"]), P.index(foot["swing"]["on"])
    for name in FOOT_FIELDS:
        out[f"FOOT_{name.upper()}"] = P.index(foot["stance"][name]) - P.index(foot["stance"]["on"])
    for key, field in (("m", "MASS"), ("L", "LENGTH"), ("c", "COM"), ("I", "INERTIA")):
        out[f"LINK_{field}"] = P.index(link["sc"][key]) - P.index(link["sc"]["m"])
    out["N_PARAMS"] = N_PARAMS
    start = 0
    for name, size in CLOSED_LOOP_TERMS:
        out[f"T_{name.upper()}"] = start
        start += size
    out["N_TERMS"] = start
    return out


def render_layout():
    consts = layout_constants()
    lines = ["", "", "# Layouts of the packed arrays (from tools/generate_model.py's definitions; tests check them)."]
    lines += [f"{k} = {v}" for k, v in consts.items()]
    spans = []
    for name, size in CLOSED_LOOP_TERMS:
        start = consts[f"T_{name.upper()}"]
        spans.append(f'"{name}": ' + (f"{start}" if size == 1 else f"({start}, {start + size})"))
    lines.append("CLOSED_LOOP_LAYOUT = {" + ", ".join(spans) + "}")
    lines.append(
        '"""Where each term sits in ``closed_loop_terms``\' output (N_TERMS,): slices as (start, stop), scalars'
        ' as an index."""'
    )
    return "\n".join(lines) + "\n"


INTO = {
    "closed_loop_terms": f"({sum(size for _, size in CLOSED_LOOP_TERMS)},)",
    "stance_ankle_derivatives": "(4,)",
    "swing_arc_height_jacobian": "(4,)",
    "swing_foot_height_jacobian": "(4,)",
    "com_jacobian": "(2, 4)",
    "com_curvature": "(2,)",
}
"""Functions also emitted as ``<name>_into(..., out)``, writing into a caller's array (no allocation)."""


def render():
    parts = [HEADER]
    derived = derive()
    for name, (args, expr, doc) in derived.items():
        text = emit(name, args, expr, doc)
        if name in INTO:
            head, body = text.split("\n", 1)
            allocation = f"    out = np.empty({INTO[name]})\n"
            # the _into variant writes the caller's array: each rewrite must find what it replaces
            assert f"def {name}(" in head and allocation in body and body.count("    return out") == 1, name
            into = head.replace(f"def {name}(", f"def {name}_into(").replace("):", ", out):")
            body = body.replace(allocation, "")
            body = body.replace("    return out", "    return None")
            args_list = ", ".join(args)
            parts.append(f"\n\n{into}\n{body}\n")
            parts.append(
                f'\n\ndef {name}({args_list}):\n    """{doc}"""\n'
                f"    out = np.empty({INTO[name]})\n    {name}_into({args_list}, out)\n    return out\n"
            )
            continue
        parts.append("\n\n" + text + "\n")
    names = ", ".join(f'"{n}"' for n in derived)
    parts.append(render_layout())
    parts.append(f"\n\nGENERATED = ({names},)\n")
    return "".join(parts)


C_HEADER = """/* Generated by tools/generate_model.py from docs/model.md sections 3, 4 and 6. Do not edit by hand.
 *
 * The C twin of prosim/model/_generated.py, translated statement by statement from it (the same expressions in
 * the same order, so that the C engine computes what the Python functions compute, bit for bit under IEEE
 * arithmetic without contraction): every array-valued function is NAME_into(..., out), writing a row-major
 * out; the scalar functions return a double. Arguments as in the Python module.
 */
"""

_PY_INT = re.compile(r"(?<![\w.\[])(\d+)(?![\w.\]])")


def _c_expr(text):
    """A generated Python expression as C: math.sin -> sin, integer literals as doubles (1/2 is 0.5 in both)."""
    text = text.replace("math.pi", "M_PI").replace("math.", "")
    return _PY_INT.sub(r"\1.0", text)


def _split_top(text):
    """``text`` split at its top-level commas (not those inside parentheses)."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += ch in "([" or -(ch in ")]")
        if ch == "," and depth == 0:
            parts.append(text[start:i].strip())
            start = i + 1
    parts.append(text[start:].strip())
    return parts


def _c_function(block):
    """One generated Python function as C, or None for an allocating wrapper of an ``_into`` function (C has
    only the ``_into`` form)."""
    lines = block.strip().splitlines()
    m = re.fullmatch(r"def (\w+)\(([^)]*)\):", lines[0])
    assert m, lines[0]
    name, args = m.group(1), [a.strip() for a in m.group(2).split(",")]
    doc = lines[1].strip().strip('"')
    body = lines[2:]
    if any(re.fullmatch(rf"    {name}_into\(.*\)", line) for line in body):
        return None  # the allocating wrapper of NAME_into
    cols, returns_array = 1, False
    if name.endswith("_into"):  # its output's shape is in INTO (the Python _into has no allocation to read)
        shape = [int(s) for s in INTO[name.removesuffix("_into")].strip("(),").split(",") if s.strip()]
        cols, returns_array = (shape[1] if len(shape) == 2 else 1), True
    out_lines = []
    for line in body:
        stmt = line.strip()
        alloc = re.fullmatch(r"out = np\.empty\(\((\d+),(?: (\d+))?\)\)", stmt)
        if alloc:
            cols, returns_array = int(alloc.group(2) or 1), True
            continue
        if stmt in ("return out", "return None"):
            continue
        if stmt.startswith("return "):
            out_lines.append(f"    return {_c_expr(stmt[7:])};")
            continue
        lhs, rhs = (s.strip() for s in stmt.split(" = ", 1))
        target = re.fullmatch(r"out\[(\d+)(?:, (\d+))?\]", lhs)
        if target:
            r, c = int(target.group(1)), target.group(2)
            index = r if c is None else f"{r} * {cols} + {c}" if cols > 1 else r
            out_lines.append(f"    out[{index}] = {_c_expr(rhs)};")
            continue
        names = [s.strip() for s in lhs.split(",")]
        values = _split_top(rhs)
        assert len(names) == len(values), stmt
        unpack = all(re.fullmatch(r"\w+\[\d+\]", v) for v in values)
        pairs = [(n, v if unpack else _c_expr(v)) for n, v in zip(names, values, strict=True)]
        out_lines.append(pairs)  # declared below, once it is known which names the function uses
    used = set(re.findall(r"\w+", " ".join(" ".join(v for _, v in s) if isinstance(s, list) else s for s in out_lines)))
    decls = []
    for s in out_lines:
        if isinstance(s, list):  # keep what is used (Python unpacks all four coordinates; C warns of unused)
            s = [(n, v) for n, v in s if n in used]
            if not s:
                continue
            s = "    const double " + ", ".join(f"{n} = {v}" for n, v in s) + ";"
        decls.append(s)
    out_lines = decls
    c_args = []
    for a in args:
        if a == "out":
            continue
        c_args.append(f"double {a}" if a == "psi" else f"const double *restrict {a}")
    if returns_array:
        c_name = name if name.endswith("_into") else f"{name}_into"
        c_args.append("double *restrict out")
        head = f"static void {c_name}({', '.join(c_args)})"
    else:
        head = f"static double {name}({', '.join(c_args)})"
    return f"/* {doc} */\n{head}\n{{\n" + "\n".join(out_lines) + "\n}\n"


def render_c(python_text):
    """The generated module ``python_text`` (``render``'s) as C (``C_TARGET``), with its layout constants."""
    code, _, rest = python_text.partition("\n\n# Layouts of the packed arrays")
    blocks = code.split("\n\n\n")[1:]  # after the header and imports
    parts = [C_HEADER, "#include <math.h>\n"]
    parts += [f"#define {k} {v}" for k, v in layout_constants().items()]
    parts.append("")
    for block in blocks:
        text = _c_function(block)
        if text is not None:
            parts.append(text)
    return "\n".join(parts)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the committed module instead of writing")
    args = ap.parse_args(argv)
    text = render()
    outputs = {TARGET: text, C_TARGET: render_c(text)}
    if args.check:
        stale = [t for t, body in outputs.items() if not (t.exists() and t.read_text() == body)]
        for t in stale:
            print(f"{t} differs from a fresh derivation")
        if not stale:
            print("generated model is up to date")
        return 1 if stale else 0
    for target, body in outputs.items():
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(body)
        print(f"wrote {target} ({len(body.splitlines())} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
