"""The sweep section's yardstick (bench_studies.two_processes): two plain processes share the crossings and
report their time; a failing process is an error, not a figure.  Timings are printed by the bench, never asserted."""
import math

import pytest

from bvi_lib.app import bench_studies


@pytest.mark.slow
def test_two_processes_time_their_share_of_the_crossings(monkeypatch):
    t = bench_studies.two_processes(4)
    assert math.isfinite(t) and t > 0
    monkeypatch.setattr(bench_studies, "_SHARE_SCRIPT", "import sys; sys.exit(3)")
    with pytest.raises(RuntimeError, match=r"exit codes \[3, 3\]"):
        bench_studies.two_processes(4)
