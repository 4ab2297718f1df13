#include "platform/operator/status_page.hpp"

namespace aca::op {

// The plot keeps the last kKeep samples (poll every 200 ms: one minute) against the controller's
// time. Separation (m, left axis, blue) and TCP speed (m/s, right axis, orange), the
// reduced-speed limit dashed.
std::string_view status_page_html() {
  static constexpr std::string_view kPage = R"html(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>ACA controller status</title>
<style>
body{font-family:sans-serif;margin:16px;background:#f4f4f4;color:#222}
h1{font-size:20px;margin:0 0 8px}
.state{font-size:28px;font-weight:bold;padding:4px 12px;border-radius:4px;display:inline-block}
.RUN{background:#2e7d32;color:#fff}.READY{background:#1565c0;color:#fff}
.SAFE_STOP{background:#f9a825}.FAULT{background:#c62828;color:#fff}.BOOT{background:#999}
table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}
#err{color:#c62828}canvas{background:#fff;border:1px solid #bbb}
</style></head><body>
<h1>ACA controller</h1>
<div><span id="state" class="state BOOT">-</span> <span id="err"></span></div>
<table id="figures">
<tr><th>stop reason</th><td id="stop_reason">-</td><th>separation</th><td id="separation">-</td></tr>
<tr><th>people</th><td id="people">-</td><th>TCP speed</th><td id="speed">-</td></tr>
<tr><th>cycle compute</th><td id="compute">-</td><th>max / overruns</th><td id="compute_max">-</td></tr>
<tr><th>speed mode</th><td id="mode">-</td><th>cycle</th><td id="cycle">-</td></tr>
</table>
<table><thead><tr><th>joint</th><th>CiA 402 state</th></tr></thead><tbody id="drives"></tbody></table>
<canvas id="plot" width="760" height="260"></canvas>
<div><span style="color:#1565c0">&#9632; separation (m, left)</span>
<span style="color:#ef6c00">&#9632; TCP speed (m/s, right)</span></div>
<script>
"use strict";
const kKeep = 300, kPollMs = 200;
const samples = [];
function fixed(v, d, unit) { return v === null || v === undefined ? "-" : v.toFixed(d) + unit; }
function setText(id, text) { document.getElementById(id).textContent = text; }
function show(s) {
  const st = document.getElementById("state");
  st.textContent = s.state; st.className = "state " + s.state;
  setText("stop_reason", s.stop_reason === null ? "-" : s.stop_reason);
  setText("separation", fixed(s.separation_m, 3, " m"));
  setText("people", String(s.people));
  setText("speed", fixed(s.tcp_speed_mps, 3, " m/s"));
  setText("compute", fixed(s.cycle_compute_us, 0, " \u00b5s"));
  setText("compute_max", fixed(s.cycle_compute_max_us, 0, " \u00b5s") + " / " + s.overruns);
  setText("mode", s.reduced_speed ? "reduced (" + fixed(s.speed_limit_mps, 2, " m/s") + ")" : "full");
  setText("cycle", String(s.cycle));
  const body = document.getElementById("drives");
  body.textContent = "";
  for (const d of s.drives) {
    const row = body.insertRow();
    row.insertCell().textContent = "J" + d.joint;
    row.insertCell().textContent = d.state;
  }
}
function axis(ctx, h, pad, max, x, color, align) {
  ctx.fillStyle = color; ctx.textAlign = align;
  for (let k = 0; k <= 4; ++k) {
    const y = h - pad - (h - 2 * pad) * k / 4;
    ctx.fillText((max * k / 4).toFixed(2), x, y + 4);
  }
}
function line(ctx, w, h, pad, max, key, color, dash) {
  ctx.strokeStyle = color; ctx.lineWidth = 2; ctx.setLineDash(dash || []);
  ctx.beginPath();
  let drawn = false;
  const tEnd = samples.length ? samples[samples.length - 1].time_s : 0;
  samples.forEach((s) => {
    const v = typeof key === "function" ? key(s) : s[key];
    if (v === null || v === undefined) { drawn = false; return; }
    const x = pad + (w - 2 * pad) * (1 - (tEnd - s.time_s) / span());
    const y = h - pad - (h - 2 * pad) * Math.min(v, max) / max;
    if (drawn) ctx.lineTo(x, y); else ctx.moveTo(x, y);
    drawn = true;
  });
  ctx.stroke(); ctx.setLineDash([]);
}
// The time axis: the samples' span, at least 10 s, at most the minute kept.
function span() {
  if (samples.length < 2) return 10;
  return Math.max(10, samples[samples.length - 1].time_s - samples[0].time_s);
}
function timeAxis(ctx, w, h, pad) {
  ctx.fillStyle = "#555"; ctx.textAlign = "center";
  const s = span();
  for (let k = 0; k <= 5; ++k) {
    ctx.fillText("-" + (s * (5 - k) / 5).toFixed(0) + " s", pad + (w - 2 * pad) * k / 5, h - pad + 16);
  }
}
function draw() {
  const c = document.getElementById("plot"), ctx = c.getContext("2d");
  const w = c.width, h = c.height, pad = 36;
  ctx.clearRect(0, 0, w, h);
  ctx.strokeStyle = "#ddd"; ctx.lineWidth = 1;
  for (let k = 0; k <= 4; ++k) {
    const y = h - pad - (h - 2 * pad) * k / 4;
    ctx.beginPath(); ctx.moveTo(pad, y); ctx.lineTo(w - pad, y); ctx.stroke();
  }
  let sepMax = 1, speedMax = 0.5;
  for (const s of samples) {
    if (s.separation_m !== null) sepMax = Math.max(sepMax, s.separation_m);
    speedMax = Math.max(speedMax, s.tcp_speed_mps);
  }
  ctx.font = "11px sans-serif";
  timeAxis(ctx, w, h, pad);
  axis(ctx, h, pad, sepMax, pad - 4, "#1565c0", "right");
  axis(ctx, h, pad, speedMax, w - pad + 4, "#ef6c00", "left");
  line(ctx, w, h, pad, sepMax, "separation_m", "#1565c0");
  line(ctx, w, h, pad, speedMax, "tcp_speed_mps", "#ef6c00");
  line(ctx, w, h, pad, speedMax, s => s.reduced_speed ? s.speed_limit_mps : null, "#ef6c00", [6, 4]);
}
async function poll() {
  try {
    const r = await fetch("/status.json", {cache: "no-store"});
    const s = await r.json();
    show(s);
    samples.push(s);
    if (samples.length > kKeep) samples.shift();
    draw();
    setText("err", "");
  } catch (e) {
    setText("err", "no answer from the controller");
  }
  setTimeout(poll, kPollMs);
}
// The last minute first (a page opened late starts with it), then the live polls.
async function start() {
  try {
    const r = await fetch("/history.json", {cache: "no-store"});
    for (const s of await r.json()) samples.push(s);
  } catch (e) {
    setText("err", "no history from the controller");
  }
  poll();
}
start();
</script></body></html>
)html";
  return kPage;
}

}  // namespace aca::op
