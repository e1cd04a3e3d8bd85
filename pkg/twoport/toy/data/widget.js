// The notebook toy's front end (twoport.toy.widget, an anywidget ES module; nothing is fetched).
// It only draws what the kernel sends and sends back the pointer and the controls: the physics,
// the validation and every number shown are Python's (twoport.toy.widget.ToySession).

const W = 820, H = 580;                       // the canvas: scene 600 x 400, inset, readout, strip
const INSET = [610, 0, 210, 200], STRIP = [0, 410, 820, 170], READ = [610, 214];
const C = {
  bg: "#fafafa", wall: "#a5a5af", device: "#1e64dc", band: "#96b9f5", proxy: "#f08c14",
  hand: "#149632", coupling: "#dc2828", ink: "#141414", grid: "#d7d7d7", energy: "#28aa3c",
};

function fmt(x, digits = 4) {
  if (typeof x === "string") return x;        // "inf", "nan" (the kernel's JSON)
  if (x === null || x === undefined) return "-";
  return Number(x.toPrecision(digits)).toString();
}

function nice(x) {                            // the 1-2-5 number at or above x > 0
  const e = Math.pow(10, Math.floor(Math.log10(x)));
  for (const f of [1, 2, 5, 10]) if (f * e >= x * (1 - 1e-12)) return f * e;
  return 10 * e;
}

function polygon(ctx, pts) {
  ctx.beginPath();
  pts.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
  ctx.closePath();
}

function arrow(ctx, x0, y0, dx, dy, colour) {
  const L = Math.hypot(dx, dy);
  if (L < 1) return;
  const ux = dx / L, uy = dy / L, h = Math.min(10, L / 2);
  ctx.strokeStyle = ctx.fillStyle = colour;
  ctx.lineWidth = 3;
  ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x0 + dx - ux * h, y0 + dy - uy * h); ctx.stroke();
  ctx.beginPath();
  ctx.moveTo(x0 + dx, y0 + dy);
  ctx.lineTo(x0 + dx - ux * h - uy * h / 2, y0 + dy - uy * h + ux * h / 2);
  ctx.lineTo(x0 + dx - ux * h + uy * h / 2, y0 + dy - uy * h - ux * h / 2);
  ctx.closePath(); ctx.fill();
}

function render({ model, el }) {
  const v = model.get("view");
  const [SW, SH] = v.scene, R = v.proxy_radius;
  const sx = (x) => SW / 2 + v.scale * x, sy = (y) => SH / 2 - v.scale * y;

  const root = document.createElement("div");
  root.className = "twoport-toy";
  root.style.font = "13px sans-serif";
  const canvas = document.createElement("canvas");
  canvas.width = W; canvas.height = H;
  canvas.style.cssText = "max-width:100%;height:auto;cursor:crosshair;touch-action:none;" +
    "outline:1px solid #ddd";                  // an outline: the pointer's pixels stay the canvas's
  const controls = document.createElement("div");
  controls.style.cssText = "display:flex;flex-wrap:wrap;gap:4px 12px;margin:6px 0";
  const status = document.createElement("div");
  status.style.cssText = "min-height:2.6em";
  root.append(canvas, controls, status);
  el.append(root);
  const ctx = canvas.getContext("2d");

  let state = null, lastError = null;
  let running = true, alive = true;
  // real time (twoport.toy.widget's docstring): the pointer's path goes to the kernel every SEND s
  // (at most MAX_IN_FLIGHT messages unanswered); the periods that come back are played out at the
  // display's rate, each at its own time plus the latency L (measured: over the last LATE_SPAN s,
  // the largest age of the newest period at a batch's arrival, plus one frame)
  const SEND = 1 / 30, MAX_IN_FLIGHT = 4, LATE_SPAN = 2;
  let path = [], inFlight = 0, lastSend = -Infinity, lastReply = 0, latency = 0.1, prevEnd = null;
  const lates = [];                           // [arrival time, its age of the newest period] (s)
  const queue = [];                           // periods: {t, te, xd, xp, xh, F, sat}
  let shown = null, trail = [], fps = 0, frames = [], statusKey = "", drawMs = 0;
  const strip = [];                           // per frame: [penetration, force, energy], each [lo, hi]

  // -- the controls: each change is one message; the kernel validates, the reply shows the values
  const inputs = {};
  const send = (msg) => { lastError = null; model.send(msg); };
  const field = (label, node) => {
    const l = document.createElement("label");
    l.append(label + " ", node);
    controls.append(l);
    return node;
  };
  const select = (name, options) => {
    const s = document.createElement("select");
    for (const o of options) s.append(new Option(o, o));
    s.addEventListener("change", () => send({ type: "set", name, value: s.value }));
    inputs[name] = field(name, s);
  };
  const button = (text, msg) => {
    const b = document.createElement("button");
    b.textContent = text;
    b.addEventListener("click", () => (typeof msg === "function" ? msg(b) : send(msg)));
    controls.append(b);
  };
  select("display", ["impedance", "admittance"]);
  select("environment", ["rigid", "penalty"]);
  select("grip", v.grips);
  for (const name of v.controls) {
    const inp = document.createElement("input");
    inp.size = 7;
    inp.addEventListener("change", () => send({ type: "set", name, value: inp.value }));
    inputs[name] = field(name, inp);
  }
  button("bound's coupling", { type: "coupling", which: "bound" });
  button("default coupling", { type: "coupling", which: "default" });
  button("reset", () => { strip.length = 0; send({ type: "reset" }); });
  button("pause", (b) => {
    running = !running; b.textContent = running ? "pause" : "run";
    if (running) resync();
  });

  function syncControls(p) {
    for (const [name, node] of Object.entries(inputs)) {
      if (document.activeElement === node) continue;  // do not overwrite what is being typed
      node.value = name in p ? (node.tagName === "SELECT" ? p[name] : fmt(p[name], 5)) : "";
    }
    inputs.k_c.disabled = p.display !== "impedance";
    inputs.m_c.disabled = p.display !== "admittance";
  }

  // -- the pointer, in canvas pixels (the canvas may be shown smaller than its size), timestamped
  canvas.addEventListener("pointermove", (e) => {
    const r = canvas.getBoundingClientRect();
    const px = (e.clientX - r.left) * W / r.width, py = (e.clientY - r.top) * H / r.height;
    if (path.length < 1000) path.push([performance.now() / 1000, px, py]);
  });

  const resync = () => {                      // after a pause: the kernel forgets the clock
    path = []; queue.length = 0; shown = null; trail = []; prevEnd = null; lates.length = 0;
    model.send({ type: "resync" });
  };

  let raf = requestAnimationFrame(function tick(now) {
    if (!alive) return;
    raf = requestAnimationFrame(tick);
    if (!running) return;
    if (inFlight > 0 && now - lastReply > 2000) inFlight = 0;  // a reply lost: go on
    if (now - lastSend >= SEND * 1000 && inFlight < MAX_IN_FLIGHT) {
      const until = performance.now() / 1000; // the samples are stamped on this clock
      model.send({ type: "path", path, until });
      path = []; inFlight++; lastSend = now;
    }
    frames = (frames.length > 30 ? frames.slice(1) : frames).concat([now]);
    if (frames.length > 1) fps = 1000 * (frames.length - 1) / (frames[frames.length - 1] - frames[0]);
    // the period of pointer time now - L, and the ones since the last frame (the trail)
    const td = performance.now() / 1000 - latency;
    trail = shown ? [shown.xd] : [];
    while (queue.length && queue[0].t <= td) { shown = queue.shift(); trail.push(shown.xd); }
    if (state) {
      const t0 = performance.now();
      draw();
      drawMs += 0.05 * (performance.now() - t0 - drawMs);
    }
    root.dataset.fps = fps.toFixed(1);          // for the page's tests and benchmarks
    root.dataset.drawms = drawMs.toFixed(2);
    root.dataset.latency = latency.toFixed(4);
    root.dataset.shown = shown ? String(shown.t) : "";
  });

  function onMessage(msg) {
    if (!msg || msg.type !== "state") return;
    lastReply = performance.now();
    if (msg.reply_to === "path") inFlight = Math.max(0, inFlight - 1);
    state = msg;
    if (msg.error) lastError = msg.error;
    const b = msg.batch;
    if (b) {
      const end = b.t0 + b.n * b.T, nowS = lastReply / 1000;
      // the drawing must not run out before this batch came: L >= now - the previous batch's end
      if (prevEnd !== null) lates.push([nowS, nowS - prevEnd]);
      prevEnd = end;
      for (let k = 0; k < b.n; k++) {
        const t = b.t0 + k * b.T;
        queue.push({
          t, te: msg.t - (end - t),
          xd: [b.x_device[2 * k], b.x_device[2 * k + 1]], xp: [b.x_proxy[2 * k], b.x_proxy[2 * k + 1]],
          xh: [b.x_hand[2 * k], b.x_hand[2 * k + 1]], F: [b.F_device[2 * k], b.F_device[2 * k + 1]],
          sat: b.saturated[k],
        });
      }
      if (queue.length > 5000) queue.splice(0, queue.length - 5000);
      while (lates.length && lates[0][0] < nowS - LATE_SPAN) lates.shift();
      const want = lates.length ? Math.max(...lates.map((e) => e[1])) + 1 / 60 : latency;
      // up at once (no gap in the drawing), down slowly (no jump back in time)
      latency = want > latency ? want : latency + 0.02 * (want - latency);
    }
    if (msg.frame) {
      strip.push([msg.frame.penetration, msg.frame.force, msg.frame.energy]);
      if (strip.length > v.strip_frames) strip.shift();
    }
    if (!b) draw();                           // a control's reply: shown at once
    syncControls(msg.params);
  }
  model.on("msg:custom", onMessage);
  model.send({ type: "hello" });
  draw();

  // what is drawn: the last reply, with the device, proxy, hand and force of the period shown
  function shownState() {
    if (!state || !shown) return state;
    return { ...state, x_device: shown.xd, x_proxy: shown.xp, x_hand: shown.xh, F_device: shown.F,
      saturated: shown.sat, t: shown.te, force: Math.hypot(...shown.F),
      frame: trail.length > 1 ? { ...(state.frame || {}), trail } : null };
  }

  function drawScene(s) {
    ctx.fillStyle = C.wall;
    for (const poly of v.walls) { polygon(ctx, poly.map(([x, y]) => [sx(x), sy(y)])); ctx.fill(); }
    if (!s) return;
    const d = [sx(s.x_device[0]), sy(s.x_device[1])], p = [sx(s.x_proxy[0]), sy(s.x_proxy[1])];
    const h = [sx(s.x_hand[0]), sy(s.x_hand[1])];
    if (s.frame && s.frame.trail.length > 1) {   // where the device went during the frame
      ctx.strokeStyle = C.band; ctx.lineWidth = 5; ctx.lineCap = "round";
      ctx.beginPath();
      s.frame.trail.forEach(([x, y], i) => (i ? ctx.lineTo(sx(x), sy(y)) : ctx.moveTo(sx(x), sy(y))));
      ctx.stroke();
    }
    ctx.lineWidth = 2;
    ctx.strokeStyle = C.hand; ctx.beginPath(); ctx.moveTo(...h); ctx.lineTo(...d); ctx.stroke();
    ctx.strokeStyle = C.coupling; ctx.beginPath(); ctx.moveTo(...d); ctx.lineTo(...p); ctx.stroke();
    ctx.strokeStyle = C.proxy; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.arc(...p, R * v.scale, 0, 2 * Math.PI); ctx.stroke();
    ctx.fillStyle = C.device; ctx.beginPath(); ctx.arc(...d, 5, 0, 2 * Math.PI); ctx.fill();
    ctx.strokeStyle = C.hand; ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.arc(...h, 8, 0, 2 * Math.PI);
    ctx.moveTo(h[0] - 12, h[1]); ctx.lineTo(h[0] + 12, h[1]);
    ctx.moveTo(h[0], h[1] - 12); ctx.lineTo(h[0], h[1] + 12); ctx.stroke();
    // the actuator's force on the device is -F_d, to scale
    arrow(ctx, ...d, -s.F_device[0] * v.arrow_px_per_n, s.F_device[1] * v.arrow_px_per_n, C.coupling);
    ctx.fillStyle = C.ink; ctx.font = "12px sans-serif";
    ctx.fillText(`arrow: force on the device, ${v.arrow_px_per_n} px/N`, 28, SH - 26);
  }

  function drawInset(s) {
    const [x0, y0, w, h] = INSET;
    ctx.fillStyle = "#fff"; ctx.fillRect(x0, y0, w, h);
    ctx.save();
    ctx.beginPath(); ctx.rect(x0, y0, w, h); ctx.clip();
    const f = s.wall ? s.wall.point : s.x_device, S = v.inset_scale;
    const ix = (x) => x0 + w / 2 + S * (x - f[0]), iy = (y) => y0 + h / 2 - S * (y - f[1]);
    ctx.fillStyle = C.wall;
    for (const poly of v.walls) { polygon(ctx, poly.map(([x, y]) => [ix(x), iy(y)])); ctx.fill(); }
    if (s.frame && s.wall) {                     // the device's rim at its extremes over the frame
      const n = s.wall.normal, along = s.frame.trail.map(([x, y]) => x * n[0] + y * n[1]);
      ctx.strokeStyle = C.band; ctx.lineWidth = 1;
      for (const k of [along.indexOf(Math.min(...along)), along.indexOf(Math.max(...along))]) {
        const [x, y] = s.frame.trail[k];
        ctx.beginPath(); ctx.arc(ix(x), iy(y), R * S, 0, 2 * Math.PI); ctx.stroke();
      }
    }
    ctx.strokeStyle = C.proxy; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.arc(ix(s.x_proxy[0]), iy(s.x_proxy[1]), R * S, 0, 2 * Math.PI); ctx.stroke();
    ctx.strokeStyle = C.device; ctx.lineWidth = 2; ctx.setLineDash([6, 4]);
    ctx.beginPath(); ctx.arc(ix(s.x_device[0]), iy(s.x_device[1]), R * S, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.restore();
    ctx.strokeStyle = C.grid; ctx.lineWidth = 1; ctx.strokeRect(x0 + 0.5, y0 + 0.5, w - 1, h - 1);
    ctx.fillStyle = C.ink; ctx.font = "12px sans-serif";
    ctx.fillText(`contact x${v.inset_scale / v.scale}: proxy (orange),`, x0 + 6, y0 + 14);
    ctx.fillText("device's disc (dashed)", x0 + 6, y0 + 28);
    ctx.fillRect(x0 + 10, y0 + h - 12, 0.5e-3 * S, 3);
    ctx.fillText("0.5 mm", x0 + 16 + 0.5e-3 * S, y0 + h - 7);
  }

  function drawReadout(s) {
    const lib = s.library, p = s.params, bound = p.display === "impedance" ? "(12)" : "(21)";
    const lines = [
      [`t = ${s.t.toFixed(2)} s | ${fps.toFixed(0)} fps`, C.ink],
      [`latency ${(latency * 1e3).toFixed(0)} ms${s.slowed ? " | SLOWED DOWN" : ""}`,
        s.slowed ? C.coupling : C.ink],
      [`penetration ${fmt(s.penetration * 1e3, 3)} mm`, C.ink],
      [`|F_d| = ${s.force.toFixed(2)} N${s.saturated ? " SATURATED" : ""}`, C.ink],
      [`energy into the controller`, C.ink],
      [`   ${(s.energy * 1e3).toFixed(3)} mJ`, s.energy < 0 ? C.coupling : C.energy],
      [`the run: ${s.verdict}`, s.verdict === "stable" ? C.energy : C.coupling],
      lib.error ? [lib.error, C.coupling] :
        [`bound ${bound}: ${lib.bound ? "uncond. stable" : "NOT uncond. stable"}`, C.ink],
      lib.error ? ["", C.ink] :
        [`exact loop${lib.active_wall ? ", active wall" : ""}: ${lib.exact ? "stable" : "UNSTABLE"} (|z| = ${fmt(lib.radius, 6)})`,
          lib.exact ? C.ink : C.coupling],
    ];
    ctx.font = "12px sans-serif";
    lines.forEach(([text, colour], i) => {
      ctx.fillStyle = colour; ctx.fillText(text, READ[0], READ[1] + 15 * i);
    });
  }

  function drawStrip(s) {
    const [x0, y0, w, h] = STRIP, rows = 3, rh = (h - 8) / rows;
    const n = v.strip_frames, cw = w / n;
    ctx.fillStyle = "#fff"; ctx.fillRect(x0, y0, w, h);
    const top = (k) => Math.max(...strip.map((e) => Math.max(Math.abs(e[k][0]), Math.abs(e[k][1]))),
      1e-12);
    const scales = [nice(Math.max(top(0), 1e-4)), s.params.F_max, nice(Math.max(top(2), 1e-4))];
    const names = [`penetration (0-${fmt(scales[0] * 1e3)} mm)`, `|F_d| (0-${fmt(scales[1])} N)`,
      `energy (+-${fmt(scales[2] * 1e3)} mJ)`];
    const colours = [C.device, C.coupling, C.energy];
    for (let r = 0; r < rows; r++) {
      const ry = y0 + 4 + r * rh, sym = r === 2;
      ctx.strokeStyle = C.grid; ctx.lineWidth = 1; ctx.strokeRect(x0 + 0.5, ry + 0.5, w - 1, rh - 1);
      const yOf = (val) => sym ? ry + rh / 2 - (val / scales[r]) * (rh / 2 - 2)
        : ry + rh - 2 - (val / scales[r]) * (rh - 4);
      ctx.fillStyle = colours[r];
      strip.forEach((e, i) => {                   // one column per frame, its min to its max
        const a = yOf(e[r][1]), b = yOf(e[r][0]);
        ctx.fillRect(x0 + w - (strip.length - i) * cw, a, Math.max(cw, 1), Math.max(b - a, 1));
      });
      ctx.fillStyle = C.ink; ctx.font = "11px sans-serif"; ctx.fillText(names[r], x0 + 6, ry + 12);
    }
  }

  function draw() {
    ctx.fillStyle = C.bg; ctx.fillRect(0, 0, W, H);
    const state = shownState();
    drawScene(state);
    if (!state) {
      ctx.fillStyle = C.ink; ctx.font = "14px sans-serif";
      ctx.fillText("waiting for the kernel ...", 20, 30);
      return;
    }
    drawInset(state);
    drawReadout(state);
    drawStrip(state);
    const lines = [[`the run: ${state.verdict_reason}`, C.ink]];
    if (state.failed) lines.push([state.failed, C.coupling]);
    if (lastError) lines.push([lastError, C.coupling]);
    const key = JSON.stringify(lines);
    if (key === statusKey) return;             // the page's layout only when the text changes
    statusKey = key;
    status.textContent = "";
    for (const [text, colour] of lines) {
      const d = document.createElement("div");
      d.textContent = text; d.style.color = colour;
      status.append(d);
    }
  }

  return () => {                                  // the view is removed: stop the loop
    alive = false;
    cancelAnimationFrame(raf);
    model.off("msg:custom", onMessage);
  };
}

export default { render };
