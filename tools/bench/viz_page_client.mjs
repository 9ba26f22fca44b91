// A page connected to phri-viz for the latency runs of docs/benchmarks.md: Debian's chromium,
// headless, holds the page open (rendering every frame it gets) for --seconds, retrying until
// the server answers, then prints how many frames the page took. Exit 1 if it never connected.
//   node tools/bench/viz_page_client.mjs --modules build/viz/web/node_modules --url http://127.0.0.1:8080/ --seconds 60
import { mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { parseArgs } from 'node:util';

const { values: args } = parseArgs({
  options: { modules: { type: 'string' }, url: { type: 'string' }, seconds: { type: 'string', default: '60' } },
});
const puppeteer = createRequire(join(resolve(args.modules), 'noop.js'))('puppeteer-core');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const profile = mkdtempSync(join(tmpdir(), 'phri-viz-client-'));
const browser = await puppeteer.launch({
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader', `--user-data-dir=${profile}`],
});
const end = Date.now() + 1000 * Number(args.seconds);
let frames = 0, connected = false;
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 900 });
  while (!connected && Date.now() < end) {
    try {
      await page.goto(args.url, { waitUntil: 'load', timeout: 5000 });
      await page.waitForFunction(() => window.phriView?.snapshots() >= 1, { timeout: 5000 });
      connected = true;
      console.log(`viz page client: connected to ${args.url}`);
    } catch {
      await sleep(500);
    }
  }
  while (connected && Date.now() < end) {
    await sleep(1000);
    frames = await page.evaluate(() => window.phriView.frames()).catch(() => frames);
    console.log(`viz page client: ${frames} frames`);
  }
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
console.log(connected ? `viz page client: ${frames} frames` : 'viz page client: never connected');
process.exit(connected ? 0 : 1);
