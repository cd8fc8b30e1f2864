"""Bridge and Prestress: geometry, derived quantities, input validation."""
import numpy as np
import pytest

import bvi_lib as bvi
from conftest import EI_T21, M_T21


def test_prestress_from_eccentricity():
    ps = bvi.Prestress(P=3.113e6, e=0.34)
    assert ps.Mo == pytest.approx(3.113e6 * 0.34)
    assert bvi.Prestress(P=2.0, Mo=1.0).e == pytest.approx(0.5)


def test_prestress_inconsistent_mo_and_e():
    with pytest.raises(ValueError, match="Mo or e"):
        bvi.Prestress(P=1e6, Mo=1e5, e=0.5)


def test_prestress_scaling_keeps_eccentricity():
    ps = bvi.Prestress(P=3.113e6, Mo=1.058e6)
    s = ps.scaled(P_factor=0.6)
    assert s.P == pytest.approx(0.6 * ps.P) and s.Mo == pytest.approx(0.6 * ps.Mo)
    s2 = ps.scaled(P_factor=2.0, e_factor=0.5)
    assert s2.Mo == pytest.approx(ps.Mo)


def test_supports_and_segments():
    b = bvi.Bridge(spans=[11.0, 18.0, 30.0], EI=1e9, m=1000.0)
    np.testing.assert_allclose(b.supports, [0, 11, 29, 59])
    assert len(b.segments) == 1 and b.segments[0].support_ids == (0, 1, 2, 3)
    h = b.with_(continuous=False)
    assert [s.support_ids for s in h.segments] == [(0, 1), (1, 2), (2, 3)]


# Bad input: see tests/test_bad_input.py (one table for the whole public API).


@pytest.mark.slow
def test_prestress_at_buckling_is_rejected():
    """P_cr of two equal continuous spans is pi^2 EI / L^2 (each span buckles
    as a pinned column, the interior support sitting on a node)."""
    P_cr = np.pi**2 * EI_T21 / 18.0**2
    with pytest.warns(UserWarning, match="buckling load"):          # legal, but amplified 100x
        bvi.Bridge(spans=[18.0, 18.0], EI=EI_T21, m=M_T21, prestress=bvi.Prestress(P=0.99 * P_cr))
    with pytest.raises(ValueError, match="buckling"):
        bvi.Bridge(spans=[18.0, 18.0], EI=EI_T21, m=M_T21, prestress=bvi.Prestress(P=1.001 * P_cr))


def test_settlement_sign():
    b = bvi.Bridge(spans=[18.0, 18.0], EI=EI_T21, m=M_T21, settlement={1: 0.072})
    assert b.support_displacement(1) == -0.072 and b.support_displacement(0) == 0.0
