// The console in a real browser while the simulated tiny fleet sails: Playwright (playwright-core from the
// page's own node_modules) drives Debian's Chromium headless against rivermap-console, started by
// rivermap-fleet --console beside the server and three boats. Checks that the page shows the three boats,
// that their positions change, that a click on a boat opens its correction log, that killing the server raises
// "server gone" within 3 s (and that it clears once the server is back), that the map-changes panel shows the
// server's list (scans voted, the same rows as the API), and writes a screenshot.
// Usage: node console_browser_test.mjs <web folder> <out folder> <rivermap-fleet> <fleet arguments...>
import { spawn } from "node:child_process";
import { createRequire } from "node:module";
import path from "node:path";
import fs from "node:fs";

const [webDir, outDir, fleetBin, ...fleetArgs] = process.argv.slice(2);
const require = createRequire(path.resolve(webDir, "package.json"));
const { chromium } = require("playwright-core");
const kServerGoneWithin_s = 3.0;

function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exitCode = 1;
  throw new Error(message);
}

function check(condition, message) {
  if (!condition) fail(message);
  console.log(`ok: ${message}`);
}

fs.mkdirSync(outDir, { recursive: true });
const fleet = spawn(fleetBin, [...fleetArgs, "--out", outDir], { stdio: ["ignore", "pipe", "pipe"] });
const fleetExit = new Promise((resolve) => fleet.on("exit", (code, signal) => resolve(code ?? 128 + (signal ? 9 : 0))));
const events = { url: null, killed_ms: null, restarted: false };
let pending = "";
fleet.stderr.on("data", (chunk) => {
  process.stderr.write(chunk);
  pending += chunk.toString();
  for (let at; (at = pending.indexOf("\n")) >= 0; pending = pending.slice(at + 1)) {
    const line = pending.slice(0, at);
    const url = line.match(/console at (http:\/\/\S+)/);
    if (url) events.url = url[1];
    if (line.includes("killing the server")) events.killed_ms = Date.now();
  }
});
fleet.stdout.on("data", (chunk) => process.stdout.write(chunk));

async function until(what, predicate, timeout_ms) {
  const end = Date.now() + timeout_ms;
  while (Date.now() < end) {
    if (await predicate()) return;
    await new Promise((r) => setTimeout(r, 50));
  }
  fail(`${what}: not within ${timeout_ms / 1000} s`);
}

const positions = async (page) => page.$$eval("#fleet tbody tr", (rows) =>
  Object.fromEntries(rows.map((r) => [r.dataset.boat, [Number(r.dataset.xM), Number(r.dataset.yM)]])));

let browser;
try {
  await until("the console's URL from rivermap-fleet", async () => events.url !== null, 30000);
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
           "--disable-component-update", "--disable-sync"],
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 1100 } });
  const pageErrors = [];
  page.on("pageerror", (error) => pageErrors.push(String(error)));
  await page.goto(events.url);
  await until("three boats in the fleet table", async () => (await page.$$("#fleet tbody tr")).length === 3, 30000);
  await until("three boats on the map", async () => (await page.$$(".boat-marker")).length === 3, 10000);
  const names = Object.keys(await positions(page)).sort();
  check(names.join(",") === "boat-1,boat-2,boat-3", `the table lists boat-1, boat-2 and boat-3 (${names.join(", ")})`);

  await until("a position for every boat", async () =>
    Object.values(await positions(page)).every(([x, y]) => Number.isFinite(x) && Number.isFinite(y)), 30000);
  const before = await positions(page);
  await page.waitForTimeout(3000);
  const after = await positions(page);
  for (const boat of names) {
    const moved_m = Math.hypot(after[boat][0] - before[boat][0], after[boat][1] - before[boat][1]);
    check(moved_m > 1.0, `${boat} moved ${moved_m.toFixed(1)} m on the page in 3 s`);
  }

  await page.click('#fleet tbody tr[data-boat="boat-1"]');
  await until("boat-1's correction log", async () => (await page.$$('[data-testid="correction-log"] tbody tr')).length > 0, 10000);
  const firstStatus = await page.textContent('[data-testid="correction-log"] tbody tr td:nth-child(3)');
  check(["ok", "degenerate", "failed", "no_map", "busy", "rejected"].includes(firstStatus ?? ""),
        `a click on boat-1 shows its correction log (newest answer: ${firstStatus})`);

  await until("the server's kill", async () => events.killed_ms !== null, 60000);
  await until("the 'server gone' banner", async () => (await page.$('#banner:not([hidden]) [data-kind="server_gone"]')) !== null,
              10000);
  const gone_s = (Date.now() - events.killed_ms) / 1000;
  check(gone_s <= kServerGoneWithin_s, `'server gone' shown ${gone_s.toFixed(2)} s after the kill (at most ${kServerGoneWithin_s} s)`);
  const text = await page.textContent('#banner [data-kind="server_gone"]');
  console.log(`banner: ${text}`);
  await page.screenshot({ path: path.join(outDir, "console.png"), fullPage: true });
  console.log(`screenshot: ${path.join(outDir, "console.png")}`);

  await until("'server gone' cleared after the restart",
              async () => (await page.$('#banner [data-kind="server_gone"]')) === null, 30000);
  check(true, "'server gone' cleared once the server was back");
  // The server's change list, over DDS to the console and the page: the scans it voted, the rows of the API.
  const listed = async () => {
    const text = (await (await page.$('[data-testid="map-changes-summary"]'))?.textContent()) ?? "";
    const voted = Number((text.match(/scans \d+ offered, (\d+) voted/) ?? [])[1] ?? 0);
    const rows = (await page.$$('[data-testid="map-changes-table"] tbody tr')).length;
    const api = await page.evaluate(async () => (await (await fetch("api/map_changes", { cache: "no-store" })).json()));
    return { voted, rows, api_rows: api.changes.length, text };
  };
  await until("the map changes panel with voted scans", async () => (await listed()).voted > 0, 30000);
  await until("the panel's rows as the API's", async () => { const l = await listed(); return l.rows === l.api_rows; }, 15000);
  const changes = await listed();
  check(changes.voted > 0 && changes.rows === changes.api_rows,
        `the map changes panel shows the restarted server's list (${changes.text}; ${changes.rows} rows, as /api/map_changes)`);

  check(pageErrors.length === 0, `no script errors on the page${pageErrors.length ? ": " + pageErrors.join("; ") : ""}`);
} catch (error) {
  process.exitCode = 1;
  if (!String(error).includes("FAIL")) console.error(error);
} finally {
  if (browser) await browser.close();
}
const code = await fleetExit;
check(code === 0 || process.exitCode === 1, `rivermap-fleet finished (exit code ${code})`);
if (code !== 0) process.exitCode = 1;
