"""Bridge and Prestress: geometry, derived quantities, input validation."""
import os

import numpy as np
import pytest

import bvi_lib as bvi
from conftest import EI_T21, M_T21

#: True under mutation testing (tools/mutate.py): mutmut 3 sets MUTANT_UNDER_TEST in every process
#: it runs tests in (to "" for the clean run).  Its trampoline wraps each mutated function in one
#: more frame, so a warning's ``stacklevel`` points inside mutmut, not at the caller: the checks
#: that a warning names the caller's line are not made there (everything else is).
UNDER_MUTMUT = "MUTANT_UNDER_TEST" in os.environ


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


def test_prestress_scaling_at_zero_and_without_force():
    """Mutation testing (bridge.Prestress.scaled): factors of 0 are legal (no prestress, a straight
    tendon), negative ones are refused naming the factor; a pure moment (P = 0) is scaled by
    e_factor alone (there is no force to scale)."""
    ps = bvi.Prestress(P=3.113e6, Mo=1.058e6)
    none = ps.scaled(P_factor=0.0)
    assert none.P == 0.0 and none.Mo == 0.0
    straight = ps.scaled(e_factor=0.0)
    assert straight.P == ps.P and straight.Mo == 0.0
    moment = bvi.Prestress(P=0.0, Mo=1e5).scaled(P_factor=0.5, e_factor=2.0)
    assert moment.P == 0.0 and moment.Mo == pytest.approx(2e5)
    for kw, name in ((dict(P_factor=-0.1), "P_factor"), (dict(e_factor=-0.1), "e_factor")):
        with pytest.raises(ValueError, match=f"^{name} must be"):
            ps.scaled(**kw)


def test_bridge_stores_its_validated_values():
    """Spans become a tuple of floats (a scalar is one span), EI, m and zeta Python floats; 20 spans
    are the most accepted; a span of any positive length is legal."""
    b = bvi.Bridge(spans=np.array([18, 18]), EI=np.int64(3_000_000_000), m=np.array(2000), zeta=np.float32(0.02))
    assert b.spans == (18.0, 18.0) and all(type(s) is float for s in b.spans)
    assert type(b.EI) is float and type(b.m) is float and type(b.zeta) is float
    assert bvi.Bridge(spans=18.0, EI=1e9, m=1e3).spans == (18.0,)
    assert bvi.Bridge(spans=[0.5], EI=1e9, m=1e3).length == 0.5
    assert bvi.Bridge(spans=[5.0] * 20, EI=1e9, m=1e3).n_spans == 20
    with pytest.raises(ValueError, match="^spans: at most 20 spans are supported, got 21$"):
        bvi.Bridge(spans=[5.0] * 21, EI=1e9, m=1e3)


@pytest.mark.parametrize("kw, match", [(dict(spans=[]), r"^spans must be a non-empty sequence"),
                                       (dict(EI=-1.0), r"^EI \[N m\^2\] must be"),
                                       (dict(m=0.0), r"^m \[kg/m\] must be"),
                                       (dict(zeta=1.0), r"^zeta must be")])
def test_bridge_errors_name_the_parameter_with_its_unit(kw, match):
    args = dict(spans=[18.0], EI=1e9, m=1e3)
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        bvi.Bridge(**args)


def test_high_damping_warns_above_20_percent_at_the_callers_line():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        bvi.Bridge(spans=[18.0], EI=1e9, m=1e3, zeta=0.2)                 # the threshold itself: no warning
    with pytest.warns(UserWarning, match="zeta = 0.25 is far above") as rec:
        bvi.Bridge(spans=[18.0], EI=1e9, m=1e3, zeta=0.25)
    assert UNDER_MUTMUT or rec[0].filename == __file__                  # stacklevel points at the caller


def test_settlement_limits_use_the_spans_beside_the_support():
    """Mutation testing (bridge._checked_settlement): every support 0..n_spans may settle; the angular
    distortion s / (shorter adjacent span) is checked against AASHTO's 0.004 (continuous, warning)
    and the model's 0.05 (error, which prints the limit in metres) -- with the spans beside the
    support: on spans 10, 30, 30 m, 0.2 m at support 1 is 0.02 of the 10 m span."""
    import warnings

    b = bvi.Bridge(spans=[18.0, 18.0], EI=1e9, m=1e3, settlement={np.int64(2): 0.01})
    assert b.settlement == {2: 0.01} and type(next(iter(b.settlement))) is int and b.support_displacement(2) == -0.01
    with pytest.raises(ValueError, match="settlement support number"):
        bvi.Bridge(spans=[18.0, 18.0], EI=1e9, m=1e3, settlement={3: 0.01})
    with pytest.warns(UserWarning, match=r"support 1: angular distortion 0.02 exceeds the AASHTO limit 0.004") as rec:
        bvi.Bridge(spans=[10.0, 30.0, 30.0], EI=1e9, m=1e3, settlement={1: 0.2})
    assert UNDER_MUTMUT or rec[0].filename == __file__                  # (not under mutmut: see UNDER_MUTMUT)
    with warnings.catch_warnings():
        warnings.simplefilter("error")                                   # exactly at the limit: legal, silent
        bvi.Bridge(spans=[10.0, 30.0, 30.0], EI=1e9, m=1e3, settlement={3: 0.12})
    with pytest.raises(ValueError, match=r"adjacent span \(0\.5 m\)"):
        bvi.Bridge(spans=[10.0, 30.0, 30.0], EI=1e9, m=1e3, settlement={1: 0.6})
    with pytest.raises(ValueError, match=r"adjacent span \(0\.5 m\)"):
        bvi.Bridge(spans=[30.0, 30.0, 10.0], EI=1e9, m=1e3, settlement={3: 0.6})


def test_near_buckling_warning_states_the_fraction_and_the_amplification():
    """One simply supported span: P_cr = pi^2 EI / L^2 (Euler); at 95 % the camber is amplified
    1 / (1 - 0.95) = 20x, and exactly P_cr is refused."""
    EI, L = 1e9, 20.0
    P_cr = np.pi**2 * EI / L**2
    with pytest.warns(UserWarning, match=r"is 95 % of the buckling load .* amplified 20x") as rec:
        bvi.Bridge(spans=[L], EI=EI, m=1e3, prestress=bvi.Prestress(P=0.95 * P_cr))
    assert UNDER_MUTMUT or rec[0].filename == __file__                  # (not under mutmut: see UNDER_MUTMUT)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")                                   # half the buckling load: silent
        bvi.Bridge(spans=[L], EI=EI, m=1e3, prestress=bvi.Prestress(P=0.5 * P_cr))
    exact = bvi.Bridge(spans=[L], EI=EI, m=1e3).buckling_load
    assert exact == pytest.approx(P_cr, rel=1e-6)
    with pytest.raises(ValueError, match="at or beyond the buckling load"):
        bvi.Bridge(spans=[L], EI=EI, m=1e3, prestress=bvi.Prestress(P=exact))


def test_flags_and_prestress_are_stored_as_checked():
    b = bvi.Bridge(spans=[18.0], EI=1e9, m=1e3, prestress=None, gravity=np.True_, continuous=np.False_)
    assert b.prestress == bvi.Prestress() and b.gravity is True and b.continuous is False and b.settlement == {}
    for text in ("18", b"18", {0: 18.0}, None):
        with pytest.raises(TypeError, match=r"^spans must be a sequence of span lengths in m"):
            bvi.Bridge(spans=text, EI=1e9, m=1e3)
    with pytest.raises(TypeError, match=r"^prestress .*bvi_lib\.Prestress, or None"):
        bvi.Bridge(spans=[18.0], EI=1e9, m=1e3, prestress=5.0)


def test_settlement_messages_and_the_model_limit_itself():
    """Mutation testing (bridge._checked_settlement): the support number's error names it first; the
    model's limit |s| <= 0.05 x the shorter adjacent span is inclusive (0.5 m beside a 10 m span is
    legal, with the AASHTO warning); the warning names the span type with its own limit (AASHTO
    angular distortion 0.004 continuous, 0.008 simple spans)."""
    with pytest.raises(ValueError, match=r"^settlement support number must be an integer in \[0, 2\], got 3"):
        bvi.Bridge(spans=[18.0, 18.0], EI=1e9, m=1e3, settlement={3: 0.01})
    with pytest.warns(UserWarning, match=r"angular distortion 0\.05 exceeds the AASHTO limit 0\.004 for continuous spans"):
        b = bvi.Bridge(spans=[10.0, 30.0, 30.0], EI=1e9, m=1e3, settlement={1: 0.5})
    assert b.support_displacement(1) == -0.5
    with pytest.warns(UserWarning, match=r"angular distortion 0\.01 exceeds the AASHTO limit 0\.008 for simple spans"):
        bvi.Bridge(spans=[10.0, 30.0, 30.0], EI=1e9, m=1e3, settlement={1: 0.1}, continuous=False)


def test_the_near_buckling_warning_starts_above_the_documented_fraction():
    """NEAR_BUCKLING is the fraction "above which a warning is given": at exactly 0.9 P_cr the bridge is
    built silently, one ulp above it warns (the buckling load depends on EI and the spans only, so the
    unstressed bridge gives the P_cr the check uses)."""
    import warnings

    from bvi_lib.model.bridge import NEAR_BUCKLING

    EI, L = 1e9, 20.0
    P_cr = bvi.Bridge(spans=[L], EI=EI, m=1e3).buckling_load
    at = NEAR_BUCKLING * P_cr
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        b = bvi.Bridge(spans=[L], EI=EI, m=1e3, prestress=bvi.Prestress(P=at))
    assert b.buckling_load == P_cr
    with pytest.warns(UserWarning, match=r"is 90 % of the buckling load .* amplified 10x"):
        bvi.Bridge(spans=[L], EI=EI, m=1e3, prestress=bvi.Prestress(P=np.nextafter(at, np.inf)))


def test_type_errors_name_the_field_and_the_buckling_check_has_no_threshold():
    """Mutation testing (Bridge.__post_init__): wrong types are refused naming the field and what it
    takes; the buckling check applies to any positive P -- a 10 m span with EI = 1 N m^2 buckles at
    P_cr = pi^2 EI / L^2 = 0.099 N (Euler), so P = 0.5 N is refused."""
    with pytest.raises(TypeError, match=r"^prestress must be a Prestress \(bvi_lib\.Prestress, or None\), got str"):
        bvi.Bridge(spans=[10.0], EI=1e9, m=1e3, prestress="x")
    with pytest.raises(TypeError, match=r"^gravity must be True or False, got str"):
        bvi.Bridge(spans=[10.0], EI=1e9, m=1e3, gravity="yes")
    with pytest.raises(TypeError, match=r"^continuous must be True or False, got int"):
        bvi.Bridge(spans=[10.0], EI=1e9, m=1e3, continuous=1)
    assert bvi.Bridge(spans=[10.0], EI=1.0, m=1e3).buckling_load == pytest.approx(np.pi**2 / 100.0, rel=1e-6)
    with pytest.raises(ValueError, match=r"prestress P = 0\.5 N is at or beyond the buckling load P_cr = 0\.098696 N"):
        bvi.Bridge(spans=[10.0], EI=1.0, m=1e3, prestress=bvi.Prestress(P=0.5))


def test_prestress_type_errors_name_the_field_with_its_unit():
    """Mutation testing (Prestress.__post_init__): each field's error starts with its name and unit."""
    with pytest.raises(TypeError, match=r"^P \[N\] \(compression positive\) must be a real number, got str"):
        bvi.Prestress(P="a")
    with pytest.raises(TypeError, match=r"^Mo \[N m\] must be a real number, got str"):
        bvi.Prestress(P=1.0, Mo="x")
    with pytest.raises(TypeError, match=r"^e \[m\] must be a real number, got str"):
        bvi.Prestress(P=1.0, e="y")


def test_prestress_fields_are_consistent_floats_and_the_eccentricity_bound_is_inclusive():
    """Prestress (thesis Mo = P e): given e, Mo is P e (and e is kept even when P = 0); given neither,
    Mo = 0 and e = 0; both given must agree to 1e-9 relative or 1e-9 N m absolute; every field is a
    Python float; |e| <= 10 m is the bound (10 m accepted, a hair beyond refused)."""
    p = bvi.Prestress(P=np.float32(2.0e6), e=1)
    assert (p.P, p.Mo, p.e) == (2.0e6, 2.0e6, 1.0) and all(type(v) is float for v in (p.P, p.Mo, p.e))
    assert (bvi.Prestress(P=1e6).Mo, bvi.Prestress(P=1e6).e) == (0.0, 0.0)
    zero = bvi.Prestress(P=0.0, e=0.3)
    assert (zero.Mo, zero.e) == (0.0, 0.3)
    ok = bvi.Prestress(P=1e7, Mo=1e7 * 0.5 * (1 + 1e-10), e=0.5)
    assert ok.Mo == 5e6
    assert bvi.Prestress(P=0.0, Mo=5e-10, e=0.3).Mo == 0.0
    msg = r"^give either Mo or e \(Mo = P\*e\), not two inconsistent values$"
    for P, Mo, e in ((1e7, 5e6 * (1 + 1e-6), 0.5), (1e7, 5e6 + 0.5, 0.5), (0.0, 5e-9, 0.3)):
        with pytest.raises(ValueError, match=msg):
            bvi.Prestress(P=P, Mo=Mo, e=e)
    for e in (10.0, -10.0):
        assert bvi.Prestress(P=1e6, e=e).Mo == 1e7 * np.sign(e)
    for e in (10.000001, -10.5):
        with pytest.raises(ValueError, match=r"^e \[m\] \(tendon eccentricity\) must satisfy \|e\| <= 10 m, got "):
            bvi.Prestress(P=1e6, e=e)
