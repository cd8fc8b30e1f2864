"""Shared fixtures: the thesis's bridges (Table 2.1 and Sections 3.4.2, 4.4.2)."""
import os

import pytest

import bvi_lib as bvi


@pytest.fixture(autouse=True)
def _serial_sweeps(monkeypatch):
    """Unit tests run sweeps in the test process unless they pass their own Dask client
    (tests/test_sweep_dask.py): no unit test starts a local cluster behind the suite's back."""
    if "BVI_DASK_SCHEDULER" not in os.environ:
        monkeypatch.setenv("BVI_DASK_SCHEDULER", "serial")


@pytest.fixture(autouse=True)
def _no_api_reference(monkeypatch):
    """``reproduce`` in a test skips the API reference (BVI_API=0; ~25 s of CPU per run) unless the test
    asks for it (tests/test_reproduce.py's web-pages test; tests/test_api.py builds it directly)."""
    if "BVI_API" not in os.environ:
        monkeypatch.setenv("BVI_API", "0")


#: Table 2.1: E = 32 GPa, I = 0.1014 m^4, A = 0.76 m^2, rho = 2700 kg/m^3.
EI_T21 = 32e9 * 0.1014
M_T21 = 2700.0 * 0.76
P_T21, MO_T21 = 3.113e6, 1.058e6


@pytest.fixture
def table21_two_span():
    return bvi.Bridge(spans=[18.0, 18.0], EI=EI_T21, m=M_T21, zeta=0.02,
                      prestress=bvi.Prestress(P=P_T21, Mo=MO_T21))
