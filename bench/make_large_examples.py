"""Build the three large example domains (b = 14, 16, 20) from their parametric formulas.

    python bench/make_large_examples.py            # writes paramopt/examples/{blade_passage,gear_tooth,ship}.json
    python bench/make_large_examples.py --check    # exit 1 if a written file differs from what it builds

The shapes and their dimensions are documented in ``paramopt/examples/LARGE.md``.
Every segment is a quadratic B-spline with 5 control points (knots 0,0,0,1/3,2/3,1,1,1,
the space of the paper's examples).  Straight segments are exact (control points at
the Greville abscissae); curved ones are least-squares fits of 400 points of the
exact curve with both end points and both end tangent directions kept, so a joint
that is tangent in the real shape stays exactly tangent (a G1 joint, non-convex by
§2.1).  The largest fitting error of each segment is printed.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from paramopt.geometry.spline import SplineSpace

OUT = Path(__file__).resolve().parents[1] / "paramopt" / "examples"
DEGREE, N_CTRL = 2, 5
KNOTS = ["0", "0", "0", "1/3", "2/3", "1", "1", "1"]
WEIGHTS = {"length": 0, "uniformity": 0.1, "orthogonality": 0.1, "skewness": 0, "area": 2}
INITIAL = {"length": 1, "uniformity": 1}
SPACE = SplineSpace.uniform(DEGREE, N_CTRL)
GREVILLE = np.array([0.0, 1 / 6, 1 / 2, 5 / 6, 1.0])  # of the knots above


def line(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return (1 - GREVILLE[:, None]) * a + GREVILLE[:, None] * b, 0.0


def curve(points, t0, t1):
    """Control points fitting ``points`` (m, 2): ends kept, end tangent directions ``t0``, ``t1``
    (the exact ones of the curve, so that tangent joints stay exactly tangent)."""
    P = np.asarray(points, float)
    chord = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))]
    x = chord / chord[-1]
    t0, t1 = np.asarray(t0, float), np.asarray(t1, float)
    t0, t1 = t0 / np.linalg.norm(t0), t1 / np.linalg.norm(t1)
    B = SPACE.basis(x)
    # unknowns: alpha (C1 = P0 + alpha t0), beta (C3 = Pm - beta t1), C2 (2 values)
    fixed = np.outer(B[:, 0] + B[:, 1], P[0]) + np.outer(B[:, 3] + B[:, 4], P[-1])
    rhs = (P - fixed).T.reshape(-1)
    A = np.zeros((2 * len(x), 4))
    for d in range(2):
        rows = slice(d * len(x), (d + 1) * len(x))
        A[rows, 0] = B[:, 1] * t0[d]
        A[rows, 1] = -B[:, 3] * t1[d]
        A[rows, 2 + d] = B[:, 2]
    alpha, beta, cx, cy = np.linalg.lstsq(A, rhs, rcond=None)[0]
    C = np.array([P[0], P[0] + alpha * t0, [cx, cy], P[-1] - beta * t1, P[-1]])
    dense = SPACE.basis(np.linspace(0, 1, 4001)) @ C
    err = float(max(np.min(np.linalg.norm(dense - q, axis=1)) for q in P))  # distance of each point from the curve
    return C, err


def arc_points(center, r, a0, a1, n=400):
    t = np.linspace(a0, a1, n)
    return np.c_[center[0] + r * np.cos(t), center[1] + r * np.sin(t)]


def arc(center, r, a0, a1):
    """A circular arc from angle ``a0`` to ``a1``, fitted (exact end tangents)."""
    turn = math.copysign(math.pi / 2, a1 - a0)
    return curve(arc_points(center, r, a0, a1), unit(a0 + turn), unit(a1 + turn))


def unit(angle):
    return np.array([math.cos(angle), math.sin(angle)])


# --------------------------------------------------------------- blade passage
def blade_passage():
    """Linear turbine cascade: the passage between two neighbouring blades (b = 14)."""
    c, s = 60.0, 45.0                                  # chord length (LE to TE), pitch, mm
    beta1, beta2 = math.radians(25), math.radians(-55)  # inlet and exit metal angles
    stagger = math.radians(-22)
    r_le, h_te, bump = 2.0, 0.9, 6.0                   # LE circle radius, TE half-thickness, thickness hump
    L, T = np.zeros(2), c * unit(stagger)
    # quadratic Bezier camber line with the metal angles at its ends
    M = np.array([[math.cos(beta1), -math.cos(beta2)], [math.sin(beta1), -math.sin(beta2)]])
    lam = np.linalg.solve(M, T - L)
    K = L + lam[0] * unit(beta1)
    u = np.linspace(0, 1, 401)[:, None]
    C = (1 - u) ** 2 * L + 2 * u * (1 - u) * K + u ** 2 * T
    dC = 2 * (1 - u) * (K - L) + 2 * u * (T - K)
    tang = dC / np.linalg.norm(dC, axis=1, keepdims=True)
    nrm = np.c_[-tang[:, 1], tang[:, 0]]
    uu = u[:, 0]
    h = r_le + (h_te - r_le) * (3 * uu ** 2 - 2 * uu ** 3) + bump * np.sin(math.pi * uu) ** 2 * (1 - 0.5 * uu)
    ss, ps = C + h[:, None] * nrm, C - h[:, None] * nrm
    up = np.array([0.0, s])
    half = 200
    t0, n0, t1 = tang[0], nrm[0], tang[-1]
    stag = L - r_le * t0
    a_stag, a_n = math.atan2(-t0[1], -t0[0]), math.atan2(n0[1], n0[0])
    d_ss, d_ps = ss[half + 1] - ss[half - 1], ps[half + 1] - ps[half - 1]  # tangents at the split
    x_in, x_out = stag[0] - 0.5 * c, T[0] + 0.6 * c
    inlet0 = stag + (x_in - stag[0]) / t0[0] * t0
    wake_end = T + (x_out - T[0]) / t1[0] * t1
    segs = [
        line(inlet0, stag),                                        # 1 periodic line upstream (lower)
        (arc(L, r_le, a_stag, a_stag - math.pi / 2)),         # 2 leading-edge circle, suction side quarter
        curve(ss[:half + 1], t0, d_ss),                            # 3 suction side, front half
        curve(ss[half:], d_ss, ss[-1] - ss[-2]),                   # 4 suction side, rear half
        line(ss[-1], T),                                           # 5 blunt trailing edge, upper half
        line(T, wake_end),                                         # 6 periodic line downstream (lower)
        line(wake_end, wake_end + up),                             # 7 outlet
        line(wake_end + up, T + up),                               # 8 periodic line downstream (upper)
        line(T + up, ps[-1] + up),                                 # 9 blunt trailing edge, lower half (next blade)
        curve(ps[half:][::-1] + up, ps[-2] - ps[-1], -d_ps),       # 10 pressure side, rear half
        curve(ps[:half + 1][::-1] + up, -d_ps, -t0),               # 11 pressure side, front half
        (arc(L + up, r_le, a_n + math.pi, a_n + math.pi / 2)),               # 12 leading-edge circle, pressure side quarter
        line(stag + up, inlet0 + up),                              # 13 periodic line upstream (upper)
        line(inlet0 + up, inlet0),                                 # 14 inlet
    ]
    assert np.allclose(segs[1][0][-1], ss[0]) and np.allclose(segs[11][0][0], ps[0] + up)
    return segs, {
        "name": "blade_passage",
        "description": "Linear turbine cascade: the flow passage between two neighbouring blades with "
                       "leading-edge circles and blunt trailing edges, bounded by periodic lines, inlet and outlet",
        "units": "mm",
    }


# ----------------------------------------------------------------- gear tooth
def involute_angle(r_b, r):
    """inv(alpha) at radius r: the polar angle of the involute of the base circle."""
    a = math.acos(r_b / r)
    return math.tan(a) - a


def gear_tooth():
    """A two-tooth sector of a spur gear, from gap centre to gap centre, down to the bore (b = 16)."""
    m, z, alpha = 4.0, 20, math.radians(20)         # module mm, teeth, pressure angle
    r_p = m * z / 2
    r_b, r_a, r_f = r_p * math.cos(alpha), r_p + m, r_p - 1.25 * m
    rho = 0.25 * m                                  # root fillet radius
    r_i = 25.0                                      # bore radius
    pitch = 2 * math.pi / z
    psi_p = math.pi / (2 * z)                       # half tooth thickness angle at the pitch circle
    psi = lambda r: psi_p + involute_angle(r_b, r_p) - involute_angle(r_b, r) if r > r_b else psi_b  # noqa: E731
    psi_b = psi_p + involute_angle(r_b, r_p)
    delta = math.asin(rho / (r_f + rho))
    foot_r = math.sqrt((r_f + rho) ** 2 - rho ** 2)  # the fillet touches the radial flank here

    def tooth(centre):
        """Right fillet, right flank, tip, left flank, left fillet of the tooth at angle ``centre``
        (each a fitted segment), and the angles where the fillets meet the root circle."""
        th_r, th_l = centre - psi_b, centre + psi_b
        rr = np.r_[np.linspace(foot_r, r_b, 40, endpoint=False), np.linspace(r_b, r_a, 400)]
        right = np.c_[rr * np.cos(centre - np.array([psi(r) for r in rr])),
                      rr * np.sin(centre - np.array([psi(r) for r in rr]))]
        left = np.c_[rr * np.cos(centre + np.array([psi(r) for r in rr])),
                     rr * np.sin(centre + np.array([psi(r) for r in rr]))][::-1]
        fc_r, fc_l = (r_f + rho) * unit(th_r - delta), (r_f + rho) * unit(th_l + delta)
        a_r = math.atan2(-fc_r[1], -fc_r[0])        # fillet (clockwise around its centre) from the root circle
        a_l = th_l - math.pi / 2                    # left fillet: from the flank foot
        tip0 = math.atan2(right[-1, 1], right[-1, 0])
        tip1 = math.atan2(left[0, 1], left[0, 0])
        segs = [
            arc(fc_r, rho, a_r, a_r - (math.pi / 2 - delta)),                                   # fillet (right)
            curve(right, unit(th_r), right[-1] - right[-2]),                                    # flank (right)
            arc((0, 0), r_a, tip0, tip1),                                                       # tip circle
            curve(left, left[1] - left[0], -unit(th_l)),                                        # flank (left)
            arc(fc_l, rho, a_l, a_l - (math.pi / 2 - delta)),                                   # fillet (left)
        ]
        return segs, th_r - delta, th_l + delta

    c1, c2 = math.pi / 2 - pitch / 2, math.pi / 2 + pitch / 2
    t1, r1, l1 = tooth(c1)
    t2, r2, l2 = tooth(c2)
    side_r, side_l = math.pi / 2 - pitch, math.pi / 2 + pitch   # gap centres
    segs = [
        line(r_i * unit(side_r), r_f * unit(side_r)),                # 1 sector side (right), radial
        arc((0, 0), r_f, side_r, r1),                                # 2 root circle
        *t1,                                                         # 3-7 fillet, flank, tip, flank, fillet
        arc((0, 0), r_f, l1, r2),                                    # 8 root circle between the teeth
        *t2,                                                         # 9-13 fillet, flank, tip, flank, fillet
        arc((0, 0), r_f, l2, side_l),                                # 14 root circle
        line(r_f * unit(side_l), r_i * unit(side_l)),                # 15 sector side (left), radial
        arc((0, 0), r_i, side_l, side_r),                            # 16 bore
    ]
    return segs, {
        "name": "gear_tooth",
        "description": "Two-tooth sector of a spur gear (module 4 mm, 20 teeth, 20 deg pressure angle), from gap "
                       "centre to gap centre, down to the bore: involute flanks (radial below the base circle), "
                       "root fillets, root, tip and bore circles",
        "units": "mm",
    }


# ------------------------------------------------------------------------ ship
X_SCALE = 0.35  # the profile drawn on a 104 m grid, compressed lengthwise to the proportions of a tug (36.4 m)

def ship():
    """Side profile of a small cargo ship: bulbous bow, forecastle, deckhouse, funnel, transom (b = 20)."""
    def bez(P0, P1, P2, P3, n=400):
        """A cubic Bezier curve, fitted (its end tangents are P1 - P0 and P3 - P2)."""
        t = np.linspace(0, 1, n)[:, None]
        P = (1 - t) ** 3 * P0 + 3 * t * (1 - t) ** 2 * P1 + 3 * t ** 2 * (1 - t) * P2 + t ** 3 * P3
        return curve(P, P1 - P0, P3 - P2)

    A = lambda x, y: np.array([X_SCALE * x, y], float)  # noqa: E731
    keel_aft, keel_fwd, nose, neck = A(10, 0), A(88, 0), A(102.5, 3), A(99.5, 5.5)
    stem_top, skeg_top, transom_low = A(104, 14), A(7, 3), A(1, 6)
    segs = [
        line(keel_aft, keel_fwd),                                                 # 1 keel
        (bez(keel_fwd, A(95, 0), A(102.5, 1.0), nose)),                      # 2 bulb, lower
        (bez(nose, A(102.5, 5), A(101, 5.3), neck)),                         # 3 bulb, upper, into the neck
        line(neck, stem_top),                                                     # 4 stem
        line(stem_top, A(84, 14)),                                                # 5 forecastle deck
        line(A(84, 14), A(84, 11)),                                               # 6 forecastle break
        line(A(84, 11), A(30, 11)),                                               # 7 main deck
        line(A(30, 11), A(30, 20)),                                               # 8 deckhouse front
        line(A(30, 20), A(22, 20)),                                               # 9 wheelhouse roof
        line(A(22, 20), A(22, 17)),                                               # 10 wheelhouse aft wall
        line(A(22, 17), A(18, 17)),                                               # 11 boat deck
        line(A(18, 17), A(16, 25)),                                               # 12 funnel front
        line(A(16, 25), A(12, 25)),                                               # 13 funnel top
        line(A(12, 25), A(10.5, 17)),                                             # 14 funnel aft
        line(A(10.5, 17), A(8, 17)),                                              # 15 deckhouse roof, aft
        line(A(8, 17), A(8, 11)),                                                 # 16 deckhouse aft wall
        line(A(8, 11), A(0, 11)),                                                 # 17 poop deck
        line(A(0, 11), transom_low),                                              # 18 transom
        (bez(transom_low, A(3, 5.2), A(5, 5), skeg_top)),                    # 19 stern counter
        line(skeg_top, keel_aft),                                                 # 20 skeg
    ]
    return segs, {
        "name": "ship",
        "description": "Side profile of a small ship (36.4 m, a cargo ship profile compressed lengthwise): bulbous "
                       "bow, raked stem, forecastle, main deck, deckhouse with wheelhouse, funnel, poop deck, transom, "
                       "stern counter and skeg",
        "units": "m",
    }


# ----------------------------------------------------------------------- files
def corner_groups(flags):
    """The authors' corner_groups of the geometry's flags (the last corner convex)."""
    assert not flags[-1]
    groups, run = [], 1
    for f in flags:
        if f:
            run += 1
        else:
            groups.append(run)
            run = 1
    return groups


def build(maker):
    from paramopt.geometry.corners import nonconvex_from_geometry
    from paramopt.io.geometry_json import read_boundary
    from pagenum.theory.fewest import fewest_patches

    segs, meta = maker()
    ctrl = [np.round(C, 9) for C, _ in segs]
    for k in range(len(ctrl)):  # consecutive segments share their end point exactly
        ctrl[k][-1] = ctrl[(k + 1) % len(ctrl)][0]
    B = read_boundary({"segments": [C.tolist() for C in ctrl], "degree": DEGREE, "knots": KNOTS})
    flags = nonconvex_from_geometry(B)
    p_min = fewest_patches(flags)[0]
    data = {"name": meta["name"], "description": meta["description"],
            "source": "built by bench/make_large_examples.py, see paramopt/examples/LARGE.md",
            "units": meta["units"], "degree": DEGREE, "knots": KNOTS,
            "segments": [C.tolist() for C in ctrl], "orientation": "ccw", "scale_to_square": None,
            "corner_groups": corner_groups(flags), "p_max": P_MAX[meta["name"]], "weights": WEIGHTS,
            "initial_weights": INITIAL}
    info = {"b": B.b, "area": B.area, "pattern": "".join("N" if f else "C" for f in flags), "p_min": p_min,
            "fit_errors": [round(e, 6) for _, e in segs]}
    return data, info


MAKERS = (blade_passage, gear_tooth, ship)
P_MAX = {"blade_passage": 10, "gear_tooth": 10, "ship": 14}  # as large as the local search handles in minutes


def text(data):
    return json.dumps(data, indent=1) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the written files instead of writing")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    differ = []
    for maker in MAKERS:
        data, info = build(maker)
        path = args.out / f"{data['name']}.json"
        print(f"{data['name']}: b = {info['b']}, area {info['area']:.4g} {data['units']}^2, corners "
              f"{info['pattern']}, fewest patches {info['p_min']}, largest fitting error "
              f"{max(info['fit_errors']):.2e} {data['units']}")
        if args.check:
            if not path.exists() or path.read_text(encoding="utf-8") != text(data):
                differ.append(path.name)
        else:
            path.write_text(text(data), encoding="utf-8")
    if differ:
        print("differ from what the script builds:", ", ".join(differ))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
