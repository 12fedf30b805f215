#!/usr/bin/env python3
"""Generates worker/robot/closed_form/puma560_closed_form.cc: exact closed-form M(q) and bias
torque C(q, qd) qd + g(q) of the two PUMA 560 parameter tables of SPEC 1 (worker/robot/puma560.cc).

The equations are the ones worker/robot/dynamics.cc evaluates numerically, built here with the
parameters as exact numbers and the joint angles as symbols s_i = sin q_i, c_i = cos q_i:
  - the body placements of worker/robot/model.cc (Craig's modified DH for puma560-akb, standard DH
    for puma560-rtb), with the link inertias moved to the body origins (parallel-axis theorem);
  - the bias from the recursive Newton-Euler equations with qdd = 0 and the base accelerating at
    -gravity (Luh, Walker & Paul 1980; Featherstone, RBDA section 5.3);
  - M from the composite rigid body algorithm (Walker & Orin 1982; RBDA section 6.2).
Every intermediate vector component is expanded and named (Code), so that the products with the
exact zeros and ones of the DH tables vanish and the tables' numbers multiply out; sympy.cse then
shares the remaining common subexpressions. Where the last link is symmetric about its joint axis
(both tables), q6 cancels through s6² + c6² = 1 and is set to 0. Nothing is dropped or
approximated: check() compares the result with the plain expressions at random states, and
tests/worker/robot/robot_test.cc with the generic algorithms. Armature (added to M's diagonal), friction
and the flange wrench stay with the caller.

Usage (a developer tool; the build uses the committed output and needs neither python nor sympy):
  python3 worker/robot/closed_form/generate_puma560.py > worker/robot/closed_form/puma560_closed_form.cc
  clang-format -i worker/robot/closed_form/puma560_closed_form.cc
Needs python3-sympy (Debian). The tables below mirror worker/robot/puma560.cc; robot_test fails if
the two drift apart.
"""

import math
import random
import sys

import sympy as sp
from sympy.printing.c import C99CodePrinter

DOF = 6
R = sp.Rational
PI = sp.pi

# puma560-akb (SPEC 1.1): a[j-1], alpha[j-1], d[j], m, COM rx ry rz, Ixx Iyy Izz; modified DH.
AKB = [
    ("0", 0, "0", "0", "0", "0", "0", "0", "0", "0.35"),
    ("0", -PI / 2, "0.2435", "17.4", "0.068", "0.006", "-0.016", "0.130", "0.524", "0.539"),
    ("0.4318", 0, "-0.0934", "4.8", "0", "-0.070", "0.014", "0.066", "0.0125", "0.066"),
    ("-0.0203", PI / 2, "0.4331", "0.82", "0", "0", "-0.019", "1.8e-3", "1.8e-3", "1.3e-3"),
    ("0", -PI / 2, "0", "0.34", "0", "0", "0", "0.30e-3", "0.30e-3", "0.40e-3"),
    ("0", PI / 2, "0", "0.09", "0", "0", "0.032", "0.15e-3", "0.15e-3", "0.04e-3"),
]
# puma560-rtb (SPEC 1.2): d, a, alpha, m, COM rx ry rz, Ixx Iyy Izz; standard DH.
RTB = [
    ("0", "0", PI / 2, "0", "0", "0", "0", "0", "0.35", "0"),
    ("0", "0.4318", 0, "17.4", "-0.3638", "0.006", "0.2275", "0.13", "0.524", "0.539"),
    ("0.15005", "0.0203", -PI / 2, "4.8", "-0.0203", "-0.0141", "0.070", "0.066", "0.086",
     "0.0125"),
    ("0.4318", "0", PI / 2, "0.82", "0", "0.019", "0", "1.8e-3", "1.3e-3", "1.8e-3"),
    ("0", "0", -PI / 2, "0.34", "0", "0", "0", "0.3e-3", "0.4e-3", "0.3e-3"),
    ("0", "0", 0, "0.09", "0", "0", "0.032", "0.15e-3", "0.15e-3", "0.04e-3"),
]
GRAVITY = R("9.81")  # m/s², along -z of the world; frame 0 is not rotated in the world

s = sp.symbols("s1:7")
c = sp.symbols("c1:7")
qd = sp.symbols("qd1:7")


def num(x):
    return x if isinstance(x, sp.Basic) or isinstance(x, int) else R(x)


def rot_x(alpha):
    ca, sa = sp.cos(alpha), sp.sin(alpha)
    return sp.Matrix([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])


def skew(v):
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


class Body:
    """Body i of model.cc: X_tree (T, p) and the inertia about the body origin (m, h, I_O)."""

    def __init__(self, T, p, m, com, I_diag, link_R):
        self.T, self.p, self.m = T, p, m
        I_c = link_R * sp.diag(*I_diag) * link_R.T
        self.h = m * com
        self.I_O = I_c - m * skew(com) * skew(com)


def akb_bodies():
    bodies = []
    for a, alpha, d, m, rx, ry, rz, Ixx, Iyy, Izz in AKB:
        a, d, m = num(a), num(d), num(m)
        # X_tree = RotX(alpha[i-1]) · TransX(a[i-1]) · TransZ(d[i]).
        T = rot_x(alpha)
        p = sp.Matrix([a, 0, 0]) + T * sp.Matrix([0, 0, d])
        com = sp.Matrix([num(rx), num(ry), num(rz)])
        bodies.append(Body(T, p, m, com, [num(Ixx), num(Iyy), num(Izz)], sp.eye(3)))
    return bodies


def rtb_bodies():
    # Standard DH: body frame i is DH frame i-1 turned by q[i]; X_tree is the previous row's
    # TransZ(d) · TransX(a) · RotX(alpha), and the link's DH frame sits at this row's.
    def post(row):
        d, a, alpha = num(row[0]), num(row[1]), row[2]
        return rot_x(alpha), sp.Matrix([a, 0, d])

    bodies = []
    for i, row in enumerate(RTB):
        T, p = (sp.eye(3), sp.zeros(3, 1)) if i == 0 else post(RTB[i - 1])
        link_R, link_p = post(row)
        m = num(row[3])
        com = link_R * sp.Matrix([num(row[4]), num(row[5]), num(row[6])]) + link_p
        bodies.append(Body(T, p, m, com, [num(x) for x in row[7:10]], link_R))
    return bodies


def placements(bodies):
    """R_i = T_i · RotZ(q_i), as kinematics.cc's ComputeJointPlacements."""
    Rs = []
    for i, b in enumerate(bodies):
        rz = sp.Matrix([[c[i], -s[i], 0], [s[i], c[i], 0], [0, 0, 1]])
        Rs.append(b.T * rz)
    return Rs


def z_cross(v):
    return sp.Matrix([-v[1], v[0], 0])


def bias_torque(bodies, Rs, v):
    """RNEA(q, qd, 0) without friction: C(q, qd) qd + g(q) (dynamics.cc, NewtonEuler). `v` names
    each intermediate vector (Code.vector)."""
    w_p, wd_p, a_p = sp.zeros(3, 1), sp.zeros(3, 1), sp.Matrix([0, 0, GRAVITY])
    f, n = [], []
    for i, b in enumerate(bodies):
        Rt, p = Rs[i].T, b.p
        w_in = v(Rt * w_p)
        w = w_in + sp.Matrix([0, 0, qd[i]])
        wd = v(v(Rt * wd_p) - qd[i] * z_cross(w_in))
        a = v(Rt * v(a_p + wd_p.cross(p) + w_p.cross(v(w_p.cross(p)))))
        f.append(v(b.m * a + wd.cross(b.h) + w.cross(v(w.cross(b.h)))))
        n.append(v(b.I_O * wd + w.cross(v(b.I_O * w)) + b.h.cross(a)))
        w_p, wd_p, a_p = w, wd, a
    tau = [None] * DOF
    f_child, n_child = sp.zeros(3, 1), sp.zeros(3, 1)
    for i in reversed(range(DOF)):
        f_i, n_i = v(f[i] + f_child), v(n[i] + n_child)
        tau[i] = n_i[2]
        f_child = v(Rs[i] * f_i)
        n_child = v(v(Rs[i] * n_i) + bodies[i].p.cross(f_child))
    return tau


def mass_matrix(bodies, Rs, v):
    """M(q) without armature by the composite rigid body algorithm (dynamics.cc)."""
    mc = [b.m for b in bodies]
    hc = [b.h for b in bodies]
    Ic = [b.I_O for b in bodies]
    M = [[None] * DOF for _ in range(DOF)]
    for j in reversed(range(DOF)):
        # Force about body j's origin that a unit qdd_j needs: n = I_c z, f = z × h_c.
        n, f = Ic[j][:, 2], z_cross(hc[j])
        M[j][j] = n[2]
        for i in range(j, 0, -1):
            f = v(Rs[i] * f)
            n = v(v(Rs[i] * n) + bodies[i].p.cross(f))
            M[i - 1][j] = n[2]
        if j > 0:
            # Composite body j added to its parent, about the parent's origin.
            Rj, p, m = Rs[j], bodies[j].p, mc[j]
            Rh = v(Rj * hc[j])
            RIRt = v(v(Rj * Ic[j]) * Rj.T)
            Ic[j - 1] = v(Ic[j - 1] + RIRt - skew(Rh) * skew(p) - skew(p) * skew(Rh)
                          - m * skew(p) * skew(p))
            hc[j - 1] = v(hc[j - 1] + Rh + m * p)
            mc[j - 1] = mc[j - 1] + m
    return M


class Code:
    """Intermediate quantities as named temporaries: each component of a vector or matrix is
    expanded (products with the tables' numbers multiplied out) and, unless it is a number or a
    symbol, bound to a new symbol. The definitions stay in evaluation order."""

    def __init__(self):
        self.names = sp.numbered_symbols("u")
        self.definitions = []

    def bind(self, e):
        e = sp.expand(e)
        if e.is_Atom or (-e).is_Atom:
            return e
        name = next(self.names)
        self.definitions.append((name, e))
        return name

    def vector(self, m):
        return m.applyfunc(self.bind)


class Printer(C99CodePrinter):
    """Doubles with round-trip precision, integer powers as products."""

    def _print_Rational(self, e):
        return repr(float(e))

    def _print_Integer(self, e):
        return repr(float(e))

    def _print_Float(self, e):
        return repr(float(e))

    def _print_Pow(self, e):
        base, exponent = e.args
        if exponent.is_Integer and exponent > 0:
            b = self.parenthesize(base, sp.printing.precedence.PRECEDENCE["Mul"])
            return "*".join([b] * int(exponent))
        raise ValueError("unexpected power %s" % e)


def last_body_is_axisymmetric(bodies):
    """True if the last body's COM is on its joint axis and I_O = diag(I, I, I_zz): turning it
    then changes neither M nor the bias (q6 enters only through s6² + c6² = 1), and both can be
    evaluated at q6 = 0, exactly."""
    b = bodies[-1]
    off = [b.I_O[0, 1], b.I_O[0, 2], b.I_O[1, 2]]
    return b.h[0] == 0 and b.h[1] == 0 and all(x == 0 for x in off) and b.I_O[0, 0] == b.I_O[1, 1]


def check(bodies, code, outputs):
    """The emitted code against the plain expressions of the same equations, at random states
    (q6 included)."""
    Rs = placements(bodies)
    M = mass_matrix(bodies, Rs, lambda m: m)
    tau = bias_torque(bodies, Rs, lambda m: m)
    args = list(s) + list(c) + list(qd)
    plain = sp.lambdify(args, [M[i][j] for i in range(DOF) for j in range(i, DOF)] + tau, "math")
    steps = [(name, sp.lambdify(args + [n for n, _ in code.definitions], e, "math"))
             for name, e in code.definitions]
    final = sp.lambdify(args + [n for n, _ in code.definitions], outputs, "math")
    rng = random.Random(1)
    for _ in range(20):
        q = [rng.uniform(-3.2, 3.2) for _ in range(DOF)]
        x = [math.sin(a) for a in q] + [math.cos(a) for a in q] + [rng.uniform(-2, 2) for _ in q]
        values = [0.0] * len(steps)
        for k, (_, f) in enumerate(steps):
            values[k] = f(*x, *values)
        for expected, got in zip(plain(*x), final(*x, *values)):
            assert abs(expected - got) <= 1e-12 * (1 + abs(expected)), (expected, got)


def used_definitions(code, outputs):
    """The definitions the outputs need, in evaluation order."""
    needed = set().union(*(sp.sympify(e).free_symbols for e in outputs))
    kept = []
    for name, e in reversed(code.definitions):
        if name in needed:
            kept.append((name, e))
            needed |= e.free_symbols
    return kept[::-1]


def shared(definitions, outputs):
    """sympy.cse across all definitions and outputs (in place: outputs[:] are rewritten), the new
    temporaries t_k placed before their first use."""
    temps, reduced = sp.cse([e for _, e in definitions] + outputs,
                            symbols=sp.numbered_symbols("t"))
    outputs[:] = reduced[len(definitions):]
    pending = temps + [(n, e) for (n, _), e in zip(definitions, reduced)]
    ready = set(s) | set(c) | set(qd)
    ordered = []
    while pending:
        rest = []
        for n, e in pending:
            if e.free_symbols <= ready:
                ordered.append((n, e))
                ready.add(n)
            else:
                rest.append((n, e))
        pending = rest
    return ordered


def emit(name, bodies):
    Rs = placements(bodies)
    if last_body_is_axisymmetric(bodies):
        Rs[-1] = Rs[-1].subs({s[-1]: 0, c[-1]: 1})
    code = Code()
    M = mass_matrix(bodies, Rs, code.vector)
    tau = bias_torque(bodies, Rs, code.vector)
    upper = [(i, j) for i in range(DOF) for j in range(i, DOF)]
    outputs = [M[i][j] for i, j in upper] + tau
    check(bodies, code, outputs)
    definitions = shared(used_definitions(code, outputs), outputs)
    printer = Printer()
    used = set().union(*(sp.sympify(e).free_symbols for e in outputs),
                       *(e.free_symbols for _, e in definitions))
    ops = sum(sp.count_ops(e) for _, e in definitions) + sum(sp.count_ops(e) for e in outputs)
    lines = ["// %s: %d temporaries, %d operations." % (name, len(definitions), ops)]
    lines.append(
        "void %sRigidBody(const Vector6& q, const Vector6& qd, Matrix6& M, Vector6& bias) {" % name)
    for i in range(DOF):
        if s[i] in used or c[i] in used:
            lines.append("  const double s%d = std::sin(q[%d]), c%d = std::cos(q[%d]);"
                         % (i + 1, i, i + 1, i))
    for i in range(DOF):
        if qd[i] in used:
            lines.append("  const double qd%d = qd[%d];" % (i + 1, i))
    for sym, e in definitions:
        lines.append("  const double %s = %s;" % (sym, printer.doprint(e)))
    for (i, j), e in zip(upper, outputs[: len(upper)]):
        target = "M(%d, %d)" % (i, j) if i == j else "M(%d, %d) = M(%d, %d)" % (i, j, j, i)
        lines.append("  %s = %s;" % (target, printer.doprint(e)))
    for i, e in enumerate(outputs[len(upper):]):
        lines.append("  bias[%d] = %s;" % (i, printer.doprint(e)))
    lines.append("}")
    print("%s: %d temporaries, %d operations" % (name, len(definitions), ops), file=sys.stderr)
    return lines


HEADER = """\
// GENERATED by worker/robot/closed_form/generate_puma560.py; do not edit. To regenerate (needs
// python3-sympy; the build does not), in worker/robot/closed_form/:
// clang-format off
//   python3 generate_puma560.py > puma560_closed_form.cc && clang-format -i puma560_closed_form.cc
// clang-format on
// Exact closed forms of M(q) (CRBA, without armature) and of the bias C(q, qd) qd + g(q) (RNEA with
// qdd = 0, without friction) for the parameter tables of worker/robot/puma560.cc, with s_i = sin q_i
// and c_i = cos q_i (joint numbers from 1) and the common subexpressions t_k.
#include "worker/robot/closed_form/puma560_closed_form.h"

#include <cmath>

namespace pumatune::robot {
"""


def main():
    out = [HEADER]
    out += emit("Puma560Akb", akb_bodies())
    out.append("")
    out += emit("Puma560Rtb", rtb_bodies())
    out.append("")
    out.append("}  // namespace pumatune::robot")
    print("\n".join(out))


if __name__ == "__main__":
    main()
