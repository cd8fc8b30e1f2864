"""Newmark-beta time stepping of the coupled vehicle-bridge system
(thesis Fig. 2.3, Sections 2.4.1, 3.4.1, 4.4.1), compiled with numba.

Unknowns: bridge modal coordinates ``q`` (mass-normalised modes, so
``M_b = I``, ``C_b = diag(2 zeta omega)``, ``K_b - K_G = diag(omega^2)``,
Eq. 2.8) and vehicle DOFs ``Z`` (Eq. 2.17).  Axle ``k`` at step ``n`` has
mode values ``phi[n, k]`` and slopes ``dphi[n, k]`` (zero off the bridge), and
the road elevation without the dynamic deflection ``u0[n, k]`` (initial
deflection + roughness) with its time derivative ``du0[n, k]``.  The road
under the axle is ``u = u0 + phi.q``, ``u' = du0 + phi.q' + v dphi.q`` (the
``v dw/dx`` term of a moving contact), and the contact force on the bridge

    F_k = kc_k (a_k.Z - u_k) + cc_k (a_k.Z' - u_k') - Ws_k .

Two schemes:

``coupled``
    Bridge and vehicles are one system ``M X'' + C(t) X' + K(t) X = F(t)``
    at every step (contact terms in ``C`` and ``K``), solved exactly (vehicle
    DOFs eliminated, Woodbury on the diagonal-plus-low-rank bridge block);
    no iteration.
``iterative``
    The thesis's uncoupled scheme: at every step the vehicle is advanced
    with the bridge's current estimate under the wheels, the contact forces
    are applied to the bridge, and the two are iterated until the change of
    the bridge deflection under the wheels (Eq. 2.20), the change of the
    contact forces and of the modal state, and the equilibrium residual are
    all within ``tol`` (Eq. 2.20 alone passes wrong forces for stiff tires).

Kernel arguments come in groups (tuples of arrays): ``bridge = (omega2,
cb)`` the modal stiffness and damping diagonals, ``vehicle = (Mv, Cv, Kv,
A, kc, cc, Ws)``, ``axles = (phi, dphi, u0, du0)``, the speed ``v``, the
Newmark constants ``k``, ``state0 = (X0, Xd0, Xdd0)`` and the histories
``out = (q, qd, qdd, Z, Zd, Zdd, F)`` that the kernel fills; the coupled
kernel :func:`run_convoy` also takes ``blocks``, which DOFs and axles belong
to which vehicle (the vehicles are solved block by block).

Speed: the small per-step helpers are compiled with ``inline="always"`` (the iterative
scheme's ``_road``, ``_vehicle_step``, ``_contact_forces`` and ``_equilibrium_ok`` are called).
numba does not let LLVM inline calls between compiled functions (each call
passes its arrays as structs), and the small per-step helpers cost more than
their arithmetic: inlining them, and writing the histories with explicit
loops instead of row assignments, took the Chapter 3 coupled run at
dt = 1e-4 from 8.1 ms to 2.9 ms with bitwise-identical results (the order of
the floating-point operations is unchanged; ``python3 -m bvi_lib bench``).
The two kernels run without the GIL (``nogil=True``: they touch no Python
object), so independent crossings can step in threads of one process
(:class:`bvi_lib.analysis.pass_batch.PassBatch` does, one per core).

Steps: the body of a time step is a named function, :func:`coupled_step` and
:func:`iterative_step` (inlined into the kernels, so no call cost; each is tested on a
hand-computed one-DOF step in ``tests/test_newmark_step.py``).  All compiled code stays
in this one module on purpose: numba's disk cache is keyed on the source file of the
kernel only, so a step function moved to another module could change while the kernel
loaded from the cache kept the old, inlined step (checked with numba 0.68.1: editing an
``inline="always"`` callee in a second file left the cached caller's result unchanged;
the same holds for the compiler pass below, which is why it lives here too).

Reference counts: numba gives every copy of an array its own reference.  Inlining a step
copies each array it is given (``phi = kernel_phi`` for a parameter, ``M, C, K = bridge``
for a tuple), inside the step loop, and LLVM's ``refprune`` removes an incref/decref pair
only when no other decref lies between the two and the decref post-dominates the incref or
follows within 15 basic blocks on every path, which the copies of a step of hundreds of
blocks never meet: the named steps alone kept ~44 increfs per step in the coupled kernel
and were 1.4-3x slower (branch i26step).  The kernels are therefore compiled with
:class:`KernelCompiler`, numba's pipeline plus :class:`ForwardStepArguments`, which makes
the inlined step read the kernel's own arrays: no reference count is left in either step
loop (``tests/test_newmark_step.py`` checks the compiled IR).  Kernels alone, interleaved
in one process on the same arguments, best of 40 (2-core Xeon 2.60 GHz, load 7-10), inline
bodies before -> named steps: coupled quarter car (10 modes, 12001 steps) 3.29 -> 3.05 ms,
9-car convoy (direct solve, 4 modes) 3.14 -> 3.19 ms, iterative quarter car 12.1 -> 7.6 ms
(that kernel had 31 increfs per step before); results bitwise equal.

Newmark constants: ``gamma = 1/2``, ``beta = 1/4`` (average acceleration),
total (not incremental) form, so time-varying matrices are exact at
``t_{n+1}``.  Signs: see :mod:`bvi_lib.model.vehicles` and :mod:`bvi_lib.model.bridge`.
"""
from __future__ import annotations

from collections import Counter

import numpy as np
from numba import njit
from numba.core import ir
from numba.core.analysis import compute_cfg_from_blocks
from numba.core.compiler import CompilerBase, DefaultPassBuilder
from numba.core.compiler_machinery import FunctionPass, register_pass
from numba.core.ir_utils import build_definitions, replace_vars_inner, replace_vars_stmt
from numba.core.untyped_passes import InlineInlinables

#: Status codes returned by the kernels.
OK, DIVERGED, NOT_CONVERGED = 0, 1, 2


# ---------------------------------------------------------------------------------------------
# Compiling the kernels: the inlined steps use the kernel's own arrays (no reference count per step)
# ---------------------------------------------------------------------------------------------

def _assigned_once(blocks):
    """``{name: (block label, value, target)}`` of the variables of numba IR `blocks` that have
    exactly one assignment statement."""
    count, found = Counter(), {}
    for label, block in blocks.items():
        for stmt in block.body:
            if isinstance(stmt, ir.Assign):
                count[stmt.target.name] += 1
                found[stmt.target.name] = (label, stmt.value, stmt.target)
    return {name: d for name, d in found.items() if count[name] == 1}


def _is_item(value):
    """True for ``t[i]`` with a constant non-negative int ``i`` (numba's static_getitem)."""
    return (isinstance(value, ir.Expr) and value.op == "static_getitem" and isinstance(value.index, int)
            and not isinstance(value.index, bool) and value.index >= 0)


def _tuple_source(name, once):
    """What the tuple variable `name` always is, following aliases and at most one unpacking
    (``exhaust_iter``): ``("items", item variables, count)`` for a ``build_tuple``, otherwise
    ``("var", variable, count)``; ``count`` is the unpacking's length (None without one)."""
    count, seen = None, set()
    while name in once and name not in seen:
        seen.add(name)
        value = once[name][1]
        if isinstance(value, ir.Var):
            name = value.name
        elif isinstance(value, ir.Expr) and value.op == "exhaust_iter" and count is None:
            name, count = value.value.name, value.count
        elif isinstance(value, ir.Expr) and value.op == "build_tuple":
            return "items", value.items, count
        else:
            break
    return "var", name, count


def _equal_to(name, once, unpacked):
    """The variable that `name` (assigned once) is a copy of -- an alias, an item of a built
    tuple, or the same item of a tuple the kernel unpacked outside its loops -- or None."""
    value = once[name][1]
    if isinstance(value, ir.Var):
        return value.name
    if _is_item(value):
        kind, src, count = _tuple_source(value.value.name, once)
        if kind == "items" and count in (None, len(src)) and value.index < len(src):
            return src[value.index].name
        if kind == "var" and unpacked.get((src, value.index, count), name) != name:
            return unpacked[(src, value.index, count)]
    return None


def _forwarding(blocks):
    """``{variable: the variable it always equals}`` for the copies (aliases, tuple items) whose
    chain of single assignments ends at a variable assigned once outside every loop.

    Such a root is assigned at most once per call and never changes after, and every copy is
    made after it, so reading the root in place of the copy reads the same value everywhere."""
    once = _assigned_once(blocks)
    loops = compute_cfg_from_blocks(blocks).loops().values()
    in_loop = set().union(*(loop.body for loop in loops))
    unpacked = {}                                # (tuple, index, count) -> item unpacked outside loops
    for name, (label, value, _) in once.items():
        if label not in in_loop and _is_item(value):
            kind, src, count = _tuple_source(value.value.name, once)
            if kind == "var":
                unpacked.setdefault((src, value.index, count), name)
    roots = {}

    def root(name):
        if name not in roots:
            roots[name] = name                   # a cycle of copies ends here
            other = _equal_to(name, once, unpacked) if name in once else None
            roots[name] = root(other) if other else name
        return roots[name]

    forward = {}
    for name in once:
        r = root(name)
        if r != name and r in once and once[r][0] not in in_loop and not name.startswith("$phi"):
            forward[name] = r
    return forward, once


@register_pass(mutates_CFG=False, analysis_only=False)
class ForwardStepArguments(FunctionPass):
    """A numba compiler pass: after numba inlined the step functions into a kernel, every use of
    a copy of a kernel variable -- a parameter of the inlined step (``arr = kernel_arr``) or an
    item of a tuple argument (``M, C, K = bridge``) -- reads the kernel variable itself.

    Why: numba gives every such copy its own reference (an atomic increment and decrement of the
    array's count), inside the step loop when the step is inlined there.  LLVM's ``refprune`` pass
    removes a pair only when no other decrement lies between the two and the decrement either
    post-dominates the increment or follows within 15 basic blocks on every path (llvmlite
    ``custom_passes.cpp``); the ~44 copies of a step of hundreds of blocks, each dying in its own
    place, never meet that, so the named steps kept ~44 pairs per step (i26step:
    coupled 1.4-3x slower).  A copy of a variable that is assigned once, outside every loop, is
    that variable wherever it is read, so the rename changes no value and no arithmetic (the
    kernels stay bitwise equal); copies of anything else are left alone.
    """

    _name = "bvi_forward_step_arguments"

    def __init__(self):
        FunctionPass.__init__(self)

    def run_pass(self, state):
        blocks = state.func_ir.blocks
        forward, once = _forwarding(blocks)
        if not forward:
            return False
        to = {name: once[r][2] for name, r in forward.items()}        # the root's own ir.Var
        for block in blocks.values():
            for stmt in block.body:
                if isinstance(stmt, ir.Assign):          # rename what is read, never the target
                    stmt.value = replace_vars_inner(stmt.value, to)
                else:
                    replace_vars_stmt(stmt, to)
        state.func_ir._definitions = build_definitions(blocks)       # as numba's own passes do
        return True


class KernelCompiler(CompilerBase):
    """numba's nopython pipeline with :class:`ForwardStepArguments` right after the inlining pass:
    the ``pipeline_class`` of :func:`run_convoy` and :func:`run_iterative`."""

    def define_pipelines(self):
        pm = DefaultPassBuilder.define_nopython_pipeline(self.state)
        pm.add_pass_after(ForwardStepArguments, InlineInlinables)
        pm.finalize()
        return [pm]


def newmark_constants(dt, beta=0.25, gamma=0.5):
    """``a0..a5`` of the total-form Newmark update (Bathe, Table 9.3)."""
    return np.array([1.0 / (beta * dt * dt), gamma / (beta * dt), 1.0 / (beta * dt),
                     1.0 / (2.0 * beta) - 1.0, gamma / beta - 1.0, dt * (gamma / (2.0 * beta) - 1.0),
                     dt * (1.0 - gamma), gamma * dt])


@njit(cache=True, inline="always")
def solve_in_place(A, b):
    """Solve ``A x = b`` by Gaussian elimination with partial pivoting, in place.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        Nonsingular; overwritten by its eliminated (upper triangular) form.
    b : ndarray, shape (n,)
        Right-hand side; overwritten by the solution x, which is also returned.

    The coupled step's small dense systems: Woodbury's capacitance matrix H (n_axles square) and,
    with more axles than modes, the Schur complement S (n_modes square).  Rows whose multiplier is
    exactly zero are skipped (the block structure of a convoy)."""
    n = b.size
    for c in range(n):
        p = c
        big = abs(A[c, c])
        for r in range(c + 1, n):
            if abs(A[r, c]) > big:
                big = abs(A[r, c])
                p = r
        if p != c:
            for j in range(n):
                t = A[c, j]; A[c, j] = A[p, j]; A[p, j] = t
            t = b[c]; b[c] = b[p]; b[p] = t
        piv = A[c, c]
        for r in range(c + 1, n):
            f = A[r, c] / piv
            if f != 0.0:
                for j in range(c, n):
                    A[r, j] -= f * A[c, j]
                b[r] -= f * b[c]
    for r in range(n - 1, -1, -1):
        s = b[r]
        for j in range(r + 1, n):
            s -= A[r, j] * b[j]
        b[r] = s / A[r, r]
    return b


@njit(cache=True, inline="always")
def _finite(x):
    """True when every entry of the 1-D array x is finite (an index loop: iterating over the
    array itself holds a reference to it, counted at every step)."""
    for i in range(x.size):
        if not np.isfinite(x[i]):
            return False
    return True


@njit(cache=True, inline="always")
def _store(out, n, x):
    """out[n, :] = x as an explicit loop (numba's row assignment ``out[n] = x``
    builds a broadcast view: a third of the coupled kernel's time)."""
    for i in range(x.size):
        out[n, i] = x[i]


@njit(cache=True, inline="always")
def _copy(dst, src):
    """dst[:] = src as a loop (see :func:`_store`)."""
    for i in range(src.size):
        dst[i] = src[i]


@njit(cache=True, inline="always")
def _record(n, qs, qds, qdds, zs, zds, zdds, phi, dphi, A, kc, cc, Ws, u0, du0, v,
            q, qd, qdd, Z, Zd, Zdd, F, adof_lo, adof_hi):
    """Store the state of step n and the contact forces it implies (axle k's attachment
    ``A[k]`` is read on its vehicle's DOFs ``adof_lo[k]:adof_hi[k]`` only, see :func:`run_convoy`)."""
    na, nb = phi.shape[1], phi.shape[2]
    _store(q, n, qs); _store(qd, n, qds); _store(qdd, n, qdds)
    _store(Z, n, zs); _store(Zd, n, zds); _store(Zdd, n, zdds)
    for kk in range(na):
        w = 0.0; wd = 0.0
        for i in range(nb):
            w += phi[n, kk, i] * qs[i]
            wd += phi[n, kk, i] * qds[i] + v * dphi[n, kk, i] * qs[i]
        az = 0.0; azd = 0.0
        for j in range(adof_lo[kk], adof_hi[kk]):
            az += A[kk, j] * zs[j]
            azd += A[kk, j] * zds[j]
        F[n, kk] = kc[kk] * (az - u0[n, kk] - w) + cc[kk] * (azd - du0[n, kk] - wd) - Ws[kk]


def one_vehicle(n_dof: int, n_axles: int) -> tuple:
    """The ``blocks`` argument of :func:`run_convoy` when all DOFs and axles form one vehicle."""
    dof = np.zeros(n_dof, dtype=np.int64), np.full(n_dof, n_dof, dtype=np.int64)
    axle = (np.zeros(n_axles, dtype=np.int64), np.full(n_axles, n_dof, dtype=np.int64),
            np.zeros(n_axles, dtype=np.int64), np.full(n_axles, n_axles, dtype=np.int64))
    return dof + axle


def run_coupled(bridge, vehicle, axles, v, k, state0, out, blocks=None):
    """Coupled scheme; fills the output arrays, returns (status, step): :func:`run_convoy`
    with `blocks` (default: all DOFs and axles one vehicle, :func:`one_vehicle`)."""
    if blocks is None:
        blocks = one_vehicle(vehicle[0].shape[0], axles[0].shape[1])
    return run_convoy(bridge, vehicle, blocks, axles, v, k, state0, out)


@njit(cache=True, inline="always")
def coupled_factors(bridge, vehicle, blocks, k):
    """The constant factors of the coupled step (:func:`coupled_step`), computed once per run.

    Parameters
    ----------
    bridge, vehicle, blocks, k
        As in :func:`run_convoy`.

    Returns
    -------
    tuple
        ``(Dm, Dinv, Kvinv, KA, Gm, alpha)``: the bridge diagonal ``D = omega^2 + a0 + a1 cb`` (n_modes,)
        and its inverse, ``Kvv^-1`` (n_dof, n_dof) inverted vehicle by vehicle, ``Kvv^-1 a_k``
        (n_dof, n_axles), ``a_k . Kvv^-1 a_l`` (n_axles, n_axles, zero between vehicles) and
        ``alpha_k = kc_k + a1 cc_k`` (n_axles,).
    """
    omega2, cb = bridge
    Mv, Cv, Kv, A, kc, cc, Ws = vehicle
    dof_lo, dof_hi, adof_lo, adof_hi, axle_lo, axle_hi = blocks
    nv, na = Mv.shape[0], A.shape[0]
    a0, a1 = k[0], k[1]
    Dm = omega2 + a0 + a1 * cb
    Dinv = 1.0 / Dm
    Kvv = Kv + a0 * Mv + a1 * Cv
    Kvinv = np.zeros((nv, nv))
    j0 = 0
    while j0 < nv:                               # one inverse per vehicle (block)
        j1 = dof_hi[j0]
        Kvinv[j0:j1, j0:j1] = np.linalg.inv(np.ascontiguousarray(Kvv[j0:j1, j0:j1]))
        j0 = j1
    KA = np.zeros((nv, na))                      # Kvv^-1 a_k
    for kk in range(na):
        for i in range(adof_lo[kk], adof_hi[kk]):
            s = 0.0
            for j in range(adof_lo[kk], adof_hi[kk]):
                s += Kvinv[i, j] * A[kk, j]
            KA[i, kk] = s
    Gm = np.zeros((na, na))                      # a_k . Kvv^-1 a_l (zero between vehicles)
    for kk in range(na):
        for l in range(axle_lo[kk], axle_hi[kk]):
            s = 0.0
            for j in range(adof_lo[kk], adof_hi[kk]):
                s += A[kk, j] * KA[j, l]
            Gm[kk, l] = s
    alpha = kc + a1 * cc
    return Dm, Dinv, Kvinv, KA, Gm, alpha


@njit(cache=True, inline="always")
def coupled_work(nb, nv, na):
    """Scratch arrays of :func:`coupled_step` for n_modes ``nb``, n_dof ``nv`` and n_axles ``na``."""
    return (np.empty(nb), np.empty(nb), np.empty(nv), np.empty(nv), np.empty(nb), np.empty(nv), np.empty(nv),
            np.empty(nb), np.empty((nb, na)), np.empty((nb, na)), np.empty((na, na)), np.empty(na),
            np.empty((nb, nb)), np.empty(na), np.empty(na), np.empty(nb), np.empty(nv))


@njit(cache=True, inline="always")
def coupled_step(n, bridge, vehicle, blocks, axles, v, k, factors, state, work):
    """One step of the coupled scheme, from t_{n-1} to t_n: solve ``M X'' + C(t_n) X' + K(t_n) X = F(t_n)``
    (total-form Newmark, vehicle DOFs eliminated, the bridge block by Woodbury or directly; the algebra
    is in :func:`run_convoy`) and move ``state`` there in place.

    Parameters
    ----------
    n : int
        The step reached, >= 1 (the axle tables are read at row n).
    bridge, vehicle, blocks, axles, v, k
        As in :func:`run_convoy`.
    factors : tuple
        :func:`coupled_factors` of the run.
    state : tuple of ndarray
        ``(q, q', q'', Z, Z', Z'')`` at t_{n-1}, shapes (n_modes,) and (n_dof,); overwritten with t_n.
    work : tuple of ndarray
        :func:`coupled_work`.

    Returns
    -------
    bool
        True when the new state is finite.
    """
    omega2, cb = bridge
    Mv, Cv, Kv, A, kc, cc, Ws = vehicle
    dof_lo, dof_hi, adof_lo, adof_hi, axle_lo, axle_hi = blocks
    phi, dphi, u0, du0 = axles
    Dm, Dinv, Kvinv, KA, Gm, alpha = factors
    qn, qdn, qddn, zn, zdn, zddn = state
    y1b, y2b, y1v, y2v, rb, rv, zc, p, U, B, H, c, S, sk, tk, xb, xv = work
    na, nb = phi.shape[1], phi.shape[2]
    nv = Mv.shape[0]
    direct = na > nb
    history(qn, qdn, qddn, k, y1b, y2b)
    history(zn, zdn, zddn, k, y1v, y2v)
    for kk in range(na):
        s = 0.0
        for i in range(nb):
            s += phi[n, kk, i] * y2b[i]
        sk[kk] = s
        t = 0.0
        for j in range(adof_lo[kk], adof_hi[kk]):
            t += A[kk, j] * y2v[j]
        tk[kk] = t
    # right-hand sides (external loads + Newmark history, with C at t_{n+1})
    for i in range(nb):
        rb[i] = y1b[i] + cb[i] * y2b[i]
    for j in range(nv):
        s = 0.0
        for l in range(dof_lo[j], dof_hi[j]):
            s += Mv[j, l] * y1v[l] + Cv[j, l] * y2v[l]
        rv[j] = s
    for kk in range(na):
        ext = kc[kk] * u0[n, kk] + cc[kk] * du0[n, kk]
        fb = -(ext + Ws[kk]) + cc[kk] * (sk[kk] - tk[kk])
        for i in range(nb):
            rb[i] += phi[n, kk, i] * fb
        fv = ext - cc[kk] * sk[kk]
        for j in range(adof_lo[kk], adof_hi[kk]):
            rv[j] += A[kk, j] * fv
    # eliminate the vehicles: z = Kvv^-1 rv, rb' = rb + sum alpha_k phi_k (a_k . z)
    for i in range(nv):
        s = 0.0
        for j in range(dof_lo[i], dof_hi[i]):
            s += Kvinv[i, j] * rv[j]
        zc[i] = s
    for kk in range(na):
        s = 0.0
        for j in range(adof_lo[kk], adof_hi[kk]):
            s += A[kk, j] * zc[j]
        for i in range(nb):
            rb[i] += alpha[kk] * phi[n, kk, i] * s
    # Schur complement D + U B^T
    for l in range(na):
        for i in range(nb):
            s = phi[n, l, i]
            for kk in range(axle_lo[l], axle_hi[l]):
                s -= alpha[kk] * Gm[kk, l] * phi[n, kk, i]
            U[i, l] = s
            B[i, l] = alpha[l] * phi[n, l, i] + v * cc[l] * dphi[n, l, i]
    if direct:                           # more axles than modes: solve S itself
        for i in range(nb):
            for j in range(nb):
                s = Dm[i] if i == j else 0.0
                for l in range(na):
                    s += U[i, l] * B[j, l]
                S[i, j] = s
            xb[i] = rb[i]
        solve_in_place(S, xb)
    else:                                # Woodbury
        for i in range(nb):
            p[i] = Dinv[i] * rb[i]
        for l in range(na):
            s = 0.0
            for i in range(nb):
                s += B[i, l] * p[i]
            c[l] = s
            for m in range(na):
                s = 1.0 if l == m else 0.0
                for i in range(nb):
                    s += B[i, l] * Dinv[i] * U[i, m]
                H[l, m] = s
        solve_in_place(H, c)             # c becomes y = H^-1 c, in place
        for i in range(nb):
            s = 0.0
            for l in range(na):
                s += U[i, l] * c[l]
            xb[i] = p[i] - Dinv[i] * s
    for j in range(nv):
        xv[j] = zc[j]
    for kk in range(na):
        s = 0.0
        for i in range(nb):
            s += B[i, kk] * xb[i]          # B[:, k] = beta_k
        for j in range(adof_lo[kk], adof_hi[kk]):
            xv[j] += KA[j, kk] * s
    advance(xb, qn, qdn, qddn, k)
    advance(xv, zn, zdn, zddn, k)
    return _finite(qn) and _finite(zn)


@njit(cache=True, nogil=True, pipeline_class=KernelCompiler)
def run_convoy(bridge, vehicle, blocks, axles, v, k, state0, out):
    """Coupled scheme; fills the output arrays, returns (status, step).

    The arguments are grouped as in the module docstring: ``bridge = (omega2,
    cb)``, ``vehicle = (Mv, Cv, Kv, A, kc, cc, Ws)``, ``axles = (phi, dphi,
    u0, du0)``, the speed ``v``, the Newmark constants ``k``, ``state0 = (X0,
    Xd0, Xdd0)`` and ``out = (q, qd, qdd, Z, Zd, Zdd, F)``; ``blocks = (dof_lo,
    dof_hi, adof_lo, adof_hi, axle_lo, axle_hi)`` (int arrays) say which vehicle
    each DOF and axle belongs to: DOF ``j`` couples to the DOFs ``dof_lo[j]:dof_hi[j]``
    of its vehicle, axle ``k`` is attached to the DOFs ``adof_lo[k]:adof_hi[k]`` and
    its vehicle's axles are ``axle_lo[k]:axle_hi[k]`` (vehicles are independent
    blocks of ``M, C, K``: :meth:`bvi_lib.solve.simulate.Convoy.blocks`).

    The effective matrix of a step is ``[[D + sum_k phi_k beta_k^T, -sum_k alpha_k phi_k a_k^T],
    [-sum_k a_k beta_k^T, Kvv]]`` with ``D`` diagonal (bridge), ``Kvv`` constant (vehicles),
    ``alpha_k = kc_k + a1 cc_k`` and ``beta_k = alpha_k phi_k + v cc_k dphi_k``.  It is solved
    exactly by eliminating the vehicle DOFs, vehicle by vehicle (constant ``Kvv^-1``, inverted
    block by block), which leaves the bridge block ``S = D + sum_l u_l beta_l^T`` with
    ``u_l = phi_l - sum_k alpha_k (a_k . Kvv^-1 a_l) phi_k`` (k over the axles of l's vehicle).
    With at most as many axles as modes, ``S`` is solved by the Sherman-Morrison-Woodbury
    formula (an n_axles x n_axles system); with more axles than modes ``S`` itself is
    assembled and solved (n_modes x n_modes).  Per step this costs
    O(n_modes n_axles min(n_axles, n_modes) + sum of the vehicles' n_dof^2), linear in the
    number of vehicles of a convoy, instead of a dense LU of the whole system.
    """
    Mv, Cv, Kv, A, kc, cc, Ws = vehicle
    dof_lo, dof_hi, adof_lo, adof_hi, axle_lo, axle_hi = blocks
    phi, dphi, u0, du0 = axles
    X0, Xd0, Xdd0 = state0
    q, qd, qdd, Z, Zd, Zdd, F = out
    ns, na, nb = phi.shape
    nv = Mv.shape[0]
    factors = coupled_factors(bridge, vehicle, blocks, k)
    qn = X0[:nb].copy(); qdn = Xd0[:nb].copy(); qddn = Xdd0[:nb].copy()
    zn = X0[nb:].copy(); zdn = Xd0[nb:].copy(); zddn = Xdd0[nb:].copy()
    state = (qn, qdn, qddn, zn, zdn, zddn)
    work = coupled_work(nb, nv, na)
    for n in range(ns):
        if n > 0 and not coupled_step(n, bridge, vehicle, blocks, axles, v, k, factors, state, work):
            return DIVERGED, n
        _record(n, qn, qdn, qddn, zn, zdn, zddn, phi, dphi, A, kc, cc, Ws, u0, du0, v, q, qd, qdd, Z, Zd, Zdd, F,
                adof_lo, adof_hi)
    return OK, ns


#: Round-off allowance of the convergence tests, relative to the magnitude of
#: the terms that cancel in the tested quantity (a thousand units of round-off):
#: no iteration can make a difference smaller than the resolution of its terms.
_ROUNDOFF = 1e3 * np.finfo(np.float64).eps

#: The iteration is declared divergent when its step (energy norm of the change
#: of q) grows this many times in a row while still above the tolerance.
_GROWTH_LIMIT = 3


@njit(cache=True)
def _road(n, phi, dphi, u0, du0, v, qs, qds, w, u, ud):
    """Bridge deflection w = phi.q under the axles of step n and the road
    u = u0 + w, u' = du0 + phi.q' + v dphi.q."""
    na, nb = phi.shape[1], phi.shape[2]
    for kk in range(na):
        s = 0.0; sd = 0.0
        for i in range(nb):
            s += phi[n, kk, i] * qs[i]
            sd += phi[n, kk, i] * qds[i] + v * dphi[n, kk, i] * qs[i]
        w[kk] = s
        u[kk] = u0[n, kk] + s
        ud[kk] = du0[n, kk] + sd


@njit(cache=True, inline="always")
def _rates(x, xn, xdn, xddn, k, xd, xdd):
    """Newmark velocity and acceleration at t_{n+1} from the displacement x
    (Bathe Table 9.3): ``x'' = a0 (x - x_n) - a2 x'_n - a3 x''_n``,
    ``x' = x'_n + g0 x''_n + g1 x''``.  The one place this update is written."""
    a0, a2, a3, g0, g1 = k[0], k[2], k[3], k[6], k[7]
    for i in range(x.size):
        acc = a0 * (x[i] - xn[i]) - a2 * xdn[i] - a3 * xddn[i]
        xd[i] = xdn[i] + g0 * xddn[i] + g1 * acc
        xdd[i] = acc


@njit(cache=True, inline="always")
def advance(x, xn, xdn, xddn, k):
    """Move the state (xn, xdn, xddn) in place to t_{n+1}, where the displacement is x."""
    _rates(x, xn, xdn, xddn, k, xdn, xddn)
    for i in range(x.size):
        xn[i] = x[i]


@njit(cache=True, inline="always")
def history(xn, xdn, xddn, k, y1, y2):
    """The Newmark history terms of the step from t_n: ``y1 = a0 x + a2 x' + a3 x''``
    (multiplies M) and ``y2 = a1 x + a4 x' + a5 x''`` (multiplies C), in place."""
    a0, a1, a2, a3, a4, a5 = k[0], k[1], k[2], k[3], k[4], k[5]
    for i in range(xn.size):
        y1[i] = a0 * xn[i] + a2 * xdn[i] + a3 * xddn[i]
        y2[i] = a1 * xn[i] + a4 * xdn[i] + a5 * xddn[i]


def integrate_linear(solve, apply_M, apply_C, f, dt, x0, v0, a0_):
    """Newmark (average acceleration) for ``M x'' + C x' + K x = f(t)`` with
    constant matrices: the reference integrations (:mod:`bvi_lib.solve.forced`,
    :mod:`bvi_lib.solve.reference`) use this, with the kernels' update.

    Parameters
    ----------
    solve : callable rhs -> x
        Solves ``(K + a0 M + a1 C) x = rhs`` (factorised once by the caller).
    apply_M, apply_C : callable y -> M y, C y
    f : ndarray, shape (n_t, n)
        Load at every step.
    dt : float
    x0, v0, a0_ : ndarray, shape (n,)
        Initial displacement, velocity and acceleration.

    Returns
    -------
    x, v, a : ndarray, shape (n_t, n)
    """
    k = newmark_constants(dt)
    n_t = f.shape[0]
    x, v, a = (np.empty((n_t, x0.size)) for _ in range(3))
    xn, vn, an = (np.array(z, dtype=float) for z in (x0, v0, a0_))
    y1, y2 = np.empty_like(xn), np.empty_like(xn)
    x[0], v[0], a[0] = xn, vn, an
    for i in range(1, n_t):
        history(xn, vn, an, k, y1, y2)
        advance(solve(f[i] + apply_M(y1) + apply_C(y2)), xn, vn, an, k)
        x[i], v[i], a[i] = xn, vn, an
    return x, v, a


@njit(cache=True)
def _vehicle_step(Kvinv, A, kc, cc, hv, u, ud, zn, zdn, zddn, k, rv, z, zd, zdd):
    """Vehicle at t_{n+1} on the road u, u': Kveff z = hv + A^T (kc u + cc u')."""
    na, nv = A.shape
    for j in range(nv):
        s = hv[j]
        for kk in range(na):
            s += A[kk, j] * (kc[kk] * u[kk] + cc[kk] * ud[kk])
        rv[j] = s
    for j in range(nv):
        s = 0.0
        for l in range(nv):
            s += Kvinv[j, l] * rv[l]
        z[j] = s
    _rates(z, zn, zdn, zddn, k, zd, zdd)


@njit(cache=True)
def _contact_forces(A, kc, cc, Ws, z, zd, u, ud, Fk, Fmag):
    """F_k = kc (a.z - u) + cc (a.z' - u') - Ws and the size of its terms, Fmag_k
    (the round-off of F_k is ~ eps Fmag_k: large for stiff tires)."""
    na, nv = A.shape
    for kk in range(na):
        az = 0.0; azd = 0.0
        for j in range(nv):
            az += A[kk, j] * z[j]
            azd += A[kk, j] * zd[j]
        Fk[kk] = kc[kk] * (az - u[kk]) + cc[kk] * (azd - ud[kk]) - Ws[kk]
        Fmag[kk] = kc[kk] * (abs(az) + abs(u[kk])) + cc[kk] * (abs(azd) + abs(ud[kk])) + Ws[kk]


@njit(cache=True)
def _equilibrium_ok(n, phi, kb, hb, qs, Kveff, A, kc, cc, hv, zs, u, ud, Fk, Fmag, Fscale, tol):
    """Residuals of both Newmark step equations at the state (qs, zs), with the
    contact forces Fk recomputed from that state, within tol of the force scale
    (plus the round-off allowance of the terms), ``Fscale_k = max(|F_k|, Ws_k)``:

    bridge  ``kb q - hb - sum_k phi_k F_k``, against ``tol sum_k |phi_k| Fscale_k``;
    vehicle ``Kveff z - hv - A^T (kc u + cc u')``, against ``tol sum_k |a_k| Fscale_k``.

    The vehicle residual is round-off (its step is solved on this road); the
    bridge one is ``sum_k phi_k (F_used - F_k)``, the force mismatch in modal
    form: evaluated from the equations, it also guards the algebra above.
    """
    na, nb = phi.shape[1], phi.shape[2]
    nv = A.shape[1]
    for i in range(nb):
        r = kb[i] * qs[i] - hb[i]
        size = abs(kb[i] * qs[i]) + abs(hb[i])
        allowed = 0.0
        for kk in range(na):
            r -= phi[n, kk, i] * Fk[kk]
            size += abs(phi[n, kk, i]) * Fmag[kk]
            allowed += abs(phi[n, kk, i]) * Fscale[kk]
        if not abs(r) <= tol * allowed + _ROUNDOFF * size:
            return False
    for j in range(nv):
        r = -hv[j]
        size = abs(hv[j])
        allowed = 0.0
        for l in range(nv):
            r += Kveff[j, l] * zs[l]
            size += abs(Kveff[j, l] * zs[l])
        for kk in range(na):
            p = A[kk, j] * (kc[kk] * u[kk] + cc[kk] * ud[kk])
            r -= p
            size += abs(p)
            allowed += abs(A[kk, j]) * Fscale[kk]
        if not abs(r) <= tol * allowed + _ROUNDOFF * size:
            return False
    return True


@njit(cache=True, inline="always")
def iterative_work(nb, nv, na):
    """Scratch arrays of :func:`iterative_step` for n_modes ``nb``, n_dof ``nv`` and n_axles ``na``."""
    return (np.empty(nb), np.empty(nb), np.empty(nb), np.empty(nb), np.empty(nv), np.empty(nv), np.empty(nv),
            np.empty(nv), np.empty(na), np.empty(na), np.empty(na), np.empty(na), np.empty(na), np.empty(na),
            np.empty(na), np.empty(na))


@njit(cache=True, inline="always")
def iterative_step(n, bridge, vehicle, axles, v, k, control, state, trial, work):
    """One step of the iterative scheme, from t_{n-1} to t_n: predictor, then bridge step under the
    contact forces and vehicle step on the new road until the four tests of :func:`run_iterative` hold.

    Parameters
    ----------
    n : int
        The step reached, >= 1 (the axle tables are read at row n).
    bridge : tuple
        ``(kb, cb)``: the effective bridge stiffness ``omega^2 + a0 + a1 cb`` and the modal damping (n_modes,).
    vehicle : tuple
        ``(Mv, Cv, Kveff, Kvinv, A, kc, cc, Ws)``: as in :func:`run_iterative`, with the effective
        vehicle stiffness ``Kveff = Kv + a0 Mv + a1 Cv`` and its inverse in place of ``Kv``.
    axles, v, k
        As in :func:`run_iterative`.
    control : tuple
        ``(tol, w_floor, q_floor, max_iter)``; ``q_floor = w_floor / max ||phi||``.
    state : tuple of ndarray
        ``(q, q', q'', Z, Z', Z'')`` at t_{n-1}, shapes (n_modes,) and (n_dof,); overwritten with t_n
        when the step converges.
    trial : tuple of ndarray
        The iterate, same shapes; holds the accepted state at t_n on return.
    work : tuple of ndarray
        :func:`iterative_work`.

    Returns
    -------
    status, iterations : int, int
        OK, DIVERGED or NOT_CONVERGED, and the iterations made.
    """
    kb, cb = bridge
    Mv, Cv, Kveff, Kvinv, A, kc, cc, Ws = vehicle
    phi, dphi, u0, du0 = axles
    tol, w_floor, q_floor, max_iter = control
    qn, qdn, qddn, zn, zdn, zddn = state
    qj, qdj, qddj, zj, zdj, zddj = trial
    qold, hb, y1b, y2b, y1v, y2v, hv, rv, w, wold, u, ud, Fk, Fold, Fmag, Fscale = work
    na, nb = phi.shape[1], phi.shape[2]
    nv = Mv.shape[0]
    dt = k[6] + k[7]
    # Newmark history of the step (constant over the iterations)
    history(qn, qdn, qddn, k, y1b, y2b)
    for i in range(nb):
        hb[i] = y1b[i] + cb[i] * y2b[i]
    history(zn, zdn, zddn, k, y1v, y2v)
    for j in range(nv):
        s = 0.0
        for l in range(nv):
            s += Mv[j, l] * y1v[l] + Cv[j, l] * y2v[l]
        hv[j] = s
    # predictor: bridge at constant acceleration, vehicle riding on it
    for i in range(nb):
        qj[i] = qn[i] + dt * qdn[i] + 0.5 * dt * dt * qddn[i]
        qdj[i] = qdn[i] + dt * qddn[i]
    _road(n, phi, dphi, u0, du0, v, qj, qdj, w, u, ud)
    _vehicle_step(Kvinv, A, kc, cc, hv, u, ud, zn, zdn, zddn, k, rv, zj, zdj, zddj)
    _contact_forces(A, kc, cc, Ws, zj, zdj, u, ud, Fk, Fmag)
    converged = False
    it = 0
    growth = 0
    step_prev = np.inf
    while it < max_iter:
        it += 1
        for i in range(nb):
            qold[i] = qj[i]
        for kk in range(na):
            wold[kk] = w[kk]
            Fold[kk] = Fk[kk]
        # bridge step under the current contact forces
        for i in range(nb):
            s = hb[i]
            for kk in range(na):
                s += phi[n, kk, i] * Fk[kk]
            qj[i] = s / kb[i]
        _rates(qj, qn, qdn, qddn, k, qdj, qddj)
        # vehicle step on the new road, and the contact forces it implies
        _road(n, phi, dphi, u0, du0, v, qj, qdj, w, u, ud)
        _vehicle_step(Kvinv, A, kc, cc, hv, u, ud, zn, zdn, zddn, k, rv, zj, zdj, zddj)
        _contact_forces(A, kc, cc, Ws, zj, zdj, u, ud, Fk, Fmag)
        if not (_finite(qj) and _finite(zj) and _finite(Fk)):
            return DIVERGED, it
        # 1. Eq. (2.20) on w under the axles
        err_w = 0.0
        for kk in range(na):
            err_w += ((w[kk] - wold[kk]) / max(abs(w[kk]), w_floor)) ** 2
        ok = np.sqrt(err_w) < tol
        # 2. contact forces
        for kk in range(na):
            Fscale[kk] = max(abs(Fk[kk]), Ws[kk])
            if not abs(Fk[kk] - Fold[kk]) <= tol * Fscale[kk] + _ROUNDOFF * Fmag[kk]:
                ok = False
        # 3. modal state
        dq2 = 0.0; q2 = 0.0; step = 0.0
        for i in range(nb):
            d = qj[i] - qold[i]
            dq2 += d * d
            q2 += qj[i] * qj[i]
            step += kb[i] * d * d
        q_ok = np.sqrt(dq2) <= tol * max(np.sqrt(q2), q_floor)
        # 4. equilibrium of both equations at this state
        if ok and q_ok and _equilibrium_ok(n, phi, kb, hb, qj, Kveff, A, kc, cc, hv, zj, u, ud,
                                           Fk, Fmag, Fscale, tol):
            converged = True
            break
        # divergence: the change keeps growing while above the tolerance
        step = np.sqrt(step)
        if step > step_prev and not q_ok:
            growth += 1
            if growth >= _GROWTH_LIMIT:
                return DIVERGED, it
        else:
            growth = 0
        step_prev = step
    if not converged:
        return NOT_CONVERGED, it
    _copy(qn, qj); _copy(qdn, qdj); _copy(qddn, qddj)
    _copy(zn, zj); _copy(zdn, zdj); _copy(zddn, zddj)
    return OK, it


@njit(cache=True, nogil=True, pipeline_class=KernelCompiler)
def run_iterative(bridge, vehicle, axles, v, k, state0, control, out, iters):
    """Iterative (uncoupled) scheme; returns (status, step).

    Arguments grouped as in :func:`run_coupled`, plus ``control = (tol,
    w_floor, max_iter)`` and ``iters`` (n_steps,) receiving the iterations.

    Step n+1 starts from a constant-acceleration predictor of the bridge and
    the vehicle riding on it.  One iteration (``iters`` counts them) is a
    bridge step under the current contact forces followed by a vehicle step
    on the road of the new bridge state, which gives new contact forces.  So
    the accepted vehicle state always satisfies its own equation exactly on
    the accepted road, and the only residual is the mismatch between the
    force the bridge was solved with and the force the final state implies.
    The iterate is accepted when all of these hold:

    1. the thesis's test, Eq. (2.20): ``sqrt(sum_k (dw_k / max(|w_k|, w_floor))^2) < tol``
       (w under the axles);
    2. contact forces: ``|dF_k| <= tol max(|F_k|, Ws_k) + r_k`` for every axle.
       ``dF`` is exactly that mismatch, and it bounds the step's force error:
       for one axle ``F - F_exact = H/(1 + H) dF`` with ``H`` the iteration
       gain, so this test cannot pass with wrong forces, however fast or slow
       the iteration converges.  (A relative change of w cannot see a stiff
       tire's force error: kc |dw| can be many times |F| while |dw| << |w|.)
       The floor ``r_k = 1e3 eps (kc_k (|a_k.z| + |u_k|) + cc_k (|a_k.z'| + |u_k'|)
       + Ws_k)`` is the resolution of ``F_k``, a difference of two nearly equal
       terms of size ``kc |u|`` for stiff tires: it keeps the test satisfiable
       where ``F_k`` and ``Ws_k`` vanish (``weight=False``, a zero crossing)
       without hiding anything physical (``kc |u|`` itself as the floor would:
       for kt = 1e12 N/m it is 1e9 N against axle loads of 3e4 N);
    3. modal state: ``||dq|| <= tol max(||q||, w_floor / max ||phi||)`` (2-norms;
       below the floor no axle position can see a deflection above w_floor);
    4. equilibrium: the residuals of the bridge and vehicle step equations at the
       accepted state, contact forces recomputed from it, within ``tol`` of the
       force scale (:func:`_equilibrium_ok`).

    Returns NOT_CONVERGED if they are not all met within ``max_iter``
    iterations, DIVERGED as soon as the iterate is not finite or its change
    (energy norm ``sqrt(sum kb dq^2)``) has grown :data:`_GROWTH_LIMIT` times
    in a row while above the tolerance (iteration gain above 1: the vehicle's
    dynamic stiffness at the contacts exceeds the bridge's).
    """
    omega2, cb = bridge
    Mv, Cv, Kv, A, kc, cc, Ws = vehicle
    phi, dphi, u0, du0 = axles
    X0, Xd0, Xdd0 = state0
    tol, w_floor, max_iter = control
    q, qd, qdd, Z, Zd, Zdd, F = out
    ns, na, nb = phi.shape
    nv = Mv.shape[0]
    a0, a1 = k[0], k[1]
    Kveff = Kv + a0 * Mv + a1 * Cv
    Kvinv = np.linalg.inv(Kveff) if nv > 0 else np.zeros((0, 0))
    kb = omega2 + a0 + a1 * cb
    phimax = 0.0
    for n in range(ns):
        for kk in range(na):
            s = 0.0
            for i in range(nb):
                s += phi[n, kk, i] ** 2
            phimax = max(phimax, np.sqrt(s))
    q_floor = w_floor / phimax if phimax > 0.0 else w_floor
    adof_lo = np.zeros(na, dtype=np.int64); adof_hi = np.full(na, nv, dtype=np.int64)
    qn = X0[:nb].copy(); qdn = Xd0[:nb].copy(); qddn = Xdd0[:nb].copy()
    zn = X0[nb:].copy(); zdn = Xd0[nb:].copy(); zddn = Xdd0[nb:].copy()
    qj = np.empty(nb); qdj = np.empty(nb); qddj = np.empty(nb)
    zj = np.empty(nv); zdj = np.empty(nv); zddj = np.empty(nv)
    state = (qn, qdn, qddn, zn, zdn, zddn)
    trial = (qj, qdj, qddj, zj, zdj, zddj)
    work = iterative_work(nb, nv, na)
    for n in range(ns):
        if n == 0:
            _copy(qj, qn); _copy(qdj, qdn); _copy(qddj, qddn)
            _copy(zj, zn); _copy(zdj, zdn); _copy(zddj, zddn)
            it = 0
        else:
            status, it = iterative_step(n, (kb, cb), (Mv, Cv, Kveff, Kvinv, A, kc, cc, Ws), axles, v, k,
                                        (tol, w_floor, q_floor, max_iter), state, trial, work)
            if status != OK:
                return status, n
        iters[n] = it
        _record(n, qj, qdj, qddj, zj, zdj, zddj, phi, dphi, A, kc, cc, Ws, u0, du0, v, q, qd, qdd, Z, Zd, Zdd, F,
                adof_lo, adof_hi)
    return OK, ns
