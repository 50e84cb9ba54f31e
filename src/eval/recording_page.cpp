#include "eval/recording_page.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace rt::eval {
namespace {

double r2(double v) { return std::round(v * 100.0) / 100.0; }

// The page: data + a small renderer. It draws frame 0 as soon as it loads and
// reports in #status ("rendered frame i of n, k tracks") so a headless browser
// can check it; window errors go to #status too.
constexpr const char* kPage = R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>@TITLE@</title>
<style>
body { font-family: sans-serif; margin: 12px; background: #fafafa; }
#view { background: #fff; border: 1px solid #ccc; }
#bar { margin: 6px 0; } #status { color: #333; font-size: 13px; }
</style></head><body>
<h3>@TITLE@</h3>
<div id="bar"><button id="play">pause</button>
<input id="slider" type="range" min="0" max="0" value="0" style="width:600px">
<span id="time"></span></div>
<canvas id="view" width="900" height="700"></canvas>
<div id="status">loading</div>
<script id="data" type="application/json">@DATA@</script>
<script>
"use strict";
const status = document.getElementById("status");
window.onerror = (m) => { status.textContent = "error: " + m; };
const D = JSON.parse(document.getElementById("data").textContent);
const cv = document.getElementById("view"), ctx = cv.getContext("2d");
const slider = document.getElementById("slider"), timeEl = document.getElementById("time");
const CLS = ["pedestrian", "cyclist", "motorcycle", "car", "truck", "other"];
// Base frame from above: +x up the page, +y to the left.
const X0 = -2, X1 = 32, Y0 = -26, Y1 = 26;
const sc = Math.min(cv.height / (X1 - X0), cv.width / (Y1 - Y0));
function P(x, y) { return [cv.width / 2 - y * sc, cv.height - (x - X0) * sc]; }
function colour(id) { return "hsl(" + ((id * 137.508) % 360).toFixed(0) + ",70%,42%)"; }
function box(x, y, l, w, yaw) {
  const c = Math.cos(yaw), s = Math.sin(yaw);
  const pts = [[l / 2, w / 2], [l / 2, -w / 2], [-l / 2, -w / 2], [-l / 2, w / 2]];
  ctx.beginPath();
  pts.forEach((p, i) => { const q = P(x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]); if (i) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
  ctx.closePath(); ctx.stroke();
  const a = P(x, y), b = P(x + c * l / 2, y + s * l / 2);
  ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
}
// The traffic stage's zones (tinted by kind), lines, labels with the counts
// after this frame, approaches top left, events up to this frame (the last 3 s strong).
const ZFILL = {lane: "rgba(50,100,230,0.10)", stop_area: "rgba(230,80,20,0.15)", crosswalk: "rgba(230,230,50,0.25)", carriageway: "rgba(128,128,128,0.10)"};
function drawTraffic(f) {
  let ly = 18;
  const placed = [];
  ctx.font = "11px sans-serif";
  D.zones.forEach((z, i) => {
    const text = f.z && f.z[i] !== undefined ? f.z[i] : "";
    if (z.k === "approach") { ctx.fillStyle = "#446"; ctx.fillText(text, 8, ly); ly += 14; return; }
    if (z.v.length < 2) return;
    ctx.beginPath();
    let cx = 0, cy = 0;
    z.v.forEach((p, k) => { const q = P(p[0], p[1]); if (k) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); cx += p[0]; cy += p[1]; });
    cx /= z.v.length; cy /= z.v.length;
    if (z.k === "line") { ctx.strokeStyle = "#1a4dd9"; ctx.lineWidth = 3; ctx.stroke(); }
    else { ctx.closePath(); ctx.fillStyle = ZFILL[z.k] || ZFILL.lane; ctx.fill(); ctx.strokeStyle = "rgba(50,80,150,0.6)"; ctx.lineWidth = 1; ctx.stroke(); }
    if (z.d) {
      const a = P(cx - 0.75 * Math.cos(z.h), cy - 0.75 * Math.sin(z.h)), b = P(cx + 0.75 * Math.cos(z.h), cy + 0.75 * Math.sin(z.h));
      ctx.strokeStyle = "#1a4dd9"; ctx.lineWidth = 1.5; ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
      ctx.beginPath(); ctx.arc(b[0], b[1], 2.5, 0, 2 * Math.PI); ctx.fillStyle = "#1a4dd9"; ctx.fill();
    }
    const c = P(cx, cy);
    let shift = 0;
    for (const q of placed) if (Math.abs(q[0] - c[0]) < 160 && Math.abs(q[1] - c[1]) < 8) shift += 13;
    placed.push(c);
    ctx.fillStyle = "#1a2a80"; ctx.fillText(text, c[0] + 6, c[1] + shift + (z.k === "line" ? -6 : 12));
  });
  for (const e of D.events) {
    if (e.t > f.s + 1e-6) continue;
    const q = P(e.x, e.y);
    ctx.strokeStyle = ctx.fillStyle = f.s - e.t <= 3 ? "rgba(220,10,10,1)" : "rgba(220,10,10,0.35)";
    ctx.lineWidth = 2.5; ctx.beginPath();
    ctx.moveTo(q[0] - 7, q[1] - 7); ctx.lineTo(q[0] + 7, q[1] + 7); ctx.moveTo(q[0] + 7, q[1] - 7); ctx.lineTo(q[0] - 7, q[1] + 7); ctx.stroke();
    ctx.fillText(e.l, q[0] + 9, q[1] + 4);
  }
}
function draw(i) {
  const f = D.frames[i];
  ctx.clearRect(0, 0, cv.width, cv.height);
  ctx.strokeStyle = "#ccc"; ctx.lineWidth = 1; ctx.beginPath();
  let o = P(0, 0); ctx.moveTo(o[0], o[1]);
  for (let k = 0; k <= 60; k++) { const a = -Math.PI / 3 + k * (2 * Math.PI / 3) / 60; const q = P(30 * Math.cos(a), 30 * Math.sin(a)); ctx.lineTo(q[0], q[1]); }
  ctx.closePath(); ctx.stroke();
  if (D.zones) drawTraffic(f);
  if (f.g) {
    ctx.setLineDash([5, 4]); ctx.strokeStyle = "#2a2"; ctx.lineWidth = 1.5;
    for (const g of f.g) box(g[2], g[3], g[4], g[5], g[6]);
    ctx.setLineDash([]);
  }
  for (const t of f.t) {
    const col = colour(t[0]);
    ctx.strokeStyle = col; ctx.fillStyle = col; ctx.lineWidth = 2;
    box(t[2], t[3], Math.max(t[4], 0.2), Math.max(t[5], 0.2), t[6]);
    const a = P(t[2], t[3]), b = P(t[2] + t[7], t[3] + t[8]);
    if (Math.hypot(t[7], t[8]) > 0.2) { ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); }
    ctx.font = "12px sans-serif";
    ctx.fillText(t[0] + " " + CLS[t[1]] + " " + Math.round(100 * t[9]) + "%", a[0] + 8, a[1] - 8);
  }
  slider.value = i;
  timeEl.textContent = "frame " + f.n + "  t = " + (f.s - D.frames[0].s).toFixed(2) + " s";
  status.textContent = "rendered frame " + i + " of " + D.frames.length + ", " + f.t.length + " tracks" + (f.g ? ", " + f.g.length + " truth" : "");
  document.body.dataset.rendered = String(i);
}
// Pixels drawn (not background): lets a headless check see that the canvas has content.
function ink() {
  const px = ctx.getImageData(0, 0, cv.width, cv.height).data;
  let n = 0;
  for (let k = 3; k < px.length; k += 4) if (px[k] > 0) n++;
  return n;
}
// "#frame=N" starts at frame N; "#paused" does not play.
const hm = /frame=(\d+)/.exec(location.hash);
let cur = hm ? Math.min(+hm[1], Math.max(0, D.frames.length - 1)) : 0, playing = !/paused/.test(location.hash);
slider.max = Math.max(0, D.frames.length - 1);
slider.oninput = () => { cur = +slider.value; draw(cur); };
const playBtn = document.getElementById("play");
playBtn.textContent = playing ? "pause" : "play";
playBtn.onclick = () => { playing = !playing; playBtn.textContent = playing ? "pause" : "play"; };
if (D.frames.length) { draw(cur); document.body.dataset.ink = String(ink()); } else status.textContent = "no frames";
setInterval(() => { if (playing && D.frames.length) { cur = (cur + 1) % D.frames.length; draw(cur); } }, D.period_ms);
</script></body></html>
)HTML";

void replace(std::string& s, const std::string& key, const std::string& value) {
  for (std::size_t p = s.find(key); p != std::string::npos; p = s.find(key, p + value.size())) s.replace(p, key.size(), value);
}

}  // namespace

std::string recording_html(const std::vector<TrackFrame>& tracks, const std::vector<TruthFrame>& truth, const std::string& title,
                           const TrafficTimeline* traffic) {
  using nlohmann::json;
  json frames = json::array();
  std::size_t j = 0;
  double period = 0.1;
  if (tracks.size() > 1)
    period = std::clamp((tracks.back().stamp - tracks.front().stamp) / static_cast<double>(tracks.size() - 1), 0.02, 1.0);
  for (const auto& f : tracks) {
    json o;
    o["n"] = f.frame;
    o["s"] = f.stamp;
    json t = json::array();
    for (const auto& a : f.objects)
      t.push_back(
          {a.id, static_cast<int>(a.cls), r2(a.x), r2(a.y), r2(a.l), r2(a.w), r2(a.yaw), r2(a.vx), r2(a.vy), r2(a.existence)});
    o["t"] = std::move(t);
    if (!truth.empty()) {
      while (j + 1 < truth.size() && std::abs(truth[j + 1].stamp - f.stamp) <= std::abs(truth[j].stamp - f.stamp)) ++j;
      if (std::abs(truth[j].stamp - f.stamp) < 0.5 * period) {
        json g = json::array();
        for (const auto& a : truth[j].objects)
          if (a.hits > 0) g.push_back({a.id, static_cast<int>(a.cls), r2(a.x), r2(a.y), r2(a.l), r2(a.w), r2(a.yaw)});
        o["g"] = std::move(g);
      }
    }
    if (traffic != nullptr && frames.size() < traffic->labels.size()) o["z"] = traffic->labels[frames.size()];
    frames.push_back(std::move(o));
  }
  json data{{"frames", frames}, {"period_ms", static_cast<int>(std::lround(period * 1000))}};
  if (traffic != nullptr) {
    json zones = json::array(), events = json::array();
    for (const TrafficZoneView& z : traffic->zones) {
      json v = json::array();
      for (const auto& p : z.vertices) v.push_back({r2(p[0]), r2(p[1])});
      zones.push_back({{"k", z.kind}, {"v", v}, {"h", r2(z.heading)}, {"d", z.directed}});
    }
    for (const TrafficEventView& e : traffic->events)
      events.push_back({{"t", e.t}, {"x", r2(e.x)}, {"y", r2(e.y)}, {"l", e.label}});
    data["zones"] = std::move(zones);
    data["events"] = std::move(events);
  }
  std::string dump = data.dump();
  // "</" cannot appear inside a script element.
  replace(dump, "</", "<\\/");
  std::string page = kPage;
  std::string safe_title;
  for (const char c : title) safe_title += (c == '<' || c == '>' || c == '&') ? '_' : c;
  replace(page, "@TITLE@", safe_title);
  replace(page, "@DATA@", dump);
  return page;
}

}  // namespace rt::eval
