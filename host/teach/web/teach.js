// beckon teach: the page. Plain JavaScript, no framework, no network beyond this server.
// The server holds the session (docs/teach.md); this page shows GET /api/state and sends the
// person's gestures and rewards. The turtle's motion is the path the server's simulator drove.
'use strict';

(() => {
  const el = (id) => document.getElementById(id);
  // The fixed facts come from the server (GET /api/constants) before anything is drawn: the
  // world's size, spawn and colours, the gestures' keys (keys 1, 2, 3) and titles.
  let world = null;          // constants.world; a state's world once there is one
  let GESTURES = [];         // gesture keys, in key order
  let TITLES = {};           // key -> title
  const PLAYBACK = 1.6;      // motion plays this many times faster than turtlesim's real time
  const FAST = 4;            // "fast motion": four times that
  // ?playback=N plays it N times faster instead (the browser tests: the same motion, shorter).
  const playbackAsked = Number(new URLSearchParams(window.location.search).get('playback'));
  const playback = Number.isFinite(playbackAsked) && playbackAsked > 0 ? playbackAsked : PLAYBACK;
  const MAX_TRAILS = 10;     // earlier trials kept, fading
  const reduceMotion = window.matchMedia('(prefers-reduced-motion: reduce)').matches;

  let state = null;
  let busy = false;
  let shownSeq = -1;         // the performance the world shows
  let current = null;        // {points, played, perf}
  let trails = [];
  let autoWasOn = false;     // the automatic teacher was on at the last state (its end changes the status)
  let anim = null;           // {start, duration}
  let pose = null;           // the spawn until the first state
  let gngScreen = [];        // [{id, x, y, node}] for hovering
  let pollTimer = null;

  // --- HTTP -------------------------------------------------------------------------------------
  async function api(method, path, body, type) {
    const opts = { method, headers: {} };
    if (body !== undefined) {
      if (type === 'application/octet-stream') {
        opts.body = body;
      } else {
        opts.body = JSON.stringify(body);
        type = 'application/json';
      }
      opts.headers['Content-Type'] = type;
    }
    const res = await fetch(path, opts);
    const text = await res.text();
    let data = null;
    try { data = text ? JSON.parse(text) : null; } catch (e) { data = null; }
    if (!res.ok) {
      const err = new Error(data && data.message ? data.message : `${res.status} ${res.statusText}`);
      err.code = data && data.error;
      throw err;
    }
    return data;
  }

  function status(message, error = false) {
    const s = el('status');
    s.textContent = message;
    s.classList.toggle('error', error);
  }

  async function act(fn) {
    if (busy) return null;
    busy = true;
    renderControls();
    try {
      const out = await fn();
      if (out && out.state) applyState(out.state);
      return out;
    } catch (e) {
      status(e.message, true);
      return null;
    } finally {
      busy = false;
      renderControls();
    }
  }

  // --- canvases -----------------------------------------------------------------------------------
  function setupCanvas(canvas, cssW, cssH, fixed = true) {
    const dpr = Math.max(1, Math.min(3, window.devicePixelRatio || 1));
    canvas.width = Math.round(cssW * dpr);
    canvas.height = Math.round(cssH * dpr);
    if (fixed) {
      canvas.style.width = `${cssW}px`;
      canvas.style.height = `${cssH}px`;
    }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return ctx;
  }
  const dprOf = (ctx) => ctx.getTransform().a;
  const worldCtx = setupCanvas(el('world'), 500, 500, false);  // sized by CSS (shrinks on narrow screens)
  const gngCanvas = el('gng');
  let gngCtx = setupCanvas(gngCanvas, 420, 290, false);  // sized by CSS (shrinks on narrow screens)
  const handCtx = setupCanvas(el('hand'), 120, 96);
  const wheelCtx = setupCanvas(el('wheel'), 64, 64);

  const worldNow = () => (state ? state.world : world);
  const worldSize = () => worldNow().size;
  const PX = 500;
  const toPx = (x) => x * (PX - 1) / worldSize();
  const toPy = (y) => (worldSize() - y) * (PX - 1) / worldSize();
  const rgb = (c, a = 1) => `rgba(${c[0]}, ${c[1]}, ${c[2]}, ${a})`;
  const deg = (rad) => rad * 180 / Math.PI;
  const fmt = (v, n = 2) => (v === undefined || v === null ? '–' : Number(v).toFixed(n));
  const dirColour = (dir, light = 48) => (dir === null || dir === undefined ? '#a4a9bd' : `hsl(${((dir % 360) + 360) % 360}, 72%, ${light}%)`);

  // --- the world ------------------------------------------------------------------------------------
  function drawTurtle(ctx, x, y, theta) {
    ctx.save();
    ctx.translate(toPx(x), toPy(y));
    ctx.rotate(-theta);
    ctx.lineWidth = 1.2;
    ctx.strokeStyle = '#1b4723';
    ctx.fillStyle = '#74c465';
    for (const [lx, ly, a] of [[7, -9.5, -0.6], [7, 9.5, 0.6], [-7.5, -9, 0.6], [-7.5, 9, -0.6]]) {
      ctx.beginPath();
      ctx.ellipse(lx, ly, 4.6, 2.9, a, 0, Math.PI * 2);
      ctx.fill();
      ctx.stroke();
    }
    ctx.beginPath();  // tail
    ctx.moveTo(-12, -2.5);
    ctx.lineTo(-17.5, 0);
    ctx.lineTo(-12, 2.5);
    ctx.closePath();
    ctx.fill();
    ctx.stroke();
    ctx.beginPath();  // head
    ctx.ellipse(15, 0, 5.8, 5, 0, 0, Math.PI * 2);
    ctx.fill();
    ctx.stroke();
    ctx.fillStyle = '#10240f';
    for (const ey of [-2.3, 2.3]) {
      ctx.beginPath();
      ctx.arc(17.3, ey, 1.1, 0, Math.PI * 2);
      ctx.fill();
    }
    const shell = ctx.createRadialGradient(-2, -3, 2, 0, 0, 14);
    shell.addColorStop(0, '#52b05c');
    shell.addColorStop(1, '#2a7434');
    ctx.fillStyle = shell;
    ctx.beginPath();
    ctx.ellipse(0, 0, 13, 10.5, 0, 0, Math.PI * 2);
    ctx.fill();
    ctx.stroke();
    ctx.strokeStyle = 'rgba(20, 60, 26, .75)';  // scutes
    ctx.lineWidth = 1;
    ctx.beginPath();
    const hex = [[5, 0], [2.5, 4.3], [-2.5, 4.3], [-5, 0], [-2.5, -4.3], [2.5, -4.3]];
    hex.forEach(([hx, hy], i) => (i ? ctx.lineTo(hx, hy) : ctx.moveTo(hx, hy)));
    ctx.closePath();
    for (const [hx, hy] of hex) {
      ctx.moveTo(hx, hy);
      ctx.lineTo(hx * 2.3, hy * 2.2);
    }
    ctx.stroke();
    ctx.restore();
  }

  function strokePath(ctx, points, upto, colour, width) {
    if (!points || points.length < 2 || upto <= 0) return;
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    ctx.beginPath();
    ctx.moveTo(toPx(points[0][0]), toPy(points[0][1]));
    const whole = Math.min(Math.floor(upto), points.length - 1);
    for (let i = 1; i <= whole; i++) ctx.lineTo(toPx(points[i][0]), toPy(points[i][1]));
    if (whole < points.length - 1 && upto > whole) {
      const f = upto - whole;
      const a = points[whole];
      const b = points[whole + 1];
      ctx.lineTo(toPx(a[0] + (b[0] - a[0]) * f), toPy(a[1] + (b[1] - a[1]) * f));
    }
    ctx.stroke();
  }

  function drawWorld() {
    if (!worldNow()) return;  // before GET /api/constants
    const ctx = worldCtx;
    const bg = worldNow().background;
    const pen = worldNow().pen;
    ctx.fillStyle = rgb(bg);
    ctx.fillRect(0, 0, PX, PX);
    const labels = [];
    if (state && el('show-goals').checked) {
      const tol = Math.max(4, toPx(state.world.tolerance));
      GESTURES.forEach((key, i) => {
        const g = state.world.goals[key];
        if (!g) return;
        const gx = toPx(g.abs_x);
        const gy = toPy(g.abs_y);
        ctx.save();
        ctx.setLineDash([4, 4]);
        ctx.strokeStyle = 'rgba(255, 255, 255, .55)';
        ctx.lineWidth = 1.5;
        ctx.beginPath();
        ctx.arc(gx, gy, 16, 0, Math.PI * 2);
        ctx.stroke();
        ctx.restore();
        ctx.fillStyle = 'rgba(255, 255, 255, .9)';
        ctx.beginPath();
        ctx.arc(gx, gy, tol, 0, Math.PI * 2);
        ctx.fill();
        // The label on an opaque dark pill outside the disc: white text on it is 15:1 (AA needs
        // 4.5), whatever lies under it (the disc, a trail, the blue world).
        const text = `${i + 1} · ${TITLES[key]}`;
        ctx.font = '600 12px system-ui, sans-serif';
        const w = Math.ceil(ctx.measureText(text).width) + 12;
        const h = 18;
        const below = g.abs_y > state.world.spawn.y;
        const cy = below ? Math.min(PX - h / 2 - 1, gy + tol + 4 + h / 2) : Math.max(h / 2 + 1, gy - tol - 4 - h / 2);
        const x0 = Math.round(Math.min(PX - w - 1, Math.max(1, gx - w / 2)));
        const y0 = Math.round(cy - h / 2);
        ctx.fillStyle = '#1d2233';
        ctx.beginPath();
        if (ctx.roundRect) ctx.roundRect(x0, y0, w, h, 9); else ctx.rect(x0, y0, w, h);
        ctx.fill();
        ctx.fillStyle = '#ffffff';
        ctx.textAlign = 'center';
        ctx.textBaseline = 'middle';
        ctx.fillText(text, x0 + w / 2, y0 + h / 2 + 0.5);
        ctx.textBaseline = 'alphabetic';
        labels.push({ text, x: x0 * dprOf(worldCtx), y: y0 * dprOf(worldCtx), w: w * dprOf(worldCtx), h: h * dprOf(worldCtx) });
      });
    }
    window.beckonGoalLabels = labels;  // where the labels are, in canvas pixels (the browser test reads their contrast)
    if (state) {  // the start pose
      const sx = toPx(state.world.spawn.x);
      const sy = toPy(state.world.spawn.y);
      ctx.strokeStyle = 'rgba(255, 255, 255, .35)';
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(sx - 6, sy);
      ctx.lineTo(sx + 6, sy);
      ctx.moveTo(sx, sy - 6);
      ctx.lineTo(sx, sy + 6);
      ctx.stroke();
    }
    trails.forEach((t, i) => strokePath(ctx, t, t.length, rgb(pen, 0.18 + 0.5 * (i + 1) / (trails.length + 1)), 3));
    if (current) strokePath(ctx, current.points, current.played, rgb(pen), 3);
    drawTurtle(ctx, pose.x, pose.y, pose.theta);
  }

  const PHASES = { face: 'rotating to face the goal', drive: 'driving', turn: 'rotating to the heading', done: 'arrived' };
  function phaseAt(perf, tick) {
    let name = 'face';
    let best = -1;
    for (const [k, v] of Object.entries(perf.robot.phases || {})) {
      if (v <= tick && v > best) {
        best = v;
        name = k;
      }
    }
    return name;
  }

  function showPose(animating) {
    if (!pose) return;  // before GET /api/constants
    const p = el('pose');
    p.dataset.x = pose.x.toFixed(4);
    p.dataset.y = pose.y.toFixed(4);
    p.dataset.theta = pose.theta.toFixed(4);
    p.dataset.animating = animating ? 'true' : 'false';
    p.dataset.seq = String(shownSeq);
    el('pose-x').textContent = pose.x.toFixed(3);
    el('pose-y').textContent = pose.y.toFixed(3);
    el('pose-theta').textContent = `${deg(pose.theta).toFixed(1)}°`;
    if (!animating) {
      el('world').setAttribute('aria-label',
        `The turtle's world. The turtle is at x ${pose.x.toFixed(2)}, y ${pose.y.toFixed(2)}, facing ${deg(pose.theta).toFixed(0)} degrees.`);
    }
  }

  function startMotion(perf, animate) {
    const path = perf.robot.path || [];
    if (current && current.points.length > 1) {
      trails.push(current.points);
      if (trails.length > MAX_TRAILS) trails.shift();
    }
    current = { points: path, played: 0, perf };
    document.querySelectorAll('.gesture').forEach((b) => b.classList.toggle('playing', b.dataset.gesture === perf.gesture));
    const ticks = Math.max(0, path.length - 1);
    let duration = ticks * perf.robot.dt_s * 1000 / (playback * (el('fast-motion').checked ? FAST : 1));
    if (state && state.auto.on) duration = Math.min(duration, 850 / state.auto.rate_hz);
    if (!animate || reduceMotion || ticks === 0) duration = 0;
    anim = { start: performance.now(), duration, token: (anim ? anim.token : 0) + 1 };
    const token = anim.token;
    requestAnimationFrame((now) => frame(now, token));
  }

  function frame(now, token) {
    if (!anim || !current || anim.token !== token) return;  // a newer motion took over
    const pts = current.points;
    // rAF's timestamp is the frame's start, which can precede the motion's start.
    const t = anim.duration > 0 ? Math.min(1, Math.max(0, (now - anim.start) / anim.duration)) : 1;
    const f = t * Math.max(0, pts.length - 1);
    const i = Math.min(Math.floor(f), Math.max(0, pts.length - 1));
    if (pts.length) {
      const a = pts[i];
      const b = pts[Math.min(i + 1, pts.length - 1)];
      const k = f - i;
      const dth = Math.atan2(Math.sin(b[2] - a[2]), Math.cos(b[2] - a[2]));
      pose = { x: a[0] + (b[0] - a[0]) * k, y: a[1] + (b[1] - a[1]) * k, theta: a[2] + dth * k };
    }
    current.played = f;
    const done = t >= 1;
    el('phase').textContent = done ? arrivedText() : PHASES[phaseAt(current.perf, i)];
    drawWorld();
    if (!done) {
      showPose(true);
      requestAnimationFrame((next) => frame(next, token));
    } else {
      anim = null;
      document.querySelectorAll('.gesture').forEach((b) => b.classList.remove('playing'));
      if (state) {  // the answer is shown: now it can be judged
        renderDecision();
        renderControls();
      }
      showPose(false);
    }
  }

  function arrivedText() {
    if (!current || !current.perf) return 'at the start';
    const r = current.perf.robot;
    let s = `arrived · ${r.status}`;
    if (r.goal_clamped) s += ' · goal clamped to the world';
    else if (r.hit_wall) s += ' · touched a wall';
    return s;
  }

  // --- the page from the state ---------------------------------------------------------------------
  function applyState(s) {
    const first = state === null;
    state = s;
    const sess = s.session;
    el('s-dataset').textContent = `${sess.dataset} (${sess.samples})`;
    el('s-radius').textContent = sess.radius;
    el('s-learner').textContent = `${sess.preset} (${sess.rule} rule)`;
    el('s-seed').textContent = sess.seed;
    el('s-nodes').textContent = `${s.gng.nodes.length}/${s.gng.capacity}`;

    if (s.last && s.last.seq !== shownSeq) {
      shownSeq = s.last.seq;
      startMotion(s.last, !first);
    } else if (!s.last && shownSeq !== 0) {
      shownSeq = 0;  // a fresh session (start, or after a reset)
      current = null;
      trails = [];
      anim = null;
      pose = { x: s.robot.pose.x, y: s.robot.pose.y, theta: s.robot.pose.theta };
      el('phase').textContent = 'at the start';
      drawWorld();
      showPose(false);
    }
    renderDecision();
    renderLearned();
    renderHistory();
    renderGng();
    renderAuto();
    renderModel();
    renderLive();
    renderControls();
    schedulePoll();
  }

  // --- teach --stream: the hand's trail and the spotted gestures ---------------------------------
  function renderLive() {
    const live = state.live;
    el('live').hidden = !live;
    if (!live) return;
    const st = live.stream;
    el('live-source').textContent = live.source;
    const where = st.stalled ? 'stalled' : st.connected ? 'connected' : 'not connected';
    el('live-stream').textContent = `${where} · ${st.note || ''} · ${st.frames || 0} frames, ${st.malformed || 0} malformed lines`;
    el('live-stream').dataset.malformed = String(st.malformed || 0);
    el('live-stream').dataset.frames = String(st.frames || 0);
    el('live-stream').dataset.connected = String(!!st.connected);
    const c = live.counts;
    el('live-counts').textContent = `${c.spotted} spotted: ${c.accepted} accepted, ${c.unknown} unknown · rejection ` +
      (live.reject ? `beyond ${live.threshold} from every node` : 'off');
    el('live-counts').dataset.spotted = String(c.spotted);
    el('live-counts').dataset.accepted = String(c.accepted);
    el('live-counts').dataset.unknown = String(c.unknown);
    const ol = el('live-spots');
    ol.replaceChildren(...live.spots.map((p) => {
      const li = document.createElement('li');
      li.className = p.accepted ? 'accepted' : 'unknown';
      li.dataset.n = String(p.n);
      const what = p.accepted ? `accepted → node ${p.node}, the turtle acts` : `${p.verdict || 'unknown'}: nothing moves`;
      li.textContent = `${p.decision_s.toFixed(1)} s · ${what} · distance ${p.distance} (${p.tag || 'no tag'})`;
      return li;
    }));
    el('live-errors').replaceChildren(...(st.errors || []).map((e) => {
      const li = document.createElement('li');
      li.textContent = e;
      return li;
    }));
    drawTrail(live.trail);
  }

  function drawTrail(trail) {
    const cv = el('live-trail');
    const g = cv.getContext('2d');
    g.clearRect(0, 0, cv.width, cv.height);
    if (trail.length < 2) return;
    const xs = trail.map((p) => p[0]);
    const ys = trail.map((p) => p[1]);
    const x0 = Math.min(...xs); const y0 = Math.min(...ys);
    const span = Math.max(0.3, Math.max(...xs) - x0, Math.max(...ys) - y0);  // metres; small jitter stays small
    const k = (Math.min(cv.width, cv.height) - 12) / span;
    g.lineWidth = 2;
    for (let i = 1; i < trail.length; ++i) {
      g.strokeStyle = `rgba(30, 90, 200, ${(0.15 + 0.85 * i / trail.length).toFixed(3)})`;  // older fades
      g.beginPath();
      g.moveTo(6 + (trail[i - 1][0] - x0) * k, cv.height - 6 - (trail[i - 1][1] - y0) * k);
      g.lineTo(6 + (trail[i][0] - x0) * k, cv.height - 6 - (trail[i][1] - y0) * k);
      g.stroke();
    }
  }

  function renderControls() {
    const auto = state && state.auto.on;
    document.querySelectorAll('.gesture').forEach((b) => {
      const n = state && state.session.windows[b.dataset.gesture];
      b.disabled = busy || auto || !state || !n;
      b.title = !n ? 'the dataset has no recording of this gesture' : auto ? 'the automatic teacher is performing' : '';
    });
    const pending = state && state.pending && !auto;
    // A reward judges what the person saw: the buttons wait until the turtle has shown its answer.
    const shown = anim === null;
    document.querySelectorAll('.reward[data-reward]').forEach((b) => { b.disabled = busy || !pending || !shown; });
    el('r-undo').disabled = busy || auto || !state || !state.undo || state.undo.available === 0;
    // What each button will do now (after "done" good and bad change meaning).
    const effects = state && state.buttons;
    el('r-good').title = effects ? `good: ${effects.good}` : '';
    el('r-bad').title = effects ? `bad: ${effects.bad}` : '';
    el('r-done').title = effects ? `done: ${effects.done}` : '';
    el('button-effects').textContent = effects
      ? `Now: good ${effects.good}; bad ${effects.bad}; done ${effects.done}.` : '';
    el('upload-go').disabled = busy || auto || !state;
    el('reset').disabled = busy || !state;
    el('load').disabled = busy || auto || !state || !state.session.model_file;
    el('save').disabled = busy || !state || !state.session.model_file;
    el('image-file').disabled = busy || auto || !state;
    document.querySelector('.rewards').classList.toggle('waiting', !!pending && shown);
  }

  function branchText(d) {
    if (d.branch === 'extend') return d.source === d.node ? 'extend its own action' : `extend node ${d.source}'s action`;
    if (d.branch === 'correct') return 'retry at a new angle';
    if (d.branch === 'adopt') return `try what node ${d.source} learned`;
    return 'trained: repeat it';
  }

  function renderDecision() {
    const s = state;
    const last = s.last;
    const ref = s.reference;
    if (!last) {
      el('prompt').textContent = 'Perform a gesture first: press 1, 2 or 3.';
      for (const id of ['d-gesture', 'd-node', 'd-branch', 'd-action', 'd-q', 'd-trained', 'd-reward']) el(id).textContent = '–';
      el('neighbourhood').innerHTML = '<li class="muted">–</li>';
      drawHand(null);
      return;
    }
    const d = last.decision;
    el('d-gesture').textContent = `${last.title}${last.by === 'teacher' ? '' : ` (${last.by})`}`;
    el('d-node').textContent = `#${d.node}`;
    el('d-branch').textContent = branchText(d) + (last.reward === 0 && d.branch !== 'trained' ? ' — then done: taught' : '');
    el('d-action').textContent = `(${fmt(d.action.x)}, ${fmt(d.action.y)}, ${deg(d.action.theta).toFixed(0)}°)`;
    el('d-q').textContent = fmt(d.q, 3);
    el('d-trained').textContent = ref ? (ref.trained ? 'yes' : 'no') : '–';
    el('d-reward').textContent = ref ? ref.reward : '–';
    const end = last.robot.end;
    el('d-reached').textContent = `(${fmt(end.x - s.world.spawn.x)}, ${fmt(end.y - s.world.spawn.y)})${last.robot.hit_wall ? ' — stopped at a wall' : ''}`;
    el('d-stored').textContent = ref ? `(${fmt(ref.stored.x)}, ${fmt(ref.stored.y)})${ref.stored_differs ? ` — ${ref.stored_note}` : ''}` : '–';
    el('d-stored').classList.toggle('warn', !!(ref && ref.stored_differs));
    if (s.pending && anim !== null) {
      el('prompt').textContent = `The robot is answering “${last.title}”: watch where it ends.`;
    } else if (s.pending) {
      el('prompt').textContent = `The robot answered “${last.title}” with node ${d.node}. Was that what you meant?`;
    } else if (last.reward !== undefined) {
      const word = last.reward === 1 ? 'good' : last.reward === -1 ? 'bad' : 'done';
      el('prompt').textContent = last.reward === 0
        ? `Done: node ${d.node} keeps this action for “${last.title}”.`
        : `Rewarded ${word}. Perform “${last.title}” again to see what it learned.`;
    } else {
      el('prompt').textContent = 'Perform a gesture.';
    }
    el('nb-radius').textContent = `(${s.session.radius})`;
    const list = el('neighbourhood');
    list.textContent = '';
    for (const m of (ref ? ref.neighbourhood : [])) {
      const li = document.createElement('li');
      if (m.node === ref.node) li.className = 'ref';
      const sw = document.createElement('span');
      sw.className = 'swatch';
      const node = s.gng.nodes.find((n) => n.id === m.node);
      sw.style.background = dirColour(node ? node.dir : null);
      li.append(sw, `#${m.node} · Q ${fmt(m.q)}${m.trained ? ' · trained' : ''}`);
      li.title = `node ${m.node}: action (${fmt(m.action.x)}, ${fmt(m.action.y)}, ${deg(m.action.theta).toFixed(0)}°), last reward ${m.reward}`;
      list.append(li);
    }
    drawHand(last.hand);
  }

  function drawHand(points) {
    const ctx = handCtx;
    ctx.clearRect(0, 0, 120, 96);
    if (!points || points.length < 2) return;
    let [minx, maxx, miny, maxy] = [Infinity, -Infinity, Infinity, -Infinity];
    for (const [x, y] of points) {
      minx = Math.min(minx, x); maxx = Math.max(maxx, x);
      miny = Math.min(miny, y); maxy = Math.max(maxy, y);
    }
    const span = Math.max(maxx - minx, maxy - miny, 1e-3);
    const sc = Math.min(100 / span, 76 / span);
    const cx = (minx + maxx) / 2;
    const cy = (miny + maxy) / 2;
    const X = (x) => 60 + (x - cx) * sc;
    const Y = (y) => 48 - (y - cy) * sc;
    ctx.strokeStyle = '#4556ff';
    ctx.lineWidth = 1.6;
    ctx.lineJoin = 'round';
    ctx.beginPath();
    points.forEach(([x, y], i) => (i ? ctx.lineTo(X(x), Y(y)) : ctx.moveTo(X(x), Y(y))));
    ctx.stroke();
    ctx.fillStyle = '#1b8a4b';
    ctx.beginPath();
    ctx.arc(X(points[0][0]), Y(points[0][1]), 3, 0, Math.PI * 2);
    ctx.fill();
    ctx.fillStyle = '#c63737';
    const e = points[points.length - 1];
    ctx.beginPath();
    ctx.arc(X(e[0]), Y(e[1]), 3, 0, Math.PI * 2);
    ctx.fill();
  }

  function renderLearned() {
    const body = el('learned');
    body.textContent = '';
    for (const g of state.gestures) {
      const tr = document.createElement('tr');
      if (state.last && g.key === state.last.gesture) tr.className = 'current';
      const cells = [];
      const name = document.createElement('td');
      if (g.shortcut) {
        const k = document.createElement('kbd');
        k.textContent = g.shortcut;
        name.append(k, ' ');
      }
      name.append(g.title);
      cells.push(name);
      const td = (text) => { const c = document.createElement('td'); c.textContent = text; cells.push(c); return c; };
      td(g.node !== undefined ? `#${g.node}` : '–');
      const action = td(g.action ? `(${fmt(g.action.x)}, ${fmt(g.action.y)}) ${deg(g.action.theta).toFixed(0)}°` : '–');
      action.className = 'nowrap';
      if (g.q !== undefined) action.title = `Q = ${fmt(g.q, 3)}; ${fmt(g.error, 2)} from the automatic teacher's goal`;
      const counts = td('');
      counts.className = 'counts';
      counts.innerHTML = `<span class="g">${g.good}</span> / <span class="b">${g.bad}</span> / <span class="d">${g.done}</span>`;
      counts.title = `${g.performed} performed: ${g.good} good, ${g.bad} bad, ${g.done} done`;
      const trained = td('');
      if (g.key !== null) {
        const b = document.createElement('span');
        b.className = `badge ${g.trained ? 'yes' : 'no'}`;
        b.textContent = g.trained ? 'trained' : 'learning';
        trained.append(b);
      }
      tr.append(...cells);
      body.append(tr);
    }
  }

  function renderHistory() {
    const list = el('history');
    list.textContent = '';
    const h = state.history;
    if (!h.length) {
      const li = document.createElement('li');
      li.className = 'empty';
      li.textContent = 'no rewards yet';
      list.append(li);
    }
    for (const e of h) {
      const li = document.createElement('li');
      li.className = `r${e.reward}${e.by === 'auto' ? ' auto' : ''}`;
      li.textContent = e.reward === 1 ? '+' : e.reward === -1 ? '−' : '✓';
      const word = e.reward === 1 ? 'good' : e.reward === -1 ? 'bad' : 'done';
      li.title = `#${e.seq} ${e.gesture ? TITLES[e.gesture] : 'upload'} → node ${e.node}: ${word}${e.by === 'auto' ? ' (automatic)' : ''}`;
      list.append(li);
    }
    const r = state.rewards;
    el('history-count').textContent = `(${r.good} good · ${r.bad} bad · ${r.done} done)`;
  }

  // --- the GNG ---------------------------------------------------------------------------------------
  function renderGng() {
    const ctx = gngCtx;
    const W = 420;
    const H = 290;
    ctx.clearRect(0, 0, W, H);
    const nodes = state.gng.nodes;
    const ex = state.gng.explained;
    el('gng-sub').textContent = `(${nodes.length} nodes · ${state.gng.trained} trained · PCA ${(100 * (ex[0] + ex[1])).toFixed(0)} % of variance)`;
    gngScreen = [];
    if (!nodes.length) {
      ctx.fillStyle = '#5d6479';
      ctx.font = '14px system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.fillText('no nodes yet: perform a gesture', W / 2, H / 2);
      return;
    }
    let [minx, maxx, miny, maxy] = [Infinity, -Infinity, Infinity, -Infinity];
    for (const n of nodes) {
      minx = Math.min(minx, n.p[0]); maxx = Math.max(maxx, n.p[0]);
      miny = Math.min(miny, n.p[1]); maxy = Math.max(maxy, n.p[1]);
    }
    const pad = 40;  // room for the spreading below
    const sc = Math.min((W - 2 * pad) / Math.max(maxx - minx, 1e-6), (H - 2 * pad) / Math.max(maxy - miny, 1e-6));
    const ox = (W - (maxx - minx) * sc) / 2;
    const oy = (H - (maxy - miny) * sc) / 2;
    // The ideal data's nodes sit in tight clusters that PCA draws on top of each other: nudge
    // overlapping nodes apart (deterministically), with a weak pull back to their PCA place.
    const pts = nodes.map((n) => {
      const x = ox + (n.p[0] - minx) * sc;
      const y = H - (oy + (n.p[1] - miny) * sc);
      return { n, x, y, ax: x, ay: y };
    });
    const gap = 11;
    for (let it = 0; it < 80; it++) {
      let moved = false;
      for (let i = 0; i < pts.length; i++) {
        for (let j = i + 1; j < pts.length; j++) {
          const a = pts[i];
          const b = pts[j];
          let dx = b.x - a.x;
          let dy = b.y - a.y;
          let d = Math.hypot(dx, dy);
          if (d >= gap) continue;
          if (d < 1e-6) {
            const ang = ((i * 37 + j * 101) % 360) * Math.PI / 180;
            dx = Math.cos(ang);
            dy = Math.sin(ang);
            d = 1;
          }
          const push = (gap - d) / 2;
          a.x -= (dx / d) * push; a.y -= (dy / d) * push;
          b.x += (dx / d) * push; b.y += (dy / d) * push;
          moved = true;
        }
      }
      for (const p of pts) {
        p.x = Math.min(W - 8, Math.max(8, p.x + (p.ax - p.x) * 0.03));
        p.y = Math.min(H - 8, Math.max(8, p.y + (p.ay - p.y) * 0.03));
      }
      if (!moved) break;
    }
    const at = new Map(pts.map((p) => [p.n.id, [p.x, p.y]]));
    const ref = state.reference;
    const members = new Set(ref ? ref.neighbourhood.map((m) => m.node) : []);
    ctx.lineWidth = 1;
    ctx.strokeStyle = '#cdd1e4';
    ctx.beginPath();
    for (const [a, b] of state.gng.edges) {
      const pa = at.get(a);
      const pb = at.get(b);
      if (!pa || !pb) continue;
      ctx.moveTo(pa[0], pa[1]);
      ctx.lineTo(pb[0], pb[1]);
    }
    ctx.stroke();
    if (ref) {
      ctx.strokeStyle = '#1d2233';
      ctx.lineWidth = 1.6;
      ctx.beginPath();
      for (const [a, b] of state.gng.edges) {
        if (!((a === ref.node && members.has(b)) || (b === ref.node && members.has(a)))) continue;
        const pa = at.get(a);
        const pb = at.get(b);
        ctx.moveTo(pa[0], pa[1]);
        ctx.lineTo(pb[0], pb[1]);
      }
      ctx.stroke();
    }
    const order = [...nodes].sort((a, b) => Number(members.has(a.id)) - Number(members.has(b.id)));
    for (const n of order) {
      const [x, y] = at.get(n.id);
      const r = n.trained ? 6.5 : 5;
      if (ref && n.id === ref.node) {
        ctx.fillStyle = 'rgba(255, 179, 0, .35)';
        ctx.beginPath();
        ctx.arc(x, y, r + 7, 0, Math.PI * 2);
        ctx.fill();
        ctx.strokeStyle = '#ffb300';
        ctx.lineWidth = 2.5;
        ctx.beginPath();
        ctx.arc(x, y, r + 4, 0, Math.PI * 2);
        ctx.stroke();
      } else if (members.has(n.id)) {
        ctx.strokeStyle = '#1d2233';
        ctx.lineWidth = 1.5;
        ctx.beginPath();
        ctx.arc(x, y, r + 3, 0, Math.PI * 2);
        ctx.stroke();
      }
      ctx.fillStyle = dirColour(n.dir);
      ctx.beginPath();
      ctx.arc(x, y, r, 0, Math.PI * 2);
      ctx.fill();
      ctx.lineWidth = n.trained ? 2 : 1;
      ctx.strokeStyle = n.trained ? '#1d2233' : 'rgba(255, 255, 255, .9)';
      ctx.stroke();
      gngScreen.push({ x, y, n });
    }
    // Where each gesture lands now.
    ctx.font = '700 11px system-ui, sans-serif';
    ctx.textAlign = 'left';
    ctx.textBaseline = 'middle';
    for (const g of state.gestures) {
      if (g.node === undefined || !g.shortcut || !at.has(g.node)) continue;
      const [x, y] = at.get(g.node);
      const label = `${g.shortcut} ${g.title}`;
      const w = ctx.measureText(label).width + 10;
      const lx = Math.min(W - w - 2, x + 12);
      const ly = Math.max(10, y - 14);
      ctx.fillStyle = 'rgba(29, 34, 51, .85)';
      ctx.beginPath();
      ctx.roundRect(lx, ly - 8, w, 16, 4);
      ctx.fill();
      ctx.fillStyle = '#fff';
      ctx.fillText(label, lx + 5, ly);
    }
  }

  function drawWheel() {
    const ctx = wheelCtx;
    const c = 32;
    for (let a = 0; a < 360; a += 5) {
      ctx.fillStyle = dirColour(a);
      ctx.beginPath();
      ctx.moveTo(c, c);
      ctx.arc(c, c, 28, -(a + 3) * Math.PI / 180, -(a - 3) * Math.PI / 180);
      ctx.closePath();
      ctx.fill();
    }
    ctx.fillStyle = '#fff';
    ctx.beginPath();
    ctx.arc(c, c, 12, 0, Math.PI * 2);
    ctx.fill();
    ctx.fillStyle = '#1d2233';
    ctx.font = '700 9px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    // Each gesture's key number at the direction of its goal (the paper's: 1 at 45, 2 at -45, 3 at -135 degrees).
    GESTURES.forEach((key, i) => {
      const goal = world.goals[key];
      if (!goal) return;
      const label = String(i + 1);
      const r = Math.atan2(goal.y, goal.x);
      ctx.fillText(label, c + 20 * Math.cos(r), c - 20 * Math.sin(r));
    });
    ctx.fillText('dir', c, c);
  }

  gngCanvas.addEventListener('mousemove', (e) => {
    const box = gngCanvas.getBoundingClientRect();
    const x = (e.clientX - box.left) * (420 / box.width);
    const y = (e.clientY - box.top) * (290 / box.height);
    let best = null;
    let bestD = 12 * 12;
    for (const p of gngScreen) {
      const d = (p.x - x) ** 2 + (p.y - y) ** 2;
      if (d < bestD) { bestD = d; best = p; }
    }
    const tip = el('gng-tip');
    if (!best) { tip.hidden = true; return; }
    const n = best.n;
    tip.textContent = `node ${n.id}${n.trained ? ' · trained' : ''}\naction (${fmt(n.action.x)}, ${fmt(n.action.y)}, ${deg(n.action.theta).toFixed(0)}°)\nQ ${fmt(n.q)} · last reward ${n.reward}`;
    tip.style.left = `${best.x * box.width / 420}px`;
    tip.style.top = `${best.y * box.height / 290}px`;
    tip.hidden = false;
  });
  gngCanvas.addEventListener('mouseleave', () => { el('gng-tip').hidden = true; });

  // --- auto, model -----------------------------------------------------------------------------------
  function renderAuto() {
    const a = state.auto;
    if (autoWasOn && !a.on) {  // it ended: by itself (every gesture trained) or switched off
      status(a.finished ? `The automatic teacher finished after ${a.episodes} episodes: every gesture is trained.` : 'The automatic teacher is off.');
    }
    autoWasOn = a.on;
    el('auto').checked = a.on;
    if (document.activeElement !== el('rate')) {
      el('rate').value = String(a.rate_hz);
      el('rate-out').textContent = String(a.rate_hz);
    }
    el('tolerance').textContent = String(state.world.tolerance);  // one value per learner
    el('auto-note').textContent = a.on
      ? `Teaching by itself: ${a.episodes} episodes so far. It rewards each answer by whether it got closer to the paper's goal for that gesture.`
      : a.finished
        ? `Finished after ${a.episodes} episodes: every gesture is trained.`
        : 'Performs the gestures in turn and rewards each by whether it got closer to the paper\'s goal for that gesture (done within the tolerance); stops when every gesture is trained.';
  }

  function renderModel() {
    const f = state.session.model_file;
    el('model-note').textContent = `${state.session.note}. ${f ? `Model file: ${f}.` : 'No model file: start with --model FILE to save and load; Download works always.'}`;
    el('save').title = f ? `write the model to ${f}` : 'start beckon teach with --model FILE';
    el('load').title = f ? `read the model from ${f}` : 'start beckon teach with --model FILE';
  }

  // --- actions ------------------------------------------------------------------------------------------
  async function perform(gesture) {
    const out = await act(() => api('POST', '/api/gesture', { gesture }));
    if (out) {
      const d = out.performance.decision;
      status(`${TITLES[gesture]} → node ${d.node}: ${branchText(d)}.`);
    }
  }

  async function reward(r) {
    const out = await act(() => api('POST', '/api/reward', { reward: r }));
    if (out) {
      const e = out.reward;
      const word = r === 1 ? 'Good' : r === -1 ? 'Bad' : 'Done';
      status(`${word} → node ${e.node}${e.trained ? ' is trained' : ''}.`);
    }
  }

  async function undo() {
    const out = await act(() => api('POST', '/api/undo', {}));
    if (out) {
      const e = out.undone;
      status(e ? `Took back “${e.reward === 1 ? 'good' : e.reward === -1 ? 'bad' : 'done'}” for node ${e.node}: reward it again.` : 'Took back the last reward.');
    }
  }

  async function setAuto(on) {
    const rate = Number(el('rate').value);
    const out = await act(() => api('POST', '/api/auto', { on, rate_hz: rate }));
    // Refused (or busy): the box shows what the server has again. Accepted: applyState has set
    // it; "off" and "finished" are renderAuto's to say.
    if (!out) el('auto').checked = state ? state.auto.on : false;
    else if (on) status('The automatic teacher is on.');
  }

  document.querySelectorAll('.gesture').forEach((b) => b.addEventListener('click', () => perform(b.dataset.gesture)));
  document.querySelectorAll('.reward[data-reward]').forEach((b) => b.addEventListener('click', () => reward(Number(b.dataset.reward))));
  el('r-undo').addEventListener('click', () => undo());
  el('auto').addEventListener('change', (e) => setAuto(e.target.checked));
  el('rate').addEventListener('input', (e) => { el('rate-out').textContent = e.target.value; });
  el('rate').addEventListener('change', () => { if (state && state.auto.on) setAuto(true); });
  el('show-goals').addEventListener('change', () => drawWorld());
  el('fast-motion').checked = window.localStorage.getItem('beckon-fast-motion') === '1';
  el('fast-motion').addEventListener('change', (e) => window.localStorage.setItem('beckon-fast-motion', e.target.checked ? '1' : '0'));
  el('clear-trails').addEventListener('click', () => { trails = []; drawWorld(); });
  el('save').addEventListener('click', async () => {
    const out = await act(() => api('POST', '/api/save', {}));
    if (out) status(`Saved ${out.bytes} bytes to ${out.saved}.`);
  });
  el('load').addEventListener('click', async () => {
    const out = await act(() => api('POST', '/api/load', {}));
    if (out) status(`Loaded ${out.bytes} bytes from ${out.loaded}.`);
  });
  el('image-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    e.target.value = '';
    if (!file) return;
    const out = await act(() => api('POST', '/api/load', file, 'application/octet-stream'));
    if (out) status(`Loaded the model image ${file.name} (${out.bytes} bytes).`);
  });
  el('reset').addEventListener('click', async () => {
    if (!window.confirm('Start over with a fresh robot? What it has learned is lost (unless saved).')) return;
    const out = await act(() => api('POST', '/api/reset', {}));
    if (out) status('Started over: a freshly pretrained GNG, nothing learned yet.');
  });
  el('upload-form').addEventListener('submit', async (e) => {
    e.preventDefault();
    const file = el('upload-file').files[0];
    if (!file) { status('Choose a recording first.', true); return; }
    const w = Math.max(0, Math.floor(Number(el('upload-window').value) || 0));
    const path = `/api/upload?name=${encodeURIComponent(file.name)}&window=${w}`;
    const out = await act(() => api('POST', path, file, 'application/octet-stream'));
    if (out) {
      const p = out.performance;
      status(`${file.name}: window ${w} of ${out.usable_windows} (${p.gesture ? TITLES[p.gesture] : 'no known gesture'}) → node ${p.decision.node}.`);
    }
  });

  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey || e.repeat) return;
    const t = e.target;
    if (t && ((t.tagName === 'INPUT' && !['checkbox', 'range', 'button'].includes(t.type)) || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA' || t.isContentEditable)) return;
    const k = e.key.toLowerCase();
    if (k >= '1' && k <= String(GESTURES.length)) {
      const b = el(`g-${GESTURES[Number(k) - 1]}`);
      if (!b.disabled) perform(b.dataset.gesture);
    } else if (k === 'g' || k === 'b' || k === 'd') {
      const b = el(k === 'g' ? 'r-good' : k === 'b' ? 'r-bad' : 'r-done');
      if (!b.disabled) reward(Number(b.dataset.reward));
    } else if (k === 'u') {
      if (!el('r-undo').disabled) undo();
    } else if (k === 'a') {
      el('auto').checked = !el('auto').checked;
      setAuto(el('auto').checked);
    } else {
      return;
    }
    e.preventDefault();
  });

  // --- polling: the automatic teacher (and other tabs) change the state too ---------------------------
  function schedulePoll() {
    if (pollTimer) clearTimeout(pollTimer);
    pollTimer = setTimeout(poll, state && (state.auto.on || state.live) ? 250 : 1500);
  }
  async function poll() {
    pollTimer = null;
    try {
      const s = await api('GET', '/api/state');
      if (!state || s.revision !== state.revision) applyState(s);
      else schedulePoll();
      if (el('status').classList.contains('error') && el('status').textContent.startsWith('Lost')) status('');
    } catch (e) {
      status(`Lost the server (${e.message}); retrying…`, true);
      pollTimer = setTimeout(poll, 2000);
    }
  }

  async function start() {
    let constants = null;
    while (!constants) {
      try {
        constants = await api('GET', '/api/constants');
      } catch (e) {
        status(`Lost the server (${e.message}); retrying…`, true);
        await new Promise((resolve) => setTimeout(resolve, 2000));
      }
    }
    world = constants.world;
    GESTURES = constants.gestures.map((g) => g.key);
    TITLES = Object.fromEntries(constants.gestures.map((g) => [g.key, g.title]));
    // The buttons follow the vocabulary: the page ships the paper's three (with their icons); a
    // gesture of another vocabulary gets a plain button, one the vocabulary lacks is removed.
    const group = document.querySelector('.gestures');
    document.querySelectorAll('.gesture').forEach((b) => { if (!GESTURES.includes(b.dataset.gesture)) b.remove(); });
    constants.gestures.forEach((g, i) => {
      let b = el(`g-${g.key}`);
      if (!b) {
        b = document.createElement('button');
        b.type = 'button';
        b.className = 'gesture';
        b.id = `g-${g.key}`;
        b.dataset.gesture = g.key;
        const label = document.createElement('span');
        label.className = 'label';
        const kbd = document.createElement('kbd');
        b.append(label, kbd);
        b.addEventListener('click', () => perform(b.dataset.gesture));
      }
      b.querySelector('.label').textContent = g.title;
      if (i < 9) {
        b.querySelector('kbd').textContent = String(i + 1);
        b.setAttribute('aria-keyshortcuts', String(i + 1));
      }
      group.append(b);  // in vocabulary order
    });
    pose = { ...world.spawn };
    el('spawn').textContent = `${world.spawn.x.toFixed(3)}, ${world.spawn.y.toFixed(3)}, ${world.spawn.theta}`;
    drawWheel();
    drawWorld();
    showPose(false);
    poll();
  }
  start();
})();
