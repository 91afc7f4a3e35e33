// Verity case page: one viewport showing realtime, reference, FLIP map and error map, switched
// by keys 1–4 (as tev does) and split by a swipe handle; wheel zoom to pixels (nearest
// neighbour), drag to pan, and a probe that reads both colours, the error, the FLIP value and
// the masks under the cursor. Every pixel comes from data: URIs in the page (a canvas fed from
// data: URIs is not tainted, so getImageData works on a page opened from disk).
(function () {
  "use strict";
  const D = JSON.parse(document.getElementById("verity-data").textContent);
  const W = D.width, H = D.height;
  const NAMES = ["realtime", "reference", "flip", "error"];
  const TITLES = { realtime: "1 realtime", reference: "2 reference", flip: "3 FLIP", error: "4 error" };
  const vp = document.getElementById("viewport");
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const handle = document.getElementById("handle");
  const st = { a: 0, b: 1, split: 1, zoom: 1, ox: 0, oy: 0, probe: null, ready: false };
  let moved = false; // zoomed or panned since the last fit
  const raw = {}; // RGBA bytes of each embedded image
  const views = {}; // an offscreen canvas per view

  function decode(uri) {
    return new Promise(function (ok, fail) {
      const img = new Image();
      img.onload = function () {
        const c = document.createElement("canvas");
        c.width = W; c.height = H;
        const g = c.getContext("2d");
        g.drawImage(img, 0, 0);
        ok(g.getImageData(0, 0, W, H).data);
      };
      img.onerror = function () { fail(new Error("cannot decode an embedded image")); };
      img.src = uri;
    });
  }

  // The error map of compare's maps::abs_heat_rgb8: the largest channel error, black → red →
  // yellow → white at 16 steps; a non-zero error never black.
  function heat(e) {
    let t = e > 0 ? Math.max(e / D.heat_full_scale, 0.08) : 0;
    t = Math.min(Math.max(t, 0), 1) * 3;
    const c = function (x) { return Math.round(Math.min(Math.max(x, 0), 1) * 255); };
    return [c(t), c(t - 1), c(t - 2)];
  }

  function build() {
    const n = W * H;
    const make = function (name, fill) {
      const c = document.createElement("canvas");
      c.width = W; c.height = H;
      const g = c.getContext("2d");
      const im = g.createImageData(W, H);
      fill(im.data);
      g.putImageData(im, 0, 0);
      views[name] = c;
    };
    make("realtime", function (d) { d.set(raw.realtime); for (let i = 0; i < n; i++) d[4 * i + 3] = 255; });
    make("reference", function (d) { d.set(raw.reference); for (let i = 0; i < n; i++) d[4 * i + 3] = 255; });
    make("flip", function (d) {
      for (let i = 0; i < n; i++) {
        const v = raw.flip[4 * i];
        d[4 * i] = D.magma[3 * v]; d[4 * i + 1] = D.magma[3 * v + 1]; d[4 * i + 2] = D.magma[3 * v + 2]; d[4 * i + 3] = 255;
      }
    });
    make("error", function (d) {
      const a = raw.realtime, b = raw.reference;
      for (let i = 0; i < n; i++) {
        const e = Math.max(Math.abs(a[4 * i] - b[4 * i]), Math.abs(a[4 * i + 1] - b[4 * i + 1]), Math.abs(a[4 * i + 2] - b[4 * i + 2]));
        const c = heat(e);
        d[4 * i] = c[0]; d[4 * i + 1] = c[1]; d[4 * i + 2] = c[2]; d[4 * i + 3] = 255;
      }
    });
  }

  function resize() {
    const r = vp.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(r.width * dpr));
    canvas.height = Math.max(1, Math.round(r.height * dpr));
  }

  // Viewport size in CSS pixels.
  function size() { const r = vp.getBoundingClientRect(); return [r.width, r.height]; }

  function fit() {
    moved = false;
    const s = size();
    st.zoom = Math.min(s[0] / W, s[1] / H);
    st.ox = (W - s[0] / st.zoom) / 2;
    st.oy = (H - s[1] / st.zoom) / 2;
    draw();
  }

  function zoomAt(factor, mx, my) {
    const z = Math.min(Math.max(st.zoom * factor, 0.05), 256);
    const ix = st.ox + mx / st.zoom, iy = st.oy + my / st.zoom;
    st.zoom = z;
    moved = true;
    st.ox = ix - mx / z;
    st.oy = iy - my / z;
    draw();
  }

  function draw() {
    if (!st.ready) return;
    const s = size();
    // The canvas follows the viewport's size (a resize the observer has not reported yet).
    const want = Math.max(1, Math.round(s[0] * (window.devicePixelRatio || 1)));
    if (canvas.width !== want) resize();
    const dpr = canvas.width / s[0];
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.imageSmoothingEnabled = false;
    const splitX = Math.round(st.split * canvas.width);
    const put = function (name, x0, x1) {
      if (x1 <= x0) return;
      ctx.save();
      ctx.beginPath(); ctx.rect(x0, 0, x1 - x0, canvas.height); ctx.clip();
      ctx.setTransform(st.zoom * dpr, 0, 0, st.zoom * dpr, -st.ox * st.zoom * dpr, -st.oy * st.zoom * dpr);
      ctx.drawImage(views[name], 0, 0);
      ctx.restore();
    };
    put(NAMES[st.a], 0, splitX);
    put(NAMES[st.b], splitX, canvas.width);
    if (st.probe && st.zoom >= 4) {
      ctx.strokeStyle = "#0ff"; ctx.lineWidth = 1;
      const x = (st.probe[0] - st.ox) * st.zoom * dpr, y = (st.probe[1] - st.oy) * st.zoom * dpr;
      ctx.strokeRect(x + 0.5, y + 0.5, st.zoom * dpr - 1, st.zoom * dpr - 1);
    }
    handle.style.left = (st.split * 100) + "%";
    document.getElementById("label-a").textContent = TITLES[NAMES[st.a]];
    const lb = document.getElementById("label-b");
    lb.textContent = TITLES[NAMES[st.b]];
    lb.style.display = st.split < 1 ? "" : "none";
    document.querySelectorAll("[data-view]").forEach(function (b) {
      b.classList.toggle("on", +b.dataset.view === st.a);
    });
    vp.dataset.view = NAMES[st.a];
    vp.dataset.second = NAMES[st.b];
    vp.dataset.split = st.split.toFixed(3);
    vp.dataset.zoom = st.zoom.toFixed(4);
  }

  function hex(r, g, b) { return "#" + [r, g, b].map(function (v) { return v.toString(16).padStart(2, "0"); }).join(""); }
  function rgb(d, i) { return [d[4 * i], d[4 * i + 1], d[4 * i + 2]]; }
  function mask(d, i) {
    const o = d[4 * i], h = d[4 * i + 1], g = d[4 * i + 2];
    return (o ? "object " + (o - 1) : "no object") + (h ? ", halo bit " + (h - 1) : "") + (g ? ", glass " + (g - 1) : "");
  }

  // Shows the pixel (x, y) in the probe table; returns what it shows (for tests).
  function probe(x, y) {
    const out = document.getElementById("probe");
    if (x < 0 || y < 0 || x >= W || y >= H) {
      st.probe = null;
      out.dataset.x = ""; out.dataset.y = "";
      document.getElementById("p-xy").textContent = "outside the frame";
      draw();
      return null;
    }
    st.probe = [x, y];
    const i = y * W + x;
    const a = rgb(raw.realtime, i), b = rgb(raw.reference, i);
    const e = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    const flip = raw.flip[4 * i] / 255;
    const v = {
      x: x, y: y, realtime: a, reference: b, error: e,
      max_error: Math.max(Math.abs(e[0]), Math.abs(e[1]), Math.abs(e[2])),
      flip: flip,
      realtime_mask: [raw.rtmasks[4 * i], raw.rtmasks[4 * i + 1], raw.rtmasks[4 * i + 2]],
      reference_mask: [raw.refmasks[4 * i], raw.refmasks[4 * i + 1], raw.refmasks[4 * i + 2]],
    };
    const set = function (id, html) { document.getElementById(id).innerHTML = html; };
    set("p-xy", x + ", " + y);
    set("p-rt", '<span class=swatch style="background:' + hex(a[0], a[1], a[2]) + '"></span> ' + a.join(", "));
    set("p-ref", '<span class=swatch style="background:' + hex(b[0], b[1], b[2]) + '"></span> ' + b.join(", "));
    set("p-err", e.map(function (c) { return (c > 0 ? "+" : "") + c; }).join(", ") + " (max " + v.max_error + " steps)");
    set("p-flip", flip.toFixed(3));
    set("p-mrt", mask(raw.rtmasks, i));
    set("p-mref", mask(raw.refmasks, i));
    out.dataset.x = x; out.dataset.y = y;
    out.dataset.value = JSON.stringify(v);
    draw();
    return v;
  }

  function eventPixel(ev) {
    const r = vp.getBoundingClientRect();
    const mx = ev.clientX - r.left, my = ev.clientY - r.top;
    return [mx, my, Math.floor(st.ox + mx / st.zoom), Math.floor(st.oy + my / st.zoom)];
  }

  let drag = null;
  vp.addEventListener("mousedown", function (ev) {
    vp.focus();
    if (ev.target === handle) { drag = { handle: true }; }
    else { drag = { x: ev.clientX, y: ev.clientY, ox: st.ox, oy: st.oy, moved: false }; }
    ev.preventDefault();
  });
  window.addEventListener("mousemove", function (ev) {
    if (drag && drag.handle) {
      const r = vp.getBoundingClientRect();
      st.split = Math.min(Math.max((ev.clientX - r.left) / r.width, 0), 1);
      draw();
      return;
    }
    if (drag) {
      const dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 2) drag.moved = true;
      st.ox = drag.ox - dx / st.zoom; st.oy = drag.oy - dy / st.zoom;
      moved = true;
      draw();
    }
  });
  window.addEventListener("mouseup", function () { drag = null; });
  vp.addEventListener("mousemove", function (ev) {
    if (!st.ready || (drag && drag.handle)) return;
    const p = eventPixel(ev);
    probe(p[2], p[3]);
  });
  vp.addEventListener("wheel", function (ev) {
    const p = eventPixel(ev);
    zoomAt(ev.deltaY < 0 ? 1.25 : 0.8, p[0], p[1]);
    ev.preventDefault();
  }, { passive: false });

  function key(ev) {
    if (ev.target && (ev.target.tagName === "INPUT" || ev.target.tagName === "SELECT")) return;
    const k = ev.key;
    const digit = ev.code && ev.code.indexOf("Digit") === 0 ? +ev.code.slice(5) : +k;
    if (digit >= 1 && digit <= 4) {
      if (ev.shiftKey) st.b = digit - 1; else st.a = digit - 1;
      draw();
    } else if (k === "f" || k === "0") fit();
    else if (k === "+" || k === "=") { const s = size(); zoomAt(1.25, s[0] / 2, s[1] / 2); }
    else if (k === "-") { const s = size(); zoomAt(0.8, s[0] / 2, s[1] / 2); }
    else if (k === "s") { st.split = st.split < 1 ? 1 : 0.5; draw(); }
    else if (k === "ArrowLeft" || k === "ArrowRight" || k === "ArrowUp" || k === "ArrowDown") {
      if (!st.probe) return;
      const x = st.probe[0] + (k === "ArrowLeft" ? -1 : k === "ArrowRight" ? 1 : 0);
      const y = st.probe[1] + (k === "ArrowUp" ? -1 : k === "ArrowDown" ? 1 : 0);
      probe(Math.min(Math.max(x, 0), W - 1), Math.min(Math.max(y, 0), H - 1));
    } else return;
    ev.preventDefault();
  }
  document.addEventListener("keydown", key);
  document.querySelectorAll("[data-view]").forEach(function (b) {
    b.addEventListener("click", function (ev) {
      const v = +b.dataset.view;
      if (ev.shiftKey) st.b = v; else st.a = v;
      draw();
    });
  });
  document.getElementById("fit").addEventListener("click", fit);
  document.getElementById("swipe").addEventListener("click", function () { st.split = st.split < 1 ? 1 : 0.5; draw(); });
  // Keep the canvas at the viewport's size; refit until the user zooms or pans.
  new ResizeObserver(function () {
    if (!st.ready) return;
    resize();
    if (moved) draw(); else fit();
  }).observe(vp);

  Promise.all(["realtime", "reference", "flip", "rtmasks", "refmasks"].map(function (k) {
    return decode(D.images[k]).then(function (d) { raw[k] = d; });
  })).then(function () {
    build();
    resize();
    st.ready = true;
    fit();
    vp.dataset.ready = "1";
  }, function (e) {
    document.getElementById("p-xy").textContent = String(e);
  });

  // For tests and the console: the state, the probe, and the pixel of an image.
  window.verity = { state: st, probe: probe, fit: fit, width: W, height: H };
})();
