// kinspline view: the player of one self-contained page (see viewer/README.md).
// The data arrive as JSON in the page's application/json script element #kinspline-data; every text
// from the input reaches the page through textContent or <option> text, never as markup.
(function () {
  'use strict';

  // ---------------------------------------------------------------- data
  const timings = { start: performance.now() };
  const DATA = JSON.parse(document.getElementById('kinspline-data').textContent);

  if (new Uint8Array(new Uint16Array([1]).buffer)[0] !== 1) {
    throw new Error('kinspline view needs a little-endian platform (the data are little-endian floats)');
  }

  /** Bytes of a base64 text. */
  function bytes(b64) {
    const bin = atob(b64);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out.buffer;
  }
  const f32 = (b64) => new Float32Array(bytes(b64));
  const f64 = (b64) => new Float64Array(bytes(b64));

  // Frame layout written by crates/kinspline-cli/src/cmd_view.rs.
  const FRAME = 11; // t - t0, d (3), n (3), phi, Q_L (3)
  const KEY = 7; // x, y, z, qw, qx, qy, qz
  const GOLD = 8; // t - t0, x, y, z, qw, qx, qy, qz

  // Body colours (paths, axes, legend): none of them the red, green and blue of the key triads
  // or the grey of the interpolation.
  const PALETTE = ['#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2', '#bcbd22', '#393b79',
    '#637939', '#843c39', '#7b4173', '#3182bd', '#e6550d'];
  const XYZ = ['#d62728', '#2ca02c', '#1f77b4']; // the paper's Fig. 2 key triads: x red, y green, z blue
  const INTERPOLATED = '#a0a0a0';
  const TRAIL = '#d4d4d4';
  const GOLD_COLOUR = '#b8860b';

  const bodies = DATA.bodies.map((b, index) => {
    const frames = f32(b.frames);
    const times = new Float64Array(b.frameCount);
    for (let i = 0; i < b.frameCount; i++) times[i] = b.t0 + frames[i * FRAME];
    const gold = b.gold ? { count: b.gold.count, frames: f32(b.gold.frames) } : null;
    let goldTimes = null;
    if (gold) {
      goldTimes = new Float64Array(gold.count);
      for (let i = 0; i < gold.count; i++) goldTimes[i] = b.t0 + gold.frames[i * GOLD];
    }
    return {
      index,
      name: b.name === null ? '(body)' : String(b.name),
      colour: PALETTE[index % PALETTE.length],
      keyTimes: f64(b.keyTimes),
      keys: f32(b.keys),
      keyCount: b.keyCount,
      reference: b.reference,
      frames,
      times,
      gold,
      goldTimes,
      visible: true,
    };
  });

  timings.decoded = performance.now();
  const markers = DATA.markers ? {
    labels: DATA.markers.labels,
    clusters: DATA.markers.clusters.map((c, i) => ({ name: String(c.name), markers: c.markers, colour: PALETTE[(i + 3) % PALETTE.length], visible: true })),
    times: (() => {
      const rel = f32(DATA.markers.times);
      const t = new Float64Array(rel.length);
      for (let i = 0; i < rel.length; i++) t[i] = DATA.markers.t0 + rel[i];
      return t;
    })(),
    positions: f32(DATA.markers.positions),
    file: String(DATA.markers.file),
  } : null;

  const LAYERS = [
    { id: 'keys', label: 'Keys (coloured triads)', on: true },
    { id: 'interpolation', label: 'Interpolation (grey triad)', on: true },
    { id: 'trail', label: 'Ghost trail', on: false },
    { id: 'path', label: 'Origin path', on: true },
    { id: 'axes', label: 'Helical axis', on: true },
    { id: 'gold', label: 'Gold standard', on: true, when: () => bodies.some((b) => b.gold) },
    { id: 'markers', label: 'Markers', on: true, when: () => markers !== null },
  ];
  const layerOn = {};
  LAYERS.forEach((l) => { layerOn[l.id] = l.on; });

  // ---------------------------------------------------------------- small math
  // Quaternions are [w, x, y, z]; poses map body to global coordinates, x_g = R x_b + d.
  function qmul(a, b) {
    return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
      a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
      a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
      a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
  }
  function qrot(q, v) {
    const [w, x, y, z] = q;
    const tx = 2 * (y * v[2] - z * v[1]), ty = 2 * (z * v[0] - x * v[2]), tz = 2 * (x * v[1] - y * v[0]);
    return [v[0] + w * tx + y * tz - z * ty, v[1] + w * ty + z * tx - x * tz, v[2] + w * tz + x * ty - y * tx];
  }
  function qaxis(n, phi) {
    const s = Math.sin(phi / 2);
    return [Math.cos(phi / 2), n[0] * s, n[1] * s, n[2] * s];
  }
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => Math.hypot(a[0], a[1], a[2]);
  const unit = (a) => scale(a, 1 / (norm(a) || 1));

  // Column-major 4x4 matrices (as WebGL expects).
  function mat4Mul(a, b) {
    const o = new Float32Array(16);
    for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
      o[c * 4 + r] = s;
    }
    return o;
  }
  function lookAt(eye, target, up) {
    const f = unit(sub(target, eye)), s = unit(cross(f, up)), u = cross(s, f);
    return new Float32Array([s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0,
      -dot(s, eye), -dot(u, eye), dot(f, eye), 1]);
  }
  function perspective(fovy, aspect, near, far) {
    const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
    return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0]);
  }
  function orthographic(halfW, halfH, near, far) {
    const nf = 1 / (near - far);
    return new Float32Array([1 / halfW, 0, 0, 0, 0, 1 / halfH, 0, 0, 0, 0, 2 * nf, 0, 0, 0, (far + near) * nf, 1]);
  }
  function rgba(hex, alpha) {
    const v = parseInt(hex.slice(1), 16);
    return [(v >> 16 & 255) / 255, (v >> 8 & 255) / 255, (v & 255) / 255, alpha === undefined ? 1 : alpha];
  }

  // ---------------------------------------------------------------- poses of the data
  /** Index of the frame nearest to p in a sorted array of times, or -1 outside [first, last]. */
  function nearest(times, p) {
    const n = times.length;
    if (n === 0 || p < times[0] - 1e-9 * Math.abs(times[0] || 1) || p > times[n - 1] + 1e-9 * Math.abs(times[n - 1] || 1)) return -1;
    let lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= p) lo = mid; else hi = mid;
    }
    return p - times[lo] <= times[hi] - p ? lo : hi;
  }
  /** Interpolated frame i of body b: pose and helical axis (relative to the reference). */
  function frameOf(b, i) {
    const f = b.frames, o = i * FRAME;
    const d = [f[o + 1], f[o + 2], f[o + 3]];
    const n = [f[o + 4], f[o + 5], f[o + 6]];
    const phi = f[o + 7];
    const ql = [f[o + 8], f[o + 9], f[o + 10]];
    // The rotation: R = R(n, phi) R_ref, since the axis is that of T T_ref^-1.
    const ref = b.reference;
    const qRel = qaxis(n, phi);
    const q = qmul(qRel, [ref[3], ref[4], ref[5], ref[6]]);
    // t_ham = n . d_rel, d_rel = d - R_rel d_ref (Spoor & Veldpaus 1980, as helical_axis.rs).
    const dRel = sub(d, qrot(qRel, [ref[0], ref[1], ref[2]]));
    return { t: b.times[i], d, q, n, phi, ql, tHam: dot(n, dRel), wellConditioned: Math.abs(phi) >= DATA.axisMinAngle };
  }
  function keyPose(b, k) {
    const o = k * KEY, f = b.keys;
    return { d: [f[o], f[o + 1], f[o + 2]], q: [f[o + 3], f[o + 4], f[o + 5], f[o + 6]] };
  }
  function goldPose(b, i) {
    const o = i * GOLD, f = b.gold.frames;
    return { d: [f[o + 1], f[o + 2], f[o + 3]], q: [f[o + 4], f[o + 5], f[o + 6], f[o + 7]] };
  }
  function markerAt(m, frame, col) {
    const o = (frame * m.labels.length + col) * 3, p = m.positions;
    return Number.isFinite(p[o]) ? [p[o], p[o + 1], p[o + 2]] : null;
  }

  // Scene extent: every position drawn.
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  function grow(x, y, z) {
    if (!Number.isFinite(x + y + z)) return;
    lo[0] = Math.min(lo[0], x); lo[1] = Math.min(lo[1], y); lo[2] = Math.min(lo[2], z);
    hi[0] = Math.max(hi[0], x); hi[1] = Math.max(hi[1], y); hi[2] = Math.max(hi[2], z);
  }
  for (const b of bodies) {
    for (let i = 0; i < b.times.length; i++) grow(b.frames[i * FRAME + 1], b.frames[i * FRAME + 2], b.frames[i * FRAME + 3]);
    for (let k = 0; k < b.keyCount; k++) grow(b.keys[k * KEY], b.keys[k * KEY + 1], b.keys[k * KEY + 2]);
  }
  if (markers) for (let i = 0; i < markers.positions.length; i += 3) grow(markers.positions[i], markers.positions[i + 1], markers.positions[i + 2]);
  if (!Number.isFinite(lo[0])) { lo.fill(-1); hi.fill(1); }
  const centre = scale(add(lo, hi), 0.5);
  const extent = Math.max(norm(sub(hi, lo)), 1e-9);
  const TRIAD = DATA.triad || 0.06 * extent;
  const AXIS_HALF = 0.3 * extent;

  // Parameter range: all bodies (and the markers).
  let tMin = Infinity, tMax = -Infinity;
  for (const b of bodies) { tMin = Math.min(tMin, b.times[0], b.keyTimes[0]); tMax = Math.max(tMax, b.times[b.times.length - 1], b.keyTimes[b.keyCount - 1]); }
  const keyTimes = [...new Set(bodies.flatMap((b) => Array.from(b.keyTimes)))].sort((a, b) => a - b);

  // ---------------------------------------------------------------- WebGL2 renderer
  const canvas = document.getElementById('scene');
  const gl = canvas.getContext('webgl2', { antialias: true, preserveDrawingBuffer: true, alpha: false });
  if (!gl) {
    const m = document.getElementById('message');
    m.hidden = false;
    m.textContent = 'This browser has no WebGL2: kinspline view cannot draw the scene.';
    throw new Error('WebGL2 is not available');
  }

  function program(vs, fs) {
    const p = gl.createProgram();
    for (const [type, src] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
      const s = gl.createShader(type);
      gl.shaderSource(s, src);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
      gl.attachShader(p, s);
    }
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
    return p;
  }

  // Thick lines: one screen-aligned quad per segment (instanced), width in CSS pixels.
  const lineProgram = program(`#version 300 es
    in vec2 corner; in vec3 a; in vec3 b; in vec4 colour;
    uniform mat4 viewProj; uniform vec2 viewport; uniform float width;
    out vec4 vColour;
    void main() {
      vec4 ca = viewProj * vec4(a, 1.0), cb = viewProj * vec4(b, 1.0);
      vec2 sa = ca.xy / ca.w * viewport, sb = cb.xy / cb.w * viewport;
      vec2 dir = sb - sa;
      float len = length(dir);
      dir = len > 1e-6 ? dir / len : vec2(1.0, 0.0);
      vec4 c = corner.x < 0.5 ? ca : cb;
      vec2 offset = vec2(-dir.y, dir.x) * corner.y * width / viewport * c.w;
      gl_Position = c + vec4(offset, 0.0, 0.0);
      vColour = colour;
    }`, `#version 300 es
    precision mediump float;
    in vec4 vColour; out vec4 outColour;
    void main() { outColour = vColour; }`);
  const pointProgram = program(`#version 300 es
    in vec3 a; in vec4 colour;
    uniform mat4 viewProj; uniform float size;
    out vec4 vColour;
    void main() { gl_Position = viewProj * vec4(a, 1.0); gl_PointSize = size; vColour = colour; }`, `#version 300 es
    precision mediump float;
    in vec4 vColour; out vec4 outColour;
    void main() { if (length(gl_PointCoord - 0.5) > 0.5) discard; outColour = vColour; }`);

  // Polylines (origin paths) and dashes (gold paths): one vertex per point, one pixel wide;
  // cheap even for 10^4 frames x 50 bodies under a software renderer.
  const stripProgram = program(`#version 300 es
    in vec3 a;
    uniform mat4 viewProj;
    void main() { gl_Position = viewProj * vec4(a, 1.0); }`, `#version 300 es
    precision mediump float;
    uniform vec4 colour; out vec4 outColour;
    void main() { outColour = colour; }`);

  /** Points on the GPU drawn as one line strip (mode LINE_STRIP) or as dashes (mode LINES). */
  class Polyline {
    constructor(points, colour, mode) {
      this.colour = colour;
      this.mode = mode;
      this.count = points.length / 3;
      this.vao = gl.createVertexArray();
      gl.bindVertexArray(this.vao);
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, points, gl.STATIC_DRAW);
      const loc = gl.getAttribLocation(stripProgram, 'a');
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
      gl.bindVertexArray(null);
    }
  }

  const cornerBuffer = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, cornerBuffer);
  gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([0, -1, 1, -1, 0, 1, 1, 1]), gl.STATIC_DRAW);

  /** A batch of segments (a, b, colour), or of points (a, colour), on the GPU. */
  class Batch {
    constructor(kind) { this.kind = kind; this.buffer = gl.createBuffer(); this.count = 0; this.vao = gl.createVertexArray(); this.setup(); }
    setup() {
      const p = this.kind === 'lines' ? lineProgram : pointProgram;
      gl.bindVertexArray(this.vao);
      if (this.kind === 'lines') {
        const c = gl.getAttribLocation(p, 'corner');
        gl.bindBuffer(gl.ARRAY_BUFFER, cornerBuffer);
        gl.enableVertexAttribArray(c);
        gl.vertexAttribPointer(c, 2, gl.FLOAT, false, 0, 0);
      }
      gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
      const stride = (this.kind === 'lines' ? 10 : 7) * 4;
      const attrs = this.kind === 'lines' ? [['a', 3, 0], ['b', 3, 12], ['colour', 4, 24]] : [['a', 3, 0], ['colour', 4, 12]];
      for (const [name, size, offset] of attrs) {
        const loc = gl.getAttribLocation(p, name);
        gl.enableVertexAttribArray(loc);
        gl.vertexAttribPointer(loc, size, gl.FLOAT, false, stride, offset);
        if (this.kind === 'lines') gl.vertexAttribDivisor(loc, 1);
      }
      gl.bindVertexArray(null);
    }
    upload(values, usage) {
      gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
      gl.bufferData(gl.ARRAY_BUFFER, values instanceof Float32Array ? values : new Float32Array(values), usage || gl.STATIC_DRAW);
      this.count = values.length / (this.kind === 'lines' ? 10 : 7);
      return this;
    }
  }
  function segment(out, a, b, colour) { out.push(a[0], a[1], a[2], b[0], b[1], b[2], colour[0], colour[1], colour[2], colour[3]); }
  function triad(out, pose, length, colours) {
    for (let k = 0; k < 3; k++) {
      const e = [0, 0, 0]; e[k] = length;
      segment(out, pose.d, add(pose.d, qrot(pose.q, e)), colours[k]);
    }
  }

  // Static geometry per body and layer, built once.
  const TRAIL_MAX = 60; // ghost triads per body at most, so that the trail stays readable
  // Points of a drawn origin path at most: finer than a screen's pixels along any path, and it
  // keeps 50 bodies x 10^4 frames quick to draw even for a software renderer (headless Chromium).
  const PATH_MAX = 2000;
  for (const b of bodies) {
    const keysOut = [], trailOut = [];
    const keyColours = XYZ.map((c) => rgba(c));
    for (let k = 0; k < b.keyCount; k++) triad(keysOut, keyPose(b, k), TRIAD, keyColours);
    // The origin path through every k-th frame and the last (PATH_MAX points at most).
    const k = Math.max(1, Math.ceil((b.times.length - 1) / (PATH_MAX - 1)));
    const along = [];
    for (let i = 0; i < b.times.length; i += k) along.push(i);
    if (along[along.length - 1] !== b.times.length - 1) along.push(b.times.length - 1);
    const path = new Float32Array(3 * along.length);
    along.forEach((i, j) => { for (let c = 0; c < 3; c++) path[3 * j + c] = b.frames[i * FRAME + 1 + c]; });
    const every = Math.max(1, Math.ceil(b.times.length / TRAIL_MAX));
    const trailColours = [0, 1, 2].map(() => rgba(TRAIL));
    for (let i = 0; i < b.times.length; i += every) triad(trailOut, frameOf(b, i), 0.6 * TRIAD, trailColours);
    // The gold path dashed: its poses in pairs, drawn as separate segments.
    const dashes = new Float32Array(b.gold ? 3 * 2 * Math.floor(b.gold.count / 2) : 0);
    for (let i = 0; i < dashes.length / 3; i++) for (let c = 0; c < 3; c++) dashes[3 * i + c] = b.gold.frames[i * GOLD + 1 + c];
    b.static = {
      keys: new Batch('lines').upload(keysOut),
      path: new Polyline(path, rgba(b.colour), gl.LINE_STRIP),
      trail: new Batch('lines').upload(trailOut),
      gold: new Polyline(dashes, rgba(GOLD_COLOUR, 0.75), gl.LINES),
    };
  }
  timings.built = performance.now();
  const dynamicLines = new Batch('lines');
  const dynamicPoints = new Batch('points');
  const goldLines = new Batch('lines');

  // ---------------------------------------------------------------- camera
  const FOV = 35 * Math.PI / 180;
  const camera = { target: centre.slice(), distance: 1, azimuth: 0, elevation: 0, ortho: false, up: DATA.up === 'z' ? 'z' : 'y' };
  const VIEWS = { front: [0, 0], side: [90, 0], top: [0, 89.9], iso: [45, 35.264] };
  function frameAxes() {
    // Right, towards-the-camera (front view) and up axes of the data's convention.
    return camera.up === 'z' ? { r: [1, 0, 0], f: [0, -1, 0], u: [0, 0, 1] } : { r: [1, 0, 0], f: [0, 0, 1], u: [0, 1, 0] };
  }
  function fit() { camera.target = centre.slice(); camera.distance = 0.6 * extent / Math.tan(FOV / 2); }
  function setView(name) { const [az, el] = VIEWS[name]; camera.azimuth = az * Math.PI / 180; camera.elevation = el * Math.PI / 180; render(); }
  function eye() {
    const { r, f, u } = frameAxes(), ce = Math.cos(camera.elevation);
    const dir = add(add(scale(f, ce * Math.cos(camera.azimuth)), scale(r, ce * Math.sin(camera.azimuth))), scale(u, Math.sin(camera.elevation)));
    return add(camera.target, scale(dir, camera.distance));
  }
  function viewProjection() {
    const w = canvas.width, h = canvas.height, aspect = w / Math.max(h, 1);
    const view = lookAt(eye(), camera.target, frameAxes().u);
    const near = camera.distance * 0.01, far = camera.distance * 10 + extent * 4;
    const halfH = camera.distance * Math.tan(FOV / 2);
    const proj = camera.ortho ? orthographic(halfH * aspect, halfH, -far, far) : perspective(FOV, aspect, near, far);
    return mat4Mul(proj, view);
  }

  // ---------------------------------------------------------------- state and drawing
  let parameter = tMin;
  let selected = 0;
  let playing = false;

  function dynamicGeometry() {
    const lines = [], points = [], gold = [];
    const grey = [0, 1, 2].map(() => rgba(INTERPOLATED));
    for (const b of bodies) {
      if (!b.visible) continue;
      const i = nearest(b.times, parameter);
      if (i >= 0) {
        const f = frameOf(b, i);
        if (layerOn.interpolation) triad(lines, f, TRIAD, grey);
        if (layerOn.axes && f.wellConditioned) {
          segment(lines, sub(f.ql, scale(f.n, AXIS_HALF)), add(f.ql, scale(f.n, AXIS_HALF)), rgba(b.colour));
        }
      }
      if (layerOn.gold && b.gold) {
        const g = nearest(b.goldTimes, parameter);
        if (g >= 0) triad(gold, goldPose(b, g), TRIAD, [0, 1, 2].map(() => rgba(GOLD_COLOUR, 0.45)));
      }
    }
    if (markers && layerOn.markers) {
      const frame = nearest(markers.times, parameter);
      if (frame >= 0) {
        for (const c of markers.clusters) {
          if (!c.visible) continue;
          const colour = rgba(c.colour);
          const at = c.markers.map((col) => markerAt(markers, frame, col));
          for (let x = 0; x < at.length; x++) {
            if (!at[x]) continue;
            points.push(at[x][0], at[x][1], at[x][2], ...colour);
            for (let y = x + 1; y < at.length; y++) if (at[y]) segment(lines, at[x], at[y], colour);
          }
        }
      }
    }
    return { lines, points, gold };
  }

  function resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(canvas.clientWidth * dpr)), h = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  }

  function drawLines(batch, vp, width) {
    if (!batch.count) return;
    gl.useProgram(lineProgram);
    gl.uniformMatrix4fv(gl.getUniformLocation(lineProgram, 'viewProj'), false, vp);
    gl.uniform2f(gl.getUniformLocation(lineProgram, 'viewport'), canvas.width / 2, canvas.height / 2);
    gl.uniform1f(gl.getUniformLocation(lineProgram, 'width'), width * (window.devicePixelRatio || 1) / 2);
    gl.bindVertexArray(batch.vao);
    gl.drawArraysInstanced(gl.TRIANGLE_STRIP, 0, 4, batch.count);
  }
  function drawPolyline(line, vp) {
    if (!line.count) return;
    gl.useProgram(stripProgram);
    gl.uniformMatrix4fv(gl.getUniformLocation(stripProgram, 'viewProj'), false, vp);
    gl.uniform4fv(gl.getUniformLocation(stripProgram, 'colour'), line.colour);
    gl.bindVertexArray(line.vao);
    gl.drawArrays(line.mode, 0, line.count);
  }
  function drawPoints(batch, vp, size) {
    if (!batch.count) return;
    gl.useProgram(pointProgram);
    gl.uniformMatrix4fv(gl.getUniformLocation(pointProgram, 'viewProj'), false, vp);
    gl.uniform1f(gl.getUniformLocation(pointProgram, 'size'), size * (window.devicePixelRatio || 1));
    gl.bindVertexArray(batch.vao);
    gl.drawArrays(gl.POINTS, 0, batch.count);
  }

  function render() {
    resize();
    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.clearColor(1, 1, 1, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.disable(gl.BLEND);
    gl.depthMask(true);
    const vp = viewProjection();
    for (const b of bodies) {
      if (!b.visible) continue;
      if (layerOn.path) drawPolyline(b.static.path, vp);
      if (layerOn.trail) drawLines(b.static.trail, vp, 1);
      if (layerOn.keys) drawLines(b.static.keys, vp, 3);
    }
    const dyn = dynamicGeometry();
    drawLines(dynamicLines.upload(dyn.lines, gl.DYNAMIC_DRAW), vp, 2.5);
    drawPoints(dynamicPoints.upload(dyn.points, gl.DYNAMIC_DRAW), vp, 8);
    // Translucent last: the gold standard, dashed path and current pose.
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.depthMask(false);
    if (layerOn.gold) for (const b of bodies) if (b.visible) drawPolyline(b.static.gold, vp);
    drawLines(goldLines.upload(dyn.gold, gl.DYNAMIC_DRAW), vp, 3);
    gl.depthMask(true);
    updateReadout();
  }

  // ---------------------------------------------------------------- page controls
  const $ = (id) => document.getElementById(id);
  const slider = $('time');
  const fmt = (v, digits) => (Number.isFinite(v) ? v.toFixed(digits === undefined ? 3 : digits) : '—');
  const unitText = DATA.unit ? ' ' + DATA.unit : '';
  const paramName = DATA.parameter === 'time' ? 'time' : DATA.parameter;
  const paramUnit = DATA.parameter === 'time' ? ' s' : '';

  document.title = 'kinspline view — ' + DATA.title;
  $('title').textContent = DATA.title;
  $('subtitle').textContent = bodies.length + (bodies.length === 1 ? ' body, ' : ' bodies, ') + keyTimes.length + ' key parameter values, ' + DATA.configuration;

  slider.min = String(tMin);
  slider.max = String(tMax);
  slider.value = String(tMin);
  for (const t of keyTimes) {
    const m = document.createElement('span');
    m.className = 'mark';
    m.style.left = (tMax > tMin ? (100 * (t - tMin) / (tMax - tMin)) : 0) + '%';
    m.title = paramName + ' ' + t;
    $('marks').appendChild(m);
  }

  function checkbox(parent, text, colour, checked, onChange) {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = checked;
    box.addEventListener('change', () => { onChange(box.checked); render(); });
    label.appendChild(box);
    if (colour) {
      const sw = document.createElement('span');
      sw.className = 'swatch';
      sw.style.background = colour;
      label.appendChild(sw);
    }
    const name = document.createElement('span');
    name.className = 'name';
    name.textContent = text;
    label.appendChild(name);
    parent.appendChild(label);
    return box;
  }
  bodies.forEach((b) => {
    checkbox($('body-list'), b.name, b.colour, true, (on) => { b.visible = on; }).dataset.body = String(b.index);
    const o = document.createElement('option');
    o.value = String(b.index);
    o.textContent = b.name;
    $('body-select').appendChild(o);
  });
  if (markers) markers.clusters.forEach((c, i) => { checkbox($('body-list'), 'markers ' + c.name, c.colour, true, (on) => { c.visible = on; }).dataset.cluster = String(i); });
  for (const l of LAYERS) {
    if (l.when && !l.when()) continue;
    checkbox($('layer-list'), l.label, null, l.on, (on) => { layerOn[l.id] = on; }).dataset.layer = l.id;
  }
  $('body-select').addEventListener('change', (e) => { selected = Number(e.target.value); render(); });

  function updateReadout() {
    $('parameter').textContent = paramName + ' = ' + fmt(parameter) + paramUnit;
    const b = bodies[selected];
    const i = b ? nearest(b.times, parameter) : -1;
    if (i < 0) { $('pose').textContent = 'outside this body\'s range'; return; }
    const f = frameOf(b, i);
    const deg = 180 / Math.PI;
    $('pose').textContent = [
      'frame ' + i + ' at ' + paramName + ' ' + fmt(f.t) + paramUnit,
      'd   = (' + f.d.map((v) => fmt(v)).join(', ') + ')' + unitText,
      'q   = (' + f.q.map((v) => fmt(v, 5)).join(', ') + ')',
      'helical axis relative to the reference:',
      'phi = ' + fmt(f.phi * deg, 3) + ' deg   t_ham = ' + fmt(f.tHam) + unitText,
      'n   = (' + f.n.map((v) => fmt(v, 4)).join(', ') + ')',
      'Q_L = (' + f.ql.map((v) => fmt(v)).join(', ') + ')' + unitText + (f.wellConditioned ? '' : '  (|phi| < ' + fmt(DATA.axisMinAngle * deg, 2) + ' deg: not drawn)'),
    ].join('\n');
  }

  function seek(p) {
    parameter = Math.min(tMax, Math.max(tMin, Number(p)));
    slider.value = String(parameter);
    render();
  }
  slider.addEventListener('input', () => { seek(Number(slider.value)); });

  /** The frame times of the selected body (the step of the arrow keys). */
  function step(direction) {
    const b = bodies[selected];
    const i = nearest(b.times, parameter);
    if (i < 0) { seek(direction > 0 ? b.times[0] : b.times[b.times.length - 1]); return; }
    seek(b.times[Math.min(b.times.length - 1, Math.max(0, i + direction))]);
  }

  // Playback: 1x is real time for `time`, else the whole range in 10 s.
  const unitsPerSecond = DATA.parameter === 'time' ? 1 : (tMax - tMin) / 10;
  let speed = 1, last = null;
  function tick(now) {
    if (!playing) { last = null; return; }
    if (last !== null) {
      let p = parameter + (now - last) / 1000 * speed * unitsPerSecond;
      if (p > tMax) {
        if ($('loop').checked) p = tMin + (p - tMax) % Math.max(tMax - tMin, 1e-12); else { p = tMax; setPlaying(false); }
      }
      seek(p);
    }
    last = now;
    requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on;
    $('play').textContent = on ? 'Pause' : 'Play';
    if (on) { if (parameter >= tMax && !$('loop').checked) seek(tMin); requestAnimationFrame(tick); }
  }
  $('play').addEventListener('click', () => setPlaying(!playing));
  $('speed').addEventListener('input', () => { speed = Number($('speed').value); $('speed-value').textContent = speed.toFixed(1) + '×'; });

  document.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLSelectElement) return;
    if (e.key === ' ') { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === 'ArrowRight') { e.preventDefault(); step(1); }
    else if (e.key === 'ArrowLeft') { e.preventDefault(); step(-1); }
    else if (e.key === 'Home') { e.preventDefault(); seek(tMin); }
    else if (e.key === 'End') { e.preventDefault(); seek(tMax); }
  });

  document.querySelectorAll('[data-view]').forEach((btn) => btn.addEventListener('click', () => setView(btn.dataset.view)));
  $('up').value = camera.up;
  $('up').addEventListener('change', () => { camera.up = $('up').value; render(); });
  $('projection').addEventListener('click', () => {
    camera.ortho = !camera.ortho;
    $('projection').textContent = camera.ortho ? 'Orthographic' : 'Perspective';
    render();
  });
  $('fit').addEventListener('click', () => { fit(); render(); });

  function exportPng() {
    render();
    canvas.toBlob((blob) => {
      const a = document.createElement('a');
      a.href = URL.createObjectURL(blob);
      a.download = 'kinspline-view-' + paramName.replace(/[^A-Za-z0-9_-]/g, '_') + '-' + fmt(parameter) + '.png';
      document.body.appendChild(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(a.href), 1000);
    }, 'image/png');
  }
  $('png').addEventListener('click', exportPng);

  // Mouse: left drag orbits, right drag or shift + drag pans, the wheel zooms.
  let drag = null;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey }; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const perPixel = 2 * camera.distance * Math.tan(FOV / 2) / canvas.clientHeight;
      const forward = unit(sub(camera.target, eye()));
      const right = unit(cross(forward, frameAxes().u)), up = cross(right, forward);
      camera.target = add(camera.target, add(scale(right, -dx * perPixel), scale(up, dy * perPixel)));
    } else {
      camera.azimuth -= dx * 0.01;
      camera.elevation = Math.max(-1.5690, Math.min(1.5690, camera.elevation + dy * 0.01));
    }
    render();
  });
  canvas.addEventListener('wheel', (e) => { e.preventDefault(); camera.distance *= Math.exp(e.deltaY * 0.001); render(); }, { passive: false });
  window.addEventListener('resize', render);

  fit();
  setView('iso');
  seek(tMin);
  gl.finish();
  timings.drawn = performance.now();

  // For tests and scripting: the same operations as the controls.
  window.kinsplineView = {
    ready: true,
    /** performance.now() at the script's start, after decoding, after building the geometry, after the first frame. */
    timings,
    get parameter() { return parameter; },
    range: [tMin, tMax],
    keyTimes,
    bodies: bodies.map((b) => ({ name: b.name, frames: Array.from(b.times) })),
    seek,
    setView,
  };
})();
