// A page connected to phri-viz for the latency runs of docs/benchmarks.md: Debian's chromium,
// headless, holds the page open (rendering every frame it gets) for --seconds, retrying until
// the server answers, then prints how many frames the page took. Exit 1 if it never connected.
//   node tools/bench/viz_page_client.mjs --modules build/viz/web/node_modules --url http://127.0.0.1:8080/ --seconds 60
import { mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { parseArgs } from 'node:util';

const { values: args } = parseArgs({
  options: { modules: { type: 'string' }, url: { type: 'string' }, seconds: { type: 'string', default: '60' } },
});
const puppeteer = createRequire(join(resolve(args.modules), 'noop.js'))('puppeteer-core');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// CPU seconds used so far by process `root` and its descendants (/proc, clock ticks of 1/100 s).
function treeCpuSeconds(root) {
  const procs = new Map();
  for (const name of readdirSync('/proc')) {
    if (!/^\d+$/.test(name)) continue;
    try {
      const stat = readFileSync(`/proc/${name}/stat`, 'utf8');
      const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');  // fields from 3 (state) on
      procs.set(Number(name), { ppid: Number(f[1]), ticks: Number(f[11]) + Number(f[12]) });
    } catch { /* gone */ }
  }
  const inTree = (pid) => { for (let p = pid; p > 1; p = procs.get(p)?.ppid ?? 0) if (p === root) return true; return false; };
  let ticks = 0;
  for (const [pid, p] of procs) if (inTree(pid)) ticks += p.ticks;
  return ticks / 100;
}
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
  const cpu = treeCpuSeconds(browser.process().pid);
  console.log(`viz page client: chromium used ${cpu.toFixed(1)} CPU s in ${args.seconds} s`);
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
console.log(connected ? `viz page client: ${frames} frames` : 'viz page client: never connected');
process.exit(connected ? 0 : 1);
