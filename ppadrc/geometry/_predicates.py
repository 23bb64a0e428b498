"""Exact geometric predicates for floating-point input (numba kernels).

Determinant signs of matrices whose rows are differences ``a_r - b_r`` of float64 vectors are
computed exactly, for every finite input whose entries satisfy |a|, |b| <= 1 (callers rescale by
a power of two, see ``_scaling``): a floating-point filter with a rigorous error bound first,
and when the filter cannot decide, an exact evaluation that expands the determinant into
monomials, computes each product of doubles exactly as a floating-point expansion (Dekker's
two-product) and sums all terms exactly (Shewchuk/``math.fsum`` partials). The sign of a
non-overlapping expansion is the sign of its largest non-zero component.

Underflow. Products of tiny coordinates (e.g. 2**-600 next to 1) fall below the float64 range;
the predicates stay exact there:

* every filter bound carries an absolute term ``_UFLOW`` = 2**-1000 covering gradual underflow
  (each product that lands below 2**-1022 has an absolute error <= 2**-1075, later multiplied by
  entries <= 2 in magnitude: at most 24 such products of <= 4 factors, far below 2**-1000), and
  "all products are 0" is only trusted when every product has an exactly-zero factor;
* the exact evaluation multiplies the input coordinates directly when every non-zero entry is
  >= 2**-200 in magnitude (then every partial product of <= 4 factors is a multiple of
  2**-1008 and nothing underflows); otherwise it runs with extended exponents: each factor is
  split as mantissa * 2**e (``math.frexp``), mantissa products are exact expansions, and the
  exact sum keeps a separate int64 exponent per component (``_ext_add``), i.e. the same fsum
  algorithm over binary64 with an unbounded exponent range.

Differences a - b of entries <= 1 in magnitude never overflow; a difference rounds to 0 only
when it is exactly 0 (gradual underflow). ``det_sign_sum2`` gives the exact sign of a sum of two
determinants (points given as unevaluated sums c + delta of two doubles, see ``exact3d``).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numba import njit

_EPS = 2.0**-53
_SPLITTER = 134217729.0  # 2**27 + 1
_UFLOW = 2.0**-1000  # absolute error allowance of a filter for gradual underflow
_SAFE_MIN = 2.0**-200  # exact products of <= 4 entries >= this never underflow
# far-apart components: |y| < 2**-960 |x| cannot overlap x (and scaling y into x's frame
# would leave the normal range)
_EXT_GAP = -960


def _perm_tables(d: int) -> tuple[np.ndarray, np.ndarray]:
    perms = list(itertools.permutations(range(d)))
    signs = []
    for p in perms:
        inv = sum(1 for i in range(d) for j in range(i + 1, d) if p[i] > p[j])
        signs.append(-1.0 if inv % 2 else 1.0)
    return np.array(perms, dtype=np.int64), np.array(signs)


PERMS = {d: _perm_tables(d) for d in (1, 2, 3, 4)}


@njit(cache=True, inline="always")
def _two_prod(a, b):
    p = a * b
    c = _SPLITTER * a
    ahi = c - (c - a)
    alo = a - ahi
    c = _SPLITTER * b
    bhi = c - (c - b)
    blo = b - bhi
    err = alo * blo - (((p - ahi * bhi) - alo * bhi) - ahi * blo)
    return p, err


@njit(cache=True)
def exact_sum_sign(terms, nterms, partials):
    """Sign (-1, 0, 1) of the exact sum of ``terms[:nterms]`` (``partials`` is scratch).

    Exact for any doubles (two-sums are error-free also under gradual underflow)."""
    npart = 0
    for t in range(nterms):
        x = terms[t]
        i = 0
        for j in range(npart):
            y = partials[j]
            if abs(x) < abs(y):
                x, y = y, x
            hi = x + y
            lo = y - (hi - x)
            if lo != 0.0:
                partials[i] = lo
                i += 1
            x = hi
        partials[i] = x
        npart = i + 1
    for j in range(npart - 1, -1, -1):
        if partials[j] > 0.0:
            return 1
        if partials[j] < 0.0:
            return -1
    return 0


# ----------------------------------------------------------------------------------------------
# extended-exponent expansions: a component is (m, e) with m = 0 or 0.5 <= |m| < 1, value m 2**e
# ----------------------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _norm(v, e):
    if v == 0.0:
        return 0.0, 0
    mv, ev = math.frexp(v)
    return mv, e + ev


@njit(cache=True, inline="always")
def _ext_less(am, ae, bm, be):
    """|a| < |b| for normalised extended components."""
    if am == 0.0:
        return bm != 0.0
    if bm == 0.0:
        return False
    if ae != be:
        return ae < be
    return abs(am) < abs(bm)


@njit(cache=True)
def _ext_add(pm, pe, npart, xm, xe):
    """Add x = xm 2**xe to the non-overlapping partials (pm, pe)[:npart]; returns the new count.

    fsum's grow step with exact two-sums over an unbounded exponent range: components more than
    2**960 apart are kept as they are (hi = x, lo = y is the exact, correctly rounded split);
    otherwise y is scaled into x's frame (exact, it stays normal) and Dekker's fast two-sum is
    applied (error-free, also under gradual underflow)."""
    i = 0
    for j in range(npart):
        ym = pm[j]
        ye = pe[j]
        if _ext_less(xm, xe, ym, ye):
            xm, ym = ym, xm
            xe, ye = ye, xe
        if ym == 0.0:
            continue
        if ye - xe < _EXT_GAP:
            lm = ym
            le = ye
        else:
            yy = math.ldexp(ym, ye - xe)
            hi = xm + yy
            lo = yy - (hi - xm)
            lm, le = _norm(lo, xe)
            xm, xe = _norm(hi, xe)
        if lm != 0.0:
            pm[i] = lm
            pe[i] = le
            i += 1
    pm[i] = xm
    pe[i] = xe
    return i + 1


@njit(cache=True)
def _ext_sign(pm, npart):
    for j in range(npart - 1, -1, -1):
        if pm[j] > 0.0:
            return 1
        if pm[j] < 0.0:
            return -1
    return 0


# ----------------------------------------------------------------------------------------------
# exact determinant of A - B by expansion into monomials
# ----------------------------------------------------------------------------------------------


@njit(cache=True)
def _plain_safe(A, B, d):
    """Every non-zero entry of A, B has magnitude in [2**-200, 2]: the plain exact path cannot
    underflow or overflow."""
    for r in range(d):
        for c in range(d):
            a = abs(A[r, c])
            b = abs(B[r, c])
            if (a != 0.0 and (a < _SAFE_MIN or a > 2.0)) or (
                b != 0.0 and (b < _SAFE_MIN or b > 2.0)
            ):
                return False
    return True


@njit(cache=True)
def _det_terms(A, B, d, perms, psigns, sgn, terms, nt, prod, tmp):
    """Append the exact monomial expansion of sgn * det(A - B) to terms[nt:]; returns nt."""
    nperm = perms.shape[0]
    for p in range(nperm):
        for mask in range(1 << d):
            s = psigns[p] * sgn
            zero = False
            m = 1
            prod[0] = 1.0
            for r in range(d):
                c = perms[p, r]
                if (mask >> r) & 1:
                    f = B[r, c]
                    s = -s
                else:
                    f = A[r, c]
                if f == 0.0:
                    zero = True
                    break
                k = 0
                for q in range(m):
                    hi, lo = _two_prod(prod[q], f)
                    if lo != 0.0:
                        tmp[k] = lo
                        k += 1
                    tmp[k] = hi
                    k += 1
                for q in range(k):
                    prod[q] = tmp[q]
                m = k
            if zero:
                continue
            for q in range(m):
                terms[nt] = s * prod[q]
                nt += 1
    return nt


@njit(cache=True)
def _det_terms_ext(A, B, d, perms, psigns, sgn, pm, pe, npart, prod, tmp):
    """Add the exact monomials of sgn * det(A - B) to the extended partials; returns npart."""
    nperm = perms.shape[0]
    for p in range(nperm):
        for mask in range(1 << d):
            s = psigns[p] * sgn
            zero = False
            m = 1
            prod[0] = 1.0
            ex = 0
            for r in range(d):
                c = perms[p, r]
                if (mask >> r) & 1:
                    f = B[r, c]
                    s = -s
                else:
                    f = A[r, c]
                if f == 0.0:
                    zero = True
                    break
                fm, fe = math.frexp(f)
                ex += fe
                k = 0
                for q in range(m):
                    hi, lo = _two_prod(prod[q], fm)
                    if lo != 0.0:
                        tmp[k] = lo
                        k += 1
                    tmp[k] = hi
                    k += 1
                for q in range(k):
                    prod[q] = tmp[q]
                m = k
            if zero:
                continue
            for q in range(m):
                vm, ve = _norm(s * prod[q], ex)
                npart = _ext_add(pm, pe, npart, vm, ve)
    return npart


@njit(cache=True)
def _exact_det_sign(A, B, d, perms, psigns):
    """Exact sign of det(A - B) for d x d float64 matrices (expansion into monomials)."""
    return _exact_det_sign2(A, B, A, B, d, perms, psigns, np.bool_(False))


@njit(cache=True)
def _exact_det_sign2(A1, B1, A2, B2, d, perms, psigns, two):
    """Exact sign of det(A1 - B1) (+ det(A2 - B2) if ``two``)."""
    nperm = perms.shape[0]
    maxterms = nperm * (1 << d) * (1 << (d - 1)) * (2 if two else 1)
    prod = np.empty(1 << d)
    tmp = np.empty(1 << d)
    if _plain_safe(A1, B1, d) and (not two or _plain_safe(A2, B2, d)):
        terms = np.empty(maxterms)
        partials = np.empty(maxterms + 1)
        nt = _det_terms(A1, B1, d, perms, psigns, 1.0, terms, np.int64(0), prod, tmp)
        if two:
            nt = _det_terms(A2, B2, d, perms, psigns, 1.0, terms, nt, prod, tmp)
        return exact_sum_sign(terms, nt, partials)
    pm = np.zeros(maxterms + 1)
    pe = np.zeros(maxterms + 1, dtype=np.int64)
    npart = _det_terms_ext(A1, B1, d, perms, psigns, 1.0, pm, pe, np.int64(0), prod, tmp)
    if two:
        npart = _det_terms_ext(A2, B2, d, perms, psigns, 1.0, pm, pe, npart, prod, tmp)
    return _ext_sign(pm, npart)


@njit(cache=True, inline="always")
def _filter3(A, B):
    m00 = A[0, 0] - B[0, 0]
    m01 = A[0, 1] - B[0, 1]
    m02 = A[0, 2] - B[0, 2]
    m10 = A[1, 0] - B[1, 0]
    m11 = A[1, 1] - B[1, 1]
    m12 = A[1, 2] - B[1, 2]
    m20 = A[2, 0] - B[2, 0]
    m21 = A[2, 1] - B[2, 1]
    m22 = A[2, 2] - B[2, 2]
    a = m11 * m22
    b = m12 * m21
    c = m10 * m22
    e = m12 * m20
    f = m10 * m21
    g = m11 * m20
    det = m00 * (a - b) - m01 * (c - e) + m02 * (f - g)
    perm = (
        abs(m00) * (abs(a) + abs(b)) + abs(m01) * (abs(c) + abs(e)) + abs(m02) * (abs(f) + abs(g))
    )
    return det, perm


@njit(cache=True, inline="always")
def _filter4(A, B):
    m00 = A[0, 0] - B[0, 0]
    m01 = A[0, 1] - B[0, 1]
    m02 = A[0, 2] - B[0, 2]
    m03 = A[0, 3] - B[0, 3]
    m10 = A[1, 0] - B[1, 0]
    m11 = A[1, 1] - B[1, 1]
    m12 = A[1, 2] - B[1, 2]
    m13 = A[1, 3] - B[1, 3]
    m20 = A[2, 0] - B[2, 0]
    m21 = A[2, 1] - B[2, 1]
    m22 = A[2, 2] - B[2, 2]
    m23 = A[2, 3] - B[2, 3]
    m30 = A[3, 0] - B[3, 0]
    m31 = A[3, 1] - B[3, 1]
    m32 = A[3, 2] - B[3, 2]
    m33 = A[3, 3] - B[3, 3]
    # Laplace expansion along the first two rows (2x2 minors times complementary minors)
    x0, y0 = m00 * m11, m01 * m10
    x1, y1 = m00 * m12, m02 * m10
    x2, y2 = m00 * m13, m03 * m10
    x3, y3 = m01 * m12, m02 * m11
    x4, y4 = m01 * m13, m03 * m11
    x5, y5 = m02 * m13, m03 * m12
    u0, v0 = m20 * m31, m21 * m30
    u1, v1 = m20 * m32, m22 * m30
    u2, v2 = m20 * m33, m23 * m30
    u3, v3 = m21 * m32, m22 * m31
    u4, v4 = m21 * m33, m23 * m31
    u5, v5 = m22 * m33, m23 * m32
    det = (
        (x0 - y0) * (u5 - v5)
        - (x1 - y1) * (u4 - v4)
        + (x2 - y2) * (u3 - v3)
        + (x3 - y3) * (u2 - v2)
        - (x4 - y4) * (u1 - v1)
        + (x5 - y5) * (u0 - v0)
    )
    perm = (
        (abs(x0) + abs(y0)) * (abs(u5) + abs(v5))
        + (abs(x1) + abs(y1)) * (abs(u4) + abs(v4))
        + (abs(x2) + abs(y2)) * (abs(u3) + abs(v3))
        + (abs(x3) + abs(y3)) * (abs(u2) + abs(v2))
        + (abs(x4) + abs(y4)) * (abs(u1) + abs(v1))
        + (abs(x5) + abs(y5)) * (abs(u0) + abs(v0))
    )
    return det, perm


@njit(cache=True)
def _filter_generic(A, B, d, perms, psigns):
    det = 0.0
    perm = 0.0
    for p in range(perms.shape[0]):
        t = psigns[p]
        for r in range(d):
            c = perms[p, r]
            t *= A[r, c] - B[r, c]
        det += t
        perm += abs(t)
    return det, perm


@njit(cache=True, inline="always")
def _filter(A, B, d, perms, psigns):
    if d == 3:
        return _filter3(A, B)
    if d == 4:
        return _filter4(A, B)
    return _filter_generic(A, B, d, perms, psigns)


@njit(cache=True)
def _products_vanish(A, B, d, perms):
    """Every product of the Leibniz expansion of det(A - B) has an exactly-zero factor."""
    for p in range(perms.shape[0]):
        has_zero = False
        for r in range(d):
            c = perms[p, r]
            if A[r, c] == B[r, c]:
                has_zero = True
                break
        if not has_zero:
            return False
    return True


@njit(cache=True)
def _equal_rows(A, B, d):
    for r in range(d):
        for q in range(r + 1, d):
            same = True
            for c in range(d):
                if A[r, c] != A[q, c] or B[r, c] != B[q, c]:
                    same = False
                    break
            if same:
                return True
    return False


@njit(cache=True)
def det_sign(A, B, d, perms, psigns):
    """Exact sign of det(A - B) (rows a_r - b_r), filtered: fast when not near-degenerate.

    Requires |A|, |B| <= 1 entrywise (power-of-two scaled input; unit rows allowed). Filter:
    the float determinant and the permanent P of |A - B| (sum of the absolute values of all d!
    products); the rounding error of the float evaluation is below (4d + 2 d! + 4) eps P
    (entry subtraction, d - 1 multiplications per product, the additions) plus ``_UFLOW`` for
    gradual underflow, else exact."""
    det, perm = _filter(A, B, d, perms, psigns)
    bound = (4.0 * d + 2.0 * perms.shape[0] + 4.0) * _EPS * perm + _UFLOW
    if det > bound:
        return 1
    if det < -bound:
        return -1
    if perm == 0.0 and _products_vanish(A, B, d, perms):
        return 0  # every product has a factor a - b that is exactly 0
    if _equal_rows(A, B, d):
        return 0  # two identical rows (same a and b)
    return _exact_det_sign(A, B, d, perms, psigns)


@njit(cache=True)
def det_sign_sum2(A1, B1, A2, B2, d, perms, psigns):
    """Exact sign of det(A1 - B1) + det(A2 - B2) (same requirements as ``det_sign``).

    Used for points given as unevaluated sums c + delta of two doubles: a determinant that is
    linear in one row splits into the row c - b and the row delta - 0."""
    d1, p1 = _filter(A1, B1, d, perms, psigns)
    d2, p2 = _filter(A2, B2, d, perms, psigns)
    det = d1 + d2
    # each filter errs by <= c eps P_i + _UFLOW; the final addition by <= eps |d1 + d2|, and
    # |d_i| <= (1 + c eps) P_i
    bound = (4.0 * d + 2.0 * perms.shape[0] + 8.0) * _EPS * (p1 + p2) + 2.0 * _UFLOW
    if det > bound:
        return 1
    if det < -bound:
        return -1
    if p1 == 0.0 and p2 == 0.0 and _products_vanish(A1, B1, d, perms):
        if _products_vanish(A2, B2, d, perms):
            return 0
    return _exact_det_sign2(A1, B1, A2, B2, d, perms, psigns, np.bool_(True))


@njit(cache=True)
def _orient2d_exact(ax, ay, bx, by, zx, zy):
    if (ax == bx and ay == by) or (ax == zx and ay == zy) or (bx == zx and by == zy):
        return 0
    vals = (ax, ay, bx, by, zx, zy)
    safe = True
    for v in vals:
        a = abs(v)
        if a != 0.0 and (a < _SAFE_MIN or a > 2.0):
            safe = False
    if not safe:
        A = np.empty((2, 2))
        B = np.empty((2, 2))
        A[0, 0] = ax
        A[0, 1] = ay
        A[1, 0] = bx
        A[1, 1] = by
        B[0, 0] = zx
        B[0, 1] = zy
        B[1, 0] = zx
        B[1, 1] = zy
        perms, psigns = _P2, _S2
        return _exact_det_sign(A, B, 2, perms.copy(), psigns.copy())
    # exact: ax*by - ax*zy - zx*by - ay*bx + ay*zx + zy*bx  (zx*zy cancels)
    terms = np.empty(12)
    partials = np.empty(13)
    k = 0
    for s, u, v in (
        (1.0, ax, by),
        (-1.0, ax, zy),
        (-1.0, zx, by),
        (-1.0, ay, bx),
        (1.0, ay, zx),
        (1.0, zy, bx),
    ):
        hi, lo = _two_prod(u, v)
        terms[k] = s * hi
        terms[k + 1] = s * lo
        k += 2
    return exact_sum_sign(terms, k, partials)


_P2, _S2 = PERMS[2]


@njit(cache=True, inline="always")
def orient2d(ax, ay, bx, by, zx, zy):
    """Exact sign of det[[ax - zx, ay - zy], [bx - zx, by - zy]] (cross(a - z, b - z)).

    Requires |coordinates| <= 1 (power-of-two scaled input)."""
    dax = ax - zx
    day = ay - zy
    dbx = bx - zx
    dby = by - zy
    l = dax * dby
    r = day * dbx
    det = l - r
    bound = (3.0 + 16.0 * _EPS) * _EPS * (abs(l) + abs(r)) + _UFLOW
    if det > bound:
        return 1
    if det < -bound:
        return -1
    if (dax == 0.0 or dby == 0.0) and (day == 0.0 or dbx == 0.0):
        return 0  # both products have an exactly-zero factor
    return _orient2d_exact(ax, ay, bx, by, zx, zy)


_O3BOUND = (7.0 + 56.0 * _EPS) * _EPS  # Shewchuk's orient3d error bound A


@njit(cache=True, inline="always")
def orient3_filter(adx, ady, adz, bdx, bdy, bdz, cdx, cdy, cdz):
    """Filtered sign of det[a; b; c] of rounded differences of inputs (|inputs| <= 1): 1 / -1,
    0 (exact zero: every product has an exactly-zero factor) or 2 (undecided; use the exact
    predicate). Shewchuk's orient3d bound plus ``_UFLOW`` for gradual underflow."""
    bdxcdy = bdx * cdy
    cdxbdy = cdx * bdy
    cdxady = cdx * ady
    adxcdy = adx * cdy
    adxbdy = adx * bdy
    bdxady = bdx * ady
    det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady)
    perm = (
        (abs(bdxcdy) + abs(cdxbdy)) * abs(adz)
        + (abs(cdxady) + abs(adxcdy)) * abs(bdz)
        + (abs(adxbdy) + abs(bdxady)) * abs(cdz)
    )
    bound = _O3BOUND * perm + _UFLOW
    if det > bound:
        return 1
    if det < -bound:
        return -1
    if perm == 0.0:
        if (
            (adz == 0.0 or bdx == 0.0 or cdy == 0.0)
            and (adz == 0.0 or cdx == 0.0 or bdy == 0.0)
            and (bdz == 0.0 or cdx == 0.0 or ady == 0.0)
            and (bdz == 0.0 or adx == 0.0 or cdy == 0.0)
            and (cdz == 0.0 or adx == 0.0 or bdy == 0.0)
            and (cdz == 0.0 or bdx == 0.0 or ady == 0.0)
        ):
            return 0
    return 2
