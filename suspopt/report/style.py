"""The report's look, shared by the HTML and the PDF: colours, number formats."""

from __future__ import annotations

import math

BASELINE = "#8c8c8c"            # grey, dashed: the design as given
OPTIMISED = "#1f5fbf"           # blue, solid: the optimised design
BAND = "#2ca02c"                # target bands (shaded)
CASE_COLOURS = ("#1f5fbf", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
                "#8c564b", "#e377c2")
DESIGNS_STYLE = {"baseline": {"color": BASELINE, "ls": "--", "lw": 1.4, "label": "baseline"},
         "optimised": {"color": OPTIMISED, "ls": "-", "lw": 1.8, "label": "optimised"}}
PASS, FAIL = "pass", "FAIL"


def fmt(v, digits: int = 4) -> str:
    """A number for a table: ``digits`` significant figures (at least 1 decimal for
    values of 1-1000, plain notation in 1e-4..1e7), "0" below 1e-6 (zero to the solver's
    tolerance), "—" when undefined."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, str):
        return v
    v = float(v)
    if not math.isfinite(v):
        return "—"
    a = abs(v)
    if a < 1e-6:                  # zero to the solver's tolerance (a bound met exactly)
        return "0"
    if a >= 1e7 or a < 1e-4:
        return f"{v:.{digits - 1}e}"
    decimals = max(0, digits - 1 - int(math.floor(math.log10(a))))
    text = f"{v:.{decimals}f}"
    return "0" if float(text) == 0 else text


def fmt_mm(v) -> str:
    """A coordinate or a move in mm: to 0.01 mm."""
    return "—" if v is None or not math.isfinite(v) else f"{v:.2f}".replace("-0.00", "0.00")


def signed(v, digits: int = 4) -> str:
    text = fmt(v, digits)
    return text if text.startswith(("-", "—")) or text == "0" else "+" + text


#: a unit as the registry spells it (ASCII) -> as a reader reads it
_UNIT_TEXT = {"m/s2": "m/s²", "m/s^2": "m/s²", "kg cm2": "kg cm²", "m2": "m²"}


def unit_text(unit: str) -> str:
    return _UNIT_TEXT.get(unit, unit)
