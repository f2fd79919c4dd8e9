// kane viewer: draws the scene embedded as JSON in #kane-data on a 2D canvas.
// Painter's algorithm over flat-shaded faces, the same perspective projection
// and draw order as kane::visual's GIF renderer (see src/visual/scene.rs);
// contact points and force arrows are drawn over the bodies (see draw.rs).
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("kane-data").textContent);
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const bar = document.getElementById("bar");
  const playBtn = document.getElementById("play");
  const slider = document.getElementById("time");
  const label = document.getElementById("label");
  const speedSel = document.getElementById("speed");
  const trailBox = document.getElementById("trail");
  const contactBox = document.getElementById("contacts");
  const fscaleSel = document.getElementById("fscale");
  const C = D.contacts;
  let fscale = 1;
  const nb = D.names.length, nf = D.times.length;
  const t0 = D.times[0], t1 = D.times[nf - 1];
  const cam = Object.assign({}, D.camera);
  let t = t0, playing = D.autoplay, lastWall = null, dirty = true;
  let speed = D.speed;

  // --- vectors and quaternions (w, x, y, z) ---
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const unit = (a) => mul(a, 1 / Math.sqrt(dot(a, a)));
  function rotate(q, v) {
    const u = [q[1], q[2], q[3]], c1 = cross(u, v), c2 = cross(u, c1);
    return add(v, mul(add(mul(c1, q[0]), c2), 2));
  }
  function qmul(a, b) {
    return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
      a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
      a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
      a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
  }
  // A pose is {p, q}; compose(A, B) maps B's frame through A.
  const compose = (A, B) => ({ p: add(A.p, rotate(A.q, B.p)), q: qmul(A.q, B.q) });
  const apply = (A, v) => add(A.p, rotate(A.q, v));

  // --- time: the frames around t and the weight of the later one ---
  function bracket(tt) {
    if (nf === 1 || !(tt > t0)) return [0, 0, 0];
    if (tt >= t1) return [nf - 1, nf - 1, 0];
    let lo = 0, hi = nf - 1; // times[lo] <= tt < times[hi]
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (D.times[mid] <= tt) lo = mid; else hi = mid;
    }
    return [lo, hi, (tt - D.times[lo]) / (D.times[hi] - D.times[lo])];
  }
  function poseAt(i, j, s, k) {
    const a = (i * nb + k) * 7, b = (j * nb + k) * 7, P = D.poses;
    if (s === 0) return { p: [P[a], P[a + 1], P[a + 2]], q: [P[a + 3], P[a + 4], P[a + 5], P[a + 6]] };
    const p = [0, 1, 2].map((m) => P[a + m] * (1 - s) + P[b + m] * s);
    const q = [3, 4, 5, 6].map((m) => P[a + m] * (1 - s) + P[b + m] * s);
    const n = Math.hypot(q[0], q[1], q[2], q[3]);
    return { p: p, q: q.map((x) => x / n) };
  }

  // --- camera: eye on a sphere about the view centre, E's z up ---
  function basis() {
    const ce = Math.cos(cam.elevation), se = Math.sin(cam.elevation);
    const back = [ce * Math.cos(cam.azimuth), ce * Math.sin(cam.azimuth), se];
    const f = mul(back, -1), r = unit(cross(f, [0, 0, 1])), u = cross(r, f);
    const focal = 0.5 * canvas.height / Math.tan(0.5 * cam.fov);
    const light = unit(add(add(mul(r, -0.4), mul(u, 0.6)), mul(f, -0.7)));
    return { eye: mul(back, cam.distance), r: r, u: u, f: f, focal: focal, light: light };
  }
  function project(B, p) {
    const rel = sub(p, B.eye), d = dot(rel, B.f);
    if (!(d > 1e-3 * cam.distance)) return null;
    return [0.5 * canvas.width + B.focal * dot(rel, B.r) / d,
      0.5 * canvas.height - B.focal * dot(rel, B.u) / d, d];
  }
  function shade(hex, k) {
    const c = [1, 3, 5].map((m) => Math.min(255, Math.round(parseInt(hex.substr(m, 2), 16) * k)));
    return "rgb(" + c.join(",") + ")";
  }
  const lit = (B, n) => 0.45 + 0.55 * Math.max(0, dot(n, B.light));

  // --- primitives: {d: depth, kind, ...}, drawn far to near ---
  function polygon(B, out, pts, n, centre, color, stroke) {
    if (dot(n, sub(B.eye, centre)) <= 0) return; // facing away
    const c = project(B, centre);
    const xy = pts.map((p) => project(B, p));
    if (!c || xy.some((x) => !x)) return;
    const k = lit(B, n);
    out.push({ d: c[2], kind: "poly", xy: xy, fill: shade(color, k), stroke: stroke ? shade(color, 0.6 * k) : null });
  }
  function boxPrims(B, out, T, v) {
    const h = mul(v.s, 0.5);
    for (let a = 0; a < 3; a++) {
      const b = (a + 1) % 3, c = (a + 2) % 3;
      for (const sg of [-1, 1]) {
        const pts = [[-1, -1], [1, -1], [1, 1], [-1, 1]].map((e) => {
          const x = [0, 0, 0];
          x[a] = sg * h[a]; x[b] = e[0] * h[b]; x[c] = e[1] * h[c];
          return apply(T, x);
        });
        const nl = [0, 0, 0]; nl[a] = sg;
        const cl = [0, 0, 0]; cl[a] = sg * h[a];
        polygon(B, out, pts, rotate(T.q, nl), apply(T, cl), v.c, true);
      }
    }
  }
  function cylinderPrims(B, out, T, v) {
    const N = 24, hl = 0.5 * v.l, ring = [];
    for (let m = 0; m < N; m++) {
      const a = 2 * Math.PI * m / N;
      ring.push([v.r * Math.cos(a), v.r * Math.sin(a)]);
    }
    for (let m = 0; m < N; m++) {
      const p = ring[m], q = ring[(m + 1) % N], a = 2 * Math.PI * (m + 0.5) / N;
      const pts = [[p[0], p[1], -hl], [q[0], q[1], -hl], [q[0], q[1], hl], [p[0], p[1], hl]].map((x) => apply(T, x));
      const rc = v.r * Math.cos(Math.PI / N);
      polygon(B, out, pts, rotate(T.q, [Math.cos(a), Math.sin(a), 0]), apply(T, [rc * Math.cos(a), rc * Math.sin(a), 0]), v.c, false);
    }
    for (const sg of [-1, 1]) {
      const pts = ring.map((p) => apply(T, [p[0], p[1], sg * hl]));
      polygon(B, out, pts, rotate(T.q, [0, 0, sg]), apply(T, [0, 0, sg * hl]), v.c, true);
    }
  }
  function line(B, out, a, b, width, color) {
    const pa = project(B, a), pb = project(B, b), pm = project(B, mul(add(a, b), 0.5));
    if (!pa || !pb || !pm) return;
    out.push({ d: pm[2], kind: "line", xy: [pa, pb], width: width, stroke: color });
  }
  function rodPrims(B, out, T, v) {
    const a = apply(T, [0, 0, -0.5 * v.l]), b = apply(T, [0, 0, 0.5 * v.l]);
    const pm = project(B, T.p);
    if (!pm) return;
    line(B, out, a, b, Math.max(1.5, 2 * v.r * B.focal / pm[2]), shade(v.c, 0.85));
  }
  function spherePrims(B, out, T, v) {
    const c = project(B, T.p);
    if (!c) return;
    // Sorted by its nearest point, so that a rod ending at its centre is drawn under it.
    out.push({ d: c[2] - v.r, kind: "disc", xy: [c], radius: B.focal * v.r / c[2], fill: shade(v.c, 0.9), stroke: shade(v.c, 0.6) });
  }
  const builders = { box: boxPrims, cyl: cylinderPrims, rod: rodPrims, sph: spherePrims };

  function draw() {
    const W = canvas.width, H = canvas.height, B = basis();
    const [i, j, s] = bracket(t);
    ctx.fillStyle = D.background;
    ctx.fillRect(0, 0, W, H);
    if (D.trail && trailBox.checked) {
      ctx.strokeStyle = D.trailColor;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      let first = true;
      const point = (m) => [D.trail[3 * m], D.trail[3 * m + 1], D.trail[3 * m + 2]];
      const cur = add(mul(point(i), 1 - s), mul(point(j), s));
      for (let m = 0; m <= i + 1; m++) {
        const xy = project(B, m <= i ? point(m) : cur);
        if (!xy) { first = true; continue; }
        if (first) ctx.moveTo(xy[0], xy[1]); else ctx.lineTo(xy[0], xy[1]);
        first = false;
      }
      ctx.stroke();
    }
    const prims = [];
    if (D.axes > 0) {
      const colors = ["#d62728", "#2ca02c", "#1f77b4"];
      for (let a = 0; a < 3; a++) {
        const e = [0, 0, 0]; e[a] = D.axes;
        line(B, prims, [0, 0, 0], e, 2, colors[a]);
      }
    }
    for (let k = 0; k < nb; k++) {
      const P = poseAt(i, j, s, k);
      for (const v of D.visuals[k]) {
        const T = compose(P, { p: v.p.slice(0, 3), q: v.p.slice(3) });
        builders[v.k](B, prims, T, v);
      }
    }
    prims.sort((a, b) => b.d - a.d); // far first; stable for equal depths
    for (const p of prims) {
      ctx.beginPath();
      if (p.kind === "disc") {
        ctx.arc(p.xy[0][0], p.xy[0][1], p.radius, 0, 2 * Math.PI);
      } else {
        ctx.moveTo(p.xy[0][0], p.xy[0][1]);
        for (const q of p.xy.slice(1)) ctx.lineTo(q[0], q[1]);
      }
      if (p.kind === "line") {
        ctx.lineWidth = p.width;
        ctx.lineCap = "round";
        ctx.strokeStyle = p.stroke;
        ctx.stroke();
        continue;
      }
      ctx.closePath();
      ctx.fillStyle = p.fill;
      ctx.fill();
      ctx.lineWidth = 1;
      ctx.strokeStyle = p.stroke || p.fill;
      ctx.stroke();
    }
    document.body.dataset.arrows = String(contactsOverlay(B, s < 0.5 ? i : j));
    if (D.axes > 0) {
      ctx.font = "12px sans-serif";
      ["x", "y", "z"].forEach((name, a) => {
        const e = [0, 0, 0]; e[a] = 1.12 * D.axes;
        const xy = project(B, e);
        if (xy) { ctx.fillStyle = "#333"; ctx.fillText(name, xy[0] - 3, xy[1] + 4); }
      });
    }
    legend();
    label.textContent = "t = " + t.toFixed(2) + " s / " + t1.toFixed(2) + " s";
    slider.value = String(t);
    document.body.dataset.frame = String(s < 0.5 ? i : j);
    document.body.dataset.t = t.toFixed(6);
  }
  // --- contacts of the nearest frame, over the bodies (as draw.rs) ---
  // Returns the number of arrows drawn.
  function contactsOverlay(B, frame) {
    if (!contactBox.checked) return 0;
    const a = C.start[frame], b = frame + 1 < nf ? C.start[frame + 1] : C.p.length / 3;
    const vec = (X, m) => [X[3 * m], X[3 * m + 1], X[3 * m + 2]];
    let arrows = 0;
    for (let m = a; m < b; m++) {
      const p = vec(C.p, m), pa = project(B, p);
      const pb = project(B, add(p, mul(vec(C.f, m), C.scale * fscale)));
      if (pa && pb && arrow(pa, pb)) arrows++;
    }
    ctx.fillStyle = C.pointColor;
    for (let m = a; m < b; m++) {
      const xy = project(B, vec(C.p, m));
      if (!xy) continue;
      ctx.beginPath();
      ctx.arc(xy[0], xy[1], 4, 0, 2 * Math.PI);
      ctx.fill();
    }
    return arrows;
  }
  // Shaft to the head's base, head of length min(10, 0.4 |b - a|) px and half-width half that.
  function arrow(a, b) {
    const dx = b[0] - a[0], dy = b[1] - a[1], len = Math.hypot(dx, dy);
    if (!(len >= 1)) return false;
    const ux = dx / len, uy = dy / len, h = Math.min(10, 0.4 * len);
    const base = [b[0] - h * ux, b[1] - h * uy], px = -uy * 0.5 * h, py = ux * 0.5 * h;
    ctx.strokeStyle = C.forceColor;
    ctx.fillStyle = C.forceColor;
    ctx.lineWidth = 2;
    ctx.lineCap = "round";
    ctx.beginPath();
    ctx.moveTo(a[0], a[1]);
    ctx.lineTo(base[0], base[1]);
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(b[0], b[1]);
    ctx.lineTo(base[0] + px, base[1] + py);
    ctx.lineTo(base[0] - px, base[1] - py);
    ctx.closePath();
    ctx.fill();
    return true;
  }
  function legend() {
    ctx.font = "13px sans-serif";
    ctx.fillStyle = "#222";
    ctx.fillText(D.title, 10, 18);
    D.names.forEach((name, k) => {
      if (!D.visuals[k].length) return;
      ctx.fillStyle = D.visuals[k][0].c;
      ctx.fillRect(10, 28 + 16 * k, 10, 10);
      ctx.fillStyle = "#222";
      ctx.fillText(name, 26, 37 + 16 * k);
    });
  }

  // --- controls ---
  function setPlaying(on) {
    playing = on;
    playBtn.textContent = on ? "pause" : "play";
    lastWall = null;
    if (on) requestAnimationFrame(tick);
  }
  function tick(now) {
    if (playing) {
      if (lastWall !== null) {
        t += (now - lastWall) / 1000 * speed;
        if (t > t1) t = t0 + (t - t1) % Math.max(t1 - t0, 1e-300);
      }
      lastWall = now;
      dirty = true;
    }
    if (dirty) { draw(); dirty = false; }
    if (playing) requestAnimationFrame(tick);
  }
  const redraw = () => { if (!playing) { draw(); dirty = false; } else dirty = true; };
  function resize() {
    canvas.width = Math.max(1, window.innerWidth);
    canvas.height = Math.max(1, window.innerHeight - bar.offsetHeight);
    redraw();
  }
  slider.min = String(t0);
  slider.max = String(t1);
  slider.step = String((t1 - t0) / 10000 || 1);
  slider.addEventListener("input", () => { t = parseFloat(slider.value); redraw(); });
  playBtn.addEventListener("click", () => setPlaying(!playing));
  for (const x of [0.1, 0.25, 0.5, 1, 2, 5, 10, 20, 50, 100, speed].sort((a, b) => a - b)) {
    if ([...speedSel.options].some((o) => parseFloat(o.value) === x)) continue;
    const o = document.createElement("option");
    o.value = String(x);
    o.textContent = x + "\u00d7";
    o.selected = x === speed;
    speedSel.appendChild(o);
  }
  speedSel.addEventListener("change", () => { speed = parseFloat(speedSel.value); });
  if (D.trail) trailBox.addEventListener("change", redraw);
  else trailBox.parentNode.style.display = "none";
  for (const x of [0.25, 0.5, 1, 2, 4]) {
    const o = document.createElement("option");
    o.value = String(x);
    o.textContent = x + "\u00d7";
    o.selected = x === 1;
    fscaleSel.appendChild(o);
  }
  contactBox.checked = C.show;
  if (C.p.length) {
    contactBox.addEventListener("change", redraw);
    fscaleSel.addEventListener("change", () => { fscale = parseFloat(fscaleSel.value); redraw(); });
  } else {
    contactBox.checked = false;
    document.getElementById("contactControls").style.display = "none";
  }
  document.getElementById("reset").addEventListener("click", () => { Object.assign(cam, D.camera); redraw(); });
  let drag = null;
  canvas.addEventListener("pointerdown", (e) => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    cam.azimuth -= 0.01 * (e.clientX - drag[0]);
    cam.elevation = Math.max(-1.55, Math.min(1.55, cam.elevation + 0.01 * (e.clientY - drag[1])));
    drag = [e.clientX, e.clientY];
    redraw();
  });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    cam.distance *= Math.exp(0.001 * e.deltaY);
    redraw();
  }, { passive: false });
  window.addEventListener("keydown", (e) => {
    if (e.key === " " && e.target === document.body) { e.preventDefault(); setPlaying(!playing); }
  });
  window.addEventListener("resize", resize);

  // The address may pick a time and pause: viewer.html#t=12.5&paused.
  // `slider=F` then moves the slider to the fraction F of the span as a drag
  // would (an input event), which the browser test uses.
  const args = new URLSearchParams(location.hash.slice(1));
  if (args.has("t")) t = Math.min(t1, Math.max(t0, parseFloat(args.get("t")) || t0));
  if (args.has("paused")) playing = false;
  // contacts=0 hides the contacts, contacts=1 shows them; fscale=F picks an arrow scale.
  if (args.has("contacts") && C.p.length) contactBox.checked = args.get("contacts") !== "0";
  if (args.has("fscale")) {
    fscaleSel.value = args.get("fscale");
    fscale = parseFloat(fscaleSel.value) || 1;
  }
  resize();
  setPlaying(playing);
  draw();
  if (args.has("slider")) {
    slider.value = String(t0 + parseFloat(args.get("slider")) * (t1 - t0));
    slider.dispatchEvent(new Event("input"));
  }
  document.body.dataset.ready = "1";
})();
