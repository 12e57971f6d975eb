// SPDX-License-Identifier: Apache-2.0
#include "app/web_page.hpp"

namespace panonav::app {

// The page passes its own ?token= on to every request it makes, so that a view behind a token
// works from one URL.
const char* web_page_html() {
  return R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>panonav live view</title>
<style>
body { font-family: sans-serif; margin: 1em; background: #fafafa; color: #222; }
main { display: flex; flex-wrap: wrap; gap: 1.5em; align-items: flex-start; }
#overlay { max-width: 100%; border: 1px solid #888; }
table { border-collapse: collapse; font-size: 0.85em; }
td, th { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
.free { background: #d8f0d8; } .obstacle { background: #f6d0d0; } .unknown { background: #ddd; }
#status { margin: 0.5em 0; }
</style>
</head>
<body>
<h1>panonav live view</h1>
<div id="status">waiting for the first scan&hellip;</div>
<main>
<img id="overlay" alt="overlay of the newest frame">
<section><h2>Sectors</h2>
<table id="sectors"><thead><tr><th>angle (&deg;)</th><th>range (m)</th><th>state</th>
<th>source</th></tr></thead><tbody></tbody></table></section>
</main>
<script>
const q = new URLSearchParams(location.search).get('token');
const suffix = q ? '?token=' + encodeURIComponent(q) : '';
// The newest overlay, fetched again once each one has loaded (the MJPEG stream, stream.mjpg,
// is for viewers that take it; a polled image shows in every browser and in screenshots).
const overlay = document.getElementById('overlay');
function next_overlay() {
  overlay.src = 'overlay.jpg' + (suffix ? suffix + '&' : '?') + 't=' + Date.now();
}
// The title says where the overlay is drawn, for a browser test that screenshots the page.
overlay.onload = () => {
  const r = overlay.getBoundingClientRect();
  document.title = 'panonav overlay ' + overlay.naturalWidth + 'x' + overlay.naturalHeight +
      ' at ' + Math.round(r.left) + ',' + Math.round(r.top) + ' size ' + Math.round(r.width) +
      'x' + Math.round(r.height);
  setTimeout(next_overlay, 200);
};
overlay.onerror = () => setTimeout(next_overlay, 1000);
next_overlay();
function text(v, digits) { return v === null ? '-' : v.toFixed(digits); }
async function refresh() {
  try {
    const r = await fetch('sectors.json' + suffix, {cache: 'no-store'});
    if (r.ok) {
      const d = await r.json();
      const body = document.querySelector('#sectors tbody');
      body.replaceChildren();
      for (const s of d.sectors) {
        const row = body.insertRow();
        row.className = s.state;
        for (const v of [text(s.angle_deg, 1), text(s.range_m, 2), s.state, s.source || '']) {
          row.insertCell().textContent = v;
        }
      }
      document.getElementById('status').textContent = 'scan ' + d.sequence +
          ', depth scale ' + text(d.diagnostics.depth_scale, 2);
    } else {
      document.getElementById('status').textContent = 'no scan yet (' + r.status + ')';
    }
  } catch (e) {
    document.getElementById('status').textContent = 'daemon unreachable';
  }
  setTimeout(refresh, 500);
}
refresh();
</script>
</body>
</html>
)html";
}

}  // namespace panonav::app
