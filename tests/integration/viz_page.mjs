// Drives phri-viz's page in Debian's chromium (headless) with puppeteer-core, for viz_page.sh:
// opens the page, plays the log twice with lcm-logplayer, then checks what the page shows
// against the log (--facts, from viz_log_facts) and phri fk (--fk). Exit 0 when all hold.
import { execFileSync, spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { parseArgs } from 'node:util';

const { values: args } = parseArgs({
  options: Object.fromEntries(['modules', 'url', 'log', 'lcm-url', 'facts', 'fk', 'screenshot', 'bad-publisher'].map((k) => [k, { type: 'string' }])),
});
const puppeteer = createRequire(join(resolve(args.modules), 'noop.js'))('puppeteer-core');
const facts = JSON.parse(readFileSync(args.facts, 'utf8'));
const fk = JSON.parse(readFileSync(args.fk, 'utf8')).links.j2s7s300_link_7.position;
const problems = [];
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) problems.push(what); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function waitFor(page, expression, ms, what, ...args) {
  try {
    await page.waitForFunction(expression, { timeout: ms, polling: 100 }, ...args);
  } catch {
    throw new Error(`timed out after ${ms} ms waiting for ${what}`);
  }
}

const profile = mkdtempSync(join(tmpdir(), 'phri-viz-chromium-'));
const browser = await puppeteer.launch({
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader',  // WebGL on the CPU: no GPU here
    `--user-data-dir=${profile}`, '--window-size=1400,900'],
});
try {
  const page = await browser.newPage();
  page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') console.log(`page ${m.type()}: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.setViewport({ width: 1400, height: 900 });
  await page.goto(args.url, { waitUntil: 'load' });
  await waitFor(page, () => window.phriView && window.phriView.snapshots() >= 1 && window.phriView.link7Position() !== null,
    20000, 'the snapshot and the URDF');

  // Twice: the second play starts at the first's oldest utimes, so the page must start over.
  // During the second, malformed messages on every channel: refused, they must change nothing.
  let bad = null;
  for (const play of [1, 2]) {
    const start = Date.now();
    if (play === 2) {
      const child = spawn(args['bad-publisher'], [args['lcm-url']], { stdio: ['ignore', 'pipe', 'inherit'] });
      let out = '';
      child.stdout.on('data', (d) => { out += d; });
      bad = new Promise((done) => child.on('close', (code) => done({ code, out })));
    }
    execFileSync('lcm-logplayer', ['--speed=2', `--lcm-url=${args['lcm-url']}`, args.log], { stdio: 'inherit' });
    console.log(`play ${play}: ${((Date.now() - start) / 1000).toFixed(1)} s`);
  }
  const published = await bad;
  check(published.code === 0, `malformed messages sent: ${published.out.trim().split('\n').join(', ')}`);
  const last = facts.last_arm;
  await waitFor(page, (utime) => window.phriView.lastStatus()?.utime === utime, 5000, 'the last ARM_STATUS', last.utime)
    .catch((e) => problems.push(e.message));
  await sleep(500);  // the last frames drawn

  const shown = await page.evaluate(() => ({
    status: window.phriView.lastStatus(),
    link7: window.phriView.link7Position(),
    theta: window.phriView.thetaShown(),
    arrows: window.phriView.pushArrows(),
    executed: window.phriView.lastExecuted(),
    thetas: window.phriView.thetaCount(),
    snapshots: window.phriView.snapshots(),
    resets: window.phriView.resets(),
    frames: window.phriView.frames(),
    software: window.phriView.softwareRendering(),
    verdict: window.phriView.verdictShown(),
  }));
  console.log(`the page took ${shown.frames} frames, ${shown.snapshots} of them snapshots; WebGL ${shown.software ? 'on the CPU' : 'on a GPU'}`);
  check(shown.status?.utime === last.utime, `the page's arm is at the log's last ARM_STATUS (utime ${shown.status?.utime} vs ${last.utime})`);
  check(shown.status && shown.status.q.every((v, i) => v === last.q[i]), 'with its joint angles');
  const error = Math.hypot(...shown.link7.map((v, i) => v - fk[i]));
  check(error <= 1e-3, `link 7 at [${shown.link7.map((v) => v.toFixed(4))}] m, phri fk [${fk.map((v) => v.toFixed(4))}]: ${(1e3 * error).toFixed(4)} mm ≤ 1 mm`);
  // The executed path (phri's FK in phri-viz, one point per 0.05 s of arm time) ends at the arm.
  const gap = shown.executed ? Math.hypot(...shown.executed.map((v, i) => v - shown.link7[i])) : Infinity;
  check(gap <= 0.02, `the executed path ends ${(1e3 * gap).toFixed(1)} mm from link 7 (≤ 20 mm)`);
  const theta = facts.last_theta;
  theta.features.forEach((name, i) => {
    check(shown.theta[name] === theta.theta[i].toFixed(4), `θ̂ panel: ${name} = ${shown.theta[name]} (log's last THETA: ${theta.theta[i]})`);
  });
  const verdict = facts.last_verdict;
  if (verdict) {
    check(shown.verdict.alarm === verdict.alarm && shown.verdict.line.includes(verdict.suggestion),
      `misspecification panel: "${shown.verdict.line}" (log's last verdict: alarm ${verdict.alarm}, ${verdict.suggestion})`);
    for (const [name, rho] of Object.entries({ ...verdict.known, ...verdict.candidates })) {
      check(shown.verdict.evidence[name] === rho.toFixed(3), `evidence of ${name}: ${shown.verdict.evidence[name]} (log: ${rho})`);
      const ratio = (rho / verdict.chance[name]).toFixed(2);
      check(shown.verdict.above_chance[name] === ratio, `× chance of ${name}: ${shown.verdict.above_chance[name]} (log: ${ratio})`);
    }
  } else {
    check(false, 'the recorded run has a MISSPECIFICATION verdict to show');
  }
  check(shown.resets >= 1, `the second play reset the view (${shown.resets} reset(s))`);
  check(shown.thetas === facts.theta_changes, `θ̂ history of ${shown.thetas} changes, the log's ${facts.theta_changes}: the run shown once`);
  check(shown.arrows === facts.pushes, `${shown.arrows} push arrows for ${facts.pushes} pushes in the log`);

  // Not blank: the share of canvas pixels that differ from the background (0xf4f4f2).
  const drawn = await page.evaluate(() => {
    const gl = document.getElementById('scene');
    const c = document.createElement('canvas');
    c.width = gl.width; c.height = gl.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(gl, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let differ = 0, red = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - 0xf4) + Math.abs(d[i + 1] - 0xf4) + Math.abs(d[i + 2] - 0xf2) > 30) ++differ;
      if (d[i] > 180 && d[i + 1] < 90 && d[i + 2] < 80) ++red;  // the push arrows' colour
    }
    return { share: differ / (d.length / 4), red, width: c.width, height: c.height };
  });
  check(drawn.share > 0.05, `canvas ${drawn.width}×${drawn.height}: ${(100 * drawn.share).toFixed(1)} % drawn (> 5 %)`);
  check(facts.pushes === 0 || drawn.red > 20, `push arrows visible (${drawn.red} arrow-red pixels)`);
  await page.screenshot({ path: args.screenshot });
  console.log(`screenshot: ${args.screenshot}`);
} catch (e) {
  problems.push(e.message);
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
if (problems.length) {
  console.log(`${problems.length} problem(s):\n${problems.join('\n')}`);
  process.exit(1);
}
