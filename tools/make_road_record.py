"""Make data/roads/iso_b_record.csv: a synthetic profilometer record for notebook 00 (run from the
repository root: python3 tools/make_road_record.py).  Deterministic: the same file every time.

An ISO 8608 class B realisation (bvi_lib.RoadProfile, amplitude="iso", seed 2026, no end taper,
shortest wavelength 0.1 m) over 80 m, sampled every 5 cm as a profilometer would, elevations
rounded to 0.01 mm (a profilometer's resolution).  It is *not* a measurement: it stands in for one
so that the format, the validation and a run on approach, bridge and exit can be shown with data
that ships with the repository.
"""
from pathlib import Path

import numpy as np

import bvi_lib as bvi
from bvi_lib.model.road_record import write_csv

LENGTH, DX, SEED, RESOLUTION = 80.0, 0.05, 2026, 1e-5
OUT = Path(__file__).resolve().parent.parent / "data" / "roads" / "iso_b_record.csv"


def main():
    profile = bvi.RoadProfile("B", LENGTH, seed=SEED, spacing=0.1, taper=0.0, amplitude="iso")
    x = np.round(np.arange(0.0, LENGTH + DX / 2, DX), 10)
    r = np.round(profile(x) / RESOLUTION) * RESOLUTION
    source = (f"Synthetic profilometer record (not a measurement), made by tools/make_road_record.py:\n"
              f"ISO 8608 class B, bvi_lib.RoadProfile('B', {LENGTH:g}, seed={SEED}, spacing=0.1, taper=0.0, "
              f"amplitude='iso'),\nsampled every {DX:g} m, elevations rounded to {RESOLUTION * 1e3:g} mm.\n"
              "Columns: x_m = position along the wheel track (m), r_m = elevation (m, upward positive).")
    write_csv(OUT, x, r, source=source)
    print(f"wrote {OUT} ({x.size} samples)")


if __name__ == "__main__":
    main()
