"""What the browser tests read from a loaded page (a helper module, not a test file)."""

WRAPPED_CELLS = """
return Array.from(document.querySelectorAll('td')).filter(td => {
    const range = document.createRange();
    range.selectNodeContents(td);
    const lines = new Set(Array.from(range.getClientRects()).map(r => Math.round(r.top)));
    return lines.size > 1;
}).map(td => td.textContent);
"""
"""Script giving the text of every table cell laid out over more than one line."""
IMAGES = "return Array.from(document.images).map(i => [i.complete, i.naturalWidth]);"
"""Script giving (loaded, natural width [px]) of every image."""


def page_state(driver, uri):
    """(images as (loaded, width), the console's errors, the wrapped cells) of the page."""
    driver.get(uri)
    images = [tuple(image) for image in driver.execute_script(IMAGES)]
    errors = [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]
    return images, errors, driver.execute_script(WRAPPED_CELLS)
