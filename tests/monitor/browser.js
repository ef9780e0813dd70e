// Drives Debian's chromium (headless, through puppeteer-core; nothing downloads a browser)
// on gyro-monitor's page and checks what a person would look at:
//   node browser.js live URL SHOT.png [README_SHOT.png]   a run under way until it completes
//   node browser.js recorded URL SHOT.png                 a finished run directory
// live: the four members listed, the step counter increasing between two reads, the plots
// drawn (their lines' colours on the canvases), the certificate badge, "completed" at the end.
// PAGE_OPEN_FILE: written once the page has loaded.
// Prints one JSON line: the frames the page got per second, and what it saw.
"use strict";
const path = require("path");
const { launchChromium } = require(path.join(__dirname, "../../deploy/monitor/headless-chromium.js"));

const [mode, url, shot, readmeShot] = process.argv.slice(2);
const fail = (why) => { console.error("FAIL: " + why); process.exit(1); };
if (!["live", "recorded"].includes(mode) || !url || !shot) {
  fail("usage: browser.js live|recorded URL SHOT.png [README_SHOT.png]");
}

// Pixels of one series' stroke colour on a canvas: a drawn line, not just axes.
function coloured(canvasSelector, rgb) {
  const c = document.querySelector(canvasSelector);
  if (!c) return -1;
  const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
  let n = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - rgb[0]) < 12 && Math.abs(d[i + 1] - rgb[1]) < 12 && Math.abs(d[i + 2] - rgb[2]) < 12 && d[i + 3] > 60) n++;
  }
  return n;
}

async function waitFor(page, what, fn, timeoutMs, ...args) {
  try {
    await page.waitForFunction(fn, { timeout: timeoutMs, polling: 100 }, ...args);
  } catch (e) {
    const text = await page.evaluate(() => document.body.innerText).catch(() => "?");
    fail(what + " within " + timeoutMs / 1000 + " s; the page shows:\n" + text.slice(0, 1500));
  }
}

(async () => {
  const browser = await launchChromium();
  const timer = setTimeout(() => fail("the browser test took over 180 s"), 180000);
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 1000 });
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    // Nothing but the monitor: any other request would mean the page needs a network.
    await page.setRequestInterception(true);
    const origin = new URL(url).origin;
    page.on("request", (r) => (r.url().startsWith(origin) ? r.continue() : (errors.push("request to " + r.url()), r.abort())));
    await page.goto(url, { waitUntil: "load", timeout: 30000 });
    // The test starts the run once the page is open (a browser starts slowly on a busy machine).
    if (process.env.PAGE_OPEN_FILE) require("fs").writeFileSync(process.env.PAGE_OPEN_FILE, "open\n");
    const seen = {};
    if (mode === "live") {
      await waitFor(page, "the page never listed the four members",
        () => ["trajectory", "plant", "correction", "logger"].every((r) =>
          [...document.querySelectorAll("#members tr td:first-child")].some((td) => td.textContent === r)), 30000);
      await waitFor(page, "the step counter never moved", () => window.monitor.step > 0, 20000);
      const a = await page.evaluate(() => window.monitor.step);
      await new Promise((r) => setTimeout(r, 1000));
      const b = await page.evaluate(() => window.monitor.step);
      if (!(b > a)) fail("the step counter did not increase in 1 s: " + a + " then " + b);
      seen.steps = [a, b];
      await waitFor(page, "the certificate badge never showed", () =>
        /^certificate: (inside now|OUTSIDE now)/.test(document.getElementById("certificate").textContent), 10000);
      if (readmeShot) {
        // README_SHOT_STEP: the README's screenshot later in the run (after its manoeuvres).
        const at = Number(process.env.README_SHOT_STEP || 0);
        if (at > 0) await waitFor(page, "the run never reached step " + at, (k) => window.monitor.step >= k, 120000, at);
        await page.screenshot({ path: readmeShot, fullPage: true });
      }
    }
    // The lines drawn: alpha (red) on the angles plot, speed (blue) on the vehicle plot, the track (blue).
    await waitFor(page, "the plots were not drawn", (sel) => {
      const n = (s, rgb) => {
        const c = document.querySelector(s);
        if (!c) return 0;
        const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
        let k = 0;
        for (let i = 0; i < d.length; i += 4) {
          if (Math.abs(d[i] - rgb[0]) < 12 && Math.abs(d[i + 1] - rgb[1]) < 12 && Math.abs(d[i + 2] - rgb[2]) < 12 && d[i + 3] > 60) k++;
        }
        return k;
      };
      return n("#plot-angles canvas", [214, 39, 40]) > 50 && n("#plot-torques canvas", [31, 119, 180]) > 50 &&
             n("#plot-vehicle canvas", [31, 119, 180]) > 50 && n("#track", [31, 119, 180]) > 50;
    }, 20000);
    seen.alpha_pixels = await page.evaluate(coloured, "#plot-angles canvas", [214, 39, 40]);
    await waitFor(page, "the page never said completed", () => window.monitor.status === "completed" &&
      document.getElementById("status").textContent === "completed", 60000);
    if (mode === "recorded") {
      await waitFor(page, "the certificate badge never showed", () =>
        /^certificate: (held at every step|outside at \d+ steps|does not apply)/.test(document.getElementById("certificate").textContent), 10000);
    }
    seen.certificate = await page.evaluate(() => document.getElementById("certificate").textContent);
    await page.screenshot({ path: shot, fullPage: true });
    const m = await page.evaluate(() => window.monitor);
    if (errors.length) fail("the page reported errors: " + errors.join("; "));
    const span = (m.lastFrameAt - m.firstFrameAt) / 1000;
    const perSecond = span > 0 ? (m.frames - 1) / span : null;
    // A live page is updated at least 5 times a second (a recorded run's may end after one frame).
    if (mode === "live" && !(perSecond >= 5)) fail("the page got " + perSecond + " frames a second (at least 5 expected)");
    console.log(JSON.stringify({ mode, frames: m.frames, frames_per_s: perSecond, ...seen }));
  } finally {
    clearTimeout(timer);
    await browser.close();
  }
})().catch((e) => fail(String(e && e.stack || e)));
