"""The browser preview end to end: `musa render --preview` watched by a headless Chromium
(Debian's, driven by Playwright): the page shows the image as it converges and the status
text, its stop button ends the render with a valid image, and the image on the page is the
render's pixel for pixel. And the same preview from Python (render(preview=True))."""
import json
import os
import re
import shutil
import signal
import subprocess
import time
import urllib.request

import numpy as np
import pytest

import musa

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"


def start_preview(musa_cli, root, tmp_path, *extra):
    cmd = [musa_cli, "render", str(root / "scenes" / "cornell_box.json"), "--spp", "1000000", "--resolution", "96x72",
           "--threads", "1", "--preview", "--preview-hold", "-o", str(tmp_path / "out.exr"), "-o",
           str(tmp_path / "out.png"), *extra]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    url = None
    for _ in range(200):
        line = proc.stderr.readline()
        m = re.search(r"preview: (http://127\.0\.0\.1:\d+/\?token=[0-9a-f]{32})", line)
        if m:
            url = m.group(1)
            break
    assert url, "no preview address printed"
    return proc, url


def test_chromium_shows_the_render_and_its_stop_button_ends_it(musa_cli, root, tmp_path):
    if not os.path.exists(CHROMIUM):
        pytest.fail("Debian's chromium is not installed (scripts/install-deps installs it)")
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is in make test's pins")
    proc, url = start_preview(musa_cli, root, tmp_path)
    try:
        with sync_api.sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
            # (bypass_csp: the test's own probes are evaluated scripts, which the page's policy forbids)
            page = browser.new_page(viewport={"width": 800, "height": 600}, device_scale_factor=1, bypass_csp=True)
            page.goto(url)
            page.wait_for_function("document.getElementById('view').dataset.version", timeout=30000)
            page.wait_for_function("document.getElementById('status').textContent.includes('rendering')")
            status = page.inner_text("#status")
            assert re.search(r"rendering: \d+ of 1000000 spp \(pass \d+\), 96x72, elapsed .*, ETA .*, "
                             r"[\d.]+ [kMG]?samples/s, [\d.]+ [kMG]?rays/s", status), status
            assert page.inner_text("#scene") == "cornell_box.json"
            shot = tmp_path / "during.png"
            page.screenshot(path=str(shot))
            during = musa.read(shot)
            assert during.shape == (600, 800, 3) and during.max() > 0.2  # the render is on the page

            page.click("#stop")
            page.wait_for_function("document.getElementById('status').textContent.startsWith('stopped')",
                                   timeout=60000)
            # The page shows the final version, which is what was written.
            page.wait_for_function(
                "fetch('status' + location.search).then(r => r.json()).then(s => "
                "String(s.version) === document.getElementById('view').dataset.version)", timeout=30000)
            time.sleep(0.3)
            element = tmp_path / "view.png"
            page.locator("#view").screenshot(path=str(element))
            browser.close()
        for _ in range(100):
            if (tmp_path / "out.png").exists():
                break
            time.sleep(0.1)
        shown = musa.read(element)  # both decoded from sRGB the same way
        written = musa.read(tmp_path / "out.png")
        assert shown.shape == written.shape == (72, 96, 3)
        assert np.array_equal(shown, written)
    finally:
        proc.send_signal(signal.SIGINT)  # ends --preview-hold
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:  # (still rendering: a test failed before the stop)
            proc.kill()
            proc.wait()
    assert proc.returncode == 130  # stopped, as by Ctrl-C
    info = musa.part_info(tmp_path / "out.exr")
    assert 0 < info["spp_done"] < 1000000 and not info["finished"]  # a valid, resumable image


def test_the_preview_from_python_and_its_stop(root, capfd):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    seen = {}

    def progress(done, total, elapsed):
        if "url" not in seen:
            m = re.search(r"preview: (\S+)", capfd.readouterr().err)
            seen["url"] = m.group(1)
            status = json.load(urllib.request.urlopen(seen["url"].replace("/?", "/status?")))
            seen["status"] = status
            stop = urllib.request.Request(seen["url"].replace("/?", "/stop?"), method="POST")
            urllib.request.urlopen(stop).read()
        return True

    image = scene.render(spp=1000000, resolution=(48, 36), threads=1, progress=progress, preview=True)
    assert seen["status"]["scene"] == "cornell_box.json" and seen["status"]["sppTotal"] == 1000000
    assert scene.last_stats["interrupted"] and scene.last_stats["preview_url"] == seen["url"]
    assert image.shape == (36, 48, 3) and image.max() > 0
    with pytest.raises(RuntimeError, match="not a loopback address"):
        scene.render(spp=1, resolution=(8, 8), preview="0.0.0.0:0")
