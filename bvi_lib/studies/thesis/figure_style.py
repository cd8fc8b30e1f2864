"""The line styles and axis labels shared by the thesis's figures (:mod:`.figures`): speeds, spans,
prestress levels, settlement cases and road classes, as the thesis draws them."""
from __future__ import annotations

#: Line styles of the thesis's figures: speeds (Figs. 2.10-2.13), spans, prestress levels,
#: settlement cases (Figs. 3.8-3.18) and road classes.
SPEED_STYLE = {10.0: "D:", 20.0: "o-", 30.0: "*--", 40.0: "s-."}
SPAN_STYLE = {1: ":", 2: "-", 3: "--"}
SPAN_MARK = {1: "D:", 2: "o-", 3: "*--"}
LEVEL_STYLE = {0: ":", 50: "-", 80: "--", 100: "-."}
CH4_LEVEL_STYLE = {0: "-", 60: ":", 80: "-", 100: "--"}
CASE_STYLE = {"No": ":", "Left": "-", "Center": "--"}
CASE_MARK = {"No": "D:", "Left": "o-", "Center": "*-"}
CLASS_STYLE = {"S": ":", "A": "-", "B": "--", "C": "-."}
ACC = "body acceleration [m/s$^2$]"
MAX_ACC = "max |acceleration| [m/s$^2$]"
FRONT = "front wheel position [m]"


#: Spectra are drawn as their bins (a crossing of length L at speed v resolves only v/L): steps and markers.
SPECTRUM_BINS = {"drawstyle": "steps-mid", "marker": "o", "ms": 2.5}


def class_name(c: str) -> str:
    """'Smooth' for the smooth road "S", else 'Class A' etc."""
    return "Smooth" if c == "S" else f"Class {c}"
