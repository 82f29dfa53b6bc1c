"""The review page in a real browser: Debian's chromium through chromium-driver and Selenium.

Skipped where chromium, chromium-driver or Selenium is missing (``make setup`` installs them).
Set ``CRAFTER_REVIEW_SCREENSHOT`` to a PNG path to keep the page's screenshot (as
``stages/review/page.png`` was made).
"""
from __future__ import annotations

import os
import shutil

import pytest

CHROMIUM = shutil.which("chromium")
CHROMEDRIVER = shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(not (CHROMIUM and CHROMEDRIVER), reason="needs Debian's chromium and chromium-driver")


@pytest.fixture
def browser():
    webdriver = pytest.importorskip("selenium.webdriver")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1400,900",
                 "--use-angle=swiftshader", "--enable-unsafe-swiftshader"):
        options.add_argument(flag)
    driver = webdriver.Chrome(service=webdriver.ChromeService(executable_path=CHROMEDRIVER), options=options)
    # A loaded machine's software WebGL can keep the renderer busy past the 10 s defaults.
    driver.set_script_timeout(120)
    driver.set_page_load_timeout(300)
    yield driver
    driver.quit()


def _save_screenshot(browser, path: str, tries: int = 3) -> bool:
    """Return whether the page's screenshot was saved to ``path``: a software-WebGL renderer on a loaded machine
    (two test processes on two cores) can miss chromedriver's fixed 10 s reply once; a later try is asked."""
    from selenium.common.exceptions import TimeoutException

    for _ in range(tries - 1):
        try:
            return browser.save_screenshot(path)
        except TimeoutException:
            pass
    return browser.save_screenshot(path)


def test_mute_collision_changes_frames_and_clicking_an_order_jumps_to_it(paper_shot, serve, browser, tmp_path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    wait = WebDriverWait(browser, 60)
    browser.get(serve(paper_shot) + "/?view3d=off")  # no Blender export in this quick test
    wait.until(lambda d: d.execute_script("return window.reviewReady === true"))
    assert not browser.find_element(By.ID, "error").is_displayed()
    frames = browser.find_element(By.ID, "frames").text
    assert "Amy" in frames and "interact" in frames

    for name in ("collision.usda", "sync.usda"):
        browser.find_element(By.CSS_SELECTOR, f'input[data-layer="{name}"]').click()
    wait.until(lambda d: d.execute_script("return window.reviewOrdersMuted") == "collision.usda,sync.usda")
    assert browser.find_element(By.ID, "frames").text != frames
    assert "muted=collision.usda,sync.usda" in browser.current_url

    hug = next(li for li in browser.find_elements(By.CSS_SELECTOR, "li.order[data-character=Amy]")
               if "hug" in li.text)
    hug.click()
    assert browser.find_element(By.ID, "frame").text == hug.get_attribute("data-start")
    assert browser.find_element(By.ID, "scrub").get_attribute("value") == hug.get_attribute("data-start")
    assert "active" in hug.get_attribute("class")

    screenshot = os.environ.get("CRAFTER_REVIEW_SCREENSHOT") or str(tmp_path / "page.png")
    assert _save_screenshot(browser, screenshot)


def _pixels(browser) -> "np.ndarray":
    import base64
    import io

    import numpy as np
    from PIL import Image

    url = browser.execute_script("return window.review.capture()")
    return np.asarray(Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB"), dtype=np.int16)


def _contact_frame(shot) -> int:
    """Return the frame the motion module says the paper shot's hug holds its contacts."""
    import json

    from pxr import Usd

    stage = Usd.Stage.Open(str(shot))
    checks = stage.GetPrimAtPath("/Shot/Orders/Amy").GetAttribute("crafter:motionChecks").Get()
    return next(int(check["frame"]) for check in map(json.loads, checks) if check["kind"] == "interaction")


def _changed(a, b) -> int:
    import numpy as np

    return int((np.abs(a - b).max(axis=-1) > 24).sum())


def _settled(browser, tries: int = 60):
    """Return the 3D view's pixels once two captures 0.5 s apart agree (textures decode after load)."""
    import time

    previous = _pixels(browser)
    for _ in range(tries):
        time.sleep(0.5)
        current = _pixels(browser)
        if _changed(current, previous) < 0.0005 * current.shape[0] * current.shape[1]:
            return current
        previous = current
    raise AssertionError("the 3D view kept changing")


def test_worst_frames_and_the_3d_view_show_both_characters_at_the_hug(paper_shot, serve, browser, tmp_path):
    """The GLB of the shot is exported (Blender) and drawn by three.js; at the hug's contact frame,
    hiding either character changes the live camera's image: both are in view."""
    import numpy as np
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    browser.get(serve(paper_shot) + "/")
    WebDriverWait(browser, 600).until(lambda d: d.execute_script("return window.reviewModelLoaded > 0"))
    wait = WebDriverWait(browser, 120)
    wait.until(lambda d: d.find_elements(By.CSS_SELECTOR, "#worst tr.worst-row"))
    row = browser.find_elements(By.CSS_SELECTOR, "#worst tr.worst-row")[0]
    frame = float(row.find_elements(By.TAG_NAME, "td")[3].text)
    row.click()
    assert browser.find_element(By.ID, "scrub").get_attribute("value") == str(round(frame))
    assert browser.find_elements(By.CSS_SELECTOR, "#marks span.worst")
    assert browser.find_elements(By.CSS_SELECTOR, "li.order .figures")

    browser.execute_script(f"window.review.setFrame({_contact_frame(paper_shot)})")
    both = _settled(browser)
    changed = {}
    for name in ("Amy", "Jack"):
        browser.execute_script(f"window.review.showCharacter('{name}', false)")
        without = _pixels(browser)
        browser.execute_script(f"window.review.showCharacter('{name}', true)")
        changed[name] = _changed(both, without)
    area = both.shape[0] * both.shape[1]
    again = _changed(_pixels(browser), both)  # both shown again
    assert again < 0.0005 * area < 0.002 * area < min(changed.values()), (changed, again, area)

    browser.find_element(By.ID, "renderFrame").click()  # this frame at preview quality
    WebDriverWait(browser, 600).until(lambda d: d.execute_script(
        "const i = document.getElementById('still'); return i.complete && i.naturalWidth > 0"))
    assert browser.execute_script("return document.getElementById('still').naturalWidth") == 320
    assert not browser.find_element(By.ID, "error").is_displayed()
    screenshot = os.environ.get("CRAFTER_REVIEW_SCREENSHOT") or str(tmp_path / "page3d.png")
    assert _save_screenshot(browser, screenshot)
