// The live view in headless Chromium (Debian's /usr/bin/chromium, driven by puppeteer-core):
//   node live_browser_test.mjs FESCTL OUT_DIR      (run_live_browser_test.sh sets it up)
// Starts `fesctl session isotonic-cadence examples/isotonic_cadence.toml --realtime --live
// 127.0.0.1:0`, opens the page, checks that the plots move (the number of points drawn
// grows), takes a screenshot (OUT_DIR/live_view.png), clicks STOP and checks that the
// session ends with the operator stop: the page shows the end with exit 130 and
// operator_stop, fesctl exits 130, summary.json says operator_stop for Test PRBS. Any
// console error or page error of the page fails the test.
import { spawn } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import puppeteer from "puppeteer-core";

const [fesctl, outDir] = process.argv.slice(2);
const chromium = process.env.CHROMIUM || "/usr/bin/chromium";
const fail = (msg) => { console.log("FAIL: " + msg); process.exit(1); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

fs.rmSync(path.join(outDir, "run"), { recursive: true, force: true });
fs.mkdirSync(outDir, { recursive: true });
const proc = spawn(fesctl, ["session", "isotonic-cadence", "examples/isotonic_cadence.toml", "--out",
  path.join(outDir, "run"), "--no-plots", "--realtime", "--live", "127.0.0.1:0"], { stdio: ["ignore", "ignore", "pipe"] });
let stderr = "";
const exited = new Promise((resolve) => proc.on("exit", (code) => resolve(code)));
const url = await new Promise((resolve) => {
  proc.stderr.on("data", (d) => {
    stderr += d.toString();
    const m = stderr.match(/live view at (http:\/\/\S+)/);
    if (m) resolve(m[1]);
  });
  setTimeout(() => resolve(null), 20000);
});
if (!url) { proc.kill("SIGKILL"); fail("fesctl printed no live view address: " + stderr); }

const problems = [];
const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"] });
try {
  const page = await browser.newPage();
  page.on("console", (m) => { if (m.type() === "error") problems.push("console error: " + m.text()); });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  // the page closes its stream itself at the session's end (net::ERR_ABORTED): not a failure
  page.on("requestfailed", (r) => {
    const why = r.failure()?.errorText ?? "";
    if (!(r.url().includes("/api/stream") && why === "net::ERR_ABORTED")) problems.push("request failed: " + r.url() + " " + why);
  });
  await page.setViewport({ width: 1280, height: 900 });
  await page.goto(url, { waitUntil: "load" });

  // the plots move: points drawn grow while the session runs
  await page.waitForFunction(() => window.fesctlLive && window.fesctlLive.points > 5, { timeout: 20000 });
  const p0 = await page.evaluate(() => window.fesctlLive.points);
  await sleep(2000);
  const p1 = await page.evaluate(() => window.fesctlLive.points);
  if (!(p1 > p0 + 10)) fail(`the plots did not move: ${p0} -> ${p1} points in 2 s`);
  const header = await page.evaluate(() => ({ trial: document.getElementById("trial").textContent,
    safety: document.getElementById("safety").textContent, link: document.getElementById("link").textContent }));
  if (header.trial !== "prbs" || header.safety !== "supervising" || header.link !== "live") {
    fail("header while Test PRBS runs: " + JSON.stringify(header));
  }
  const canvases = await page.$$eval("canvas", (c) => c.length);
  if (canvases < 4) fail(`${canvases} plot canvases, expected 4`);
  const shot = path.join(outDir, "live_view.png");
  await page.screenshot({ path: shot });
  console.log(`plots moved: ${p0} -> ${p1} points in 2 s; screenshot ${shot}`);

  // the stop button: the session ends with the operator stop
  await page.click("#stop");
  await page.waitForFunction(() => window.fesctlLive.ended, { timeout: 20000 });
  const outcome = await page.evaluate(() => window.fesctlLive.outcome);
  const shown = await page.evaluate(() => ({ reason: document.getElementById("stop_reason").textContent,
    banner: document.getElementById("banner").textContent }));
  if (outcome.exit_code !== 130 || outcome.stop_reason !== "operator_stop") fail("end event: " + JSON.stringify(outcome));
  if (shown.reason !== "operator_stop" || !shown.banner.includes("exit 130")) fail("page after stop: " + JSON.stringify(shown));
  await page.screenshot({ path: path.join(outDir, "live_view_stopped.png") });
  console.log("page after STOP: " + shown.banner);
} finally {
  await browser.close();
}
const code = await Promise.race([exited, sleep(20000).then(() => null)]);
if (code !== 130) { proc.kill("SIGKILL"); fail(`fesctl exit ${code}, expected 130`); }
const summary = JSON.parse(fs.readFileSync(path.join(outDir, "run", "summary.json"), "utf8"));
if (summary.stop_reasons.prbs !== "operator_stop") fail("summary stop reasons " + JSON.stringify(summary.stop_reasons));
if (problems.length) fail(problems.join("\n"));
console.log("fesctl exit 130, summary: Test PRBS operator_stop; no console errors");
console.log("PASS");
