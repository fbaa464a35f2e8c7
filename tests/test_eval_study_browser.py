"""The rating page in a real headless browser: Debian's chromium + chromium-driver via Selenium.

Load the page from file://, rate every clip, download the CSV and aggregate it. Skips when the
browser is not installed (`apt-get install -y chromium chromium-driver`, as the README's test
command does).
"""

from __future__ import annotations

import shutil
import time

import pytest

from anyskill_cli.eval import aggregate, study
from test_eval_study import METHODS, key_of, make_eval_dir

CHROMIUM = next((shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome") if shutil.which(b)), None)
DRIVER = shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None or DRIVER is None,
    reason="headless browser test needs chromium and chromedriver: apt-get install -y chromium chromium-driver",
)


def score(info: dict, criterion: str) -> int:
    """What our test rater answers: AnySkillFull 8 (9 for physics), the baseline 4."""
    return (8 if info["method"] == "AnySkillFull" else 4) + (criterion == "physics")


@pytest.fixture()
def browser(tmp_path):
    webdriver = pytest.importorskip("selenium.webdriver", reason="needs selenium (pip install -e '.[test]')")
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    downloads = tmp_path / "downloads"
    downloads.mkdir()
    opts = Options()
    opts.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu",
                "--autoplay-policy=no-user-gesture-required", f"--user-data-dir={tmp_path / 'profile'}"):
        opts.add_argument(arg)
    opts.add_experimental_option("prefs", {"download.default_directory": str(downloads),
                                           "download.prompt_for_download": False})
    driver = webdriver.Chrome(service=Service(DRIVER), options=opts)
    driver.execute_cdp_cmd("Browser.setDownloadBehavior", {"behavior": "allow", "downloadPath": str(downloads)})
    driver.implicitly_wait(0)
    driver.downloads = downloads
    try:
        yield driver
    finally:
        driver.quit()


def wait_for(predicate, timeout: float = 15.0, what: str = "condition"):
    end = time.time() + timeout
    while time.time() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def current_clip(driver) -> str:
    return driver.execute_script("return order[index];")


def rate(driver, key: dict) -> str:
    """Rate the clip on screen (checking Next stays disabled until all four are set); returns its id."""
    from selenium.webdriver.common.by import By

    clip = current_clip(driver)
    info = key["clips"][clip]
    assert driver.find_element(By.ID, "instruction").text == info["text"]
    for k, c in enumerate(study.CRITERIA_KEYS):
        assert not driver.find_element(By.ID, "next").is_enabled()
        driver.find_element(By.CSS_SELECTOR, f'input[name="{c}"][value="{score(info, c)}"]').click()
    assert driver.find_element(By.ID, "next").is_enabled()
    return clip


def test_rate_every_clip_and_aggregate(browser, tmp_path):
    from selenium.webdriver.common.by import By

    evals = [make_eval_dir(tmp_path, m, n, 40 + 100 * k) for k, (m, n) in enumerate(METHODS.items())]
    out = tmp_path / "study"
    study.run(study.StudyConfig(inputs=[str(d) for d in evals], out=str(out), raters=2))
    key = key_of(out)
    order = key["raters"]["R02"]

    browser.get((out / "share" / "index.html").resolve().as_uri() + "?rater=R02")
    assert browser.title == "Rate the motions"
    assert browser.find_element(By.ID, "rater").get_attribute("value") == "R02"
    browser.find_element(By.ID, "start").click()

    seen = []
    for i in range(len(order)):
        # the blinded, remuxed video must load and decode in the browser
        wait_for(lambda: browser.execute_script(
            "const v = document.getElementById('video'); return v.readyState >= 2 && v.duration > 0;"),
            what=f"video {i} to load")
        assert browser.find_element(By.ID, "progress").text == f"Clip {i + 1} of {len(order)}"
        seen.append(rate(browser, key))
        if i == 1:  # going back keeps the ratings
            browser.find_element(By.ID, "back").click()
            assert current_clip(browser) == seen[0]
            checked = browser.find_element(By.CSS_SELECTOR, 'input[name="success"]:checked').get_attribute("value")
            assert int(checked) == score(key["clips"][seen[0]], "success")
            browser.find_element(By.ID, "next").click()
            assert current_clip(browser) == seen[1]
        if i == 2:  # a reload resumes at the first unrated clip
            browser.refresh()
            browser.find_element(By.ID, "start").click()
            assert browser.find_element(By.ID, "progress").text == f"Clip 4 of {len(order)}"
            continue
        browser.find_element(By.ID, "next").click()
    assert seen == order  # the rater's own order

    wait_for(lambda: browser.find_element(By.ID, "done").is_displayed(), what="the end page")
    browser.find_element(By.ID, "download").click()
    csv_path = browser.downloads / f"ratings-{key['study']}-R02.csv"
    wait_for(lambda: csv_path.is_file() and csv_path.read_text().count("\n") == len(order) + 1, what="the CSV download")

    lines = csv_path.read_text().splitlines()
    assert lines[0] == "study,rater,position,clip,success,naturalness,smoothness,physics"
    assert [line.split(",")[3] for line in lines[1:]] == order
    assert [int(line.split(",")[2]) for line in lines[1:]] == list(range(1, len(order) + 1))
    result, table = aggregate.run(aggregate.AggregateConfig(ratings=[str(csv_path)], key=str(out / "key.json")))
    full, base = result["methods"]["AnySkillFull"], result["methods"]["MotionCLIPbase"]
    assert full["success"]["mean"] == 8 and full["physics"]["mean"] == 9 and base["naturalness"]["mean"] == 4
    assert full["success"]["ratings"] == 3 and full["success"]["raters"] == 1
    assert result["raters"]["R02"] == {"ratings": len(order), "repeat_differences": [0.0], "flags": [], "flagged": False}
    assert "| MotionCLIPbase | 4.00 [4.00, 4.00] |" in table
