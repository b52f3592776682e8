from __future__ import annotations

import pandas as pd

from fiberdt.presentation.tables import to_latex, to_markdown


def test_renderings_keep_every_cell():
    frame = pd.DataFrame({"scheme": ["vv_paper", "euler"], "alpha": [2.82051, 3.99271], "n": [100, 500]})
    md = to_markdown(frame, {"alpha": "{:.3f}"})
    assert md.splitlines()[0] == "| scheme | alpha | n |"
    assert "| vv_paper | 2.821 | 100 |" in md
    tex = to_latex(frame, {"alpha": "{:.3f}"})
    assert r"vv\_paper & 2.821 & 100 \\" in tex
    assert r"\begin{tabular}{lrr}" in tex


def test_latex_escapes_what_latex_would_read_as_markup():
    frame = pd.DataFrame({"diff. (%)": [1.5], "fit_name": ["a&b"]})
    tex = to_latex(frame, {"diff. (%)": "{:+.2f}"})
    assert r"diff. (\%) & fit\_name \\" in tex
    assert r"+1.50 & a\&b \\" in tex
    assert "(%)" not in tex


def test_a_math_cell_is_kept_and_every_other_cell_escaped():
    """The reference-step cells read sqrt(Me/K) and dt_Guo, raw text, when
    every cell was escaped."""
    from fiberdt.presentation.tables import TexMath

    frame = pd.DataFrame({"reference": [TexMath(r"$\sqrt{M_e/K}$"), "dt_Guo"], "share": ["5%", "a&b"]})
    body = to_latex(frame).splitlines()
    assert r"$\sqrt{M_e/K}$ & 5\% \\" in body and r"dt\_Guo & a\&b \\" in body


def test_tex_number_keeps_the_digits_rounding_made():
    """6002.6 s printed as 6 x 10^3 and 0.0019988 as 0.002 (%g drops
    trailing zeros, so three significant digits read as one); a setting such
    as 1e-6 keeps its short form."""
    from fiberdt.presentation.tables import tex_number

    assert tex_number(6002.6, 3) == "$6.00\\times 10^{3}$"
    assert tex_number(0.0019988, 3) == "0.00200"
    assert tex_number(1e-6, 3) == "$1\\times 10^{-6}$"
    assert tex_number(0.5, 3) == "0.5"
    assert tex_number(100.0, 3) == "100"
    assert tex_number(2.60854e-6, 6) == "$2.60854\\times 10^{-6}$"
    for value in (6002.6, 0.0019988, 3.04e-16, 1.5e9, 123456.0):
        shown = tex_number(value, 3).strip("$").replace("\\times 10^{", "e").rstrip("}")
        assert float(shown) == float(f"{value:.3g}")
