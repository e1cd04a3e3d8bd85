/* twoport_toy.js: the in-page virtual wall of the book (page book/push).
 *
 * The engine is the twin of twoport.toy.line_trace (Python,
 * pkg/twoport/toy/exact_line.py): the same loop, the same arithmetic in the same
 * order, the same domain checks with the same messages, held equal to it by
 * tests/test_browser_toy.py.  Read the Python module's docstring for the
 * semantics; in short, every T the controller samples the device velocity and
 * runs the coupling (8) against the wall: the library's control law, the rows of
 * twoport.sampled.controllers.linear_step (read off its step on unit vectors, as
 * here); the force held is limited to |F| <= F_max; between samples device and
 * grip are integrated exactly (twoport.sampled.plant.zoh_plant: the matrix
 * exponential of twoport.sampled.plant.expm, scaling and squaring with a
 * degree-16 Taylor polynomial carried as exp(X) - I); the hand anchor moves
 * linearly within a period.
 *
 * Plain JavaScript, no library, no request: the design map is embedded in the
 * page by the notebook (computed by the library at build time).
 */
(function () {
  "use strict";

  // ------------------------------------------------------------------ engine

  //: twoport.toy.exact_line.MAX_SAMPLES, F_MAX and NOT_FINITE
  var MAX_SAMPLES = 2000000;
  var F_MAX = 10.0;
  var NOT_FINITE = "the trace is not finite for these parameters: the loop grew past the doubles" +
    " (an unlimited actuator, F_max = inf, past the stability limit); a finite F_max bounds it";
  var HAND = "hand must be a non-empty list of [t, x] waypoints (s, m)";

  function fail(msg) { throw new RangeError(msg); }

  // Python's repr of a float (shortest round trip; scientific below 1e-4 and from 1e16).
  function pyFloat(x) {
    if (Number.isNaN(x)) return "nan";
    if (x === Infinity) return "inf";
    if (x === -Infinity) return "-inf";
    if (x === 0) return Object.is(x, -0) ? "-0.0" : "0.0";
    var ex = x.toExponential(), i = ex.indexOf("e");
    var mant = ex.slice(0, i), e = parseInt(ex.slice(i + 1), 10);
    var neg = mant[0] === "-", digits = mant.replace("-", "").replace(".", "");
    var sign = neg ? "-" : "";
    if (e < -4 || e >= 16) {
      var m = digits.length > 1 ? digits[0] + "." + digits.slice(1) : digits;
      return sign + m + "e" + (e < 0 ? "-" : "+") + (Math.abs(e) < 10 ? "0" : "") + Math.abs(e);
    }
    if (e < 0) return sign + "0." + "0".repeat(-e - 1) + digits;
    if (digits.length <= e + 1) return sign + digits + "0".repeat(e + 1 - digits.length) + ".0";
    return sign + digits.slice(0, e + 1) + "." + digits.slice(e + 1);
  }

  // Python's format(x, ".6g").
  function pyG6(x) {
    if (!Number.isFinite(x)) return pyFloat(x);
    if (x === 0) return Object.is(x, -0) ? "-0" : "0";
    var ex = x.toExponential(5), i = ex.indexOf("e");
    var mant = ex.slice(0, i), e = parseInt(ex.slice(i + 1), 10);
    var strip = function (t) { return t.indexOf(".") < 0 ? t : t.replace(/0+$/, "").replace(/\.$/, ""); };
    if (e < -4 || e >= 6) {
      return strip(mant) + "e" + (e < 0 ? "-" : "+") + (Math.abs(e) < 10 ? "0" : "") + Math.abs(e);
    }
    return strip(x.toFixed(5 - e));
  }

  // Python's repr of what a JSON value becomes in Python (for the messages of a value not a number).
  function pyRepr(x) {
    if (x === null || x === undefined) return "None";
    if (x === true) return "True";
    if (x === false) return "False";
    if (typeof x === "number") return Number.isInteger(x) && Math.abs(x) < 1e16 ? String(x) : pyFloat(x);
    if (typeof x === "string") {
      var q = x.indexOf("'") >= 0 && x.indexOf('"') < 0 ? '"' : "'";
      var body = x.replace(/\\/g, "\\\\").replace(/\n/g, "\\n").replace(/\r/g, "\\r").replace(/\t/g, "\\t");
      if (q === "'") body = body.replace(/'/g, "\\'");
      return q + body + q;
    }
    if (Array.isArray(x)) return "[" + x.map(pyRepr).join(", ") + "]";
    return "{" + Object.keys(x).map(function (k) { return pyRepr(k) + ": " + pyRepr(x[k]); }).join(", ") + "}";
  }

  // twoport._validate: the band [1e-20, 1e20] and its messages.
  var MAG_MIN = 1e-20, MAG_MAX = 1e20, BAND = "[1e-20, 1e+20]";
  function inBand(x) { return MAG_MIN <= Math.abs(x) && Math.abs(x) <= MAG_MAX; }
  var INTERVALS = {
    "(0, inf)": [function (x) { return x > 0 && inBand(x); }, BAND],
    "[0, inf)": [function (x) { return x === 0 || (x > 0 && inBand(x)); }, "0 or " + BAND],
    "(0, inf]": [function (x) { return x === Infinity || (x > 0 && inBand(x)); }, BAND + " or inf"]
  };
  function scalar(name, x, rule) {
    var asNumber = rule === "must be finite" ? "must be a finite real number"
      : rule.replace("must be", "must be a real number");
    if (typeof x !== "number") fail(name + " " + asNumber + ", got " + pyRepr(x));
    if (Number.isNaN(x)) fail(name + " " + rule + ", got NaN");
    return x;
  }
  function interval(name, x, iv, unit) {
    var rule = "must be in " + iv + (unit ? " " + unit : "");
    scalar(name, x, rule);
    if (!INTERVALS[iv][0](x)) fail(name + " " + rule + ", got " + pyFloat(x) + " (domain: " + INTERVALS[iv][1] + ")");
    return x;
  }
  function positive(name, x, unit) { return interval(name, x, "(0, inf)", unit); }
  function nonnegative(name, x, unit) { return interval(name, x, "[0, inf)", unit); }
  function positiveOrInf(name, x, unit) { return interval(name, x, "(0, inf]", unit); }
  function finiteReal(name, x) {
    scalar(name, x, "must be finite");
    if (!(x === 0 || inBand(x))) fail(name + " must be finite, got " + pyFloat(x) + " (domain: 0 or |x| in " + BAND + ")");
    return x;
  }
  function none(x) { return x === null || x === undefined; }

  // Python's round(): half to even (0.0025 s at T = 1 ms is 2.5 periods: 2, three samples).
  function roundHalfEven(x) {
    var r = Math.round(x);
    if (r - x === 0.5 && r % 2 !== 0) r -= 1;
    return r;
  }

  // twoport.sampled.plant.expm for one 3x3 matrix: the same operations in the same order.
  function matmul3(P, Q) {
    var R = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
    for (var i = 0; i < 3; i++) {
      for (var j = 0; j < 3; j++) {
        R[i][j] = P[i][0] * Q[0][j] + P[i][1] * Q[1][j] + P[i][2] * Q[2][j];
      }
    }
    return R;
  }

  function expm3(A) {
    var nrm = 0;
    for (var i = 0; i < 3; i++) nrm = Math.max(nrm, Math.abs(A[i][0]) + Math.abs(A[i][1]) + Math.abs(A[i][2]));
    // unreachable after the domain checks (every entry is then finite): a defence, the page never hangs
    if (!Number.isFinite(nrm)) fail(NOT_FINITE);
    var s = Math.max(0, Math.ceil(Math.log2(Math.max(nrm, 1e-300) / 0.25)));
    var f = Math.pow(2, s);
    var X = A.map(function (row) { return row.map(function (a) { return a / f; }); });
    var term = X.map(function (row) { return row.slice(); });
    var R = X.map(function (row) { return row.slice(); });
    var j;
    for (var k = 2; k <= 16; k++) {
      term = matmul3(term, X).map(function (row) { return row.map(function (a) { return a / k; }); });
      for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) R[i][j] = R[i][j] + term[i][j];
    }
    for (k = 0; k < s; k++) {
      var RR = matmul3(R, R);
      for (i = 0; i < 3; i++) for (j = 0; j < 3; j++) R[i][j] = 2.0 * R[i][j] + RR[i][j];
    }
    for (i = 0; i < 3; i++) R[i][i] = R[i][i] + 1.0;
    return R;
  }

  // twoport.sampled.plant.zoh_plant for one grip: state [x - a, v], input F_d, the exponential
  // of [[A, B], [0, 0]] T taken in the coordinates [x, v T, F T^2/M] (exact_zoh's scale).
  function plant(m, b, T, m_h, b_h, k_h) {
    var M = m + m_h;
    var A10 = -k_h / M, A11 = -(b + b_h) / M, B1 = -1.0 / M;
    var sc = [1.0, 1.0 / T, M / (T * T)];
    var X = [[0.0, 1.0 * T, 0.0], [A10 * T, A11 * T, B1 * T], [0.0, 0.0, 0.0]];
    for (var i = 0; i < 3; i++) for (var j = 0; j < 3; j++) X[i][j] = X[i][j] / sc[i] * sc[j];
    var E = expm3(X);
    var e = function (i, j) { return E[i][j] * sc[i] / sc[j]; };
    return {a00: e(0, 0), a01: e(0, 1), a10: e(1, 0), a11: e(1, 1), g0: e(0, 2), g1: e(1, 2)};
  }

  // twoport.sampled.controllers._impedance_step (velocity sensing), rigid or wall environment:
  // one sample of the coupling (8) with the wall, from the state [s, q] and the velocity v_d.
  function couplingStep(k_c, b_c, T, K_e, rigid, s, q, vd) {
    if (rigid) return {u: k_c * s + b_c * vd, q: 0.0};
    var Bw = 0.0 + 0.5 * K_e * T;  // trapezoidal spring = rectangular spring + K_e T/2 of damping
    var ve = (k_c * s - K_e * q + b_c * vd) / (b_c + Bw);
    var u = k_c * s + b_c * (vd - ve);
    return {u: u, q: q + T * ve};
  }

  // linear_step's rows, read off the step on the unit vectors of [s, q] and [x, v] (x: a zero column).
  function contactRows(k_c, b_c, T, k_w) {
    var rigid = k_w === Infinity;
    var unit = [[1, 0, 0], [0, 1, 0], [0, 0, 0], [0, 0, 1]];  // s, q, x, v
    var r = unit.map(function (u) { return couplingStep(k_c, b_c, T, k_w, rigid, u[0], u[1], u[2]); });
    if (rigid) return {c: [r[0].u, 0.0, r[2].u, r[3].u], a: [0.0, 0.0, 0.0, 0.0]};
    return {c: [r[0].u, r[1].u, r[2].u, r[3].u], a: [r[0].q, r[1].q, r[2].q, r[3].q]};
  }

  // line_trace's checks of everything but the hand and the duration, in its order.
  function checkParams(p) {
    var q = {
      m: positive("m", p.m, "kg"), b: nonnegative("b", p.b, "N s/m"), T: positive("T", p.T, "s"),
      k_c: nonnegative("k_c", p.k_c, "N/m"), b_c: positive("b_c", p.b_c, "N s/m"),
      m_h: nonnegative("m_h", p.m_h, "kg"), b_h: nonnegative("b_h", p.b_h, "N s/m"),
      k_h: nonnegative("k_h", p.k_h, "N/m")
    };
    if (none(p.wall)) {
      if (!none(p.k_w)) fail("k_w applies only with a wall position: without a wall the line is free space");
      q.wall = null; q.k_w = Infinity;
    } else {
      q.wall = finiteReal("wall", p.wall);
      q.k_w = none(p.k_w) ? Infinity : positiveOrInf("k_w", p.k_w, "N/m");
    }
    q.F_max = p.F_max === undefined ? F_MAX : positiveOrInf("F_max", p.F_max, "N");
    return q;
  }

  function checkHand(hand) {
    if (!Array.isArray(hand) || hand.length < 1) fail(HAND);
    var tw = [], xw = [], i;
    for (i = 0; i < hand.length; i++) {
      var h = hand[i];
      if (!Array.isArray(h) || h.length !== 2) fail(HAND + ": waypoint " + i + " is not a [t, x] pair");
      if (typeof h[0] !== "number" || typeof h[1] !== "number") fail(HAND + ": waypoint " + i + " must hold two real numbers");
      tw.push(h[0]); xw.push(h[1]);
    }
    for (i = 0; i < hand.length; i++) if (!(Number.isFinite(tw[i]) && Number.isFinite(xw[i]))) fail("hand waypoints must be finite numbers");
    for (i = 1; i < tw.length; i++) if (!(tw[i] - tw[i - 1] > 0)) fail("hand waypoint times must be strictly increasing");
    return [tw, xw];
  }

  // numpy.interp for one point (the same branches).
  function interp(x, xp, fp) {
    var n = xp.length;
    if (x < xp[0]) return fp[0];
    if (x > xp[n - 1]) return fp[n - 1];
    var lo = 0, hi = n - 1;
    while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (xp[mid] <= x) lo = mid; else hi = mid; }
    if (x >= xp[n - 1]) return fp[n - 1];
    if (xp[lo] === x) return fp[lo];
    var slope = (fp[lo + 1] - fp[lo]) / (xp[lo + 1] - xp[lo]);
    return slope * (x - xp[lo]) + fp[lo];
  }

  // One loop: sample() runs the controller at t_k, advance() integrates to t_{k+1}.
  function Loop(params, x0) {
    var p = checkParams(params);
    this.p = p;
    this.P = plant(p.m, p.b, p.T, p.m_h, p.b_h, p.k_h);
    this.rows = contactRows(p.k_c, p.b_c, p.T, p.k_w);
    this.x = x0; this.v = 0; this.xh = x0; this.q = 0; this.u = 0; this.proxy = x0;
    this.saturated = false;
  }
  Loop.prototype.sample = function () {
    var p = this.p, u = 0, pr, sat = false;
    if (p.wall === null) {
      pr = this.xh;
    } else {
      if (this.q <= 0) this.q = 0;
      if (this.q > 0 || this.xh > p.wall) {  // in contact (the spring wall holds it while q > 0)
        var s = this.xh - p.wall - this.q, c = this.rows.c, a = this.rows.a;
        u = c[0] * s + c[1] * this.q + c[2] * this.x + c[3] * this.v;
        pr = p.wall + this.q;
        this.q = a[0] * s + a[1] * this.q + a[2] * this.x + a[3] * this.v;
        if (u > p.F_max) { u = p.F_max; sat = true; }
        else if (u < -p.F_max) { u = -p.F_max; sat = true; }
      } else {
        pr = this.xh;
      }
    }
    this.u = u; this.proxy = pr; this.saturated = sat;
    return u;
  };
  Loop.prototype.advance = function (a0, a1) {
    var P = this.P, T = this.p.T;
    var r = (a1 - a0) / T;
    var e = this.x - a0, w = this.v - r;
    var fe = this.u + this.p.b * r;
    var e1 = P.a00 * e + P.a01 * w + P.g0 * fe;
    var w1 = P.a10 * e + P.a11 * w + P.g1 * fe;
    this.xh = this.xh + T * this.v;
    this.x = e1 + a1;
    this.v = w1 + r;
    return Number.isFinite(this.x) && Number.isFinite(this.v) && Number.isFinite(this.q);
  };

  function simulate(params) {
    var p = checkParams(params);
    var hw = checkHand(params.hand), tw = hw[0], xw = hw[1];
    var T = p.T;
    var duration = positive("duration", params.duration, "s");
    var n = roundHalfEven(duration / T);
    if (n < 1) fail("duration must cover at least one sample period T = " + pyG6(T) + " s, got " + pyFloat(duration));
    if (n > MAX_SAMPLES) {
      fail("duration must cover at most " + MAX_SAMPLES + " samples, got " + pyFloat(duration) + " s = " +
           BigInt(n).toString() + " samples of T = " + pyG6(T) + " s");
    }
    var t = new Array(n + 1), a = new Array(n + 1);
    for (var k = 0; k <= n; k++) { t[k] = k * T; a[k] = interp(t[k], tw, xw); }
    var loop = new Loop(params, a[0]);
    var xd = new Array(n + 1), force = new Array(n + 1), proxy = new Array(n + 1);
    for (k = 0; k <= n; k++) {
      loop.sample();
      xd[k] = loop.x; force[k] = loop.u; proxy[k] = loop.proxy;
      if (k === n) break;
      if (!loop.advance(a[k], a[k + 1])) fail(NOT_FINITE);
    }
    for (k = 0; k <= n; k++) if (!(Number.isFinite(force[k]) && Number.isFinite(proxy[k]))) fail(NOT_FINITE);
    return {t: t, x_device: xd, force: force, x_proxy: proxy, x_hand: a};
  }

  // ---------------------------------------------------------------------- UI

  var COLORS = {device: "#1f77b4", proxy: "#ff7f0e", hand: "#555", wall: "#444", force: "#d62728",
                stable: "#cfe8cf", unstable: "#f3c9c9", marginal: "#f2df8a", bound: "#1f4e9c", grid: "#ddd", text: "#222"};

  function el(tag, attrs, parent) {
    var e = document.createElement(tag);
    Object.keys(attrs || {}).forEach(function (k) {
      if (k === "text") e.textContent = attrs[k]; else e.setAttribute(k, attrs[k]);
    });
    if (parent) parent.appendChild(e);
    return e;
  }

  // The map's rates (1/s), packed by the notebook as little-endian float32: the library's values
  // to 7 digits, a marginal mode exactly 0.
  function decodeRates(b64) {
    var bin = atob(b64), n = bin.length / 4, bytes = new Uint8Array(bin.length), out = new Float64Array(n);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    var view = new DataView(bytes.buffer);
    for (i = 0; i < n; i++) out[i] = view.getFloat32(4 * i, true);
    return out;
  }

  // The exact loop's verdict from a rate: < 0 stable, 0 marginal, > 0 unstable.
  function rateClass(rate) { return rate < 0 ? "stable" : rate > 0 ? "unstable" : "marginal"; }

  function fmt(x, d) {
    if (!Number.isFinite(x)) return String(x);
    var a = Math.abs(x);
    if (a !== 0 && (a >= 1e5 || a < 1e-3)) return x.toExponential(d === undefined ? 2 : d);
    return x.toFixed(d === undefined ? (a >= 100 ? 0 : a >= 10 ? 1 : 2) : d);
  }

  function App(root, data) {
    this.root = root; this.data = data;
    this.rates = {};
    var self = this;
    Object.keys(data.maps).forEach(function (key) { self.rates[key] = decodeRates(data.maps[key]); });
    this.iT = data.T_default; this.grip = data.grip_default; this.wall = data.wall_default;
    this.ik = data.op_default[0]; this.ib = data.op_default[1];
    this.best = false;  // true: the bound's own stiffest coupling (its dot on the map), not a grid cell
    this.paused = false;
    this.build();
    this.reset();
    this.last = null;
    requestAnimationFrame(function (ts) { self.frame(ts); });
  }

  App.prototype.params = function () {
    var d = this.data, T = d.T[this.iT], g = d.grips[this.grip], bc = d.best_by_T[this.iT];
    return {m: d.m, b: d.b, T: T, k_c: this.best ? bc.k_c : d.kappa[this.ik] * d.b / T,
            b_c: this.best ? bc.b_c : d.beta[this.ib] * d.b, F_max: d.F_max,
            m_h: g[0], b_h: g[1], k_h: g[2], wall: 0.0, k_w: d.walls[this.wall]};
  };

  App.prototype.build = function () {
    var self = this, d = this.data, root = this.root;
    root.innerHTML = "";
    var controls = el("div", {"class": "tp-controls"}, root);
    function select(label, options, value, onchange) {
      var wrap = el("label", {"class": "tp-ctl"}, controls);
      el("span", {text: label}, wrap);
      var s = el("select", {}, wrap);
      options.forEach(function (o) { var op = el("option", {value: o[0], text: o[1]}, s); if (o[0] === String(value)) op.selected = true; });
      s.addEventListener("change", function () { onchange(s.value); });
      return s;
    }
    function slider(label, n, value, onchange) {
      var wrap = el("label", {"class": "tp-ctl"}, controls);
      var span = el("span", {text: label}, wrap);
      var s = el("input", {type: "range", min: 0, max: n - 1, step: 1, value: value}, wrap);
      s.addEventListener("input", function () { onchange(parseInt(s.value, 10)); });
      return {input: s, label: span};
    }
    this.kSlider = slider("k_c", d.kappa.length, this.ik, function (i) { self.ik = i; self.best = false; self.reset(); });
    this.bSlider = slider("b_c", d.beta.length, this.ib, function (i) { self.ib = i; self.best = false; self.reset(); });
    select("grip", Object.keys(d.grips).map(function (g) { return [g, g]; }), this.grip,
           function (v) { self.grip = v; self.reset(); });
    select("wall", Object.keys(d.walls).map(function (w) { return [w, w]; }), this.wall,
           function (v) { self.wall = v; self.reset(); });
    select("T", d.T.map(function (T, i) { return [String(i), (T * 1e3) + " ms"]; }), this.iT,
           function (v) { self.iT = parseInt(v, 10); self.reset(); });
    this.pauseBtn = el("button", {type: "button", "class": "tp-btn", text: "pause"}, controls);
    this.pauseBtn.addEventListener("click", function () {
      self.paused = !self.paused; self.pauseBtn.textContent = self.paused ? "run" : "pause";
    });
    var resetBtn = el("button", {type: "button", "class": "tp-btn", text: "reset"}, controls);
    resetBtn.addEventListener("click", function () { self.reset(); });

    this.verdict = el("div", {"class": "tp-verdict", "aria-live": "polite"}, root);
    el("div", {"class": "tp-caption", text: "Drag the hand (or focus and use the arrow keys) to push the device into the wall."}, root);
    this.scene = el("canvas", {"class": "tp-canvas tp-scene", tabindex: "0", "aria-label": "device, hand and wall"}, root);
    var panels = el("div", {"class": "tp-panels"}, root);
    var left = el("div", {"class": "tp-col"}, panels);
    var right = el("div", {"class": "tp-col"}, panels);
    this.strip = el("canvas", {"class": "tp-canvas tp-strip", "aria-label": "penetration and force against time"}, left);
    el("div", {"class": "tp-caption", text: "Design map: click to choose (k_c, b_c)."}, right);
    var legend = el("div", {"class": "tp-legend"}, right);
    [["rgba(31, 78, 156, 0.6)", "bound (12) admits"], [COLORS.stable, "exact loop stable"],
     [COLORS.marginal, "marginal (|z| = 1)"], [COLORS.unstable, "unstable"]].forEach(function (l) {
      var item = el("span", {"class": "tp-key"}, legend);
      el("span", {"class": "tp-swatch", style: "background:" + l[0]}, item);
      el("span", {text: l[1]}, item);
    });
    this.map = el("canvas", {"class": "tp-canvas tp-map", "aria-label": "design map"}, right);
    this.fx = el("canvas", {"class": "tp-canvas tp-fx", "aria-label": "force against penetration"}, right);

    // hand input: pointer (mouse, touch, pen) on the scene, arrow keys
    this.dragging = false;
    this.scene.addEventListener("pointerdown", function (ev) {
      self.dragging = true; self.scene.setPointerCapture(ev.pointerId); self.pointer(ev); ev.preventDefault();
    });
    this.scene.addEventListener("pointermove", function (ev) { if (self.dragging) self.pointer(ev); });
    ["pointerup", "pointercancel"].forEach(function (n) {
      self.scene.addEventListener(n, function () { self.dragging = false; });
    });
    this.scene.addEventListener("keydown", function (ev) {
      var step = ev.shiftKey ? 5e-3 : 1e-3;
      if (ev.key === "ArrowRight") { self.target += step; ev.preventDefault(); }
      else if (ev.key === "ArrowLeft") { self.target -= step; ev.preventDefault(); }
      self.target = Math.min(Math.max(self.target, d.view[0]), d.view[1]);
    });
    this.map.addEventListener("click", function (ev) { self.pick(ev); });
    window.addEventListener("resize", function () { self.resize(); });
    this.resize();
  };

  App.prototype.resize = function () {
    var dpr = window.devicePixelRatio || 1;
    // [canvas, height / width, least height]: the scene keeps room for its readouts above the line
    [[this.scene, 0.3, 200], [this.strip, 0.6, 150], [this.map, 0.75, 150], [this.fx, 0.6, 150]].forEach(function (c) {
      var w = Math.max(200, c[0].clientWidth || 300);
      var h = Math.round(Math.max(w * c[1], c[2]));
      c[0].style.height = h + "px";
      c[0].width = Math.round(w * dpr); c[0].height = Math.round(h * dpr);
      c[0]._w = w; c[0]._h = h; c[0]._dpr = dpr;
    });
  };

  App.prototype.sceneX = function (x) {  // world (m) -> scene px
    var v = this.data.view, c = this.scene;
    return 20 + (x - v[0]) / (v[1] - v[0]) * (c._w - 40);
  };

  App.prototype.pointer = function (ev) {
    var r = this.scene.getBoundingClientRect(), v = this.data.view;
    var x = v[0] + (ev.clientX - r.left - 20) / (this.scene._w - 40) * (v[1] - v[0]);
    this.target = Math.min(Math.max(x, v[0]), v[1]);
  };

  App.prototype.reset = function () {
    var d = this.data;
    this.target = d.hand_start;
    this.anchor = d.hand_start;
    this.loop = new Loop(this.params(), d.hand_start);
    this.loop.sample();
    this.t = 0; this.acc = 0;
    this.clock = {wall: 0, sim: 0}; this.speed = 1;
    this.env = null;  // [x min, x max, F min, F max] over the last frame's samples
    this.hist = [];  // [t, penetration, force]
    this.diverged = false;
    this.kSlider.input.value = this.ik; this.bSlider.input.value = this.ib;
    var p = this.params();
    this.kSlider.label.textContent = "k_c = " + fmt(p.k_c) + " N/m";
    this.bSlider.label.textContent = "b_c = " + fmt(p.b_c) + " N s/m";
    this.updateVerdict();
  };

  App.prototype.key = function () { return this.iT + "|" + this.grip + "|" + this.wall; };

  App.prototype.updateVerdict = function () {
    var d = this.data, p = this.params(), nk = d.kappa.length;
    var bound = d.bound[this.iT], bc = d.best_by_T[this.iT];
    var kmin = this.best ? bc.k_c_min : bound.k_c_min[this.ib], kmax = this.best ? bc.k_c_max : bound.k_c_max[this.ib];
    var inBound = this.best ? bc.ok : bound.ok[this.ib * nk + this.ik] === "1";
    var rate = this.best ? bc.rates[this.key()] : this.rates[this.key()][this.ib * nk + this.ik];
    var b1 = inBound ? "satisfied" : "violated";
    var range = kmax === null ? "no k_c satisfies (12) at this b_c"
      : "it admits " + fmt(kmin) + " \u2264 k_c \u2264 " + fmt(kmax) + " N/m at this b_c";
    var cls = rateClass(rate);
    var exact = cls === "stable" ? "stable: the slowest mode decays at " + fmt(-rate) + " /s"
      : cls === "marginal" ? "marginal: a mode on the unit circle (|z| = 1 within " + fmt(d.marginal) +
        "), it neither decays nor grows"
      : "unstable: it grows at " + fmt(rate) + " /s (e-fold in " + fmt(1e3 / rate) + " ms)";
    this.verdict.innerHTML = "";
    el("div", {"class": "tp-v " + (inBound ? "tp-ok" : "tp-bad"), "data-verdict": "bound",
               text: "Bound (12): " + b1 + " (" + range + ")."}, this.verdict);
    el("div", {"class": "tp-v " + (cls === "stable" ? "tp-ok" : cls === "marginal" ? "tp-marginal" : "tp-bad"),
               "data-verdict": "exact",
               text: "Exact loop in contact (" + this.grip + " grip, " + this.wall + " wall): " + exact + "."}, this.verdict);
    this.status = el("div", {"class": "tp-v tp-status"}, this.verdict);
  };

  App.prototype.pick = function (ev) {
    var r = this.map.getBoundingClientRect(), g = this.mapGeom();
    var x = ev.clientX - r.left, y = ev.clientY - r.top;
    var dot = this.bestDot();
    if (Math.hypot(x - dot[0], y - dot[1]) <= 9) { this.best = true; this.reset(); return; }
    this.best = false;
    var i = Math.round((x - g.x0) / g.cw - 0.5), j = Math.round((g.y0 - y) / g.ch - 0.5);
    if (i < 0 || j < 0 || i >= this.data.kappa.length || j >= this.data.beta.length) return;
    this.ik = i; this.ib = j; this.reset();
  };

  App.prototype.frame = function (ts) {
    var self = this;
    var raw = this.last === null ? 0 : (ts - this.last) / 1000, dt = Math.min(raw, 0.05);
    this.last = ts;
    if (!this.paused && !this.diverged) {
      var t0 = this.t;
      this.run(dt);
      // real time: simulated over wall-clock time, per second of running; below 0.95 the scene says so
      if (raw > 0.5) this.clock = {wall: 0, sim: 0};  // the tab was hidden: not a slow machine
      else { this.clock.wall += raw; this.clock.sim += this.t - t0; }
      if (this.clock.wall >= 1.0) {
        this.speed = this.clock.sim / this.clock.wall;
        this.clock = {wall: 0, sim: 0};
      }
    } else {
      this.clock = {wall: 0, sim: 0};
    }
    this.draw();
    requestAnimationFrame(function (t2) { self.frame(t2); });
  };

  // Real time: the samples of this frame, the hand moving linearly from its last position to the target.
  App.prototype.run = function (dt) {
    var T = this.loop.p.T;
    this.acc += dt;
    var n = Math.min(Math.floor(this.acc / T), 400);
    this.acc -= n * T;
    if (this.acc > T) this.acc = 0;
    var a0 = this.anchor, a1 = this.target;
    var finite = true, env = n > 0 ? [Infinity, -Infinity, Infinity, -Infinity] : this.env;
    for (var k = 0; k < n && finite; k++) {
      var aa = a0 + (a1 - a0) * (k / n), ab = a0 + (a1 - a0) * ((k + 1) / n);
      finite = this.loop.advance(aa, ab);
      this.loop.sample();
      var xk = this.loop.x, uk = this.loop.u;
      if (xk < env[0]) env[0] = xk; if (xk > env[1]) env[1] = xk;
      if (uk < env[2]) env[2] = uk; if (uk > env[3]) env[3] = uk;
      this.t += T;
      this.hist.push([this.t, this.loop.x, this.loop.u]);
    }
    if (n > 0) this.anchor = a1;
    this.env = env;
    var keep = 2.0;
    while (this.hist.length && this.hist[0][0] < this.t - keep) this.hist.shift();
    if (!finite || !(Math.abs(this.loop.x) < 1.0)) {  // diverged: start again, and say so
      var when = this.t;
      this.reset();
      this.status.textContent = "The loop diverged (the device passed 1 m from the wall after " + fmt(when) +
        " s): the toy was reset to the start.";
    }
  };

  function ctx2d(c) {
    var g = c.getContext("2d");
    g.setTransform(c._dpr, 0, 0, c._dpr, 0, 0);
    g.clearRect(0, 0, c._w, c._h);
    g.font = "12px sans-serif";
    g.fillStyle = COLORS.text;
    return g;
  }

  App.prototype.draw = function () {
    this.drawScene(); this.drawStrip(); this.drawMap(); this.drawFx();
  };

  App.prototype.drawScene = function () {
    var c = this.scene, g = ctx2d(c), L = this.loop, self = this;
    var y = Math.max(c._h * 0.35, 100), X = function (x) { return self.sceneX(x); };  // readouts above y - 50
    // line and wall
    g.strokeStyle = COLORS.grid; g.beginPath(); g.moveTo(10, y); g.lineTo(c._w - 10, y); g.stroke();
    var xw = X(0);
    g.fillStyle = "#bbb"; g.fillRect(xw, y - 40, c._w - xw, 80);
    g.strokeStyle = COLORS.wall; g.lineWidth = 2; g.beginPath(); g.moveTo(xw, y - 40); g.lineTo(xw, y + 40); g.stroke();
    g.lineWidth = 1;
    // grip spring from hand to device
    var xd = X(L.x), xa = X(this.anchor);
    g.strokeStyle = COLORS.hand; g.beginPath();
    var nz = 10;
    for (var i = 0; i <= nz; i++) {
      var xx = xa + (xd - xa) * i / nz, yy = y + 22 + ((i % 2) ? 5 : -5) * (i > 0 && i < nz ? 1 : 0);
      if (i === 0) g.moveTo(xx, yy); else g.lineTo(xx, yy);
    }
    g.stroke();
    g.fillStyle = COLORS.hand; g.beginPath(); g.arc(xa, y + 22, 7, 0, 2 * Math.PI); g.fill();
    g.fillText("hand", xa - 12, y + 44);
    // target (where the pointer/keys hold the hand)
    g.strokeStyle = COLORS.hand; g.setLineDash([3, 3]); g.beginPath(); g.moveTo(X(this.target), y - 45);
    g.lineTo(X(this.target), y + 30); g.stroke(); g.setLineDash([]);
    // the range the device and the force swept within this frame (a buzz of hundreds of hertz is
    // seen as the band it fills, not as an aliased wobble at the frame rate)
    var E = this.env, Fs0 = this.data.force_scale_px_per_N;
    if (E && E[1] - E[0] > 0) {
      g.fillStyle = "rgba(31, 119, 180, 0.3)"; g.fillRect(X(E[0]) - 16, y - 14, X(E[1]) - X(E[0]) + 16, 28);
    }
    if (E && E[3] - E[2] > 0) {
      var f0 = Math.max(-c._w, Math.min(c._w, -E[3] * Fs0)), f1 = Math.max(-c._w, Math.min(c._w, -E[2] * Fs0));
      g.fillStyle = "rgba(214, 39, 40, 0.3)"; g.fillRect(xd + f0, y - 46, f1 - f0, 8);
    }
    // device
    g.fillStyle = COLORS.device; g.fillRect(xd - 16, y - 14, 16, 28);
    g.fillStyle = COLORS.text; g.fillText("device", xd - 40, y - 18);
    // proxy
    g.fillStyle = COLORS.proxy; g.beginPath(); g.arc(X(L.proxy), y, 4, 0, 2 * Math.PI); g.fill();
    // force arrow to scale (on the device, pointing away from the wall for F > 0)
    var Fs = this.data.force_scale_px_per_N, len = -L.u * Fs;
    len = Math.max(-c._w, Math.min(c._w, len));
    if (Math.abs(len) > 1) {
      g.strokeStyle = COLORS.force; g.fillStyle = COLORS.force; g.lineWidth = 3;
      g.beginPath(); g.moveTo(xd, y - 42); g.lineTo(xd + len, y - 42); g.stroke();
      var hd = len > 0 ? 7 : -7;
      g.beginPath(); g.moveTo(xd + len + hd, y - 42); g.lineTo(xd + len, y - 47); g.lineTo(xd + len, y - 37); g.fill();
      g.lineWidth = 1;
    }
    g.fillStyle = COLORS.text;
    g.fillText("F = " + fmt(L.u) + " N", 10, 16);
    g.fillText("arrow: 1 cm = " + fmt(10 / Fs) + " N", 10, 30);
    // zoomed view of the penetration: +-zoom m around the wall
    var zw = Math.min(170, c._w * 0.45), zh = 44, zx = c._w - zw - 8, zy = 6;  // top right, clear of the hand
    var Z = this.data.zoom_m;
    var ZX = function (x) { return zx + zw * 0.5 + (x / Z) * zw * 0.5; };
    g.fillStyle = "#fff"; g.fillRect(zx, zy, zw, zh); g.strokeStyle = "#888"; g.strokeRect(zx, zy, zw, zh);
    g.save(); g.beginPath(); g.rect(zx, zy, zw, zh); g.clip();
    g.fillStyle = "#ddd"; g.fillRect(ZX(0), zy, zw, zh);
    g.strokeStyle = COLORS.wall; g.beginPath(); g.moveTo(ZX(0), zy); g.lineTo(ZX(0), zy + zh); g.stroke();
    var ym = zy + zh * 0.55;
    g.strokeStyle = COLORS.proxy; g.beginPath(); g.moveTo(ZX(L.proxy), ym); g.lineTo(ZX(L.x), ym); g.stroke();
    g.fillStyle = COLORS.device; g.fillRect(ZX(L.x) - 3, ym - 9, 3, 18);
    g.fillStyle = COLORS.proxy; g.beginPath(); g.arc(ZX(L.proxy), ym, 3, 0, 2 * Math.PI); g.fill();
    g.restore();
    g.fillStyle = COLORS.text;
    g.fillText("zoom \u00b1" + fmt(Z * 1e3) + " mm", zx + 3, zy + 13);
    g.fillText("penetration " + fmt(L.x * 1e3, 3) + " mm", 10, 44);
    if (this.speed < 0.95) {  // the machine cannot keep up: simulated time runs slower than the clock
      g.fillStyle = COLORS.force;
      g.fillText("slowed down: " + fmt(this.speed, 2) + "x real time", 10, 58);
    }
  };

  function axes(g, c, x0, x1, y0, y1, labelx, labely) {
    var L = 54, R = 8, Tp = 22, B = 30, w = c._w - L - R, h = c._h - Tp - B;
    var fx = function (x) { return L + (x - x0) / (x1 - x0) * w; };
    var fy = function (y) { return Tp + (1 - (y - y0) / (y1 - y0)) * h; };
    g.strokeStyle = "#999"; g.strokeRect(L, Tp, w, h);
    g.fillStyle = COLORS.text;
    g.textAlign = "center"; g.fillText(labelx, L + w / 2, c._h - 4);
    g.save(); g.translate(12, Tp + h / 2); g.rotate(-Math.PI / 2); g.fillText(labely, 0, 0); g.restore();
    g.textAlign = "right"; g.fillText(fmt(y1), L - 3, Tp + 10); g.fillText(fmt(y0), L - 3, Tp + h);
    g.textAlign = "left"; g.fillText(fmt(x0), L, Tp + h + 13);
    g.textAlign = "right"; g.fillText(fmt(x1), L + w, Tp + h + 13); g.textAlign = "left";
    return {fx: fx, fy: fy, L: L, Tp: Tp, w: w, h: h};
  }

  function range(vals, pad) {
    var lo = Infinity, hi = -Infinity;
    vals.forEach(function (v) { if (v < lo) lo = v; if (v > hi) hi = v; });
    if (!(hi > lo)) { lo -= pad; hi += pad; }
    return [lo, hi];
  }

  App.prototype.drawStrip = function () {
    var c = this.strip, g = ctx2d(c), H = this.hist;
    var t1 = this.t, t0 = t1 - 2.0;
    var pen = H.map(function (h) { return h[1] * 1e3; }), F = H.map(function (h) { return h[2]; });
    var rp = range(pen.concat([0]), 1), rf = range(F.concat([0]), 1);
    var A = axes(g, c, t0, t1, rp[0], rp[1], "t (s), the last 2 s", "penetration (mm)");
    var fyF = function (f) { return A.Tp + (1 - (f - rf[0]) / (rf[1] - rf[0])) * A.h; };
    g.strokeStyle = COLORS.grid; g.beginPath(); g.moveTo(A.L, A.fy(0)); g.lineTo(A.L + A.w, A.fy(0)); g.stroke();
    [[pen, A.fy, COLORS.device], [F, fyF, COLORS.force]].forEach(function (s) {
      g.strokeStyle = s[2]; g.beginPath();
      for (var i = 0; i < H.length; i++) { var x = A.fx(H[i][0]), y = s[1](s[0][i]); if (i) g.lineTo(x, y); else g.moveTo(x, y); }
      g.stroke();
    });
    g.fillStyle = COLORS.device; g.fillText("penetration (left axis)", A.L, 14);
    g.fillStyle = COLORS.force; g.fillText("force " + fmt(rf[0]) + " .. " + fmt(rf[1]) + " N", A.L + 150, 14);
  };

  App.prototype.drawFx = function () {
    var c = this.fx, g = ctx2d(c), H = this.hist.filter(function (h) { return h[2] !== 0; });
    var pen = H.map(function (h) { return h[1] * 1e3; }), F = H.map(function (h) { return h[2]; });
    var p = this.params();
    var k = p.k_w === null ? p.k_c : 1 / (1 / p.k_c + 1 / p.k_w);
    var rp = range(pen.concat([0]), 0.5), rf = range(F.concat([0]), 1);
    var A = axes(g, c, rp[0], rp[1], rf[0], rf[1], "penetration (mm)", "force (N)");
    // slope guide: the rendered stiffness k_c (in series with a spring wall)
    g.save(); g.beginPath(); g.rect(A.L, A.Tp, A.w, A.h); g.clip();
    g.strokeStyle = COLORS.bound; g.setLineDash([4, 3]); g.beginPath();
    g.moveTo(A.fx(rp[0]), A.fy(k * rp[0] * 1e-3)); g.lineTo(A.fx(rp[1]), A.fy(k * rp[1] * 1e-3)); g.stroke(); g.setLineDash([]);
    g.strokeStyle = COLORS.force; g.beginPath();
    for (var i = 0; i < H.length; i++) { var x = A.fx(pen[i]), y = A.fy(F[i]); if (i) g.lineTo(x, y); else g.moveTo(x, y); }
    g.stroke(); g.restore();
    g.fillStyle = COLORS.bound; g.fillText("dashed: slope " + fmt(k) + " N/m (rendered stiffness)", A.L, 14);
  };

  // Round tick values in [lo, hi], about n of them.
  function niceTicks(lo, hi, n) {
    var raw = (hi - lo) / n, p = Math.pow(10, Math.floor(Math.log10(raw))), r = raw / p;
    var step = (r <= 1 ? 1 : r <= 2 ? 2 : r <= 5 ? 5 : 10) * p, out = [];
    for (var v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push(v);
    return out;
  }
  function fmtTick(v) { return Math.abs(v) >= 1000 ? (v / 1000) + "k" : String(Math.round(v * 100) / 100); }

  App.prototype.mapGeom = function () {
    var c = this.map, L = 52, B = 38, Tp = 8, R = 10;
    var nk = this.data.kappa.length, nb = this.data.beta.length;
    var w = c._w - L - R, h = c._h - Tp - B;
    return {x0: L, y0: Tp + h, cw: w / nk, ch: h / nb, w: w, h: h, Tp: Tp};
  };

  // Map coordinates (css px) of a coupling in the grid's units (k_c T/b, b_c/b).
  App.prototype.mapXY = function (kap, bet) {
    var d = this.data, G = this.mapGeom();
    var kap0 = d.kappa[0], dk = d.kappa[1] - d.kappa[0], bet0 = d.beta[0], db = d.beta[1] - d.beta[0];
    return [G.x0 + ((kap - kap0) / dk + 0.5) * G.cw, G.y0 - ((bet - bet0) / db + 0.5) * G.ch];
  };

  // Where the bound's stiffest coupling is drawn: clicking within 9 px of it selects it.
  App.prototype.bestDot = function () {
    var d = this.data, bc = d.best_by_T[this.iT], T = d.T[this.iT];
    return this.mapXY(bc.k_c * T / d.b, bc.b_c / d.b);
  };

  App.prototype.drawMap = function () {
    var c = this.map, g = ctx2d(c), d = this.data, G = this.mapGeom();
    var nk = d.kappa.length, nb = d.beta.length, rates = this.rates[this.key()], ok = d.bound[this.iT].ok;
    var T = d.T[this.iT];
    for (var j = 0; j < nb; j++) {
      for (var i = 0; i < nk; i++) {
        g.fillStyle = COLORS[rateClass(rates[j * nk + i])];
        g.fillRect(G.x0 + i * G.cw, G.y0 - (j + 1) * G.ch, Math.ceil(G.cw), Math.ceil(G.ch));
      }
    }
    // the region the bound (12) admits, outlined cell by cell
    g.fillStyle = "rgba(31, 78, 156, 0.35)";
    for (j = 0; j < nb; j++) for (i = 0; i < nk; i++) {
      if (ok[j * nk + i] === "1") g.fillRect(G.x0 + i * G.cw, G.y0 - (j + 1) * G.ch, Math.ceil(G.cw), Math.ceil(G.ch));
    }
    // the bound's exact edge k_c_max(b_c), from design_impedance on a fine b_c grid
    var edge = d.edge, kap0 = d.kappa[0], dk = d.kappa[1] - d.kappa[0], bet0 = d.beta[0], db = d.beta[1] - d.beta[0];
    var px = function (kap) { return G.x0 + ((kap - kap0) / dk + 0.5) * G.cw; };
    var py = function (bet) { return G.y0 - ((bet - bet0) / db + 0.5) * G.ch; };
    g.strokeStyle = COLORS.bound; g.lineWidth = 2; g.beginPath();
    for (i = 0; i < edge.beta.length; i++) {
      var X = px(edge.kappa_max[i]), Y = py(edge.beta[i]);
      if (i) g.lineTo(X, Y); else g.moveTo(X, Y);
    }
    for (i = edge.beta.length - 1; i >= 0; i--) g.lineTo(px(edge.kappa_min[i]), py(edge.beta[i]));
    g.stroke(); g.lineWidth = 1;
    // stiffest coupling of the bound (max_stiffness_coupling)
    var dot = this.bestDot();
    g.fillStyle = COLORS.bound; g.beginPath(); g.arc(dot[0], dot[1], 5, 0, 2 * Math.PI); g.fill();
    // operating point
    var ox = this.best ? dot[0] : G.x0 + (this.ik + 0.5) * G.cw, oy = this.best ? dot[1] : G.y0 - (this.ib + 0.5) * G.ch;
    g.strokeStyle = "#000"; g.lineWidth = 2; g.beginPath(); g.arc(ox, oy, 6, 0, 2 * Math.PI); g.stroke();
    g.beginPath(); g.moveTo(ox - 9, oy); g.lineTo(ox + 9, oy); g.moveTo(ox, oy - 9); g.lineTo(ox, oy + 9); g.stroke();
    g.lineWidth = 1;
    g.fillStyle = COLORS.text;
    // ticks: k_c in N/m along the bottom, b_c in N s/m up the left, at round values
    var self = this, kLo = d.kappa[0] * d.b / T, kHi = d.kappa[nk - 1] * d.b / T;
    var bLo = d.beta[0] * d.b, bHi = d.beta[nb - 1] * d.b;
    g.strokeStyle = "#555"; g.textAlign = "center";
    niceTicks(kLo, kHi, Math.max(2, Math.floor(G.w / 70))).forEach(function (k) {
      var X = self.mapXY(k * T / d.b, d.beta[0])[0];
      g.beginPath(); g.moveTo(X, G.y0); g.lineTo(X, G.y0 + 5); g.stroke();
      g.fillText(fmtTick(k), X, G.y0 + 17);
    });
    g.fillText("k_c (N/m)", G.x0 + G.w / 2, c._h - 4);
    g.textAlign = "right";
    niceTicks(bLo, bHi, Math.max(2, Math.floor(G.h / 40))).forEach(function (bb) {
      var Y = self.mapXY(d.kappa[0], bb / d.b)[1];
      g.beginPath(); g.moveTo(G.x0 - 5, Y); g.lineTo(G.x0, Y); g.stroke();
      g.fillText(fmtTick(bb), G.x0 - 7, Y + 4);
    });
    g.textAlign = "center";
    g.save(); g.translate(13, G.Tp + G.h / 2); g.rotate(-Math.PI / 2); g.fillText("b_c (N s/m)", 0, 0); g.restore();
    g.textAlign = "left";

  };

  function start() {
    var root = document.getElementById("twoport-toy");
    var src = document.getElementById("twoport-toy-data");
    if (!root || !src) return;
    var app = new App(root, JSON.parse(src.textContent));
    window.twoportToy.app = app;
    root.setAttribute("data-ready", "1");
  }

  window.twoportToy = {simulate: simulate, expm3: expm3, plant: plant, Loop: Loop, MAX_SAMPLES: MAX_SAMPLES,
                       F_MAX: F_MAX, pyFloat: pyFloat, pyG6: pyG6};
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
