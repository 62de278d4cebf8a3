// bench_console's browser part: opens the console's page in Debian's Chromium (Playwright from the page's
// node_modules), lets it follow the live fleet for <seconds>, and prints the page's own frame and message
// costs (window.rivermapConsoleStats, kept by src/main.ts) as one JSON line.
// Usage: node bench_console_page.mjs <web folder> <url> <seconds>
import { createRequire } from "node:module";
import path from "node:path";

const [webDir, url, seconds] = process.argv.slice(2);
const require = createRequire(path.resolve(webDir, "package.json"));
const { chromium } = require("playwright-core");

const quantile = (values, q) => {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted.length ? sorted[Math.min(sorted.length - 1, Math.round(q * (sorted.length - 1)))] : null;
};

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
});
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  await page.goto(url);
  await page.waitForSelector("#fleet tbody tr", { timeout: 20000 });
  await page.evaluate(() => {  // measure from here on
    window.rivermapConsoleStats.frame_ms.length = 0;
    window.rivermapConsoleStats.apply_ms.length = 0;
  });
  await page.waitForTimeout(1000 * Number(seconds) - 3000);
  const stats = await page.evaluate(() => window.rivermapConsoleStats);
  const boats = await page.$$eval(".boat-marker", (markers) => markers.length);
  console.log(JSON.stringify({
    frame_p50_ms: quantile(stats.frame_ms, 0.5), frame_p99_ms: quantile(stats.frame_ms, 0.99),
    apply_p50_ms: quantile(stats.apply_ms, 0.5), apply_p99_ms: quantile(stats.apply_ms, 0.99),
    messages: stats.messages, boats_drawn: boats,
  }));
} finally {
  await browser.close();
}
