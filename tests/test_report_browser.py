"""The browser checks of the reports (`tests/page_checks.py`) fail where they should: a missing
figure, a script error and a wrapped value are all seen. The reports themselves are checked in
`tests/test_compare.py` (the compare report)."""

from page_checks import page_state


def test_the_checks_see_a_broken_figure_an_error_and_a_wrapped_value(browser, tmp_path):
    page = tmp_path / "broken.html"
    page.write_text("<html><body><img src='missing.png'><table><tr><td style='width:2em'>"
                    "+44.8 %</td></tr></table><script>undefined_function()</script>"
                    "</body></html>")
    images, errors, wrapped = page_state(browser, page.as_uri())
    assert images == [(True, 0)]
    assert len(errors) >= 2   # the missing figure and the script error
    assert wrapped == ["+44.8 %"]
