// Verity overview: sort the case table by any column (click its header) and filter it by
// scene, mode, status and name; the chart and the counts stay those of the whole report.
(function () {
  "use strict";
  const table = document.getElementById("cases");
  const body = table.tBodies[0];
  const rows = Array.prototype.slice.call(body.rows);
  const f = {
    scene: document.getElementById("f-scene"),
    mode: document.getElementById("f-mode"),
    status: document.getElementById("f-status"),
    text: document.getElementById("f-text"),
  };
  const shown = document.getElementById("shown");

  function apply() {
    const text = f.text.value.trim().toLowerCase();
    let n = 0;
    rows.forEach(function (r) {
      const ok = (!f.scene.value || r.dataset.scene === f.scene.value)
        && (!f.mode.value || (" " + r.dataset.modes + " ").indexOf(" " + f.mode.value + " ") >= 0)
        && (!f.status.value || r.dataset.status === f.status.value)
        && (!text || r.dataset.id.toLowerCase().indexOf(text) >= 0);
      r.hidden = !ok;
      if (ok) n++;
    });
    shown.textContent = n + " of " + rows.length + " cases shown";
    table.dataset.shown = n;
  }

  let sorted = { col: -1, dir: 1 };
  function sortBy(col, dir) {
    const th = table.tHead.rows[0].cells[col];
    const numeric = th.dataset.type === "number";
    const key = function (r) {
      const c = r.cells[col];
      const v = c.dataset.sort !== undefined ? c.dataset.sort : c.textContent;
      return numeric ? (v === "" ? -Infinity : +v) : v;
    };
    const sortedRows = rows.slice().sort(function (x, y) {
      const a = key(x), b = key(y);
      if (a < b) return -dir;
      if (a > b) return dir;
      return (+x.dataset.order) - (+y.dataset.order);
    });
    sortedRows.forEach(function (r) { body.appendChild(r); });
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (c, i) {
      c.classList.toggle("sorted-asc", i === col && dir > 0);
      c.classList.toggle("sorted-desc", i === col && dir < 0);
    });
    sorted = { col: col, dir: dir };
    table.dataset.sortedBy = th.dataset.key + (dir > 0 ? " asc" : " desc");
  }

  Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th, i) {
    th.addEventListener("click", function () {
      const first = th.dataset.type === "number" ? -1 : 1;
      sortBy(i, sorted.col === i ? -sorted.dir : first);
    });
  });
  [f.scene, f.mode, f.status].forEach(function (s) { s.addEventListener("change", apply); });
  f.text.addEventListener("input", apply);
  apply();
  table.dataset.ready = "1";
  window.verityOverview = { sortBy: sortBy, apply: apply };
})();
