// deploy/bench/monitor.sh's driver: during one run, alternates windows without any observer
// and windows with gyro-monitor started and its page open in Debian's headless chromium:
//   node monitor-windows.js CONFIG.json
// CONFIG: {launch: [deploy/launch/monitor.sh and its arguments], started_file, cycles,
// window_s, shm_file, out}. Once the browser has run 5 s and started_file is not empty (the
// run is under way), it keeps none, page, none, ..., page, none: `cycles` page windows, each
// between two none windows, every window window_s long. The browser runs throughout, on
// about:blank outside the page windows, and no DevTools client is attached to it while a
// window lasts, as in a person's browser. Writes to `out` each window's kind, its begin and
// end on CLOCK_MONOTONIC (the clock of the plant's step times) in ns, the CPU the browser
// used in it, and for a page window the frames the page got; appends the monitor's /dev/shm
// files to shm_file for the clean-up. Says each window on stderr as it ends.
"use strict";
const fs = require("fs");
const path = require("path");
const { spawn, spawnSync } = require("child_process");
const { puppeteer, launchChromium } = require(path.join(__dirname, "../monitor/headless-chromium.js"));

const fail = (why) => { console.error("monitor-windows.js: " + why); process.exit(1); };
const config = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const now = () => process.hrtime.bigint();  // CLOCK_MONOTONIC, as std::chrono::steady_clock

// The CPU time (clock ticks) of a process and all its descendants, from /proc.
function treeTicks(root) {
  const parent = new Map(), ticks = new Map();
  for (const d of fs.readdirSync("/proc")) {
    if (!/^\d+$/.test(d)) continue;
    let stat;
    try { stat = fs.readFileSync("/proc/" + d + "/stat", "utf8"); } catch (e) { continue; }
    const f = stat.slice(stat.lastIndexOf(")") + 2).split(" ");
    parent.set(Number(d), Number(f[1]));
    ticks.set(Number(d), Number(f[11]) + Number(f[12]));
  }
  let sum = 0;
  for (const [pid, t] of ticks) {
    for (let p = pid; p > 1; p = parent.get(p)) if (p === root) { sum += t; break; }
  }
  return sum;
}

// Records the /dev/shm files a process uses in shm_file, with deploy/launch/shm.sh's shm_track.
function trackShm(pid) {
  const r = spawnSync("bash", ["-c", 'source "$0" && shm_track "$1" "$2"', path.join(__dirname, "../launch/shm.sh"),
    config.shm_file, String(pid)], { stdio: ["ignore", "ignore", "inherit"] });
  if (r.status !== 0) throw new Error("shm_track of gyro-monitor (pid " + pid + ") failed");
}

// Starts gyro-monitor; resolves with the process and its page's address.
function startMonitor() {
  return new Promise((resolve, reject) => {
    const child = spawn(config.launch[0], config.launch.slice(1), { stdio: ["ignore", "pipe", "pipe"] });
    let out = "", err = "";
    const timer = setTimeout(() => reject(new Error("gyro-monitor printed no address within 20 s: " + out + err)), 20000);
    child.stderr.on("data", (d) => { err += d; });
    child.stdout.on("data", (d) => {
      out += d;
      const m = /gyro-monitor: (http:\/\/\S+)/.exec(out);
      if (m) { clearTimeout(timer); resolve({ child, url: m[1] }); }
    });
    child.on("exit", (code) => { clearTimeout(timer); reject(new Error("gyro-monitor exited (" + code + "): " + out + err)); });
  });
}

function stopMonitor(child) {
  return new Promise((resolve) => {
    child.removeAllListeners("exit");
    if (child.exitCode !== null || child.signalCode !== null) return resolve();
    child.on("exit", () => resolve());
    child.kill("SIGTERM");
  });
}

(async () => {
  const browser = await launchChromium();
  const endpoint = browser.wsEndpoint(), browserPid = browser.process().pid;
  const [blank] = await browser.pages();
  await blank.goto("about:blank");
  await browser.disconnect();
  // A browser just started works for a few seconds more (about 1 s of CPU here): not in a window.
  await sleep(5000);
  const windows = [];
  let monitor = null;  // the gyro-monitor of the page window under way
  const total = 2 * config.cycles + 1;
  const done = (w) => {
    windows.push(w);
    console.error("bench/monitor.sh: window " + windows.length + " of " + total + " (" + w.kind + ") done" +
      (w.kind === "page" ? ", the page got " + (w.frames_per_s === null ? "no" : w.frames_per_s.toFixed(2)) + " frames/s" : ""));
  };
  try {
    const deadline = Date.now() + 300000;
    while (!(fs.existsSync(config.started_file) && fs.statSync(config.started_file).size > 0)) {
      if (Date.now() > deadline) throw new Error("the run did not start within 300 s (" + config.started_file + ")");
      await sleep(100);
    }
    const noneWindow = async () => {
      const w = { kind: "none", begin_ns: now(), ticks0: treeTicks(browserPid) };
      await sleep(config.window_s * 1000);
      done(Object.assign(w, { end_ns: now(), browser_ticks: treeTicks(browserPid) - w.ticks0 }));
    };
    await noneWindow();
    for (let c = 0; c < config.cycles; c++) {
      const { child, url } = await startMonitor();
      monitor = child;
      trackShm(child.pid);
      let b = await puppeteer.connect({ browserWSEndpoint: endpoint });
      let [page] = await b.pages();
      await page.goto(url, { waitUntil: "load", timeout: 30000 });
      await b.disconnect();
      const w = { kind: "page", begin_ns: now(), ticks0: treeTicks(browserPid) };
      await sleep(config.window_s * 1000);
      w.end_ns = now();
      w.browser_ticks = treeTicks(browserPid) - w.ticks0;
      b = await puppeteer.connect({ browserWSEndpoint: endpoint });
      [page] = await b.pages();
      const m = await page.evaluate(() => window.monitor);
      const span = (m.lastFrameAt - m.firstFrameAt) / 1000;
      w.frames_per_s = span > 0 ? (m.frames - 1) / span : null;
      await page.goto("about:blank");
      await b.disconnect();
      await stopMonitor(child);
      monitor = null;
      done(w);
      await noneWindow();
    }
  } finally {
    if (monitor) monitor.kill("SIGTERM");  // a failed window leaves no monitor behind
    const b = await puppeteer.connect({ browserWSEndpoint: endpoint });
    await b.close();
  }
  fs.writeFileSync(config.out, JSON.stringify(windows.map((w) => {
    const { ticks0, ...rest } = w;
    return Object.assign(rest, { begin_ns: String(w.begin_ns), end_ns: String(w.end_ns) });
  })) + "\n");
})().catch((e) => fail(String(e && e.stack || e)));
