// How the browser tests and the bench open gyro-monitor's page: Debian's chromium
// (/usr/bin/chromium), headless, driven through puppeteer-core, which deploy/setup.sh installs
// from the committed package-lock; nothing downloads a browser of its own. Not served.
"use strict";
const path = require("path");
const puppeteer = require(path.join(__dirname, "node_modules/puppeteer-core"));

function launchChromium() {
  return puppeteer.launch({
    executablePath: "/usr/bin/chromium", headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions", "--disable-background-networking"],
  });
}

module.exports = { puppeteer, launchChromium };
