// gyro-monitor's page: one Server-Sent Events stream (/api/events), a frame every 160 ms:
// the first holds everything so far, the next ones what is new (points, events). Strings
// that came from the wire are only ever set as textContent.
"use strict";

const $ = (id) => document.getElementById(id);
const COLUMNS = ["t", "alpha", "beta", "gamma", "delta", "m_zeta", "m_xstar", "m_z", "m_y1", "lat", "lon", "speed", "course"];
const col = Object.fromEntries(COLUMNS.map((c, i) => [c, i]));
const selected = new URLSearchParams(location.search).get("run");

// What the browser tests read (tests/monitor/browser.js).
window.monitor = { frames: 0, firstFrameAt: 0, lastFrameAt: 0, step: -1, status: "", drawn: 0 };

let data = COLUMNS.map(() => []);  // the run's points, by column
let outside = [];                  // [from_t, to_t] intervals outside the certificate
let plots = null;
let dirty = false, lastPlot = -1e9;  // points not drawn yet; when the plots were last drawn
const PLOT_PERIOD_MS = 500;

function fmt(v, digits = 3) { return v === null || v === undefined ? "-" : Number(v).toPrecision(digits); }
function duration(s) {
  if (s === null || s === undefined || !isFinite(s)) return "-";
  s = Math.max(0, s);
  const h = Math.floor(s / 3600), m = Math.floor((s % 3600) / 60), r = s % 60;
  return (h ? h + " h " : "") + (h || m ? m + " min " : "") + r.toFixed(h || m ? 0 : 1) + " s";
}
// Text and classes are written only where they changed: writing the same again still costs
// the browser a style, layout and paint pass at every frame.
function setText(el, text) { if (el.textContent !== text) el.textContent = text; }
function setClass(el, cls) { if (el.className !== cls) el.className = cls; }
function setBadge(el, cls, text) { setClass(el, "badge " + cls); setText(el, text); }

// Shades the intervals outside the certified region on the angles plot.
const shade = {
  hooks: {
    drawClear: [(u) => {
      const ctx = u.ctx;
      ctx.save();
      ctx.fillStyle = "rgba(255, 160, 0, 0.18)";
      for (const [a, b] of outside) {
        const x0 = u.valToPos(a, "x", true), x1 = u.valToPos(b, "x", true);
        ctx.fillRect(x0, u.bbox.top, Math.max(1, x1 - x0), u.bbox.height);
      }
      ctx.restore();
    }],
  },
};

function makePlot(el, series, scales, axes, plugins = []) {
  const width = Math.max(300, el.clientWidth || 560);
  return new uPlot({
    width, height: 240, plugins, scales: Object.assign({ x: { time: false } }, scales), axes,
    series: [{ label: "t [s]" }].concat(series),
    legend: { live: false },
    cursor: { drag: { x: true, y: false } },
  }, [[]].concat(series.map(() => [])), el);
}

function createPlots() {
  const axesDefault = [{ label: "t [s]" }, {}];
  plots = {
    angles: makePlot($("plot-angles"), [
      { label: "alpha", stroke: "#d62728" }, { label: "beta", stroke: "#1f77b4" },
      { label: "gamma", stroke: "#2ca02c" }, { label: "delta", stroke: "#9467bd" }], {}, axesDefault, [shade]),
    torques: makePlot($("plot-torques"), [
      { label: "m_zeta", stroke: "#d62728" }, { label: "m_xstar", stroke: "#1f77b4" },
      { label: "m_z", stroke: "#2ca02c" }, { label: "m_y1", stroke: "#9467bd" }], {}, axesDefault),
    vehicle: makePlot($("plot-vehicle"), [
      { label: "speed [m/s]", stroke: "#1f77b4", scale: "v" },
      { label: "course [deg]", stroke: "#ff7f0e", scale: "c" }], { v: {}, c: {} },
      [{ label: "t [s]" }, { scale: "v", label: "m/s" }, { scale: "c", side: 1, label: "deg", grid: { show: false } }]),
  };
}

function drawTrack(latest) {
  const cv = $("track"), ctx = cv.getContext("2d");
  const lat = data[col.lat], lon = data[col.lon];
  ctx.clearRect(0, 0, cv.width, cv.height);
  if (lat.length === 0) return;
  let x0 = Math.min(...lon), x1 = Math.max(...lon), y0 = Math.min(...lat), y1 = Math.max(...lat);
  const pad = 0.05 * Math.max(x1 - x0, y1 - y0, 1e-6);
  x0 -= pad; x1 += pad; y0 -= pad; y1 += pad;
  // Equal degrees of longitude are shorter by cos(lat): keep the track's shape.
  const k = Math.cos(((y0 + y1) / 2) * Math.PI / 180);
  const scale = Math.min((cv.width - 60) / Math.max((x1 - x0) * k, 1e-9), (cv.height - 30) / Math.max(y1 - y0, 1e-9));
  const X = (v) => 50 + (v - x0) * k * scale, Y = (v) => cv.height - 20 - (v - y0) * scale;
  ctx.strokeStyle = "#999"; ctx.fillStyle = "#555"; ctx.font = "11px sans-serif";
  ctx.strokeRect(50, 10, cv.width - 60, cv.height - 30);
  ctx.fillText(y1.toFixed(2) + "\u00b0", 2, 18); ctx.fillText(y0.toFixed(2) + "\u00b0", 2, cv.height - 20);
  ctx.fillText(x0.toFixed(2) + "\u00b0", 50, cv.height - 5); ctx.fillText(x1.toFixed(2) + "\u00b0", cv.width - 50, cv.height - 5);
  ctx.strokeStyle = "#1f77b4"; ctx.lineWidth = 2; ctx.beginPath();
  for (let i = 0; i < lat.length; i++) (i ? ctx.lineTo : ctx.moveTo).call(ctx, X(lon[i]), Y(lat[i]));
  ctx.stroke();
  const p = latest || [0, 0, 0, 0, 0, 0, 0, 0, 0, lat[lat.length - 1], lon[lon.length - 1]];
  ctx.fillStyle = "#d62728"; ctx.beginPath(); ctx.arc(X(p[col.lon]), Y(p[col.lat]), 4, 0, 2 * Math.PI); ctx.fill();
}

const MEMBER_COLUMNS = 9;
// One row per member, in the frame's order; the rows stay and only their cells' text changes.
function showMembers(members) {
  const body = $("members");
  const placeholder = body.rows.length === 1 && body.rows[0].cells.length === 1;
  if (members.length === 0) {
    if (!placeholder) {
      body.replaceChildren();
      const td = body.insertRow().insertCell();
      td.colSpan = MEMBER_COLUMNS; td.className = "dim";
    }
    setText(body.rows[0].cells[0], window.monitor.mode === "recorded" ?
      "a recorded run: its members are not in the run directory" : "no member heard yet");
    return;
  }
  if (placeholder) body.replaceChildren();
  while (body.rows.length > members.length) body.deleteRow(-1);
  while (body.rows.length < members.length) {
    const tr = body.insertRow();
    for (let i = 0; i < MEMBER_COLUMNS; i++) tr.insertCell().className = i === 5 || i === 6 ? "num" : "";
  }
  members.forEach((m, r) => {
    const tr = body.rows[r];
    setClass(tr, m.silent ? "silent" : "");
    const heard = m.silent ? "silent " + fmt(m.heard_s_ago, 2) + " s" : fmt(m.heard_s_ago, 2) + " s ago";
    [m.role, m.program, m.host, m.pid, m.state, m.step, m.lag === null ? "-" : m.lag, heard, m.message]
      .forEach((v, i) => setText(tr.cells[i], String(v)));
  });
}

function showCertificate(c, now, why) {
  const el = $("certificate"), detail = $("certificate-detail");
  if (!c) { setBadge(el, "", "certificate: unknown"); setText(detail, why || ""); return; }
  if (!c.applies) { setBadge(el, "", "certificate: does not apply"); setText(detail, why || ""); return; }
  const m = c.min_margin;
  const margins = m ? "least margins a11 " + fmt(m.a11) + ", delta " + fmt(m.delta) +
    (m.a33_star === null ? "" : ", a33* " + fmt(m.a33_star) + ", delta* " + fmt(m.delta_star)) + " at t = " + fmt(m.at_t_s, 4) + " s" : "";
  const outsideText = c.steps_outside ? c.steps_outside + " steps outside, first at t = " + fmt(c.first_outside_t_s, 4) + " s; " : "";
  if (now) {
    setBadge(el, now.inside ? "inside" : "outside", now.inside ? "certificate: inside now" : "certificate: OUTSIDE now");
    setText(detail, "(2.19) now: a11 " + fmt(now.a11) + ", delta " + fmt(now.delta) +
      (now.a33_star === null ? "" : ", a33* " + fmt(now.a33_star) + ", delta* " + fmt(now.delta_star)) + "; " + outsideText + margins);
  } else {
    setBadge(el, c.holds_at_every_step ? "inside" : "outside",
      c.holds_at_every_step ? "certificate: held at every step" : "certificate: outside at " + c.steps_outside + " steps");
    setText(detail, outsideText + margins);
  }
}

function showSummary(text) {
  let s;
  try { s = JSON.parse(text); } catch (e) { setText($("summary"), "summary.json: not readable (" + e.message + ")"); return null; }
  setText($("summary"), "summary.json: " + s.status + (s.error ? " (" + s.error + ")" : "") + ", " + s.steps + " steps, " +
    fmt(s.simulated_s, 5) + " s simulated in " + fmt(s.wall_s, 4) + " s (real-time factor " + fmt(s.real_time_factor, 4) +
    "), max |alpha| " + fmt(s.max_abs_alpha_deg, 4) + " deg, final alpha " + fmt(s.final_alpha_deg, 4) + " deg");
  return s;
}

function addEvents(events) {
  const list = $("events");
  for (const e of events) {
    const li = document.createElement("li");
    li.className = e.kind;
    li.textContent = "[" + fmt(e.wall_s, 4) + " s wall" + (e.t_s === null ? "" : ", t = " + fmt(e.t_s, 5) + " s") + "] " + e.kind + ": " + e.text;
    list.appendChild(li);
  }
  if (events.length) list.scrollTop = list.scrollHeight;
}

let shownRuns = "";  // the runs list as last built (rebuilt only when it changes)
function showRuns(frame) {
  setText($("domain"), String(frame.domain));
  const box = $("runs-box"), list = $("runs");
  const hidden = frame.mode !== "live" || (frame.runs.length <= 1 && !!frame.run);
  if (box.hidden !== hidden) box.hidden = hidden;
  const key = hidden ? "" : JSON.stringify(frame.runs);
  if (key === shownRuns) return;
  shownRuns = key;
  list.replaceChildren();
  if (hidden) return;
  for (const r of frame.runs) {
    const li = document.createElement("li"), a = document.createElement("a");
    a.href = "?run=" + encodeURIComponent(r.id);
    a.textContent = r.id + ": " + r.status + ", step " + r.step + " of " + r.steps + ", " + r.members + " members";
    li.appendChild(a); list.appendChild(li);
  }
  if (frame.runs.length === 0) { const li = document.createElement("li"); li.textContent = "no run seen yet"; list.appendChild(li); }
}

function onFrame(frame) {
  const mon = window.monitor;
  mon.frames++;
  mon.lastFrameAt = performance.now();
  if (!mon.firstFrameAt) mon.firstFrameAt = mon.lastFrameAt;
  mon.mode = frame.mode;
  setBadge($("connection"), "ok", frame.mode === "live" ? "live" : "recorded run");
  showRuns(frame);
  const run = frame.run;
  if (!run) { setBadge($("status"), "", "no run"); return; }
  if (frame.reset) { data = COLUMNS.map(() => []); $("events").replaceChildren(); }
  for (const p of frame.points) p.forEach((v, i) => data[i].push(v));
  addEvents(frame.events);
  outside = run.outside;

  setText($("run-id"), frame.mode === "recorded" ? "run directory " + frame.run_dir : "run " + run.id);
  let status = run.status, cert = run.certificate, why = run.certificate_why;
  if (run.summary !== null) {
    const s = showSummary(run.summary);
    if (s) { status = s.status; cert = s.stability_certificate; why = cert && !cert.applies ? "the law or the constants are not covered by section 2" : ""; }
  }
  mon.status = status;
  mon.step = run.step;
  setBadge($("status"), status, status);
  setText($("step"), String(run.step));
  setText($("steps"), String(run.steps));
  setText($("time"), run.t_s === null ? "-" : run.t_s.toFixed(1) + " s of " + (run.duration_s === null ? "-" : run.duration_s.toFixed(1) + " s"));
  setText($("rtf"), run.rtf === null ? "-" : run.rtf.toFixed(1));
  setText($("eta"), status === "running" ? duration(run.eta_s) : "-");
  setText($("elapsed"), duration(run.elapsed_s));
  const width = (100 * Math.min(1, Math.max(0, run.progress || 0))).toFixed(1) + "%";
  if ($("bar").style.width !== width) $("bar").style.width = width;
  showMembers(run.members);
  showCertificate(cert, run.certificate_now, why);
  if (run.latest) {
    const p = run.latest;
    setText($("now"), "now: " + fmt(p[col.lat], 6) + "\u00b0, " + fmt(p[col.lon], 6) + "\u00b0, speed " + fmt(p[col.speed], 4) +
      " m/s, course " + fmt(p[col.course], 4) + "\u00b0; alpha " + fmt(p[col.alpha], 4) + "\u00b0");
  }
  // The figures change with every frame; the plots are redrawn at most every PLOT_PERIOD_MS
  // (redrawn with every frame, they cost a headless chromium 28 % of a CPU at 8 frames a second).
  if (frame.points.length || frame.reset) dirty = true;
  if (dirty && performance.now() - lastPlot >= PLOT_PERIOD_MS) {
    dirty = false;
    lastPlot = performance.now();
    if (!plots) createPlots();
    const t = data[col.t];
    plots.angles.setData([t, data[col.alpha], data[col.beta], data[col.gamma], data[col.delta]]);
    plots.torques.setData([t, data[col.m_zeta], data[col.m_xstar], data[col.m_z], data[col.m_y1]]);
    plots.vehicle.setData([t, data[col.speed], data[col.course]]);
    drawTrack(run.latest);
    mon.drawn++;
  }
}

function connect() {
  const es = new EventSource("/api/events" + (selected ? "?run=" + encodeURIComponent(selected) : ""));
  es.onmessage = (e) => {
    try { onFrame(JSON.parse(e.data)); } catch (err) { console.error("gyro-monitor frame:", err); }
  };
  // The browser reconnects by itself; the first frame of a new stream holds everything.
  es.onerror = () => setBadge($("connection"), "disconnected", "disconnected: monitor gone? retrying");
}
connect();
