#!/usr/bin/env python3
"""SymPy reference code generator for the space robot's du/dt (kane issue 25, "Speed").

The reference our own generated code is compared against: the space robot's
Kane equations derived with ``sympy.physics.mechanics.KanesMethod``, common
subexpressions eliminated with ``sympy.cse``, printed as C99 with a
straight-line (unrolled) 6x6 LDL^T solve of ``M(q, t) du/dt = f(q, u, t)``,
compiled by gcc -O2.

The model is the crate's (src/models/space_robot/robot.rs, /work/shared/SPACE_ROBOT.md),
not the seed document's: satellite box L x L/5 x L/5 of mass M with inertia
M L^2 diag(1/150, 13/150, 13/150) about its centre of mass B; two slender rods
of mass M/4 and length L with transverse inertia (M/4) L^2/12, the yellow one
hinged at r_BM = (L/2) b1 about b2 (angle ty(t) = ty0 sin(Wy t), pointing along
(-cos ty, 0, sin ty)), the green one at r_BN = -(L/2) b1 + (L/10) b2 about b3
(angle tz(t) = tz0 (1 - cos(Wz t)), pointing along (cos tz, sin tz, 0)). Free
base: q = (r_B in E, unit quaternion w, x, y, z mapping B components to E
components), u1..u3 the velocity of B in E components, u4..u6 the angular
velocity of B in E, B components. No external forces.

Parameters are the crate's defaults (SpaceRobotParams::default()), folded in at
generation time: M = 5, L = 1, Wy = 3/2, Wz = 4/5 as exact rationals; ty0 and
tz0 as C constants with the crate's values 20.0 * (M_PI / 180.0) and
-10.0 * (M_PI / 180.0) (Rust's f64::to_radians multiplies by PI/180).

The derivation follows build_sympy_kane() in scripts/space_robot_reference.py
(which checks it against two independent formulations to 1e-12).

Usage: python space_robot.py [OUTDIR]   (needs sympy; OUTDIR defaults to this
script's folder). Writes space_robot_sympy.c, space_robot_sympy.h and
space_robot_sympy_stats.json, and prints the operation counts and the
generation time.
"""

import json
import math
import os
import sys
import time

import sympy as sp
from sympy.physics.mechanics import (KanesMethod, Point, ReferenceFrame,
                                     RigidBody, dynamicsymbols, inertia)

HERE = os.path.dirname(os.path.abspath(__file__))

# The crate's default parameters (src/models/space_robot/robot.rs).
M_SAT = sp.Integer(5)           # satellite_mass
LEN = sp.Integer(1)             # length
W_Y = sp.Rational(3, 2)         # yellow_frequency 1.5
W_Z = sp.Rational(4, 5)         # green_frequency 0.8 (4.0/5.0 rounds to the literal 0.8)
TY0, TZ0 = sp.symbols('TY0 TZ0')  # amplitudes, C constants (see C_PARAMS)
C_PARAMS = {
    'TY0': '20.0 * (M_PI / 180.0)',   # yellow_amplitude = 20f64.to_radians()
    'TZ0': '-10.0 * (M_PI / 180.0)',  # green_amplitude = (-10f64).to_radians()
}
C_PARAM_VALUES = {'TY0': 20.0 * (math.pi / 180.0), 'TZ0': -10.0 * (math.pi / 180.0)}


def derive():
    """Kane's equations M(q, t) du/dt = f(q, u, t) with plain symbols.

    Returns (MM, FF, T, Q, U): the 6x6 mass matrix, the 6x1 forcing, the time
    symbol, the quaternion symbols (w, x, y, z) and the six speed symbols.
    """
    t = dynamicsymbols._t
    xs = dynamicsymbols('x0:3')
    qs = dynamicsymbols('q0:4')
    us = dynamicsymbols('u1:7')
    ty = TY0 * sp.sin(W_Y * t)
    tz = TZ0 * (1 - sp.cos(W_Z * t))
    N = ReferenceFrame('N')
    qw, qx, qy, qz = qs
    # v_E = R v_B for the unit quaternion (w, x, y, z).
    Rs = sp.Matrix([
        [1 - 2 * (qy**2 + qz**2), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx**2 + qz**2), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx**2 + qy**2)]])
    B = ReferenceFrame('B')
    # orient_explicit(N, R) sets N.dcm(B) = R, i.e. v_N = R v_B.
    B.orient_explicit(N, Rs)
    # u4..u6 are the body angular velocity components (the generalized speeds).
    B.set_ang_vel(N, us[3] * B.x + us[4] * B.y + us[5] * B.z)
    Y = B.orientnew('Y', 'Axis', (ty, B.y))
    G = B.orientnew('G', 'Axis', (tz, B.z))
    O = Point('O')
    O.set_vel(N, 0)
    Bo = O.locatenew('Bo', xs[0] * N.x + xs[1] * N.y + xs[2] * N.z)
    Bo.set_vel(N, us[0] * N.x + us[1] * N.y + us[2] * N.z)
    Mh = Bo.locatenew('Mh', LEN / 2 * B.x)               # yellow hinge
    Mh.v2pt_theory(Bo, N, B)
    Yo = Mh.locatenew('Yo', -LEN / 2 * Y.x)               # yellow rod centre
    Yo.v2pt_theory(Mh, N, Y)
    Nh = Bo.locatenew('Nh', -LEN / 2 * B.x + LEN / 10 * B.y)  # green hinge
    Nh.v2pt_theory(Bo, N, B)
    Go = Nh.locatenew('Go', LEN / 2 * G.x)                # green rod centre
    Go.v2pt_theory(Nh, N, G)
    m_arm = M_SAT / 4
    i_rod = m_arm * LEN**2 / 12
    sat = RigidBody('sat', Bo, B, M_SAT,
                    (inertia(B, M_SAT * LEN**2 / 150, 13 * M_SAT * LEN**2 / 150,
                             13 * M_SAT * LEN**2 / 150), Bo))
    # Rods along their frames' x axes: no moment about the rod axis.
    yel = RigidBody('yel', Yo, Y, m_arm, (inertia(Y, 0, i_rod, i_rod), Yo))
    grn = RigidBody('grn', Go, G, m_arm, (inertia(G, 0, i_rod, i_rod), Go))
    w4, w5, w6 = us[3:6]
    # dq/dt = q (x) (0, w) / 2
    qd = [sp.Rational(1, 2) * (-qx * w4 - qy * w5 - qz * w6),
          sp.Rational(1, 2) * (qw * w4 + qy * w6 - qz * w5),
          sp.Rational(1, 2) * (qw * w5 - qx * w6 + qz * w4),
          sp.Rational(1, 2) * (qw * w6 + qx * w5 - qy * w4)]
    kd = [xs[i].diff(t) - us[i] for i in range(3)] + \
         [qs[i].diff(t) - qd[i] for i in range(4)]
    km = KanesMethod(N, q_ind=list(xs) + list(qs), u_ind=list(us), kd_eqs=kd)
    km.kanes_equations([sat, yel, grn], [])
    MM, FF = km.mass_matrix, km.forcing
    Q = sp.symbols('q_w q_x q_y q_z')
    U = sp.symbols('u0:6')
    T = sp.Symbol('t')
    rep = dict(zip(qs, Q))
    rep.update(dict(zip(us, U)))
    MMs = MM.xreplace(rep).xreplace({t: T})
    FFs = FF.xreplace(rep).xreplace({t: T})
    if MMs.atoms(sp.Derivative) or FFs.atoms(sp.Derivative):
        raise RuntimeError("derivatives left in Kane's equations")
    if MMs.free_symbols & set(U) or (MMs.free_symbols | FFs.free_symbols) & set(xs):
        raise RuntimeError("unexpected dependence of M on u or of M, f on position")
    return MMs, FFs, T, Q, U


def ldlt_steps(Mx, fx):
    """Straight-line LDL^T solve of Mx x = fx, emitted symbolically.

    Mx: 6x6 of sympy expressions (numbers where M is constant or zero, else the
    symbols of the cse'd entries; only the lower triangle is read). Returns the
    list of (symbol, expression) assignments and the 6 solution expressions.
    Algorithm (no pivoting; M is symmetric positive definite):
      D_j = M_jj - sum_{k<j} L_jk^2 D_k,  Dinv_j = 1 / D_j
      L_ij = (M_ij - sum_{k<j} L_ik L_jk D_k) Dinv_j          (i > j)
      z = L^-1 f (forward), y = Dinv z, x = L^-T y (backward).
    The products L_jk D_k are kept as their own temporaries (LD_jk), the usual
    trick that makes the factorization cost n^3/6 multiplications.
    Numbers fold: zero entries of M make the matching products vanish.
    """
    n = 6
    steps = []

    def assign(name, expr):
        expr = sp.sympify(expr)
        if expr.is_Number or expr.is_Symbol:
            return expr  # no temporary for a constant or a copy
        s = sp.Symbol(name)
        steps.append((s, expr))
        return s

    Lm = [[sp.Integer(0)] * n for _ in range(n)]
    LD = [[sp.Integer(0)] * n for _ in range(n)]
    Dinv = [None] * n
    for j in range(n):
        d = Mx[j, j] - sum((LD[j][k] * Lm[j][k] for k in range(j)), sp.Integer(0))
        d = assign('ldl_d%d' % j, d)
        Dinv[j] = assign('ldl_dinv%d' % j, 1 / d)
        for i in range(j + 1, n):
            # LD_ij = L_ij D_j = M_ij - sum_k L_ik LD_jk ; L_ij = LD_ij / D_j
            ld = Mx[i, j] - sum((Lm[i][k] * LD[j][k] for k in range(j)), sp.Integer(0))
            LD[i][j] = assign('ldl_ld%d%d' % (i, j), ld)
            Lm[i][j] = assign('ldl_l%d%d' % (i, j), LD[i][j] * Dinv[j])
    z = [None] * n
    for i in range(n):
        z[i] = assign('ldl_z%d' % i,
                      fx[i] - sum((Lm[i][k] * z[k] for k in range(i)), sp.Integer(0)))
    x = [None] * n
    for i in reversed(range(n)):
        x[i] = assign('ldl_x%d' % i,
                      z[i] * Dinv[i] - sum((Lm[k][i] * x[k] for k in range(i + 1, n)),
                                           sp.Integer(0)))
    return steps, x


def fold_rationals(e):
    """e with each non-integer rational constant replaced by an atom.

    count_ops counts the constant 5/4 in (5/4)*x as a DIV; the compiler folds
    5.0/4.0, so the runtime count treats such a constant as one number.
    """
    rats = {r: sp.Dummy() for r in e.atoms(sp.Rational) if not r.is_Integer}
    return e.xreplace(rats)


def ops_of(exprs, folded=False):
    """Total sympy count_ops and a per-kind breakdown over expressions."""
    total = 0
    kinds = {}
    for e in exprs:
        if folded:
            e = fold_rationals(e)
        total += sp.count_ops(e)
        v = sp.count_ops(e, visual=True)
        for term in sp.Add.make_args(v):
            c, sym = term.as_coeff_Mul()
            if sym.is_Symbol:
                kinds[sym.name] = kinds.get(sym.name, 0) + int(c)
    return total, dict(sorted(kinds.items()))


def main():
    outdir = sys.argv[1] if len(sys.argv) > 1 else HERE
    timings = {}
    t0 = time.perf_counter()
    MM, FF, T, Q, U = derive()
    timings['derive_kanes_method_s'] = time.perf_counter() - t0

    # cse over every non-constant entry of M's lower triangle and of f.
    t1 = time.perf_counter()
    m_entries = []
    m_index = []
    for i in range(6):
        for j in range(i + 1):
            e = MM[i, j]
            if not e.is_Number:
                m_entries.append(e)
                m_index.append((i, j))
    f_entries = [FF[i] for i in range(6)]
    # Symmetry of Kane's mass matrix, checked symbolically where cheap: the
    # numbers must match exactly, the rest is checked numerically in check.py.
    for i in range(6):
        for j in range(i):
            if MM[i, j].is_Number or MM[j, i].is_Number:
                if sp.simplify(MM[i, j] - MM[j, i]) != 0:
                    raise RuntimeError('mass matrix not symmetric at (%d, %d)' % (i, j))
    raw_ops, raw_kinds = ops_of(m_entries + f_entries)
    repl, reduced = sp.cse(m_entries + f_entries, symbols=sp.numbered_symbols('x'),
                           optimizations='basic')
    timings['cse_s'] = time.perf_counter() - t1

    # Names of the cse'd M entries and f entries, then the LDL^T solve.
    t2 = time.perf_counter()
    assignments = list(repl)
    Mx = sp.zeros(6, 6)
    for (i, j), e in zip(m_index, reduced[:len(m_entries)]):
        if e.is_Symbol:
            Mx[i, j] = e
        else:
            s = sp.Symbol('M%d%d' % (i, j))
            assignments.append((s, e))
            Mx[i, j] = s
    for i in range(6):
        for j in range(i + 1):
            if MM[i, j].is_Number:
                Mx[i, j] = MM[i, j]
    fx = []
    for i, e in enumerate(reduced[len(m_entries):]):
        if e.is_Symbol or e.is_Number:
            fx.append(e)
        else:
            s = sp.Symbol('f%d' % i)
            assignments.append((s, e))
            fx.append(s)
    eval_ops, eval_kinds = ops_of([e for _, e in assignments])
    steps, x = ldlt_steps(Mx, fx)
    solve_ops, solve_kinds = ops_of([e for _, e in steps])
    eval_ops_rt, eval_kinds_rt = ops_of([e for _, e in assignments], folded=True)
    solve_ops_rt, solve_kinds_rt = ops_of([e for _, e in steps], folded=True)
    assignments_all = assignments + steps

    # Input names -> C arrays.
    names = {T: sp.Symbol('t')}
    for i, s in enumerate(Q):
        names[s] = sp.Symbol('q[%d]' % (3 + i))
    for i, s in enumerate(U):
        names[s] = sp.Symbol('u[%d]' % i)
    from sympy.printing.c import C99CodePrinter
    printer = C99CodePrinter()
    body = []
    for s, e in assignments_all:
        body.append('    const double %s = %s;' % (s.name, printer.doprint(e.xreplace(names))))
    for i, e in enumerate(x):
        body.append('    udot[%d] = %s;' % (i, printer.doprint(e.xreplace(names))))
    timings['solve_and_print_s'] = time.perf_counter() - t2
    timings['total_s'] = time.perf_counter() - t0

    n_const_M = sum(1 for i in range(6) for j in range(i + 1) if MM[i, j].is_Number)
    stats = {
        'sympy': sp.__version__,
        'python': sys.version.split()[0],
        'what_is_counted': (
            "sympy.count_ops (visual=False) summed over the right-hand sides of the "
            "generated straight-line C: the cse replacements and the cse'd entries of "
            "M's lower triangle (the non-constant ones) and of f ('evaluate M and f'), "
            "plus the LDL^T factorization and the forward, diagonal and backward "
            "substitutions ('solve'). count_ops counts each binary +, -, *, / and each "
            "sin, cos, pow and negation as one; x**2 counts one POW (gcc emits x*x)."),
        'ops_before_cse': raw_ops,
        'ops_before_cse_by_kind': raw_kinds,
        'ops_evaluate_M_and_f': eval_ops,
        'ops_evaluate_M_and_f_by_kind': eval_kinds,
        'ops_ldlt_solve': solve_ops,
        'ops_ldlt_solve_by_kind': solve_kinds,
        'ops_total': eval_ops + solve_ops,
        'what_is_counted_runtime': (
            "the same count with each non-integer rational constant (5/4, 2/15, ...) "
            "taken as one number instead of a DIV: gcc folds 5.0/4.0 at compile time, "
            "so these DIVs are not executed. pow(x, 2) still counts one (one multiply)."),
        'ops_runtime_evaluate_M_and_f': eval_ops_rt,
        'ops_runtime_evaluate_M_and_f_by_kind': eval_kinds_rt,
        'ops_runtime_ldlt_solve': solve_ops_rt,
        'ops_runtime_ldlt_solve_by_kind': solve_kinds_rt,
        'ops_runtime_total': eval_ops_rt + solve_ops_rt,
        'n_cse_replacements': len(repl),
        'n_assignments': len(assignments_all),
        'M_lower_entries_constant': n_const_M,
        'M_constant_entries': {'%d,%d' % (i, j): str(MM[i, j])
                               for i in range(6) for j in range(i + 1) if MM[i, j].is_Number},
        'generation_time_s': {k: round(v, 3) for k, v in timings.items()},
        'parameters': {'M': 5.0, 'L': 1.0, 'ty0': C_PARAM_VALUES['TY0'], 'Wy': 1.5,
                       'tz0': C_PARAM_VALUES['TZ0'], 'Wz': 0.8},
    }

    header = (
        '/* Generated by scripts/sympy_codegen/space_robot.py (SymPy %s): do not edit. */\n'
        '#ifndef SPACE_ROBOT_SYMPY_H\n#define SPACE_ROBOT_SYMPY_H\n\n'
        '/* du/dt of the kane space robot (SPACE_ROBOT.md) with the crate\'s default\n'
        ' * parameters, at time t, q = (r_B in E, unit quaternion w, x, y, z),\n'
        ' * u = (v_B in E components, omega_B in B components).  q[0..2] are not read\n'
        ' * (no gravity); the quaternion is used as given (it must be unit). */\n'
        'void space_robot_udot_sympy(double t, const double q[7], const double u[6],\n'
        '                            double udot[6]);\n\n#endif\n' % sp.__version__)
    src = [
        '/* Generated by scripts/sympy_codegen/space_robot.py: do not edit.',
        ' * SymPy %s KanesMethod, sympy.cse, C99 printer; straight-line 6x6 LDL^T solve of' % sp.__version__,
        ' * M(q, t) du/dt = f(q, u, t).  Operation count (sympy count_ops): %d to evaluate' % eval_ops,
        ' * M and f after cse, %d for the solve, %d in all (%d before cse).' % (
            solve_ops, eval_ops + solve_ops, raw_ops),
        ' * M has %d constant entries in its lower triangle (folded into the solve). */' % n_const_M,
        '#include <math.h>',
        '#include "space_robot_sympy.h"',
        '',
        '#ifndef M_PI',
        '#define M_PI 3.14159265358979323846',
        '#endif',
        '',
    ]
    for k, v in C_PARAMS.items():
        src.append('static const double %s = %s;' % (k, v))
    src += ['',
            'void space_robot_udot_sympy(double t, const double q[7], const double u[6],',
            '                            double udot[6])',
            '{']
    src += body
    src += ['}', '']
    with open(os.path.join(outdir, 'space_robot_sympy.h'), 'w') as f:
        f.write(header)
    with open(os.path.join(outdir, 'space_robot_sympy.c'), 'w') as f:
        f.write('\n'.join(src))
    with open(os.path.join(outdir, 'space_robot_sympy_stats.json'), 'w') as f:
        json.dump(stats, f, indent=1)
        f.write('\n')
    print(json.dumps(stats, indent=1))


if __name__ == '__main__':
    main()
