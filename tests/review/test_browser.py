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
    yield driver
    driver.quit()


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
    assert browser.save_screenshot(screenshot)
