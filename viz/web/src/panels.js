// The side panels: θ̂ per feature (its latest values and a chart over arm time), β̂ and
// P(r = 1) of every push with the sequential posterior THETA carries, the misspecification
// monitor's latest verdict (alarm, suggestion, evidence per feature), and service health.
const COLORS = ['#1f6fd1', '#d1341f', '#2a9d3a', '#8a3ab9', '#c78a00', '#00838f', '#555'];
const STALE_MS = 3000;  // a service not heard from for this long (at 1 Hz) is shown as stale

const fmt = (x, digits = 4) => (x === null || x === undefined || Number.isNaN(x) ? '–' : Number(x).toFixed(digits));

function cell(row, text, cls) {
  const td = row.insertCell();
  td.textContent = text;
  if (cls) td.className = cls;
  return td;
}

export class Panels {
  constructor(doc) {
    this.thetaTable = doc.querySelector('#theta-values tbody');
    this.chart = doc.getElementById('theta-chart');
    this.pushTable = doc.querySelector('#pushes tbody');
    this.healthTable = doc.querySelector('#health tbody');
    this.verdictLine = doc.getElementById('misspecification-verdict');
    this.evidenceTable = doc.querySelector('#misspecification tbody');
    this.reset();
    setInterval(() => this.drawHealth(), 1000);
  }

  reset() {
    this.thetas = [];
    this.estimates = new Map();  // interaction_seq → estimate
    this.health = new Map();     // name → {entry, seen}
    this.verdict = null;         // the latest MISSPECIFICATION
    this.draw();
  }

  addTheta(theta) {
    this.thetas.push(theta);
    this.draw();
  }

  addEstimate(estimate) {
    this.estimates.set(estimate.interaction_seq, estimate);
    this.drawPushes();
  }

  setVerdict(verdict) {
    this.verdict = verdict;
    this.drawVerdict();
  }

  /// The verdict as the panel shows it: {line, suggested, evidence: {feature: text},
  /// above_chance: {feature: text}}.
  verdictShown() {
    const evidence = {}, aboveChance = {};
    for (const row of this.evidenceTable.rows) {
      evidence[row.dataset.feature] = row.cells[2].textContent;
      aboveChance[row.dataset.feature] = row.cells[3].textContent;
    }
    const suggested = this.evidenceTable.querySelector('tr.suggested');
    return { line: this.verdictLine.textContent, alarm: this.verdictLine.classList.contains('alarm'),
      suggested: suggested ? suggested.dataset.feature : null, evidence, above_chance: aboveChance };
  }

  setHealth(entry) {
    this.health.set(entry.name, { entry, seen: Date.now() });
    this.drawHealth();
  }

  /// The latest θ̂ as the panel shows it: {feature: text}.
  thetaShown() {
    const out = {};
    for (const row of this.thetaTable.rows) out[row.dataset.feature] = row.cells[1].textContent;
    return out;
  }

  draw() {
    this.drawTheta();
    this.drawPushes();
    this.drawVerdict();
    this.drawHealth();
  }

  drawVerdict() {
    this.evidenceTable.replaceChildren();
    const v = this.verdict;
    this.verdictLine.classList.toggle('alarm', Boolean(v?.alarm));
    if (!v) {
      this.verdictLine.textContent = 'no push counted yet';
      return;
    }
    const pushes = `${v.pushes} push${v.pushes === 1 ? '' : 'es'} of this task`;
    this.verdictLine.textContent = v.alarm
      ? (v.suggestion === 'unexplained'
        ? `ALARM: no known feature explains the last ${v.pushes_below} push(es), and no candidate does`
        : `ALARM: a candidate explains the last ${v.pushes_below} push(es) better than every known feature; ` +
          `suggested: ${v.suggestion}`) + ` (${pushes})`
      : `no alarm (${pushes}; suggestion if raised: ${v.suggestion})`;
    // Ranked as the monitor ranks them: each share of the pushes over the share the feature takes
    // of any push by chance (1 when the relevance model has no chance efficiencies).
    const aboveChance = (f, e) => e / ((v.chance ?? {})[f] ?? 1);
    const rows = [...Object.entries(v.known).map(([f, e]) => [f, 'known', e, aboveChance(f, e)]),
      ...Object.entries(v.candidates).map(([f, e]) => [f, 'candidate', e, aboveChance(f, e)])];
    rows.sort((a, b) => b[3] - a[3]);
    for (const [feature, kind, evidence, ratio] of rows) {
      const row = this.evidenceTable.insertRow();
      row.dataset.feature = feature;
      if (kind === 'candidate' && feature === v.suggestion) row.className = 'suggested';
      cell(row, feature);
      cell(row, kind);
      cell(row, fmt(evidence, 3), 'num');
      cell(row, fmt(ratio, 2), 'num');
    }
  }

  drawTheta() {
    this.thetaTable.replaceChildren();
    const last = this.thetas[this.thetas.length - 1];
    if (last) {
      last.features.forEach((name, i) => {
        const row = this.thetaTable.insertRow();
        row.dataset.feature = name;
        cell(row, '').innerHTML = `<span class="swatch" style="background:${COLORS[i % COLORS.length]}"></span>${name}`;
        cell(row, fmt(last.theta[i]), 'num');
      });
      const row = this.thetaTable.insertRow();
      cell(row, `${last.method}, ${last.relevance_mode}`);
      cell(row, `seq ${last.seq}`, 'num');
    }
    this.drawChart();
  }

  drawChart() {
    const c = this.chart.getContext('2d');
    const w = this.chart.width, h = this.chart.height, pad = 28;
    c.clearRect(0, 0, w, h);
    if (this.thetas.length === 0) return;
    // The initial θ̂ has no push behind it (utime 0): it starts the chart at the first push's time.
    const timed = this.thetas.filter((t) => t.utime > 0);
    const t0 = timed.length ? timed[0].utime : 0;
    const xs = this.thetas.map((t) => Math.max(0, (t.utime - t0) / 1e6));
    const values = this.thetas.flatMap((t) => t.theta);
    let lo = Math.min(0, ...values), hi = Math.max(0, ...values);
    if (hi - lo < 1e-9) hi = lo + 1;
    const tMax = Math.max(1, xs[xs.length - 1]);
    const X = (x) => pad + (w - pad - 6) * (x / tMax), Y = (v) => h - 16 - (h - 24) * ((v - lo) / (hi - lo));
    c.strokeStyle = '#bbb';
    c.beginPath(); c.moveTo(pad, Y(0)); c.lineTo(w - 6, Y(0)); c.stroke();
    c.fillStyle = '#555'; c.font = '10px sans-serif';
    c.fillText(hi.toFixed(2), 0, Y(hi) + 8); c.fillText(lo.toFixed(2), 0, Y(lo));
    c.fillText(`arm time since the first push, s (0 – ${tMax.toFixed(1)})`, pad, h - 2);
    const names = this.thetas[this.thetas.length - 1].features;
    // θ̂ holds between changes: a step line per feature of the latest THETA.
    names.forEach((name, i) => {
      const points = this.thetas.map((t, k) => [xs[k], t.theta[t.features.indexOf(name)]]).filter(([, v]) => v !== undefined);
      if (!points.length) return;
      c.strokeStyle = COLORS[i % COLORS.length];
      c.beginPath();
      c.moveTo(X(points[0][0]), Y(points[0][1]));
      for (let k = 1; k < points.length; ++k) {
        c.lineTo(X(points[k][0]), Y(points[k - 1][1]));
        c.lineTo(X(points[k][0]), Y(points[k][1]));
      }
      c.lineTo(X(tMax), Y(points[points.length - 1][1]));
      c.stroke();
    });
  }

  drawPushes() {
    this.pushTable.replaceChildren();
    const sequential = new Map();  // interaction_seq → θ's p_sequential by feature
    for (const t of this.thetas) {
      sequential.set(t.interaction_seq, Object.fromEntries(t.features.map((f, i) => [f, t.p_sequential[i]])));
    }
    const seqs = [...this.estimates.keys()].sort((a, b) => b - a);  // newest first
    for (const seq of seqs) {
      for (const f of this.estimates.get(seq).features) {
        const row = this.pushTable.insertRow();
        cell(row, String(seq));
        cell(row, f.name);
        cell(row, f.status === 'converged' ? fmt(f.beta, 3) : f.status, 'num');
        cell(row, f.status === 'converged' ? fmt(f.p_relevant, 3) : '–', 'num');
        cell(row, fmt(sequential.get(seq)?.[f.name], 3), 'num');
      }
    }
  }

  drawHealth() {
    this.healthTable.replaceChildren();
    const now = Date.now();
    for (const [name, { entry, seen }] of [...this.health.entries()].sort()) {
      const row = this.healthTable.insertRow();
      const stale = now - seen > STALE_MS;
      row.className = stale ? 'stale' : entry.state;
      cell(row, name);
      cell(row, stale ? `silent ${((now - seen) / 1000).toFixed(0)} s` : entry.state);
      cell(row, entry.detail);
    }
  }
}
