// ridelab's FIS viewer: MATLAB's Rule Viewer and Surface Viewer in one page. Every number shown
// comes from ridelab's engine compiled to WebAssembly (fis_wasm.cpp, RidelabEngine): this file
// only draws. The page holds one or more FIS (RIDELAB_VIEWS, written by viewer/page.cpp), each
// in its own <section class="fis-view">.
/* global RidelabEngine, RIDELAB_VIEWS */
'use strict';

(function () {
  const SVG = 'http://www.w3.org/2000/svg';
  const COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b',
                   '#e377c2', '#7f7f7f', '#bcbd22'];

  function el(tag, attrs, parent, text) {
    const e = tag.startsWith('svg:') ? document.createElementNS(SVG, tag.slice(4))
                                     : document.createElement(tag);
    for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  // A number for a label: the shortest of 4 significant digits.
  function short(v) {
    if (v === null || !isFinite(v)) return 'n/a';
    const s = Number(v).toPrecision(4);
    return String(Number(s));
  }

  function unitOf(v) { return v.unit ? ' [' + v.unit + ']' : ''; }

  // One engine instance per FIS (each loads its own system).
  function View(M, spec, root) {
    this.M = M;
    this.spec = spec;
    this.root = root;
    const text = spec.fis;
    const n = M.lengthBytesUTF8(text) + 1, p = M._malloc(n);
    M.stringToUTF8(text, p, n);
    const rc = M._rl_load(p, spec.centroid === 'exact' ? 1 : 0, spec.points || 101,
                          spec.out_of_range === 'as-is' ? 1 : 0);
    M._free(p);
    if (rc !== 0) {
      el('p', {class: 'error'}, root, 'The engine refused this FIS: ' + M.UTF8ToString(M._rl_error()));
      return;
    }
    this.d = JSON.parse(M.UTF8ToString(M._rl_describe()));
    (spec.units_in || []).forEach((u, i) => { if (this.d.inputs[i]) this.d.inputs[i].unit = u; });
    (spec.units_out || []).forEach((u, j) => { if (this.d.outputs[j]) this.d.outputs[j].unit = u; });
    // the sliders start at the given point, else at the middle of each range
    this.x = (spec.start && spec.start.length === this.d.inputs.length)
        ? spec.start.slice() : this.d.inputs.map(v => (v.min + v.max) / 2);
    this.inbuf = M._malloc(8 * Math.max(1, this.d.inputs.length));
    this.build();
    this.update();
  }

  View.prototype.build = function () {
    const d = this.d, root = this.root;
    const head = el('div', {class: 'fis-head'}, root);
    el('h3', {}, head, (this.spec.title || d.name) + ' (' + d.type + ', ' + d.rules.length +
       ' rules)');
    el('p', {class: 'fis-ops'}, head, 'and ' + d.and + ', or ' + d.or + ', implication ' +
       d.implication + ', aggregation ' + d.aggregation + ', defuzzification ' + d.defuzz +
       (d.type === 'mamdani' ? ' (' + d.centroid + (d.centroid === 'sampled' ? ', ' + d.points +
        ' points' : '') + ')' : '') + '; inputs outside a range: ' + d.out_of_range);
    if (this.spec.note) el('p', {class: 'fis-note'}, head, this.spec.note);
    // the inputs: a slider and a box for each, and the crisp outputs
    const controls = el('div', {class: 'fis-controls'}, root);
    this.sliders = [];
    this.boxes = [];
    d.inputs.forEach((v, i) => {
      const row = el('div', {class: 'fis-input'}, controls);
      el('label', {for: this.id('slider', i)}, row, v.name + unitOf(v));
      const s = el('input', {type: 'range', id: this.id('slider', i), min: v.min, max: v.max,
                             step: (v.max - v.min) / 1000, value: this.x[i]}, row);
      const b = el('input', {type: 'text', id: this.id('in', i), value: String(this.x[i]),
                             size: 14, spellcheck: 'false'}, row);
      el('span', {class: 'range'}, row, '[' + short(v.min) + ', ' + short(v.max) + ']');
      s.addEventListener('input', () => { this.x[i] = Number(s.value); b.value = s.value;
                                          this.update(); });
      const fromBox = () => {
        const t = b.value.trim(), val = Number(t);
        if (t === '' || !isFinite(val)) { b.classList.add('bad'); return; }
        b.classList.remove('bad');
        this.x[i] = val;
        s.value = String(Math.min(v.max, Math.max(v.min, val)));
        this.update();
      };
      b.addEventListener('change', fromBox);
      b.addEventListener('keydown', e => { if (e.key === 'Enter') fromBox(); });
      this.sliders.push(s);
      this.boxes.push(b);
    });
    this.outs = d.outputs.map((v, j) => {
      const row = el('div', {class: 'fis-output'}, controls);
      el('span', {class: 'name'}, row, v.name + unitOf(v) + ' = ');
      const o = el('output', {id: this.id('out', j)}, row);
      const st = el('span', {class: 'status', id: this.id('status', j)}, row);
      return {o, st};
    });
    el('p', {class: 'fis-hint'}, controls,
       'Drag a slider, type a value (Enter), or use the arrow keys on a slider. The crisp ' +
       'outputs are the engine\'s, printed as `ridelab fis eval` prints them (%.17g).');
    // the rule viewer
    const rv = el('div', {class: 'fis-rules'}, root);
    el('h4', {}, rv, 'Rule viewer');
    this.ruleSvgHolder = el('div', {class: 'svg-holder'}, rv);
    // the surface viewer
    const sv = el('div', {class: 'fis-surface'}, root);
    el('h4', {}, sv, 'Surface viewer');
    const bar = el('div', {class: 'surface-bar'}, sv);
    const pick = (label, list, value, id) => {
      el('label', {for: id}, bar, label + ' ');
      const s = el('select', {id}, bar);
      list.forEach((v, k) => { const o = el('option', {value: k}, s, v.name); if (k === value) o.selected = true; });
      s.addEventListener('change', () => this.drawSurface());
      return s;
    };
    this.selOut = pick('output', d.outputs, 0, this.id('surf-out', 0));
    if (d.inputs.length >= 2) {
      this.selX = pick(' x', d.inputs, 0, this.id('surf-x', 0));
      this.selY = pick(' y', d.inputs, 1, this.id('surf-y', 0));
    } else {
      this.selX = pick(' x', d.inputs, 0, this.id('surf-x', 0));
      this.selY = null;
    }
    el('label', {for: this.id('surf-grid', 0)}, bar, ' grid ');
    this.selGrid = el('input', {type: 'number', id: this.id('surf-grid', 0), min: 5, max: 101,
                                value: 31, style: 'width:4em'}, bar);
    this.selGrid.addEventListener('change', () => this.drawSurface());
    this.canvas = el('canvas', {width: 720, height: 520, class: 'surface',
                                id: this.id('surface', 0)}, sv);
    el('p', {class: 'fis-hint'}, sv, 'Drag to rotate. The inputs off the axes are held at the ' +
       'sliders\' values; the dot is the sliders\' point.');
    this.az = 0.65;  // 37.5 degrees round, 30 up
    this.el = 0.52;
    let drag = null;
    this.canvas.addEventListener('mousedown', e => { drag = {x: e.clientX, y: e.clientY, az: this.az, el: this.el}; });
    window.addEventListener('mouseup', () => { drag = null; });
    window.addEventListener('mousemove', e => {
      if (!drag) return;
      this.az = drag.az + (e.clientX - drag.x) * 0.01;
      this.el = Math.max(-1.5, Math.min(1.5, drag.el + (e.clientY - drag.y) * 0.01));
      this.paintSurface();
    });
  };

  View.prototype.id = function (what, k) { return this.spec.id + '-' + what + '-' + k; };

  View.prototype.update = function () {
    const M = this.M, d = this.d;
    for (let i = 0; i < d.inputs.length; ++i) M.HEAPF64[this.inbuf / 8 + i] = this.x[i];
    this.e = JSON.parse(M.UTF8ToString(M._rl_eval(this.inbuf)));
    d.outputs.forEach((v, j) => {
      this.outs[j].o.textContent = this.e.outputs[j] === null ? 'NaN' : this.e.outputs[j];
      const s = this.e.status[j];
      this.outs[j].st.textContent = s === 'ok' ? '' : ' (' + (s === 'no_rule_fired'
          ? 'no rule fired: the middle of the range, as MATLAB gives' : s) + ')';
    });
    // the drawings once per frame, however many inputs came in it (a dragged slider sends many)
    if (!this.pending) {
      this.pending = true;
      requestAnimationFrame(() => {
        this.pending = false;
        this.drawRules();
        this.drawSurface();
      });
    }
  };

  // MATLAB's Rule Viewer: a row per rule, a column per variable; the last row aggregates.
  View.prototype.drawRules = function () {
    const d = this.d, e = this.e;
    const cw = 150, ch = 30, lw = 30, top = 30, gap = 8;
    const ni = d.inputs.length, no = d.outputs.length, nr = d.rules.length;
    const W = lw + (ni + no) * (cw + gap) + 10, H = top + (nr + 1) * ch + 40;
    this.ruleSvgHolder.textContent = '';
    const svg = el('svg:svg', {width: W, height: H, viewBox: '0 0 ' + W + ' ' + H,
                               class: 'rules', id: this.id('rules', 0)}, this.ruleSvgHolder);
    const colX = c => lw + c * (cw + gap) + (c >= ni ? gap * 2 : 0);
    const vars = d.inputs.concat(d.outputs);
    vars.forEach((v, c) => {
      el('svg:text', {x: colX(c) + cw / 2, y: 14, 'text-anchor': 'middle', class: 'colhead'}, svg,
         v.name + unitOf(v));
      el('svg:text', {x: colX(c) + cw / 2, y: 26, 'text-anchor': 'middle', class: 'colsub'}, svg,
         c < ni ? '= ' + short(e.effective[c]) : '= ' + (e.outputs[c - ni] === null ? 'NaN'
                                                         : short(Number(e.outputs[c - ni]))));
    });
    const path = (xs, ys, v, x0, y0, h, close) => {
      let s = '';
      for (let k = 0; k < xs.length; ++k) {
        const px = x0 + (xs[k] - v.min) / (v.max - v.min) * cw;
        const py = y0 + h - Math.max(0, Math.min(1, ys[k])) * h;
        s += (k ? 'L' : 'M') + px.toFixed(1) + ' ' + py.toFixed(1);
      }
      if (close) s += 'L' + (x0 + cw) + ' ' + (y0 + h) + 'L' + x0 + ' ' + (y0 + h) + 'Z';
      return s;
    };
    const xPix = (v, x0, val) => x0 + (val - v.min) / (v.max - v.min) * cw;
    for (let r = 0; r < nr; ++r) {
      const rule = d.rules[r], re = e.rules[r];
      const y0 = top + r * ch, h = ch - 6;
      const fired = re.strength > 0;
      const g = el('svg:g', {class: fired ? 'rule fired' : 'rule', 'data-rule': r + 1}, svg);
      el('svg:title', {}, g, 'R' + (r + 1) + ': ' + rule.text + '\nstrength ' + re.strength);
      el('svg:text', {x: 4, y: y0 + h / 2 + 4, class: 'rulenum'}, g, String(r + 1));
      for (let i = 0; i < ni; ++i) {
        const v = d.inputs[i], c = rule.antecedents[i], x0 = colX(i);
        el('svg:rect', {x: x0, y: y0, width: cw, height: h, class: 'cell'}, g);
        if (!c) continue;
        const t = v.terms[c.term];
        if (!t.mu) continue;
        let mu = t.mu;
        if (c.not || c.hedge !== 0) mu = t.mu.map(m => { const q = c.hedge ? Math.pow(m, c.hedge) : m; return c.not ? 1 - q : q; });
        const deg = re.degrees[i];
        // the part of the clause under its degree, filled; the clause drawn whole
        el('svg:path', {d: path(v.x, mu.map(m => Math.min(m, deg === null ? 0 : deg)), v, x0, y0, h, true),
                        class: 'ante-fill'}, g);
        el('svg:path', {d: path(v.x, mu, v, x0, y0, h, false), class: 'ante-line'}, g);
        el('svg:text', {x: x0 + 2, y: y0 + 10, class: 'term'}, g,
           (c.not ? 'not ' : '') + t.name + (deg !== null ? ' ' + short(deg) : ''));
      }
      for (let j = 0; j < no; ++j) {
        const v = d.outputs[j], c = rule.consequents[j], x0 = colX(ni + j);
        el('svg:rect', {x: x0, y: y0, width: cw, height: h, class: 'cell'}, g);
        if (!c) continue;
        const t = v.terms[c.term], imp = re.implied[j];
        if (d.type === 'mamdani') {
          let mu = t.mu;
          if (c.not || c.hedge !== 0) mu = t.mu.map(m => { const q = c.hedge ? Math.pow(m, c.hedge) : m; return c.not ? 1 - q : q; });
          el('svg:path', {d: path(v.x, imp, v, x0, y0, h, true), class: 'cons-fill'}, g);
          el('svg:path', {d: path(v.x, mu, v, x0, y0, h, false), class: 'cons-line'}, g);
        } else if (imp && imp.z !== null) {
          const px = xPix(v, x0, Math.max(v.min, Math.min(v.max, imp.z)));
          el('svg:line', {x1: px, x2: px, y1: y0 + h, y2: y0 + h - re.strength * h, class: 'sugeno'}, g);
        }
        el('svg:text', {x: x0 + 2, y: y0 + 10, class: 'term'}, g, (c.not ? 'not ' : '') + t.name);
      }
    }
    // the inputs' values through every row
    for (let i = 0; i < ni; ++i) {
      const v = d.inputs[i];
      if (e.effective[i] === null) continue;
      const px = xPix(v, colX(i), e.effective[i]);
      el('svg:line', {x1: px, x2: px, y1: top - 2, y2: top + nr * ch, class: 'input-line'}, svg);
    }
    // the aggregated sets and the crisp outputs
    const ya = top + nr * ch + 6, ha = ch;
    el('svg:text', {x: 4, y: ya + ha / 2 + 4, class: 'rulenum'}, svg, 'agg');
    for (let j = 0; j < no; ++j) {
      const v = d.outputs[j], x0 = colX(ni + j);
      el('svg:rect', {x: x0, y: ya, width: cw, height: ha, class: 'cell agg'}, svg);
      if (e.aggregated[j])
        el('svg:path', {d: path(v.x, e.aggregated[j], v, x0, ya, ha, true), class: 'agg-fill'}, svg);
      const out = e.outputs[j] === null ? NaN : Number(e.outputs[j]);
      if (isFinite(out)) {
        const px = xPix(v, x0, Math.max(v.min, Math.min(v.max, out)));
        el('svg:line', {x1: px, x2: px, y1: ya - 2, y2: ya + ha + 2, class: 'crisp'}, svg);
        el('svg:text', {x: px, y: ya + ha + 14, 'text-anchor': 'middle', class: 'crisp-label'}, svg,
           d.type === 'mamdani' ? d.defuzz + ' ' + short(out) : short(out));
      }
    }
  };

  // Viridis, from its published end points and middle (a compact approximation for display).
  function colour(t) {
    const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
    t = Math.max(0, Math.min(1, t)) * (stops.length - 1);
    const k = Math.min(stops.length - 2, Math.floor(t)), f = t - k;
    const c = stops[k].map((a, i) => Math.round(a + (stops[k + 1][i] - a) * f));
    return 'rgb(' + c.join(',') + ')';
  }

  View.prototype.drawSurface = function () {
    const M = this.M, d = this.d;
    const j = Number(this.selOut.value), ix = Number(this.selX.value);
    const iy = this.selY ? Number(this.selY.value) : -1;
    const n = Math.max(5, Math.min(101, Number(this.selGrid.value) || 31));
    for (let i = 0; i < d.inputs.length; ++i) M.HEAPF64[this.inbuf / 8 + i] = this.x[i];
    if (iy < 0 || iy === ix) {  // one input: the output over it, as a curve
      const other = d.inputs.length > 1 ? (ix + 1) % d.inputs.length : ix;
      const p = M._rl_surface(j, ix, other, n, this.inbuf) / 8;
      this.surf = {n, j, ix, iy: -1, z: Array.from({length: n}, (_, a) => M.HEAPF64[p + a])};
    } else {
      const p = M._rl_surface(j, ix, iy, n, this.inbuf) / 8;
      this.surf = {n, j, ix, iy, z: Array.from(M.HEAPF64.subarray(p, p + n * n))};
    }
    // the sliders' point, on the surface
    const here = JSON.parse(M.UTF8ToString(M._rl_eval(this.inbuf)));
    this.surf.here = here.outputs[j] === null ? NaN : Number(here.outputs[j]);
    this.paintSurface();
  };

  View.prototype.paintSurface = function () {
    const s = this.surf, d = this.d, cv = this.canvas, g = cv.getContext('2d');
    const W = cv.width, H = cv.height;
    g.clearRect(0, 0, W, H);
    g.font = '12px sans-serif';
    const vo = d.outputs[s.j], vx = d.inputs[s.ix], vy = s.iy >= 0 ? d.inputs[s.iy] : null;
    let zmin = Infinity, zmax = -Infinity;
    for (const z of s.z) if (isFinite(z)) { zmin = Math.min(zmin, z); zmax = Math.max(zmax, z); }
    if (!(zmax > zmin)) { zmin -= 1; zmax += 1; }
    const zn = z => (z - zmin) / (zmax - zmin);
    if (!vy) {  // a curve: output against the one input
      const x0 = 70, y0 = 20, w = W - 180, h = H - 80;
      g.strokeStyle = '#888'; g.strokeRect(x0, y0, w, h);
      g.beginPath();
      s.z.forEach((z, a) => { const px = x0 + a / (s.n - 1) * w, py = y0 + h - zn(z) * h; a ? g.lineTo(px, py) : g.moveTo(px, py); });
      g.strokeStyle = '#1f77b4'; g.lineWidth = 2; g.stroke(); g.lineWidth = 1;
      g.fillStyle = '#000';
      g.fillText(vx.name + unitOf(vx), x0 + w / 2 - 30, y0 + h + 30);
      g.fillText(short(vx.min), x0, y0 + h + 14); g.fillText(short(vx.max), x0 + w - 30, y0 + h + 14);
      g.fillText(short(zmax), 4, y0 + 10); g.fillText(short(zmin), 4, y0 + h);
      g.fillText(vo.name + unitOf(vo), 4, y0 + h / 2);
      return;
    }
    // a mesh in 3-D: x, y in [-1, 1], z in [-ZR, ZR]; rotation az about z, then el about x
    const ZR = 0.9;
    const ca = Math.cos(this.az), sa = Math.sin(this.az), ce = Math.cos(this.el), se = Math.sin(this.el);
    const scale = Math.min(W - 160, H) * 0.30, cx = (W - 110) / 2, cy = H / 2;
    const proj = (x, y, z) => {
      const X = x * ca - y * sa, Y = x * sa + y * ca;
      const Yr = Y * ce - z * se, Zr = Y * se + z * ce;
      return [cx + X * scale, cy - Zr * scale, Yr];
    };
    const n = s.n, P = [];
    for (let b = 0; b < n; ++b)
      for (let a = 0; a < n; ++a) {
        const z = s.z[b * n + a];
        P.push(proj(-1 + 2 * a / (n - 1), -1 + 2 * b / (n - 1), isFinite(z) ? (zn(z) - 0.5) * 2 * ZR : 0));
      }
    const quads = [];
    for (let b = 0; b < n - 1; ++b)
      for (let a = 0; a < n - 1; ++a) {
        const k = b * n + a, q = [k, k + 1, k + n + 1, k + n];
        const depth = q.reduce((t, i) => t + P[i][2], 0) / 4;
        const zz = q.reduce((t, i) => t + s.z[i], 0) / 4;
        quads.push({q, depth, zz});
      }
    // the floor's outline under the surface
    g.strokeStyle = '#bbb';
    g.beginPath();
    [[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]].forEach((c, m) => {
      const F = proj(c[0], c[1], -ZR);
      m ? g.lineTo(F[0], F[1]) : g.moveTo(F[0], F[1]);
    });
    g.stroke();
    quads.sort((u, v) => v.depth - u.depth);  // far first
    for (const f of quads) {
      g.beginPath();
      f.q.forEach((i, m) => m ? g.lineTo(P[i][0], P[i][1]) : g.moveTo(P[i][0], P[i][1]));
      g.closePath();
      g.fillStyle = colour(zn(f.zz));
      g.fill();
      g.strokeStyle = 'rgba(0,0,0,0.25)';
      g.stroke();
    }
    // axes along the floor's edges, with the ranges and units
    g.strokeStyle = '#333'; g.fillStyle = '#000';
    const axis = (a, b, label, lo, hi) => {
      const A = proj(...a), B = proj(...b);
      g.beginPath(); g.moveTo(A[0], A[1]); g.lineTo(B[0], B[1]); g.stroke();
      g.fillText(short(lo), A[0] - 10, A[1] + 14); g.fillText(short(hi), B[0] - 10, B[1] + 14);
      g.fillText(label, (A[0] + B[0]) / 2 - 20, (A[1] + B[1]) / 2 + 28);
    };
    // the x and y axes on two of the floor's edges, z up a corner
    g.strokeStyle = '#333';
    axis([-1, -1, -ZR], [1, -1, -ZR], vx.name + unitOf(vx), vx.min, vx.max);
    axis([-1, -1, -ZR], [-1, 1, -ZR], vy.name + unitOf(vy), vy.min, vy.max);
    const Z0 = proj(-1, 1, -ZR), Z1 = proj(-1, 1, ZR);
    g.beginPath(); g.moveTo(Z0[0], Z0[1]); g.lineTo(Z1[0], Z1[1]); g.stroke();
    g.fillText(short(zmin), Z0[0] - 40, Z0[1]);
    g.fillText(short(zmax), Z1[0] - 40, Z1[1]);
    // the sliders' point
    const xs = (this.x[s.ix] - vx.min) / (vx.max - vx.min) * 2 - 1;
    const ys = (this.x[s.iy] - vy.min) / (vy.max - vy.min) * 2 - 1;
    if (isFinite(s.here) && Math.abs(xs) <= 1 && Math.abs(ys) <= 1) {
      const Q = proj(xs, ys, (zn(s.here) - 0.5) * 2 * ZR);
      g.fillStyle = '#e00'; g.beginPath(); g.arc(Q[0], Q[1], 5, 0, 2 * Math.PI); g.fill();
    }
    // the colour bar, with the output's name and unit
    const bx = W - 90, by = 40, bh = H - 120;
    for (let k = 0; k < bh; ++k) { g.fillStyle = colour(1 - k / bh); g.fillRect(bx, by + k, 18, 1); }
    g.strokeStyle = '#333'; g.strokeRect(bx, by, 18, bh); g.fillStyle = '#000';
    for (let k = 0; k <= 4; ++k) {
      const v = zmax - (zmax - zmin) * k / 4;
      g.fillText(short(Math.abs(v) < 1e-9 * (zmax - zmin) ? 0 : v), bx + 22, by + bh * k / 4 + 4);
    }
    g.fillText(vo.name + unitOf(vo), bx - 20, by - 12);
  };

  function start() {
    const views = (typeof RIDELAB_VIEWS !== 'undefined') ? RIDELAB_VIEWS : [];
    // one module per FIS: each holds one loaded system
    views.forEach(spec => {
      const root = document.getElementById(spec.id);
      if (!root) return;
      RidelabEngine().then(M => {
        root.textContent = '';
        root.__view = new View(M, spec, root);
        root.setAttribute('data-ready', 'true');
      });
    });
  }
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
  else start();
})();
