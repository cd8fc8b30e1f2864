"""The chapter studies: one Chapter 2 and one Chapter 3 crossing with their
summaries (:mod:`.crossings`), the roughness Monte Carlo of Chapter 3
(:mod:`.roughness_mc`) and the quarter-car spectra of Chapter 4 over road
realizations (:mod:`.quarter_car_mc`; seeds recorded in the results).

Units SI; displacement upward positive; tire forces on the bridge upward
positive (negative under load); impact factors in percent.
"""
from __future__ import annotations

# one study per module; every name stays importable from here
from .crossings import Chapter2Crossing, Chapter3Crossing, chapter2_crossing, chapter3_crossing
from .roughness_mc import RoughnessMonteCarlo, cached_roughness_monte_carlo, roughness_monte_carlo
from .quarter_car_mc import QuarterCarSpectra, cached_quarter_car_spectra, quarter_car_spectra

__all__ = ["chapter2_crossing", "Chapter2Crossing", "chapter3_crossing", "Chapter3Crossing", "roughness_monte_carlo",
           "RoughnessMonteCarlo", "cached_roughness_monte_carlo", "quarter_car_spectra", "QuarterCarSpectra",
           "cached_quarter_car_spectra"]
