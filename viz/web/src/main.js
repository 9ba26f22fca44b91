// phri-viz's page: one WebSocket to phri-viz (/ws), a snapshot on connecting, then frames.
// window.phriView is what the page test (tests/integration/viz_page.mjs) reads back.
import { Panels } from './panels.js';
import { SceneView } from './scene_view.js';

const view = new SceneView(document.getElementById('scene'));
const panels = new Panels(document);
const status = document.getElementById('status');
let frames = 0, snapshots = 0, resets = 0, sceneReady = null;

// The status line changes with every frame (the arm's clock); redrawn at most 4 times a second,
// as each change makes the browser lay out and paint the page again.
let statusShown = 0, statusPending = null, statusText = '';
function showStatus(text, now = false) {
  statusText = text;
  const wait = 250 - (performance.now() - statusShown);
  if (!now && wait > 0) {
    // The latest state still shows once the frames pause (the end of a run, say).
    statusPending ??= setTimeout(() => { statusPending = null; showStatus(statusText, true); }, wait);
    return;
  }
  clearTimeout(statusPending);
  statusPending = null;
  statusShown = performance.now();
  const arm = view.arm;
  // The driver's clock (µs since the epoch; a replay shows the recorded run's times).
  const clock = arm ? new Date(arm.utime / 1000).toISOString().slice(11, 23) : '';
  // Why the arm holds or is stopped (a refusal, the watchdog, an e-stop or overspeed), as the driver says.
  const why = arm && arm.reason && (arm.mode === 'holding' || arm.mode === 'estop') ? ` (${arm.reason})` : '';
  status.textContent = `${text}${arm ? ` · arm clock ${clock}, ${arm.mode}${why}, plan ${arm.plan_id}` : ''}`;
}

async function onSnapshot(s) {
  ++snapshots;
  panels.reset();
  view.clearPushes();
  sceneReady = view.setScene(s.scene);
  await sceneReady;
  view.setArm(s.arm);
  view.resetExecuted(s.executed);
  view.setPlan(s.plan);
  s.pushes.forEach((p) => view.setPush(p));
  s.thetas.forEach((t) => panels.addTheta(t));
  s.estimates.forEach((e) => panels.addEstimate(e));
  s.health.forEach((h) => panels.setHealth(h));
  panels.setVerdict(s.misspecification);
}

const handlers = {
  snapshot: onSnapshot,
  reset: () => { ++resets; panels.reset(); view.clearPushes(); view.resetExecuted([]); view.setPlan(null); },
  arm: (f) => { view.setArm(f.arm); view.appendExecuted(f.executed); },
  plan: (f) => view.setPlan(f.plan),
  push: (f) => view.setPush(f.push),
  theta: (f) => { panels.addTheta(f.theta); panels.drawPushes(); },
  estimate: (f) => panels.addEstimate(f.estimate),
  health: (f) => panels.setHealth(f.health),
  misspecification: (f) => panels.setVerdict(f.misspecification),
};

function connect() {
  const socket = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
  let chain = Promise.resolve();  // frames in order, after the snapshot's URDF has loaded
  socket.onopen = () => showStatus('connected', true);
  socket.onmessage = (event) => {
    const frame = JSON.parse(event.data);
    chain = chain.then(() => handlers[frame.type]?.(frame)).then(() => { ++frames; showStatus('live'); })
      .catch((e) => { console.error(e); showStatus(`error: ${e.message}`, true); });
  };
  socket.onclose = () => { showStatus('disconnected, retrying', true); setTimeout(connect, 1000); };
}
connect();

window.phriView = {
  frames: () => frames,
  snapshots: () => snapshots,
  resets: () => resets,
  lastStatus: () => view.arm,
  /// The task's feature-frame link (j2s7s300_link_7) where three.js and urdf-loader put it, m.
  link7Position: () => view.linkPosition(view.frameLink),
  linkPosition: (name) => view.linkPosition(name),
  pushArrows: () => view.pushCount(),
  lastExecuted: () => view.lastExecuted(),
  softwareRendering: () => view.software,
  thetaShown: () => panels.thetaShown(),
  thetaCount: () => panels.thetas.length,
  verdictShown: () => panels.verdictShown(),
};
