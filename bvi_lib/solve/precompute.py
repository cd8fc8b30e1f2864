"""Interpolation tables shared by the runs on one bridge (thesis-independent).

:func:`bvi_lib.simulate` evaluates, at the axle positions of every step, the
mode shapes and their slopes and the road the tires meet (initial
deflection + roughness).  These are tabulated once on fine grids and
interpolated with cubic Hermite splines (values and slopes at the nodes),
evaluated compiled (:class:`HermiteTable`).

:class:`Precomputation` holds them explicitly for one modal basis: build it
once and pass it as ``simulate(..., modes=pre)`` to reuse the tables across
runs (sweeps).  Without one, :func:`bvi_lib.simulate` takes its tables from
:func:`shared_precomputation`, which keeps the last :data:`KEEP_BASES` (one per
modal basis passed, or per bridge and basis settings when it computes the modes
itself), so that repeated calls with a plain :class:`~bvi_lib.model.modal.ModalBasis`
or with ``n_modes`` only reuse them too.  Nothing is stored on the modal basis
itself.  :class:`PrecomputationCache` keeps one per bridge, unbounded, for
studies and panels that revisit bridges.

Units: m; displacements upward positive.
"""
from __future__ import annotations

from collections import OrderedDict

import numpy as np

from ..model.bridge import G
from .hermite import HermiteTable
from ..model.modal import ModalBasis, modal_analysis
from ..model.road import RoadProfile, ShiftedProfile
from ..model.statics import beam_column_deflection, initial_deflection

_GRID_STEP = 1e-2        # m, interpolation grid of the mode shapes and w_0
_ROAD_STEP = 5e-3        # m, finest interpolation grid when there is roughness

#: Largest axle table kept between runs (bytes of phi and dphi together): the last
#: one is reused by sweeps at one speed.  64 MiB holds a half car on the 36 m
#: chapter-3 bridge at dt = 1e-5 (2 x 22 MB; rebuilding it took 31 of the 72 ms
#: of a warm run); longer tables are rebuilt every run rather than kept.
KEEP_AXLE_BYTES = 64 * 2**20

#: Steps per block when a run's axle table is larger than :data:`KEEP_AXLE_BYTES`: the coupled
#: kernel then runs block by block on tables of this many steps (:meth:`Precomputation.axle_rows`),
#: evaluated just before use, instead of one table of the whole run (174 MB for 40 modes at
#: dt = 1e-5, rebuilt every run: most of such a run's time went into writing and reading it).
AXLE_BLOCK_STEPS = 4096

#: Road tables kept per basis (the oldest is dropped): a Monte Carlo meets a new road each run.
KEEP_PROFILES = 16

#: Precomputations kept by :func:`shared_precomputation` (the least recently used is dropped).
#: Each holds at most one axle table (:data:`KEEP_AXLE_BYTES`) and :data:`KEEP_PROFILES` road tables.
KEEP_BASES = 4


def _span_grids(bridge, step=_GRID_STEP):
    """Per span: uniform grid nodes including both supports, spacing <= step."""
    xs = bridge.supports
    grids = []
    for a, b in zip(xs[:-1], xs[1:]):
        n = max(int(np.ceil((b - a) / step)), 16)
        grids.append(np.linspace(a, b, n + 1))
    return grids


class ModeTable(HermiteTable):
    """Cubic-Hermite tables of the mode shapes, one per span (1 cm grid).

    Calling it with positions x, shape (n_x,), returns ``W, W'`` each of
    shape (n_x, n_modes): the mass-normalised modes and their slopes
    (error ~ (h k)^4 / 384, below 1e-8 relative for the tenth mode of an
    18 m span).  :meth:`fill` writes the axle tables of a run in place.
    Evaluating compiled (:class:`HermiteTable`) instead of through scipy
    took the axle tables of 40 modes at dt = 1e-5 (2 x 87 MB) 3.4x faster.
    """

    def __init__(self, modes: ModalBasis):
        L = modes.bridge.length
        nodes = []
        for g in _span_grids(modes.bridge):
            inner = np.clip(g, g[0] + 1e-9 * L, g[-1] - 1e-9 * L)   # one-sided slopes at hinges
            W, dW = modes.shapes(inner, (0, 1))
            W[:, [0, -1]] = modes.shapes(g[[0, -1]])
            nodes.append((g, W.T, dW.T))
        super().__init__(modes.bridge.supports, nodes)


def initial_table(bridge, modes, initial, step):
    """Per span: grid nodes, ``w_0`` and ``w_0'`` on them (``initial`` as in :func:`profile_table`).

    Returns
    -------
    list of (g, inner, w0, dw0)
        ``inner`` is the grid with the hinge nodes nudged inside the span (one-sided slopes).
    """
    L = bridge.length
    grids = _span_grids(bridge, step)
    inners = [np.clip(g, g[0] + 1e-9 * L, g[-1] - 1e-9 * L) for g in grids]
    if initial == "exact":
        # one beam-column solution for every span's nodes (inside, then the span ends): solving the
        # continuous beam once instead of twice per span (the values at each point do not change)
        q = -bridge.m * G if bridge.gravity else 0.0
        pts = np.concatenate(inners + [g[[0, -1]] for g in grids])
        w_all, dw_all = beam_column_deflection(bridge, pts, q=q, Mo=bridge.Mo, derivative=(0, 1))
        cuts = np.cumsum([g.size for g in inners])
        w_in, dw_in = np.split(w_all[:cuts[-1]], cuts[:-1]), np.split(dw_all[:cuts[-1]], cuts[:-1])
        w_ends = w_all[cuts[-1]:].reshape(-1, 2)
    out = []
    for s, (g, inner) in enumerate(zip(grids, inners)):
        if initial == "none":
            w0, dw0 = np.zeros(g.size), np.zeros(g.size)
        elif initial == "exact":
            w0, dw0 = w_in[s].copy(), dw_in[s]
            w0[[0, -1]] = w_ends[s]
        else:
            w0 = initial_deflection(bridge, g, modes)
            # central differences inside the segment, one-sided at its ends (the bridge's ends, a hinge's kink)
            h = 1e-6 * L
            x0, x1 = next((seg.x0, seg.x1) for seg in bridge.segments if seg.x0 <= g[0] and g[-1] <= seg.x1)
            lo, hi = np.clip(inner - h, x0, x1), np.clip(inner + h, x0, x1)
            dw0 = (initial_deflection(bridge, hi, modes) - initial_deflection(bridge, lo, modes)) / (hi - lo)
        out.append((g, inner, w0, dw0))
    return out


def profile_step(road) -> float:
    """Grid step (m) of the road tables: 1 cm, finer with roughness (1/20 of its spacing, <= 5 mm)."""
    if road is None:
        return _GRID_STEP
    return min(_GRID_STEP, getattr(road, "spacing", 0.1) / 20, _ROAD_STEP)


def profile_table(bridge, modes, road, initial, w0_table=None):
    """Cubic-Hermite table of ``w_0(x) + r(x)`` over the bridge.

    Parameters
    ----------
    bridge, modes
        The bridge and its basis (for ``initial="modal"``).
    road : None or callable ``road(x, derivative)``
        Roughness (normalised by :func:`bvi_lib.model.road.road_function`).
    initial : {"exact", "modal", "none"}
    w0_table : list, optional
        :func:`initial_table` of this bridge at :func:`profile_step` of `road`
        (reused across roads: the initial deflection does not depend on them).

    Returns
    -------
    HermiteTable
        Callable x -> (u, du/dx), each of shape (n_x,) (m, upward positive).
    """
    if w0_table is None:
        w0_table = initial_table(bridge, modes, initial, profile_step(road))
    nodes = []
    for g, inner, w0, dw0 in w0_table:
        if road is not None:
            rf = getattr(road, "fast", road)
            w0 = w0 + rf(g)
            dw0 = dw0 + rf(inner, 1)
        nodes.append((g, w0, dw0))
    return HermiteTable(bridge.supports, nodes)


class Precomputation:
    """The interpolation tables of one modal basis, reusable across runs.

    Parameters
    ----------
    modes : ModalBasis

    Attributes
    ----------
    modes : ModalBasis
    mode_table : ModeTable
        Mode shapes and slopes, built on first use.
    """

    def __init__(self, modes: ModalBasis):
        if not isinstance(modes, ModalBasis):
            raise TypeError(f"modes must be a ModalBasis (from bvi_lib.modal_analysis), got {type(modes).__name__}")
        self.modes = modes
        self._mode_table = None
        self._profiles = {}
        self._initial = {}
        self._axles = None

    def __getstate__(self):
        """Pickled (sent to sweep workers) without the per-run caches: the last axle table
        (up to 16 MB) and the road tables are rebuilt on demand; the mode table is kept."""
        state = dict(self.__dict__)
        state["_profiles"], state["_axles"] = {}, None
        return state

    @property
    def bridge(self):
        return self.modes.bridge

    @property
    def mode_table(self) -> ModeTable:
        if self._mode_table is None:
            self._mode_table = ModeTable(self.modes)
        return self._mode_table

    def profile(self, road, initial: str):
        """:func:`profile_table` for `road` (normalised) and `initial`; kept for
        smooth roads and RoadProfiles (keyed by their fingerprint, the last
        :data:`KEEP_PROFILES`), rebuilt for a plain callable (the same function
        object can return other values later).  The initial deflection on the
        grid (:func:`initial_table`) is computed once per grid step and reused
        for every road."""
        w0_key = (initial, profile_step(road))
        if w0_key not in self._initial:
            self._initial[w0_key] = initial_table(self.bridge, self.modes, initial, w0_key[1])
        w0 = self._initial[w0_key]
        if road is not None and not isinstance(road, (RoadProfile, ShiftedProfile)):
            return profile_table(self.bridge, self.modes, road, initial, w0)
        key = (initial, None if road is None else road.fingerprint)
        if key not in self._profiles:
            if len(self._profiles) >= KEEP_PROFILES:             # Monte Carlo: one road per run
                self._profiles.pop(next(iter(self._profiles)))
            self._profiles[key] = profile_table(self.bridge, self.modes, road, initial, w0)
        return self._profiles[key]

    def axle_modes(self, x, on, key) -> tuple:
        """Mode values and slopes under each axle, ``phi, dphi`` of shape
        (n_steps, n_axles, n_modes) (zero off the bridge); `key` identifies
        the kinematics (speed, dt, n_steps, offsets), the last small table is kept."""
        if self._axles is not None and self._axles[0] == key:
            return self._axles[1]
        ns, na = x.shape
        phi = np.zeros((ns, na, self.modes.n_modes))
        dphi = np.zeros_like(phi)
        self.mode_table.fill(x, on, phi, dphi)
        phi.flags.writeable = dphi.flags.writeable = False
        if 2 * phi.nbytes <= KEEP_AXLE_BYTES:
            self._axles = (key, (phi, dphi))
        return phi, dphi


    def axle_bytes(self, n_steps: int, n_axles: int) -> int:
        """Bytes of the axle tables ``phi, dphi`` of a run (:meth:`axle_modes`)."""
        return 2 * 8 * n_steps * n_axles * self.modes.n_modes

    def has_axles(self, key) -> bool:
        """Whether the axle table kept is the one of the kinematics `key` (:meth:`axle_modes`)."""
        return self._axles is not None and self._axles[0] == key

    def axle_rows(self, x, on, lo: int, hi: int) -> tuple:
        """Rows ``lo:hi`` of :meth:`axle_modes` (the same values, bit for bit), built now and not
        kept: ``phi, dphi`` of shape (hi - lo, n_axles, n_modes)."""
        shape = (hi - lo, x.shape[1], self.modes.n_modes)
        phi, dphi = np.zeros(shape), np.zeros(shape)
        self.mode_table.fill(x[lo:hi], on[lo:hi], phi, dphi)
        return phi, dphi


class PrecomputationCache:
    """One :class:`Precomputation` per bridge, built on first use.

    Sweeps and panels meet the same few bridges again and again; calling the
    cache with a bridge returns the tables of its modal basis, computing the
    modal analysis only the first time.  Bridges are keyed by their ``repr``
    (frozen value objects: equal parameters, equal key).

    Parameters
    ----------
    n_modes : int
    method : {"ritz", "fe"}
    n_functions, n_elements : int, optional
        As in :func:`bvi_lib.modal_analysis` (ritz, fe).
    """

    def __init__(self, n_modes: int = 10, method: str = "ritz", n_functions: int | None = None,
                 n_elements: int | None = None):
        self.n_modes, self.method, self.n_functions, self.n_elements = n_modes, method, n_functions, n_elements
        self._built = {}

    def __call__(self, bridge) -> Precomputation:
        key = repr(bridge)
        if key not in self._built:
            self._built[key] = Precomputation(modal_analysis(bridge, self.n_modes, self.method, n_functions=self.n_functions,
                                                                       n_elements=self.n_elements))
        return self._built[key]

    def __len__(self) -> int:
        return len(self._built)


#: The Precomputations kept by :func:`shared_precomputation`, least recently used first (read it, do not edit it).
SHARED: "OrderedDict[tuple, Precomputation]" = OrderedDict()


def shared_precomputation(bridge, n_modes: int = 10, method: str = "ritz", n_functions: int | None = None,
                          n_elements: int | None = None, modes: ModalBasis | None = None) -> Precomputation:
    """The tables :func:`bvi_lib.simulate` uses when it is given no :class:`Precomputation`.

    Given `modes`, the Precomputation of that very basis object (keyed by identity);
    otherwise the one of ``modal_analysis(bridge, n_modes, method, n_functions,
    n_elements)``, keyed by ``repr(bridge)`` and those settings (a bridge is a frozen
    value object: equal parameters, equal modes), so the modal analysis itself is
    done once.  The last :data:`KEEP_BASES` are kept, most recently used first.

    Returns
    -------
    Precomputation
    """
    if modes is not None:
        if not isinstance(modes, ModalBasis):
            raise TypeError("modes must be a ModalBasis (from bvi_lib.modal_analysis) or a Precomputation, "
                            f"got {type(modes).__name__}")
        key = ("basis", id(modes))           # the entry holds `modes`: its id is not reused while kept
    else:
        key = ("bridge", repr(bridge), n_modes, method, n_functions, n_elements)
    pre = SHARED.get(key)
    if pre is None or (modes is not None and pre.modes is not modes):
        pre = Precomputation(modes if modes is not None else
                             modal_analysis(bridge, n_modes, method, n_functions=n_functions, n_elements=n_elements))
        SHARED[key] = pre
        while len(SHARED) > KEEP_BASES:
            SHARED.popitem(last=False)
    SHARED.move_to_end(key)
    return pre


def clear_shared() -> None:
    """Drop the tables kept by :func:`shared_precomputation` (to free their memory)."""
    SHARED.clear()
