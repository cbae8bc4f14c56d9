// hilbench dashboard: draws the device and plots from the server's WebSocket state stream, and sends
// the page's actions (potentiometer, taps, faults, reset; play/seek in a replay) back as control
// requests. The stream arrives at the server's rate (50–100 Hz); drawing runs on requestAnimationFrame
// from the latest frame, so a slow tab never slows the stream and the stream never waits for a redraw.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const DEG = 180 / Math.PI;
  const WINDOW_S = 10;  // seconds of history in the plots
  // Spec-valued faults need a distribution; these are visible, harmless defaults (microseconds).
  const DEFAULT_SPECS = { reply_delay: 'fixed:2000', i2c_delay: 'fixed:1500', loop_jitter: 'uniform:0:500' };

  let info = null;
  let latest = null;
  let socket = null;
  let nextId = 1;
  const pending = new Map();
  let token = new URLSearchParams(location.search).get('token') || sessionStorage.getItem('hilbench-token') || '';
  let device = 'aeroshield';
  let drawing = { kind: 'aeroshield', angle: 'theta_rad', arm: '' };
  let framesReceived = 0;
  let lastSeeks = -1;
  let propellerPhase = 0;
  let lastDrawMs = performance.now();
  const rate = { frames: 0, draws: 0, since: performance.now() };
  const userEdit = { pot: 0, seek: 0 };  // time of the user's last touch; frames do not override it for a while

  // ---- signals -------------------------------------------------------------------------------------
  // A live frame groups signals (states, outputs, inputs, disturbances); a replay lists them flat.
  function sig(frame, name) {
    for (const group of ['states', 'outputs', 'inputs', 'disturbances', 'signals']) {
      const g = frame[group];
      if (g && g[name] !== undefined && g[name] !== null) return g[name];
    }
    return undefined;
  }
  const tel = (frame, name) => (frame.telemetry && typeof frame.telemetry[name] === 'number' ? frame.telemetry[name] : undefined);

  // How to draw the device: a live server says (its device file's "dashboard" object); a replay's record
  // does not, so its signal names decide.
  function drawingOf(m, names) {
    const d = m.device && m.device.drawing;
    if (d && d.kind) return { kind: d.kind, angle: d.angle || 'theta_rad', arm: d.arm || '' };
    if (names.includes('alpha_rad')) return { kind: 'furuta', angle: 'alpha_rad', arm: 'theta_rad' };
    if (names.includes('tilt_rad')) return { kind: 'balboa', angle: 'tilt_rad', arm: '' };
    return { kind: 'aeroshield', angle: 'theta_rad', arm: '' };
  }

  function commandOf(frame) {
    const t = tel(frame, 'control');
    if (t !== undefined) return t;
    if (frame.command && typeof frame.command.control === 'number') return frame.command.control;
    const l = tel(frame, 'cmd_left');
    if (l !== undefined) return (l + (tel(frame, 'cmd_right') ?? l)) / 2;
    return undefined;
  }

  function potentiometerOf(frame) {
    const t = tel(frame, 'potentiometer');
    if (t !== undefined) return t;
    return frame.firmware ? frame.firmware.potentiometer_percent : undefined;
  }

  // The angle a class watches: the pendulum (AeroShield, Furuta) or the body tilt (Balboa), in degrees.
  function mainAngleDeg(frame) {
    const v = sig(frame, drawing.angle);
    return v === undefined ? undefined : v * DEG;
  }

  // ---- plots ---------------------------------------------------------------------------------------
  class Plot {
    // minSpan: the smallest y range shown, so that quantisation steps (4 µs in dt) do not fill the plot.
    constructor(canvas, series, minSpan = 1) {
      this.canvas = canvas;
      this.minSpan = minSpan;
      this.series = series.map((s) => ({ ...s, t: [], v: [] }));
    }
    clear() { for (const s of this.series) { s.t.length = 0; s.v.length = 0; } }
    push(t, values) {
      values.forEach((v, i) => {
        const s = this.series[i];
        if (!s || v === undefined || v === null || !Number.isFinite(v)) return;
        if (s.t.length && t < s.t[s.t.length - 1]) { s.t.length = 0; s.v.length = 0; }  // a reset or a seek
        s.t.push(t);
        s.v.push(v);
        let drop = 0;
        while (drop < s.t.length && s.t[drop] < t - WINDOW_S) drop++;
        if (drop > 64) { s.t.splice(0, drop); s.v.splice(0, drop); }  // trim in batches: cheap per frame
      });
    }
    draw() {
      const c = this.canvas;
      const ctx = fitCanvas(c);
      const w = c.clientWidth, h = c.clientHeight;
      ctx.clearRect(0, 0, w, h);
      let tMax = -Infinity, lo = Infinity, hi = -Infinity;
      for (const s of this.series) if (s.t.length) tMax = Math.max(tMax, s.t[s.t.length - 1]);
      if (!Number.isFinite(tMax)) { label(ctx, 'no data yet', 8, h / 2, '#98a2b3'); return; }
      const tMin = tMax - WINDOW_S;
      for (const s of this.series) {
        for (let i = 0; i < s.t.length; i++) if (s.t[i] >= tMin) { lo = Math.min(lo, s.v[i]); hi = Math.max(hi, s.v[i]); }
      }
      if (!(hi - lo >= this.minSpan)) { const mid = (hi + lo) / 2; hi = mid + this.minSpan / 2; lo = mid - this.minSpan / 2; }
      const pad = (hi - lo) * 0.08; hi += pad; lo -= pad;
      const left = 46, right = w - 6, top = 6, bottom = h - 16;
      const x = (t) => left + ((t - tMin) / WINDOW_S) * (right - left);
      const y = (v) => bottom - ((v - lo) / (hi - lo)) * (bottom - top);
      ctx.strokeStyle = '#eaecf0'; ctx.lineWidth = 1; ctx.font = '11px system-ui, sans-serif'; ctx.fillStyle = '#667085';
      for (const v of ticks(lo, hi, 4)) {
        ctx.beginPath(); ctx.moveTo(left, y(v)); ctx.lineTo(right, y(v)); ctx.stroke();
        ctx.fillText(formatTick(v), 2, y(v) + 4);
      }
      for (let k = Math.ceil(tMin); k <= tMax; k += 2) ctx.fillText(String(k), x(k) - 4, h - 3);
      for (const s of this.series) {
        ctx.strokeStyle = s.color; ctx.lineWidth = 1.6; ctx.beginPath();
        let started = false;
        for (let i = 0; i < s.t.length; i++) {
          if (s.t[i] < tMin) continue;
          if (started) ctx.lineTo(x(s.t[i]), y(s.v[i])); else { ctx.moveTo(x(s.t[i]), y(s.v[i])); started = true; }
        }
        ctx.stroke();
      }
      let lx = left + 6;
      for (const s of this.series) {
        if (!s.t.length) continue;
        ctx.fillStyle = s.color; ctx.fillRect(lx, top + 3, 10, 3);
        ctx.fillStyle = '#344054'; ctx.fillText(s.label, lx + 14, top + 9);
        lx += 22 + ctx.measureText(s.label).width;
      }
    }
  }

  function ticks(lo, hi, n) {
    const step0 = (hi - lo) / n;
    const mag = Math.pow(10, Math.floor(Math.log10(step0)));
    const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step0) || step0;
    const out = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) out.push(v);
    return out;
  }
  const formatTick = (v) => (Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(1) : v.toPrecision(2));

  // Canvas pixels follow the CSS size and the screen's pixel ratio, so lines stay sharp.
  function fitCanvas(c) {
    const ratio = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(c.clientWidth * ratio)), h = Math.max(1, Math.round(c.clientHeight * ratio));
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    const ctx = c.getContext('2d');
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    return ctx;
  }
  function label(ctx, text, x, y, color) { ctx.fillStyle = color || '#344054'; ctx.font = '12px system-ui, sans-serif'; ctx.fillText(text, x, y); }

  let plots = {};
  function makePlots() {
    const angle = device === 'furuta'
      ? [{ label: 'pendulum α', color: '#1f6feb' }, { label: 'arm θ', color: '#d97706' }]
      : device === 'balboa'
        ? [{ label: 'tilt', color: '#1f6feb' }]
        : [{ label: 'true θ', color: '#1f6feb' }, { label: 'sensed (telemetry output)', color: '#16a34a' }];
    plots = {
      angle: new Plot($('plot-angle'), angle, 2),
      command: new Plot($('plot-command'), [{ label: 'command', color: '#dc2626' }, { label: 'potentiometer %', color: '#7c3aed' }, { label: 'reference', color: '#0891b2' }], 2),
      dt: new Plot($('plot-dt'), [{ label: 'dt', color: '#475467' }], 2),
      latency: new Plot($('plot-latency'), [{ label: 'control_time − time', color: '#b45309' }], 20),
    };
  }

  function record(frame) {
    const t = frame.t_s;
    if (device === 'furuta') {
      const a = sig(frame, drawing.angle), th = drawing.arm ? sig(frame, drawing.arm) : undefined;
      plots.angle.push(t, [a === undefined ? undefined : a * DEG, th === undefined ? undefined : th * DEG]);
    } else if (device === 'balboa') {
      plots.angle.push(t, [mainAngleDeg(frame)]);
    } else {
      plots.angle.push(t, [mainAngleDeg(frame), tel(frame, 'output')]);
    }
    plots.command.push(t, [commandOf(frame), tel(frame, 'potentiometer'), sig(frame, 'reference')]);
    const dt = tel(frame, 'dt');
    if (dt !== undefined && dt > 0) plots.dt.push(t, [dt / 1000]);
    const ct = tel(frame, 'control_time'), tt = tel(frame, 'time');
    if (ct !== undefined && tt !== undefined) plots.latency.push(t, [(ct - tt + 4294967296) % 4294967296]);
  }

  // ---- the device ----------------------------------------------------------------------------------
  function drawDevice(frame, dtS) {
    const c = $('device');
    const ctx = fitCanvas(c);
    const w = c.clientWidth, h = c.clientHeight;
    ctx.clearRect(0, 0, w, h);
    if (!frame) { label(ctx, 'waiting for the state stream…', 20, 30, '#98a2b3'); return; }
    if (device === 'furuta') drawFuruta(ctx, w, h, frame);
    else if (device === 'balboa') drawBalboa(ctx, w, h, frame);
    else drawAeroShield(ctx, w, h, frame, dtS);
    if (frame.held) label(ctx, 'held by hand', 12, h - 12, '#c2410c');
  }

  function drawAeroShield(ctx, w, h, f, dtS) {
    const theta = sig(f, drawing.angle) ?? 0;
    const motorV = sig(f, 'motor_v') ?? 0;
    const cx = w / 2, cy = h * 0.47, L = Math.min(w, h) * 0.33;
    const at = (a, r) => [cx + r * Math.sin(a), cy + r * Math.cos(a)];  // 0 hanging, positive to the right
    // stand
    ctx.fillStyle = '#d0d5dd';
    ctx.fillRect(cx - 8, cy - 10, 16, h - cy - 12);
    ctx.fillRect(cx - 90, h - 22, 180, 14);
    // scale and stoppers (−50° and 210° on the real rig)
    ctx.strokeStyle = '#98a2b3'; ctx.lineWidth = 1; ctx.font = '11px system-ui, sans-serif'; ctx.fillStyle = '#667085';
    for (let d = -60; d <= 210; d += 30) {
      const a = d / DEG, [x1, y1] = at(a, L + 10), [x2, y2] = at(a, L + 18), [xt, yt] = at(a, L + 32);
      ctx.beginPath(); ctx.moveTo(x1, y1); ctx.lineTo(x2, y2); ctx.stroke();
      ctx.fillText(`${d}°`, xt - 10, yt + 4);
    }
    for (const d of [-50, 210]) {
      const [x1, y1] = at(d / DEG, L - 6), [x2, y2] = at(d / DEG, L + 14);
      ctx.strokeStyle = '#dc2626'; ctx.lineWidth = 4; ctx.beginPath(); ctx.moveTo(x1, y1); ctx.lineTo(x2, y2); ctx.stroke();
    }
    // pendulum rod
    const [ex, ey] = at(theta, L);
    ctx.strokeStyle = '#344054'; ctx.lineWidth = 6; ctx.lineCap = 'round';
    ctx.beginPath(); ctx.moveTo(cx, cy); ctx.lineTo(ex, ey); ctx.stroke();
    ctx.fillStyle = '#1d2330'; ctx.beginPath(); ctx.arc(cx, cy, 9, 0, 2 * Math.PI); ctx.fill();
    // motor and propeller at the end: thrust acts along the tangent; the blades spin with the motor voltage
    propellerPhase += motorV * dtS * 40;
    ctx.save();
    ctx.translate(ex, ey);
    ctx.rotate(-theta);
    ctx.fillStyle = '#475467'; ctx.fillRect(-10, -12, 20, 24);
    const span = 46 * Math.abs(Math.cos(propellerPhase));
    ctx.strokeStyle = motorV > 0.05 ? '#1f6feb' : '#667085'; ctx.lineWidth = 5;
    ctx.beginPath(); ctx.moveTo(-16, -span); ctx.lineTo(-16, span); ctx.stroke();
    if (motorV > 0.05) {
      ctx.globalAlpha = Math.min(0.35, motorV / 10);
      ctx.fillStyle = '#1f6feb'; ctx.beginPath(); ctx.ellipse(-16, 0, 5, 46, 0, 0, 2 * Math.PI); ctx.fill();
      ctx.globalAlpha = 1;
    }
    ctx.restore();
    // potentiometer knob
    const pot = potentiometerOf(f);
    if (pot !== undefined) {
      const kx = 46, ky = h - 60, a = (-135 + (pot / 100) * 270) / DEG;
      ctx.strokeStyle = '#98a2b3'; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(kx, ky, 22, 0, 2 * Math.PI); ctx.stroke();
      ctx.strokeStyle = '#7c3aed'; ctx.lineWidth = 4; ctx.beginPath(); ctx.moveTo(kx, ky); ctx.lineTo(kx + 18 * Math.sin(a), ky - 18 * Math.cos(a)); ctx.stroke();
      label(ctx, `pot ${pot.toFixed(1)} %`, kx - 28, ky + 38);
    }
    label(ctx, `θ ${(theta * DEG).toFixed(1)}°   motor ${motorV.toFixed(2)} V`, 12, 20);
  }

  function drawFuruta(ctx, w, h, f) {
    const theta = (drawing.arm ? sig(f, drawing.arm) : undefined) ?? 0, alpha = sig(f, drawing.angle) ?? Math.PI;
    // top view: the arm turning about the motor shaft, the pendulum's swing seen as a sideways offset
    const tx = w * 0.27, ty = h * 0.5, arm = Math.min(w * 0.22, h * 0.36), pend = arm * 0.8;
    label(ctx, 'from above', tx - 30, 22, '#667085');
    ctx.strokeStyle = '#d0d5dd'; ctx.lineWidth = 1; ctx.beginPath(); ctx.arc(tx, ty, arm, 0, 2 * Math.PI); ctx.stroke();
    const axv = Math.cos(theta), ayv = -Math.sin(theta);  // counter-clockwise seen from above
    const ax = tx + arm * axv, ay = ty + arm * ayv;
    ctx.strokeStyle = '#d97706'; ctx.lineWidth = 7; ctx.lineCap = 'round';
    ctx.beginPath(); ctx.moveTo(tx, ty); ctx.lineTo(ax, ay); ctx.stroke();
    const side = pend * Math.sin(alpha);  // along the arm's tangent
    ctx.strokeStyle = '#1f6feb'; ctx.lineWidth = 4;
    ctx.beginPath(); ctx.moveTo(ax, ay); ctx.lineTo(ax - side * ayv, ay + side * axv); ctx.stroke();
    ctx.fillStyle = '#1d2330'; ctx.beginPath(); ctx.arc(tx, ty, 10, 0, 2 * Math.PI); ctx.fill();
    // side view from the arm's end: alpha 0 upright, pi hanging, positive clockwise
    const sx = w * 0.75, sy = h * 0.5;
    label(ctx, "from the arm's end", sx - 50, 22, '#667085');
    ctx.fillStyle = '#d0d5dd'; ctx.fillRect(sx - 40, sy - 6, 40, 12);
    ctx.strokeStyle = '#1f6feb'; ctx.lineWidth = 6;
    ctx.beginPath(); ctx.moveTo(sx, sy); ctx.lineTo(sx + pend * Math.sin(alpha), sy - pend * Math.cos(alpha)); ctx.stroke();
    ctx.fillStyle = '#1d2330'; ctx.beginPath(); ctx.arc(sx, sy, 7, 0, 2 * Math.PI); ctx.fill();
    label(ctx, `arm θ ${(theta * DEG).toFixed(1)}°   pendulum α ${(alpha * DEG).toFixed(1)}°`, 12, h - 12);
  }

  function drawBalboa(ctx, w, h, f) {
    const tilt = sig(f, drawing.angle) ?? 0;
    const pos = ((sig(f, 'left_pos_m') ?? 0) + (sig(f, 'right_pos_m') ?? 0)) / 2;
    const r = 30, scale = 400;  // px per metre
    const ground = h - 40;
    let x = w / 2 + pos * scale;
    x = ((x % w) + w) % w;  // wraps around the screen when it drives away
    ctx.strokeStyle = '#98a2b3'; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(0, ground); ctx.lineTo(w, ground); ctx.stroke();
    const cy = ground - r;
    ctx.save(); ctx.translate(x, cy); ctx.rotate(tilt);
    ctx.fillStyle = '#344054'; ctx.fillRect(-22, -150, 44, 150);
    ctx.fillStyle = '#16a34a'; ctx.fillRect(-14, -140, 28, 30);
    ctx.restore();
    ctx.save(); ctx.translate(x, cy); ctx.rotate(pos / 0.04);  // 80 mm wheels roll without slipping
    ctx.fillStyle = '#1d2330'; ctx.beginPath(); ctx.arc(0, 0, r, 0, 2 * Math.PI); ctx.fill();
    ctx.strokeStyle = '#98a2b3'; ctx.lineWidth = 3;
    for (let k = 0; k < 3; k++) { const a = (k * 2 * Math.PI) / 3; ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(r * Math.cos(a), r * Math.sin(a)); ctx.stroke(); }
    ctx.restore();
    label(ctx, `tilt ${(tilt * DEG).toFixed(1)}°   travel ${pos.toFixed(3)} m`, 12, 20);
  }

  // ---- readouts ------------------------------------------------------------------------------------
  function setText(id, text) { const e = $(id); if (e.textContent !== text) e.textContent = text; }
  const fmt = (v, d) => (v === undefined || v === null || !Number.isFinite(v) ? '–' : v.toFixed(d));

  function showReadouts(f) {
    const a = mainAngleDeg(f);
    const angle = $('angle');
    setText('angle', a === undefined ? '–' : `${a.toFixed(2)}°`);
    angle.dataset.deg = a === undefined ? '' : String(a);
    angle.dataset.t = String(f.t_s);
    if (device === 'furuta') {
      $('angle2-row').hidden = false;
      const th = sig(f, 'theta_rad');
      setText('angle2', th === undefined ? '–' : `${(th * DEG).toFixed(2)}°`);
      $('angle2').dataset.deg = th === undefined ? '' : String(th * DEG);
    }
    setText('plant-time', fmt(f.t_s, 2));
    setText('command', fmt(commandOf(f), 2));
    const pot = tel(f, 'potentiometer');
    setText('pot-telemetry', pot === undefined ? '–' : `${pot.toFixed(2)} %`);
    $('pot-telemetry').dataset.value = pot === undefined ? '' : String(pot);
    const c = f.counters || {};
    setText('c-packets', String(c.packets_sent ?? '–'));
    setText('c-commands', String(c.commands ?? '–'));
    setText('c-nonfinite', String(c.nonfinite_commands ?? '–'));
    const dropped = ['rx_dropped_overflow', 'wire_dropped', 'tx_refused_by_host', 'packets_lost'].reduce((s, k) => s + (c[k] || 0), 0);
    setText('c-dropped', String(dropped));
    $('c-dropped').title = ['rx_dropped_overflow', 'wire_dropped', 'tx_refused_by_host', 'packets_lost']
      .filter((k) => k in c).map((k) => `${k} ${c[k]}`).join(', ');
    setText('c-framing', String(c.framing_suspect ?? '–'));
    setText('c-resets', String(c.resets ?? '–'));
    const active = Object.keys(f.faults_active || {});
    setText('c-faults', active.length ? active.join(', ') : 'none');
    const i2c = f.faults_active && f.faults_active.i2c_delay ? `${f.faults_active.i2c_delay.spec} µs (fault)` : info && info.mode === 'serve' ? 'nominal' : '–';
    setText('i2c', i2c);
  }

  // ---- the connection ------------------------------------------------------------------------------
  function say(text, isError) {
    const m = $('message');
    m.textContent = text;
    m.classList.toggle('error', !!isError);
  }

  function request(body) {
    if (!socket || socket.readyState !== WebSocket.OPEN) { say('not connected', true); return Promise.resolve({ ok: false }); }
    const id = nextId++;
    const message = { ...body, id };
    if (token) message.token = token;
    socket.send(JSON.stringify(message));
    return new Promise((resolve) => pending.set(id, resolve)).then((reply) => {
      if (!reply.ok) say(`${body.cmd}: ${reply.error}`, true);
      return reply;
    });
  }

  function connect() {
    setText('status', 'connecting…');
    const ws = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
    socket = ws;
    ws.onmessage = (event) => {
      let m;
      try { m = JSON.parse(event.data); } catch (e) { say(`bad message from the server: ${e}`, true); return; }
      if (m.type === 'frame') onFrame(m);
      else if (m.type === 'info') onInfo(m);
      else if (m.type === 'reply') { const r = pending.get(m.id); pending.delete(m.id); if (r) r(m); else if (!m.ok) say(m.error, true); }
      else if (m.type === 'error') say(`server: ${m.error}`, true);
    };
    ws.onclose = () => {
      document.body.dataset.connected = 'false';
      setText('status', 'disconnected — retrying in 1 s');
      setText('mode', 'offline');
      for (const r of pending.values()) r({ ok: false, error: 'disconnected' });
      pending.clear();
      setTimeout(connect, 1000);
    };
  }

  function onInfo(m) {
    info = m;
    const names = (m.states || m.signals || []).map((s) => s.name);
    drawing = drawingOf(m, names);
    device = drawing.kind;
    document.body.dataset.device = device;
    document.body.dataset.mode = m.mode;
    setText('plant-name', m.mode === 'replay' ? `replay of ${m.file}` : m.plant);
    setText('mode', m.mode === 'replay' ? 'replay' : 'live');
    document.title = `hilbench ${m.mode === 'replay' ? m.file : m.plant}`;
    setText('angle-name', device === 'furuta' ? '(pendulum α, 0 upright)' : device === 'balboa' ? '(body tilt)' : '(pendulum θ)');
    makePlots();
    setupControls(m);
    if (m.token_required) {
      if (token) hello(); else { $('token-form').hidden = false; setText('status', 'this bench needs the control token'); }
    } else {
      setText('status', 'streaming');
    }
  }

  function hello() {
    request({ cmd: 'hello' }).then((r) => {
      if (r.ok) {
        sessionStorage.setItem('hilbench-token', token);
        $('token-form').hidden = true;
        setText('status', 'streaming');
      } else {
        $('token-form').hidden = false;
        setText('status', r.error || 'refused');
      }
    });
  }

  function onFrame(f) {
    if (!info) return;
    framesReceived++;
    rate.frames++;
    document.body.dataset.connected = 'true';
    document.body.dataset.frames = String(framesReceived);
    if (f.replay && f.replay.seeks !== lastSeeks) {
      if (lastSeeks !== -1) for (const p of Object.values(plots)) p.clear();
      lastSeeks = f.replay.seeks;
    }
    latest = f;
    record(f);
    syncControls(f);
  }

  // ---- controls ------------------------------------------------------------------------------------
  function setupControls(m) {
    const live = !!m.controls;
    $('live-controls').hidden = !live;
    $('replay-controls').hidden = live;
    for (const id of ['tap-minus', 'tap-plus', 'reset', 'garbage', 'pot']) $(id).disabled = !live;
    if (!live) {
      $('seek').max = String(m.duration_s || 1);
      return;
    }
    $('tap-minus').disabled = $('tap-plus').disabled = !m.tap;
    const pot = (m.board_inputs || [])[0];
    $('pot-row').hidden = !pot;
    if (pot) {
      $('pot').min = String(pot.min);
      $('pot').max = String(pot.max);
      $('pot').dataset.name = pot.name;
    }
    const box = $('faults');
    box.querySelectorAll('label').forEach((e) => e.remove());
    for (const fault of m.faults || []) {
      if (fault.name === 'garbage') continue;  // a one-time burst: its own button
      const row = document.createElement('label');
      row.title = fault.meaning;
      const check = document.createElement('input');
      check.type = 'checkbox';
      check.dataset.fault = fault.name;
      row.append(check, ` ${fault.name} `);
      const spec = (fault.parameters || []).find((p) => p.is_spec);
      let specInput = null;
      if (spec) {
        specInput = document.createElement('input');
        specInput.type = 'text';
        specInput.value = DEFAULT_SPECS[fault.name] || 'fixed:1000';
        specInput.title = spec.meaning;
        row.append(specInput);
      }
      check.addEventListener('change', () => {
        check.dataset.busy = '1';
        const req = check.checked ? { cmd: 'fault', name: fault.name } : { cmd: 'clear', name: fault.name };
        if (check.checked && spec) req[spec.key] = specInput.value;
        request(req).then((r) => {
          delete check.dataset.busy;
          if (r.ok) say(`${fault.name} ${check.checked ? 'on' : 'off'}`);
          else check.checked = !check.checked;
        });
      });
      box.append(row);
    }
  }

  function syncControls(f) {
    const now = performance.now();
    if (info.controls) {
      const pot = f.firmware ? f.firmware.potentiometer_percent : undefined;
      if (pot !== undefined && now - userEdit.pot > 1500) { $('pot').value = String(pot); setText('pot-value', pot.toFixed(1)); }
      const active = f.faults_active || {};
      document.querySelectorAll('#faults input[type=checkbox]').forEach((c) => {
        if (!c.dataset.busy) c.checked = c.dataset.fault in active;
      });
    } else if (f.replay) {
      setText('play', f.replay.playing ? 'pause' : 'play');
      $('play').dataset.playing = String(f.replay.playing);
      if (now - userEdit.seek > 500) $('seek').value = String(f.replay.position_s);
      setText('position', f.replay.position_s.toFixed(1));
      $('position').dataset.row = String(f.replay.row);
    }
  }

  // The potentiometer: sent while dragging (at most every 50 ms) and once more where it stops.
  let potTimer = null;
  function sendPot() {
    potTimer = null;
    const slider = $('pot');
    request({ cmd: 'set', [slider.dataset.name || 'pot']: Number(slider.value) });
  }
  $('pot').addEventListener('input', () => {
    userEdit.pot = performance.now();
    setText('pot-value', Number($('pot').value).toFixed(1));
    if (!potTimer) potTimer = setTimeout(sendPot, 50);
  });
  $('pot').addEventListener('change', () => { userEdit.pot = performance.now(); if (potTimer) clearTimeout(potTimer); sendPot(); });

  const tap = (dtheta) => request({ cmd: 'tap', dtheta }).then((r) => {
    if (r.ok) say(`tap: velocity ${r.velocity_before.toFixed(2)} → ${r.velocity_after.toFixed(2)} rad/s`);
  });
  $('tap-minus').addEventListener('click', () => tap(-2));
  $('tap-plus').addEventListener('click', () => tap(2));
  $('reset').addEventListener('click', () => request({ cmd: 'reset' }).then((r) => { if (r.ok) say('MCU reset'); }));
  $('garbage').addEventListener('click', () => request({ cmd: 'fault', name: 'garbage', bytes: 3 }).then((r) => {
    if (r.ok) say('3 random bytes sent into the MCU: the framing is now shifted until a reset');
  }));
  $('play').addEventListener('click', () => request({ cmd: $('play').dataset.playing === 'true' ? 'pause' : 'play' }));
  $('seek').addEventListener('input', () => { userEdit.seek = performance.now(); request({ cmd: 'seek', t_s: Number($('seek').value) }); });
  $('speed').addEventListener('change', () => request({ cmd: 'speed', x: Number($('speed').value) }));
  $('token-form').addEventListener('submit', (e) => { e.preventDefault(); token = $('token').value; hello(); });

  // ---- the redraw loop -----------------------------------------------------------------------------
  function redraw(nowMs) {
    const dtS = Math.min(0.1, (nowMs - lastDrawMs) / 1000);
    lastDrawMs = nowMs;
    rate.draws++;
    if (nowMs - rate.since >= 1000) {
      const s = (nowMs - rate.since) / 1000;
      const fps = rate.draws / s, hz = rate.frames / s;
      setText('fps', fps.toFixed(0)); $('fps').dataset.fps = fps.toFixed(1);
      setText('stream-rate', hz.toFixed(0)); $('stream-rate').dataset.hz = hz.toFixed(1);
      rate.draws = 0; rate.frames = 0; rate.since = nowMs;
    }
    drawDevice(latest, dtS);
    if (latest) showReadouts(latest);
    for (const p of Object.values(plots)) p.draw();
    requestAnimationFrame(redraw);
  }

  makePlots();
  connect();
  requestAnimationFrame(redraw);
})();
