"""The named Newmark step functions of :mod:`bvi_lib.solve.newmark` (``coupled_step``,
``iterative_step``) on one hand-computed step of a one-degree-of-freedom oscillator, and the
kernels as the sequence of their steps.

The hand computation (average acceleration, gamma = 1/2, beta = 1/4, total form; Bathe Table 9.3)
of ``m x'' + c x' + k x = F(t)`` with

    m = 1, c = 1, k = 4, dt = 0.5, x_0 = 0, x'_0 = 1, x''_0 = (F_0 - c x'_0 - k x_0) / m = -1 (F_0 = 0),
    F_1 = 3:

    a0 = 1/(beta dt^2) = 16, a1 = gamma/(beta dt) = 4, a2 = 1/(beta dt) = 8, a3 = 1/(2 beta) - 1 = 1,
    a4 = gamma/beta - 1 = 1, a5 = dt (gamma/(2 beta) - 1) = 0;
    K_eff = k + a0 m + a1 c = 4 + 16 + 4 = 24;
    R = F_1 + m (a0 x_0 + a2 x'_0 + a3 x''_0) + c (a1 x_0 + a4 x'_0 + a5 x''_0) = 3 + 7 + 1 = 11;
    x_1 = R / K_eff = 11/24;
    x''_1 = a0 (x_1 - x_0) - a2 x'_0 - a3 x''_0 = 22/3 - 8 + 1 = 1/3;
    x'_1 = x'_0 + dt/2 (x''_0 + x''_1) = 1 + (-1 + 1/3)/4 = 5/6.

Check: m x''_1 + c x'_1 + k x_1 = 1/3 + 5/6 + 11/6 = 3 = F_1.

The oscillator is posed two ways, each through the kernels' own arguments:

bridge
    one mass-normalised mode (m = 1), ``cb = c``, ``omega^2 = k``, one axle with no
    vehicle DOF and no contact spring (``kc = cc = 0``), mode value ``phi = -1`` and axle
    weight ``Ws = 3``: the load on the mode is ``-phi Ws = 3``;
vehicle
    no bridge mode, one vehicle DOF with ``Mv = m``, ``Cv = c``, ``Kv = k`` (the contact
    spring and damper are part of ``Kv``, ``Cv``, as in :mod:`bvi_lib.model.vehicles`),
    ``kc = 2``, ``cc = 1/2`` on the road ``u_1 = 1``, ``u'_1 = 2``: the load is
    ``kc u + cc u' = 3``.
"""
import re

import numpy as np
import pytest
from numba import njit
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from bvi_lib.solve import newmark

DT = 0.5
X1, V1, A1 = 11.0 / 24.0, 5.0 / 6.0, 1.0 / 3.0


def _oscillator(posed):
    """Kernel arguments of the oscillator of the module docstring, two steps (rows 0 and 1)."""
    if posed == "bridge":
        bridge = (np.array([4.0]), np.array([1.0]))
        vehicle = (np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((1, 0)),
                   np.zeros(1), np.zeros(1), np.array([3.0]))
        phi = np.full((2, 1, 1), -1.0)
        u0 = np.zeros((2, 1)); du0 = np.zeros((2, 1))
    else:
        bridge = (np.zeros(0), np.zeros(0))
        vehicle = (np.array([[1.0]]), np.array([[1.0]]), np.array([[4.0]]), np.array([[1.0]]),
                   np.array([2.0]), np.array([0.5]), np.array([0.0]))
        phi = np.zeros((2, 1, 0))
        u0 = np.array([[0.0], [1.0]]); du0 = np.array([[0.0], [2.0]])
    axles = (phi, np.zeros_like(phi), u0, du0)
    nb = phi.shape[2]
    x = (np.zeros(1), np.ones(1), -np.ones(1))                       # x_0, x'_0, x''_0
    empty = np.zeros(0)
    state = tuple(z.copy() for z in x) + (empty.copy(),) * 3 if nb else (empty.copy(),) * 3 + tuple(x)
    return bridge, vehicle, axles, state


def _displacement_rate_acceleration(posed, state):
    return state[0:3] if posed == "bridge" else state[3:6]


@pytest.mark.parametrize("posed", ["bridge", "vehicle"])
def test_coupled_step_is_the_hand_computed_newmark_step(posed):
    """coupled_step from t_0 to t_1 gives x_1 = 11/24, x'_1 = 5/6, x''_1 = 1/3 (the hand computation
    of the module docstring; closed form of the Newmark update)."""
    bridge, vehicle, axles, state = _oscillator(posed)
    k = newmark.newmark_constants(DT)
    np.testing.assert_allclose(k[:6], [16.0, 4.0, 8.0, 1.0, 1.0, 0.0], rtol=0, atol=1e-15)
    nv, na, nb = vehicle[0].shape[0], axles[0].shape[1], axles[0].shape[2]
    blocks = newmark.one_vehicle(nv, na)
    factors = newmark.coupled_factors(bridge, vehicle, blocks, k)
    finite = newmark.coupled_step(1, bridge, vehicle, blocks, axles, 0.0, k, factors, state,
                                  newmark.coupled_work(nb, nv, na))
    assert finite
    x, xd, xdd = _displacement_rate_acceleration(posed, state)
    np.testing.assert_allclose([x[0], xd[0], xdd[0]], [X1, V1, A1], rtol=1e-13)


@pytest.mark.parametrize("posed", ["bridge", "vehicle"])
def test_iterative_step_is_the_hand_computed_newmark_step(posed):
    """iterative_step from t_0 to t_1 converges to the same hand-computed step (x_1 = 11/24,
    x'_1 = 5/6, x''_1 = 1/3): the contact force does not depend on the state here, so the
    bridge (when posed as the bridge) settles at the second iteration (the first moves it off the
    predictor) and the vehicle (no bridge to iterate with) at the first."""
    bridge, vehicle, axles, state = _oscillator(posed)
    k = newmark.newmark_constants(DT)
    omega2, cb = bridge
    Mv, Cv, Kv, A, kc, cc, Ws = vehicle
    kb = omega2 + k[0] + k[1] * cb
    Kveff = Kv + k[0] * Mv + k[1] * Cv
    Kvinv = np.linalg.inv(Kveff) if Kveff.size else np.zeros((0, 0))
    nv, na, nb = Mv.shape[0], A.shape[0], axles[0].shape[2]
    trial = tuple(np.empty_like(z) for z in state)
    status, iterations = newmark.iterative_step(1, (kb, cb), (Mv, Cv, Kveff, Kvinv, A, kc, cc, Ws), axles, 0.0,
                                                k, (1e-10, 1e-12, 1e-12, 50), state, trial,
                                                newmark.iterative_work(nb, nv, na))
    assert status == newmark.OK
    assert iterations == (2 if posed == "bridge" else 1)
    for s in (state, trial):                       # the accepted iterate, copied into the state
        x, xd, xdd = _displacement_rate_acceleration(posed, s)
        np.testing.assert_allclose([x[0], xd[0], xdd[0]], [X1, V1, A1], rtol=1e-13)


def test_iterative_step_reports_not_converged_within_max_iter():
    """With max_iter = 1 the bridge posing cannot pass its modal-state test (the only iteration
    moves q off the predictor): NOT_CONVERGED after 1 iteration, state at t_0 untouched."""
    bridge, vehicle, axles, state = _oscillator("bridge")
    k = newmark.newmark_constants(DT)
    omega2, cb = bridge
    Mv, Cv, Kv, A, kc, cc, Ws = vehicle
    kb = omega2 + k[0] + k[1] * cb
    trial = tuple(np.empty_like(z) for z in state)
    status, iterations = newmark.iterative_step(1, (kb, cb), (Mv, Cv, Kv, np.zeros((0, 0)), A, kc, cc, Ws), axles,
                                                0.0, k, (1e-10, 1e-12, 1e-12, 1), state, trial,
                                                newmark.iterative_work(1, 0, 1))
    assert (status, iterations) == (newmark.NOT_CONVERGED, 1)
    assert (state[0][0], state[1][0], state[2][0]) == (0.0, 1.0, -1.0)


#: SHA-256 (first 32 hex digits) of the bytes of q, q', q'', Z, Z', Z'' of each crossing of
#: :func:`_crossing`, recorded with the kernels as they were before the steps were named (commit
#: beffe87: the step bodies written inline in run_convoy and run_iterative), numpy 2.4.6,
#: numba 0.68.1, x86-64 Linux.
BEFORE_NAMED_STEPS = {
    "convoy_woodbury": "3cba9bea21a08fdfc1f74f19dd05ad71",   # 3 axles <= 6 modes
    "convoy_direct": "2ceaea0fbe588b52a9d90a5bef4cd36f",     # 9 axles > 4 modes
    "two_iter": "ff0e0aa4ccfcb469e67cacea1912c43e",          # iterative scheme, two vehicles
}


def _crossing(case):
    import warnings
    import bvi_lib as bvi
    from bvi_lib.studies import thesis
    vehicles, n_modes, scheme = {
        "convoy_woodbury": ([bvi.QuarterCar(1000.0 + 50 * i, 4e5, cv=1e3) for i in range(3)], 6, "coupled"),
        "convoy_direct": ([bvi.QuarterCar(1000.0 + 50 * i, 4e5, cv=1e3) for i in range(9)], 4, "coupled"),
        "two_iter": ([bvi.QuarterCar(1000.0, 4e5, cv=1e3), bvi.QuarterCar(1500.0, 6e5, cv=2e3)], 6, "iterative"),
    }[case]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return bvi.simulate(thesis.chapter3_bridge(settlement={0: 0.072}), vehicles, 20.0, dt=2e-3,
                            n_modes=n_modes, scheme=scheme, road=bvi.RoadProfile("B", 60.0, seed=5), gap=4.0)


@pytest.mark.parametrize("case", sorted(BEFORE_NAMED_STEPS))
def test_kernels_with_named_steps_are_bitwise_the_inline_kernels(case):
    """Naming the steps kept the order of every floating-point operation: the histories of three
    crossings (Woodbury and direct bridge solves of a convoy, the iterative scheme) hash to the
    values recorded with the inline kernels (independent reference: the code before the change).
    Bitwise equality holds only for the same numpy/numba and instruction set, so the test is skipped
    elsewhere; a deliberate change of the arithmetic must record new digests and say why."""
    import hashlib
    import platform
    import numba
    if (np.__version__, numba.__version__, platform.machine()) != ("2.4.6", "0.68.1", "x86_64"):
        pytest.skip("digests recorded with numpy 2.4.6, numba 0.68.1 on x86_64")
    res = _crossing(case)
    h = hashlib.sha256()
    for f in ("q", "qd", "qdd", "Z", "Zd", "Zdd"):
        h.update(np.ascontiguousarray(getattr(res, f)).tobytes())
    assert h.hexdigest()[:32] == BEFORE_NAMED_STEPS[case]


def _step_loop_refcounts(kernel, name):
    """``(increfs, decrefs)``: the NRT reference-count calls in the largest cycle of the control-flow
    graph of the compiled `kernel`'s LLVM function (the loop over the time steps, which holds the
    inlined step)."""
    ir = kernel.inspect_llvm(kernel.signatures[0])
    fn = next(f for f in re.split(r"\n(?=define )", ir)
              if f.startswith("define") and name in f.split("\n", 1)[0] and "cpython" not in f.split("\n", 1)[0])
    blocks, current = {"": []}, ""
    for line in fn.split("\n")[1:]:
        label = re.match(r"^([\w.\-]+):", line)
        if label:
            current = label.group(1)
            blocks[current] = []
        else:
            blocks[current].append(line)
    index = {b: i for i, b in enumerate(blocks)}
    edges = [(index[b], index[t]) for b, lines in blocks.items() for line in lines
             if re.match(r"\s+(br|switch) ", line) for t in re.findall(r"label %([\w.\-]+)", line)]
    graph = csr_matrix((np.ones(len(edges)), tuple(zip(*edges))), shape=(len(blocks), len(blocks)))
    _, component = connected_components(graph, directed=True, connection="strong")
    loop = np.bincount(component).argmax()
    body = "\n".join("\n".join(lines) for b, lines in blocks.items() if component[index[b]] == loop)
    return body.count("@NRT_incref("), body.count("@NRT_decref(")


def _kernel_arguments(kernel):
    """Arguments of `kernel` for two steps of the bridge-posed oscillator (fresh outputs)."""
    bridge, vehicle, axles, _ = _oscillator("bridge")
    state0 = (np.array([0.0]), np.array([1.0]), np.array([-1.0]))
    out = tuple(np.zeros((2, 1)) for _ in range(3)) + tuple(np.zeros((2, 0)) for _ in range(3)) + (np.zeros((2, 1)),)
    k = newmark.newmark_constants(DT)
    if kernel == "run_convoy":
        return bridge, vehicle, newmark.one_vehicle(0, 1), axles, 0.0, k, state0, out
    return bridge, vehicle, axles, 0.0, k, state0, (1e-10, 1e-12, 50), out, np.zeros(2, dtype=np.int64)


@pytest.mark.slow
@pytest.mark.parametrize("kernel", ["run_convoy", "run_iterative"])
def test_the_step_loops_count_no_references(kernel):
    """Structure, not timing: compiled with :class:`newmark.KernelCompiler` (the kernels' pipeline), the
    loop over the steps holds no NRT_incref/NRT_decref call -- the inlined step reads the kernel's own
    arrays (:class:`newmark.ForwardStepArguments`).  Compiled from the same source by numba's default
    pipeline, it holds one pair per array the step copies (i26step measured the coupled kernel 1.4-3x
    slower for them), so the test fails if the pass stops forwarding.  Both compilations give the
    hand-computed step (x_1 = 11/24, module docstring)."""
    counts = {}
    for label, compiled in (("forwarded", njit(pipeline_class=newmark.KernelCompiler)), ("default", njit)):
        args = _kernel_arguments(kernel)
        k = compiled(getattr(newmark, kernel).py_func)
        assert k(*args) == (newmark.OK, 2)
        q = args[-1][0] if kernel == "run_convoy" else args[-2][0]
        np.testing.assert_allclose(q[:, 0], [0.0, X1], rtol=1e-13)
        counts[label] = _step_loop_refcounts(k, kernel)
    print(counts)
    assert counts["forwarded"] == (0, 0)
    assert counts["default"][0] >= 10


@njit(inline="always")
def _add_products(pair, out):
    a, b = pair
    for i in range(out.size):
        out[i] += a[i] * b[i]


def _rebinding_kernel(x, y, ns):
    out = np.zeros(x.size)
    arrays = (x, y)
    for n in range(ns):
        if n % 2 == 0:                  # a different array every other step: a copy that must not be forwarded
            a = x
        else:
            a = y
        _add_products((a, y), out)
        b = arrays[n % 2]               # assigned once, but anew at every step ...
        if n == 0:
            first = b                   # ... so this copy of step 0 is not b at the later steps
        _add_products((first, y), out)
    fixed = (x, x)                      # built once outside the loop: its items are forwarded
    for n in range(ns):
        _add_products(fixed, out)
    return out


def test_forwarding_leaves_arrays_rebound_in_the_loop_alone():
    """ForwardStepArguments replaces only copies of variables assigned once outside every loop: an
    array chosen anew at every step keeps its per-step value.  Reference: the closed form
    sum_n (a_n + x) y + ns x^2 (a_n = x for even n, y for odd; ``first`` stays x), and the same function
    compiled by numba's default pipeline (bitwise)."""
    x, y, ns = np.array([1.0, 2.0, -3.0]), np.array([0.5, -1.0, 4.0]), 5
    expected = 3 * x * y + 2 * y * y + ns * x * y + ns * x * x
    forwarded = njit(pipeline_class=newmark.KernelCompiler)(_rebinding_kernel)(x, y, ns)
    np.testing.assert_allclose(forwarded, expected, rtol=1e-15)
    np.testing.assert_array_equal(forwarded, njit(_rebinding_kernel)(x, y, ns))
