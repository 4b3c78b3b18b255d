#include "preview/preview_page.h"

namespace musa {

namespace {
// The page polls /status once a second and reloads the image when the render's version
// changes or a control does; every request carries the token of the page's own address.
// What watching costs the render is kept small: a new pass is fetched only while the tab
// is visible, and no sooner than a second, and 30 times what the last image took to
// arrive and decode, after the last one; a control, and the render's end, show at once.
const char *const kPage = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>musa preview</title>
<style>
  :root { color-scheme: dark; }
  body { margin: 0; background: #1b1b1d; color: #ddd; font: 14px/1.4 system-ui, sans-serif; }
  /* Whole-pixel heights, so that the image sits on the pixel grid at 1:1. */
  header { display: flex; flex-wrap: wrap; gap: 12px; align-items: center; padding: 0 12px; min-height: 44px;
           box-sizing: border-box; background: #26262a; }
  header label { display: flex; gap: 6px; align-items: center; }
  #status { padding: 6px 12px; line-height: 20px; font-variant-numeric: tabular-nums; white-space: pre-wrap; }
  #stage { padding: 12px; }
  #stage.fit #view { max-width: calc(100vw - 24px); max-height: calc(100vh - 110px); object-fit: contain; }
  #view { display: block; image-rendering: pixelated; background: #000; }
  button { background: #b3261e; color: #fff; border: 0; padding: 5px 14px; border-radius: 4px; cursor: pointer; }
  button:disabled { background: #555; cursor: default; }
  .state-done { color: #8bc34a; } .state-stopped { color: #ffb74d; }
</style>
</head>
<body>
<header>
  <strong id="scene">musa</strong>
  <label>output <select id="output">
    <option value="color">colour</option><option value="albedo">albedo</option>
    <option value="normal">normal</option><option value="variance">variance</option>
    <option value="denoised">denoised</option></select></label>
  <label>exposure <input id="exposure" type="range" min="-10" max="10" step="0.5" value="0">
    <span id="exposureValue">0.0</span> stops</label>
  <label><input id="fit" type="checkbox"> fit to window</label>
  <button id="stop" type="button">Stop render</button>
</header>
<div id="status">connecting...</div>
<div id="stage"><img id="view" alt="the render"></div>
<script>
"use strict";
const token = new URLSearchParams(location.search).get("token") || "";
const $ = (id) => document.getElementById(id);
let shown = "", version = -1, busy = false, nextAuto = 0, final = false, asked = false;

function seconds(s) {
  if (s < 0) return "?";
  if (s < 60) return s.toFixed(1) + " s";
  const m = Math.floor(s / 60);
  return m < 60 ? m + " min " + Math.round(s - 60 * m) + " s" : Math.floor(m / 60) + " h " + (m % 60) + " min";
}
function count(x) {
  for (const [u, k] of [["G", 1e9], ["M", 1e6], ["k", 1e3]]) if (x >= k) return (x / k).toFixed(2) + " " + u;
  return x.toFixed(0) + " ";
}
function imageUrl() {
  return "image?token=" + encodeURIComponent(token) + "&output=" + $("output").value +
         "&exposure=" + $("exposure").value + "&v=" + version;
}
function refreshImage(now) {
  const url = imageUrl();
  if (url === shown) return;
  if (busy) { asked = asked || now; return; }
  if (!now && !final && (document.hidden || performance.now() < nextAuto)) return;
  busy = true;
  const start = performance.now(), shownVersion = String(version);
  const img = new Image();
  img.onload = async () => {
    try { await img.decode(); } catch (e) {}
    $("view").src = img.src; $("view").dataset.version = shownVersion; shown = url; busy = false;
    nextAuto = performance.now() + Math.max(1000, 30 * (performance.now() - start));
    if (asked) { asked = false; refreshImage(true); }
  };
  img.onerror = () => { busy = false; asked = false; };
  img.src = url;
}
async function poll() {
  try {
    const r = await fetch("status?token=" + encodeURIComponent(token), {cache: "no-store"});
    if (r.ok) {
      const s = await r.json();
      $("scene").textContent = s.scene;
      document.title = "musa: " + s.scene + " " + s.sppDone + "/" + s.sppTotal + " spp";
      const rate = s.elapsed > 0 ? s.samples / s.elapsed : 0, rays = s.elapsed > 0 ? s.rays / s.elapsed : 0;
      $("status").textContent = s.state + ": " + s.sppDone + " of " + s.sppTotal + " spp (pass " + s.pass + "), " +
        s.width + "x" + s.height + ", elapsed " + seconds(s.elapsed) + ", ETA " + seconds(s.eta) + ", " +
        count(rate) + "samples/s, " + count(rays) + "rays/s";
      $("status").className = "state-" + s.state;
      $("stop").disabled = s.state !== "rendering" && s.state !== "starting";
      final = s.state === "done" || s.state === "stopped";
      if (s.version !== version && s.sppDone > 0) version = s.version;
      if (version >= 0) refreshImage(false);
    } else {
      $("status").textContent = "the server answered " + r.status;
    }
  } catch (e) {
    $("status").textContent = "the render's server is gone (the render has ended)";
    $("stop").disabled = true;
    return;
  }
  setTimeout(poll, 1000);
}
$("exposure").addEventListener("input", () => { $("exposureValue").textContent = Number($("exposure").value).toFixed(1); refreshImage(true); });
$("output").addEventListener("change", () => refreshImage(true));
document.addEventListener("visibilitychange", () => { if (!document.hidden && version >= 0) refreshImage(true); });
$("fit").addEventListener("change", () => $("stage").classList.toggle("fit", $("fit").checked));
$("stop").addEventListener("click", async () => {
  $("stop").disabled = true;
  await fetch("stop?token=" + encodeURIComponent(token), {method: "POST"});
});
poll();
</script>
</body>
</html>
)HTML";
}  // namespace

const std::string &previewPage() {
    static const std::string page = kPage;
    return page;
}

}  // namespace musa
