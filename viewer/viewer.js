// kinspline view: the player of one self-contained page (see viewer/README.md).
// The data arrive as JSON in the page's application/json script element #kinspline-data; every text
// from the input reaches the page through textContent or <option> text, never as markup.
(async function () {
  'use strict';

  // ---------------------------------------------------------------- data
  const timings = { start: performance.now() };
  const DATA = JSON.parse(document.getElementById('kinspline-data').textContent);
  timings.parsed = performance.now();

  if (new Uint8Array(new Uint16Array([1]).buffer)[0] !== 1) {
    throw new Error('kinspline view needs a little-endian platform (the data are little-endian floats)');
  }

  // The numeric arrays (see viewer/README.md, "The data"): little-endian floats regrouped in
  // byte planes, one array after the other in one stream, deflated, base64 in script elements
  // of type application/octet-stream and class kinspline-blob (in order). The
  // JSON's `packed` is {bytes, deflated}; an array is {offset, bytes, word, columns}.
  const damaged = (what) => new Error('kinspline view: the page\'s data are damaged (' + what + ')');
  const B64 = new Uint8Array(65536).fill(64); // every UTF-16 code: all but the 64 are bad
  'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/'.split('').forEach((c, i) => { B64[c.charCodeAt(0)] = i; });
  /** Decodes base64 text into out from byte `at`; returns the bytes written. */
  function decodeInto(text, out, at) {
    if (out.setFromBase64) return out.subarray(at).setFromBase64(text).written; // native where there is one
    // Else a table over the character codes (atob's binary string would be one more copy).
    let n = text.length;
    while (n > 0 && text.charCodeAt(n - 1) === 61) n--; // '=' padding
    if (Math.floor(n * 3 / 4) > out.length - at) throw damaged('too long');
    let o = at, bad = 0, i = 0;
    for (; i + 4 <= n; i += 4) {
      const a = B64[text.charCodeAt(i)], b = B64[text.charCodeAt(i + 1)];
      const c = B64[text.charCodeAt(i + 2)], d = B64[text.charCodeAt(i + 3)];
      bad |= a | b | c | d;
      const v = a << 18 | b << 12 | c << 6 | d;
      out[o] = v >> 16; out[o + 1] = v >> 8; out[o + 2] = v;
      o += 3;
    }
    if (n - i >= 2) {
      const a = B64[text.charCodeAt(i)], b = B64[text.charCodeAt(i + 1)];
      const c = n - i === 3 ? B64[text.charCodeAt(i + 2)] : 0;
      bad |= a | b | c;
      out[o++] = (a << 2 | b >> 4) & 255;
      if (n - i === 3) out[o++] = (b << 4 | c >> 2) & 255;
    }
    if (bad & 64 || n - i === 1) throw damaged('not base64');
    return o - at;
  }
  /** The whole stream: the blob elements decoded, then inflated. */
  async function inflateStream(packed) {
    const deflated = new Uint8Array(packed.deflated);
    let at = 0;
    for (const el of document.querySelectorAll('script.kinspline-blob')) at += decodeInto(el.textContent, deflated, at);
    if (at !== packed.deflated) throw damaged(at + ' deflated bytes, not ' + packed.deflated);
    // Inflated chunk by chunk into the stream's own array: Response.arrayBuffer() of the
    // inflating stream took 1.7 times as long (it gathers the chunks, then copies them once
    // more; the "inflate" stage of npm run bench-load in viewer/tests).
    const stream = new Uint8Array(packed.bytes);
    const inflate = new DecompressionStream('deflate-raw');
    const writer = inflate.writable.getWriter();
    const written = writer.write(deflated).then(() => writer.close());
    written.catch(() => {}); // damaged data fail the reads below (and the await of it), not also as an unhandled rejection
    const reader = inflate.readable.getReader();
    let n = 0;
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      if (value.length > stream.length - n) throw damaged('the stream inflates to more than ' + packed.bytes + ' bytes');
      stream.set(value, n);
      n += value.length;
    }
    await written;
    if (n !== packed.bytes) throw damaged('the stream inflates to ' + n + ' bytes, not ' + packed.bytes);
    return stream;
  }
  /** The bytes of array reference {offset, bytes, word, columns}, as an ArrayBuffer of their own. */
  function arrayBytes(stream, ref) {
    if (ref.offset + ref.bytes > stream.length || ref.bytes % (ref.word * ref.columns)) throw damaged('array at ' + ref.offset);
    // Byte k of column c of record i is at offset + (k * columns + c) * records + i: a word (4
    // or 8 bytes, little-endian) gathered from the planes as 32-bit halves.
    const columns = ref.columns, halves = ref.word / 4, records = ref.bytes / (ref.word * columns), plane = columns * records;
    const out = new Uint32Array(ref.bytes / 4);
    for (let half = 0; half < halves; half++) {
      const p0 = ref.offset + 4 * half * plane, p1 = p0 + plane, p2 = p1 + plane, p3 = p2 + plane;
      for (let c = 0; c < columns; c++) {
        for (let i = 0, q = c * records, o = c * halves + half; i < records; i++, q++, o += columns * halves) {
          out[o] = stream[p0 + q] | stream[p1 + q] << 8 | stream[p2 + q] << 16 | stream[p3 + q] << 24;
        }
      }
    }
    return out.buffer;
  }
  if (typeof DecompressionStream === 'undefined') {
    const m = document.getElementById('message');
    m.hidden = false;
    m.textContent = 'This browser has no DecompressionStream (Chromium 80, Firefox 113, Safari 16.4 and later have it): kinspline view cannot read its data.';
    throw new Error('DecompressionStream is not available');
  }
  // ---------------------------------------------------------------- WebGL2 renderer
  let canvas = document.getElementById('scene');
  // Multisampling (smooth line edges) where the GPU does it; a software renderer (SwiftShader,
  // what Chromium uses without a GPU; llvmpipe) draws the first frame of 50 bodies 2-3x slower
  // with it (1.5 s instead of 0.5 s on this project's machine), so there lines are drawn aliased.
  // The context is made without it and asked for its renderer; on a GPU it is replaced by one
  // with multisampling, on a fresh canvas (a canvas keeps its first context's attributes).
  const attributes = { antialias: false, preserveDrawingBuffer: true, alpha: false };
  function softwareRenderer(context) {
    const info = context.getExtension('WEBGL_debug_renderer_info');
    const name = info ? String(context.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
    return /SwiftShader|llvmpipe|softpipe|software/i.test(name);
  }
  let gl = canvas.getContext('webgl2', attributes);
  const software = gl ? softwareRenderer(gl) : false;
  if (gl && !software) {
    const lose = gl.getExtension('WEBGL_lose_context');
    if (lose) lose.loseContext();
    const fresh = canvas.cloneNode(false);
    canvas.replaceWith(fresh);
    canvas = fresh;
    gl = canvas.getContext('webgl2', { ...attributes, antialias: true });
  }
  if (!gl) {
    const m = document.getElementById('message');
    m.hidden = false;
    m.textContent = 'This browser has no WebGL2: kinspline view cannot draw the scene.';
    throw new Error('WebGL2 is not available');
  }

  // The programs are compiled and linked while the data are decoded (the GPU process compiles
  // them meanwhile); their status is asked only after, which would otherwise wait for them.
  const programs = [];
  function program(vs, fs) {
    const p = gl.createProgram();
    const shaders = [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]].map(([type, src]) => {
      const sh = gl.createShader(type);
      gl.shaderSource(sh, src);
      gl.compileShader(sh);
      gl.attachShader(p, sh);
      return sh;
    });
    gl.linkProgram(p);
    programs.push({ p, shaders });
    return p;
  }
  function checkPrograms() {
    for (const { p, shaders } of programs) {
      for (const sh of shaders) if (!gl.getShaderParameter(sh, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(sh));
      if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
    }
  }

  // Thick lines: one screen-aligned quad per segment, width in CSS pixels. The quads' four
  // corners are vertices of their own (not instances of one quad): a software renderer
  // (SwiftShader, Chromium without a GPU) sets up every instance as a draw of its own, and the
  // 15 150 key triad segments of 50 bodies took 2.3 s to draw as instances.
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

  timings.context = performance.now();
  const STREAM = await inflateStream(DATA.packed);
  timings.inflated = performance.now();
  checkPrograms();
  // The attributes' locations, asked once (each Batch and Polyline binds them).
  const attribute = (p, names) => Object.fromEntries(names.map((n) => [n, gl.getAttribLocation(p, n)]));
  const LOCATIONS = new Map([
    [lineProgram, attribute(lineProgram, ['corner', 'a', 'b', 'colour'])],
    [pointProgram, attribute(pointProgram, ['a', 'colour'])],
    [stripProgram, attribute(stripProgram, ['a'])],
  ]);
  timings.compiled = performance.now();
  const f32 = (ref) => new Float32Array(arrayBytes(STREAM, ref));
  const f64 = (ref) => new Float64Array(arrayBytes(STREAM, ref));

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
  /** Grows the extent by `count` points (x, y, z) of `f` from float `at` on, one every `stride` floats; skips non-finite ones. */
  function grow(f, at, stride, count) {
    let x0 = lo[0], y0 = lo[1], z0 = lo[2], x1 = hi[0], y1 = hi[1], z1 = hi[2];
    for (let i = 0, o = at; i < count; i++, o += stride) {
      const x = f[o], y = f[o + 1], z = f[o + 2], s = x + y + z;
      if (s - s !== 0) continue; // NaN or infinite
      if (x < x0) x0 = x; if (x > x1) x1 = x;
      if (y < y0) y0 = y; if (y > y1) y1 = y;
      if (z < z0) z0 = z; if (z > z1) z1 = z;
    }
    lo[0] = x0; lo[1] = y0; lo[2] = z0; hi[0] = x1; hi[1] = y1; hi[2] = z1;
  }
  for (const b of bodies) {
    grow(b.frames, 1, FRAME, b.times.length);
    grow(b.keys, 0, KEY, b.keyCount);
  }
  if (markers) grow(markers.positions, 0, 3, markers.positions.length / 3);
  if (!Number.isFinite(lo[0])) { lo.fill(-1); hi.fill(1); }
  const centre = scale(add(lo, hi), 0.5);
  const extent = Math.max(norm(sub(hi, lo)), 1e-9);
  const TRIAD = DATA.triad || 0.06 * extent;
  const AXIS_HALF = 0.3 * extent;

  // Parameter range: all bodies (and the markers).
  let tMin = Infinity, tMax = -Infinity;
  for (const b of bodies) { tMin = Math.min(tMin, b.times[0], b.keyTimes[0]); tMax = Math.max(tMax, b.times[b.times.length - 1], b.keyTimes[b.keyCount - 1]); }
  const keyTimes = [...new Set(bodies.flatMap((b) => Array.from(b.keyTimes)))].sort((a, b) => a - b);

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
      const loc = LOCATIONS.get(stripProgram).a;
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
      gl.bindVertexArray(null);
    }
  }

  // The quads' corners (end a or b, side -1 or +1) and their two triangles, in one index
  // buffer shared by every batch of lines (grown as needed).
  const CORNERS = [0, -1, 1, -1, 0, 1, 1, 1];
  const SEGMENT = 10; // floats per segment: a (3), b (3), colour (4)
  const LINE_VERTEX = 2 + SEGMENT; // corner (2), then the segment's floats
  const quadIndices = gl.createBuffer();
  let quadCapacity = 0;
  function ensureQuads(n) {
    if (n <= quadCapacity) return;
    quadCapacity = Math.max(n, 2 * quadCapacity, 1024);
    const idx = new Uint32Array(6 * quadCapacity);
    for (let q = 0; q < quadCapacity; q++) idx.set([4 * q, 4 * q + 1, 4 * q + 2, 4 * q + 2, 4 * q + 1, 4 * q + 3], 6 * q);
    gl.bindVertexArray(null);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, quadIndices);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, idx, gl.STATIC_DRAW);
  }

  /** A batch of segments (a, b, colour), or of points (a, colour), on the GPU. */
  class Batch {
    constructor(kind) { this.kind = kind; this.buffer = gl.createBuffer(); this.count = 0; this.vao = gl.createVertexArray(); this.setup(); }
    setup() {
      const p = this.kind === 'lines' ? lineProgram : pointProgram;
      gl.bindVertexArray(this.vao);
      gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
      const lines = this.kind === 'lines';
      const stride = (lines ? LINE_VERTEX : 7) * 4;
      const attrs = lines ? [['corner', 2, 0], ['a', 3, 8], ['b', 3, 20], ['colour', 4, 32]] : [['a', 3, 0], ['colour', 4, 12]];
      for (const [name, size, offset] of attrs) {
        const loc = LOCATIONS.get(p)[name];
        gl.enableVertexAttribArray(loc);
        gl.vertexAttribPointer(loc, size, gl.FLOAT, false, stride, offset);
      }
      if (lines) gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, quadIndices);
      gl.bindVertexArray(null);
    }
    /** Segments (SEGMENT floats each) or points (7 floats each). */
    upload(values, usage) {
      let data;
      if (this.kind === 'lines') {
        this.count = values.length / SEGMENT;
        ensureQuads(this.count);
        data = new Float32Array(4 * LINE_VERTEX * this.count);
        for (let s = 0; s < this.count; s++) {
          for (let v = 0; v < 4; v++) {
            const o = (4 * s + v) * LINE_VERTEX;
            data[o] = CORNERS[2 * v];
            data[o + 1] = CORNERS[2 * v + 1];
            for (let k = 0; k < SEGMENT; k++) data[o + 2 + k] = values[s * SEGMENT + k];
          }
        }
      } else {
        this.count = values.length / 7;
        data = values instanceof Float32Array ? values : new Float32Array(values);
      }
      gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
      gl.bufferData(gl.ARRAY_BUFFER, data, usage || gl.STATIC_DRAW);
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
  // The ghost trail: a light triad every n-th frame (`--ghost-every`, the legend's field).
  const TRAIL_DEFAULT_COUNT = 60; // triads per body by default: the trail stays readable
  // Triads per body at most, whatever n: more overlap into a grey band on any screen, and each
  // is three quads for the renderer.
  const TRAIL_CAP = 1000;
  const maxFrames = Math.max(...bodies.map((b) => b.times.length));
  let ghostEvery = DATA.ghostEvery >= 1 ? Math.floor(DATA.ghostEvery) : Math.max(1, Math.ceil(maxFrames / TRAIL_DEFAULT_COUNT));
  /** The spacing used for body b: n, or coarser where n would exceed TRAIL_CAP triads. */
  const trailSpacing = (b) => Math.max(ghostEvery, Math.ceil(b.times.length / TRAIL_CAP));
  /** Built when first shown and again when n changes (not needed for the first frame). */
  function trailBatch(b) {
    const every = trailSpacing(b);
    if (b.trail && b.trail.every === every) return b.trail.batch;
    const out = [], colours = [0, 1, 2].map(() => rgba(TRAIL));
    for (let i = 0; i < b.times.length; i += every) triad(out, frameOf(b, i), 0.6 * TRIAD, colours);
    if (b.trail) b.trail.batch.upload(out); else b.trail = { batch: new Batch('lines').upload(out) };
    b.trail.every = every;
    b.trail.count = out.length / (3 * SEGMENT);
    return b.trail.batch;
  }
  // Points of a drawn origin path at most: finer than a screen's pixels along any path, and it
  // keeps 50 bodies x 10^4 frames quick to draw even for a software renderer (headless Chromium).
  const PATH_MAX = 2000;
  for (const b of bodies) {
    const keysOut = [];
    const keyColours = XYZ.map((c) => rgba(c));
    for (let k = 0; k < b.keyCount; k++) triad(keysOut, keyPose(b, k), TRIAD, keyColours);
    // The origin path through every k-th frame and the last (PATH_MAX points at most).
    const k = Math.max(1, Math.ceil((b.times.length - 1) / (PATH_MAX - 1)));
    const along = [];
    for (let i = 0; i < b.times.length; i += k) along.push(i);
    if (along[along.length - 1] !== b.times.length - 1) along.push(b.times.length - 1);
    const path = new Float32Array(3 * along.length);
    along.forEach((i, j) => { for (let c = 0; c < 3; c++) path[3 * j + c] = b.frames[i * FRAME + 1 + c]; });
    // The gold path dashed: its poses in pairs, drawn as separate segments.
    const dashes = new Float32Array(b.gold ? 3 * 2 * Math.floor(b.gold.count / 2) : 0);
    for (let i = 0; i < dashes.length / 3; i++) for (let c = 0; c < 3; c++) dashes[3 * i + c] = b.gold.frames[i * GOLD + 1 + c];
    b.static = {
      keys: new Batch('lines').upload(keysOut),
      path: new Polyline(path, rgba(b.colour), gl.LINE_STRIP),
      gold: new Polyline(dashes, rgba(GOLD_COLOUR, 0.75), gl.LINES),
    };
  }
  timings.built = performance.now();
  const dynamicLines = new Batch('lines');
  const dynamicPoints = new Batch('points');
  const goldLines = new Batch('lines');

  // ---------------------------------------------------------------- camera
  const FOV = 35 * Math.PI / 180;
  // Up and anterior axes (as Kinetics Toolkit's player): the front view looks from the
  // anterior side, the side view from the right (up × anterior), the top view down the up axis.
  const AXES = { x: [1, 0, 0], y: [0, 1, 0], z: [0, 0, 1], '-x': [-1, 0, 0], '-y': [0, -1, 0], '-z': [0, 0, -1] };
  /** The anterior axis when none is chosen: with Y up +z (front looks along -z, x right), with Z up -y (x right). */
  const DEFAULT_ANTERIOR = { y: 'z', z: '-y' };
  const camera = { target: centre.slice(), distance: 1, azimuth: 0, elevation: 0, ortho: false, up: DATA.up === 'z' ? 'z' : 'y' };
  camera.anterior = AXES[DATA.anterior] && dot(AXES[DATA.anterior], AXES[camera.up]) === 0 ? DATA.anterior : DEFAULT_ANTERIOR[camera.up];
  const VIEWS = { front: [0, 0], side: [90, 0], top: [0, 89.9], iso: [45, 35.264] };
  function frameAxes() {
    // Right, towards-the-camera (front view) and up axes of the data's convention.
    const u = AXES[camera.up], f = AXES[camera.anterior];
    return { r: cross(u, f), f, u };
  }
  function fit() { camera.target = centre.slice(); camera.distance = 0.6 * extent / Math.tan(FOV / 2); }
  function viewAngles(name) { const [az, el] = VIEWS[name]; camera.azimuth = az * Math.PI / 180; camera.elevation = el * Math.PI / 180; }
  function setView(name) { viewAngles(name); render(); }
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
    gl.drawElements(gl.TRIANGLES, 6 * batch.count, gl.UNSIGNED_INT, 0);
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
      if (layerOn.trail) drawLines(trailBatch(b), vp, 1);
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
  /** The anterior choices along the up axis are disabled; a choice made so falls back to the default. */
  function syncAxes() {
    $('up').value = camera.up;
    if (dot(AXES[camera.anterior], AXES[camera.up]) !== 0) camera.anterior = DEFAULT_ANTERIOR[camera.up];
    for (const o of $('anterior').options) o.disabled = dot(AXES[o.value], AXES[camera.up]) !== 0;
    $('anterior').value = camera.anterior;
  }
  syncAxes();
  $('up').addEventListener('change', () => { camera.up = $('up').value; syncAxes(); render(); });
  $('anterior').addEventListener('change', () => { camera.anterior = $('anterior').value; syncAxes(); render(); });
  const ghostField = $('ghost-every');
  ghostField.value = String(ghostEvery);
  ghostField.addEventListener('change', () => {
    const n = Math.floor(Number(ghostField.value));
    if (Number.isFinite(n) && n >= 1) ghostEvery = n;
    ghostField.value = String(ghostEvery);
    render();
  });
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
  viewAngles('iso');
  seek(tMin);
  // The first frame is drawn once the GPU has run it: reading one pixel waits for that
  // (gl.finish() does not, in Chromium).
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
  timings.drawn = performance.now();
  // Input is answered from the first task after the next rendering update (which shows it).
  requestAnimationFrame(() => setTimeout(() => { timings.interactive = performance.now(); }, 0));

  // For tests and scripting: the same operations as the controls.
  let bodiesInfo = null;
  window.kinsplineView = {
    ready: true,
    /** performance.now() (from navigation start) at the script's start, after JSON.parse, after decoding, after building the geometry, after the first frame (run by the GPU), at the first task after it was shown. */
    timings,
    get parameter() { return parameter; },
    range: [tMin, tMax],
    keyTimes,
    /** The bodies' names and frame parameters (made when first asked for: 50 x 10^4 frames as arrays take a while). */
    get bodies() { return bodiesInfo || (bodiesInfo = bodies.map((b) => ({ name: b.name, frames: Array.from(b.times) }))); },
    seek,
    setView,
    /** The ghost trail's spacing n and, per body, its triads (0 before the trail was first drawn). */
    get ghostEvery() { return ghostEvery; },
    get ghostTriads() { return bodies.map((b) => (b.trail ? b.trail.count : 0)); },
  };
})().catch((e) => {
  // Shown on the page too: a page that fails to open says why.
  const m = document.getElementById('message');
  if (m.hidden) { m.hidden = false; m.textContent = String(e && e.message || e); }
  throw e;
});
