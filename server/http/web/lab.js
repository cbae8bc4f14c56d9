// hilbench lab grid: one card per seat (name, plant, angle needle, command bar, connected or not, a few
// counters), fed by the lab's WebSocket stream. The same conventions as app.js: the server's "info"
// message comes first (then a token hello if it asks for one), then "frame" messages at the lab's rate.
// The lab streams slowly (10 frames/s by default), so each frame updates the cards directly; a card
// links to that seat's own dashboard (the single-device page), where the plots and controls live.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const DEG = 180 / Math.PI;
  const NEEDLE = 44, ARM = 30;  // SVG units in a 120-unit dial
  // Counters that mean something went wrong on the line; the card shows their sum, the tooltip each.
  // Not tx_refused_by_host: a seat nobody has opened refuses its banner too, which is no error.
  const ERRORS = ['nonfinite_commands', 'rx_dropped_overflow', 'framing_suspect', 'wire_dropped',
    'wire_corrupted', 'baud_garbled_bytes'];

  let token = new URLSearchParams(location.search).get('token') || sessionStorage.getItem('hilbench-token') || '';
  let socket = null;
  let info = null;
  let frames = 0;
  const cards = new Map();  // seat name -> { el, kind, scale }

  function setText(el, text) { if (el.textContent !== text) el.textContent = text; }
  function say(text, isError) {
    setText($('message'), text);
    $('message').classList.toggle('error', !!isError);
  }

  // A seat's page, reachable from where this page was loaded: a wildcard bind (0.0.0.0, ::) names no
  // host a browser can use, so this page's host stands in; the teacher's token opens every seat's page.
  function seatUrl(dashboard) {
    const url = new URL(dashboard);
    if (url.hostname === '0.0.0.0' || url.hostname === '[::]') url.hostname = location.hostname;
    if (token) url.searchParams.set('token', token);
    return url.href;
  }

  // The needle's end for an angle, in the device page's own drawing conventions (app.js): the
  // AeroShield's pendulum hangs at 0 and swings right for positive angles; the Furuta's pendulum and the
  // Balboa's body stand upright at 0.
  function needleEnd(kind, rad, r) {
    return kind === 'aeroshield' ? [r * Math.sin(rad), r * Math.cos(rad)] : [r * Math.sin(rad), -r * Math.cos(rad)];
  }

  function buildGrid(m) {
    const grid = $('grid');
    grid.replaceChildren();
    cards.clear();
    for (const s of m.seats || []) {
      const el = $('seat-card').content.firstElementChild.cloneNode(true);
      el.dataset.seat = s.seat;
      el.dataset.kind = s.drawing.kind;
      if (s.dashboard) el.href = seatUrl(s.dashboard);  // a seat without its own page shows no link
      else el.classList.add('no-link');
      el.title = s.dashboard ? `open ${s.seat}'s device page` : `${s.seat} has no dashboard of its own`;
      setText(el.querySelector('.seat-name'), s.seat);
      setText(el.querySelector('.seat-plant'), s.plant);
      // "LINK (PLANT, BAUD baud) http ..." from the seat line: the link or address is what students use.
      setText(el.querySelector('.where'), (s.where || '').split(' (')[0]);
      el.querySelector('.arm').style.display = s.drawing.arm ? '' : 'none';
      grid.append(el);
      // The AeroShield's command is a percent (0..100); others are signed, scaled to the largest seen.
      cards.set(s.seat, { el, kind: s.drawing.kind, percent: s.drawing.kind === 'aeroshield', scale: 1 });
    }
    setText($('seat-count'), `${cards.size} seats`);
  }

  function showSeat(card, s) {
    const el = card.el;
    el.dataset.connected = String(!!s.connected);
    setText(el.querySelector('.link-state'), s.connected ? 'connected' : 'not connected');
    const needle = el.querySelector('.needle');
    if (typeof s.angle_rad === 'number') {
      const [x, y] = needleEnd(card.kind, s.angle_rad, NEEDLE);
      needle.setAttribute('x2', x.toFixed(2));
      needle.setAttribute('y2', y.toFixed(2));
      needle.dataset.deg = String(s.angle_rad * DEG);
      setText(el.querySelector('.angle-text'), `${(s.angle_rad * DEG).toFixed(1)}°`);
    }
    if (typeof s.arm_rad === 'number') {
      // The Furuta's arm seen from above: counter-clockwise for positive angles, as on its page.
      const arm = el.querySelector('.arm');
      arm.setAttribute('x2', (ARM * Math.cos(s.arm_rad)).toFixed(2));
      arm.setAttribute('y2', (-ARM * Math.sin(s.arm_rad)).toFixed(2));
      arm.dataset.deg = String(s.arm_rad * DEG);
    }
    showCommand(card, s);
    const c = s.counters || {};
    for (const dd of el.querySelectorAll('[data-counter]')) {
      const key = dd.dataset.counter;
      const value = key === 'errors' ? ERRORS.reduce((sum, k) => sum + (c[k] || 0), 0) : c[key];
      setText(dd, value === undefined ? '–' : String(value));
    }
    el.querySelector('[data-counter="errors"]').title = ERRORS.filter((k) => c[k]).map((k) => `${k} ${c[k]}`).join(', ');
  }

  // The bar: from the left edge for a percent, from the middle for a signed command.
  function showCommand(card, s) {
    const fill = card.el.querySelector('.bar-fill');
    const text = card.el.querySelector('.command-text');
    if (typeof s.command !== 'number' || !Number.isFinite(s.command)) {
      fill.style.width = '0%';
      fill.dataset.percent = '0';
      setText(text, s.command_name ? `${s.command_name} –` : 'no command yet');
      return;
    }
    let left = 0, width;
    if (card.percent) {
      width = Math.min(100, Math.max(0, s.command));
      setText(text, `${s.command_name} ${s.command.toFixed(1)} %`);
    } else {
      card.scale = Math.max(card.scale, Math.abs(s.command));
      const half = (Math.abs(s.command) / card.scale) * 50;
      left = s.command < 0 ? 50 - half : 50;
      width = half;
      setText(text, `${s.command_name} ${s.command.toFixed(2)}`);
    }
    fill.style.left = `${left}%`;
    fill.style.width = `${width}%`;
    fill.dataset.percent = width.toFixed(2);
  }

  function onFrame(f) {
    if (!info) return;
    frames++;
    document.body.dataset.connected = 'true';
    document.body.dataset.frames = String(frames);
    for (const s of f.seats || []) {
      const card = cards.get(s.seat);
      if (card) showSeat(card, s);
    }
  }

  function onInfo(m) {
    info = m;
    buildGrid(m);
    setText($('mode'), 'live');
    if (m.token_required && !token) {
      $('token-form').hidden = false;
      setText($('status'), "this lab needs the teacher's token");
    } else if (m.token_required) {
      hello();
    } else {
      setText($('status'), 'streaming');
    }
  }

  // With a token the server streams only after {"cmd":"hello","token":...} is accepted.
  function hello() {
    socket.send(JSON.stringify({ cmd: 'hello', token, id: 1 }));
  }
  function onReply(m) {
    if (m.id !== 1) return;
    if (m.ok) {
      sessionStorage.setItem('hilbench-token', token);
      $('token-form').hidden = true;
      setText($('status'), 'streaming');
      if (info) buildGrid(info);  // the seat links now carry the token
    } else {
      $('token-form').hidden = false;
      setText($('status'), m.error || 'refused');
    }
  }

  function connect() {
    setText($('status'), 'connecting…');
    const ws = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
    socket = ws;
    ws.onmessage = (event) => {
      let m;
      try { m = JSON.parse(event.data); } catch (e) { say(`bad message from the server: ${e}`, true); return; }
      if (m.type === 'frame') onFrame(m);
      else if (m.type === 'info') onInfo(m);
      else if (m.type === 'reply') onReply(m);
      else if (m.type === 'error') say(`server: ${m.error}`, true);
    };
    ws.onclose = () => {
      document.body.dataset.connected = 'false';
      setText($('status'), 'disconnected — retrying in 1 s');
      setText($('mode'), 'offline');
      setTimeout(connect, 1000);
    };
  }

  $('token-form').addEventListener('submit', (e) => { e.preventDefault(); token = $('token').value; hello(); });
  connect();
})();
