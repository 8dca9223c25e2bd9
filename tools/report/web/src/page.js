  // report.js, part page.js: the page's obligations, DOM helpers, formatting, colours, tables.
  // (web/src/ is joined into one script in one function scope: tools/report/stage_assets.cmake)

  // ---------------------------------------------------------------------------------------------
  // Page obligations: the C++ side polls flipReport.ready, then screenshots every [data-figure].

  // timings: ms since navigation start (script start, DOM built, ready), for load-time checks.
  const report = { ready: false, errors: [], figures: [], timings: { script: Math.round(performance.now()) } };
  window.flipReport = report;

  window.addEventListener("error", (e) => report.errors.push(String(e.message || e)));
  window.addEventListener("unhandledrejection", (e) => report.errors.push(String(e.reason)));

  // Figures register here and call done() once drawn; ready flips when none is pending.
  const pending = new Set();
  let built = false;

  function expectDrawn(id) {
    pending.add(id);
    let called = false;
    return function done() {
      if (called) return;
      called = true;
      pending.delete(id);
      checkReady();
    };
  }

  function checkReady() {
    if (!built || pending.size > 0 || report.ready) return;
    report.figures = Array.from(document.querySelectorAll("[data-figure]")).map((n) => n.dataset.figure);
    report.timings.ready = Math.round(performance.now());
    report.ready = true;
    document.documentElement.setAttribute("data-ready", "1");
  }

  // A figure that never draws (e.g. a zero-size container) must not hang the screenshotter.
  function readyFallback() {
    setTimeout(() => {
      if (report.ready) return;
      pending.forEach((id) => report.errors.push("figure " + id + " did not draw within 20 s"));
      pending.clear();
      checkReady();
    }, 20000);
  }

  function recordError(where, err) {
    const msg = where + ": " + (err && err.message ? err.message : String(err));
    report.errors.push(msg);
    console.error("flip report", msg, err);
    return msg;
  }

  // ---------------------------------------------------------------------------------------------
  // DOM helpers

  function el(tag, attrs, children) {
    const node = document.createElement(tag);
    if (attrs) {
      for (const k of Object.keys(attrs)) {
        const v = attrs[k];
        if (v === null || v === undefined || v === false) continue;
        if (k === "class") node.className = v;
        else if (k === "text") node.textContent = v;
        else if (k.startsWith("on")) node.addEventListener(k.slice(2), v);
        else node.setAttribute(k, v === true ? "" : String(v));
      }
    }
    append(node, children);
    return node;
  }

  function append(node, children) {
    if (children === null || children === undefined) return node;
    const list = Array.isArray(children) ? children : [children];
    for (const c of list) {
      if (c === null || c === undefined || c === false) continue;
      if (Array.isArray(c)) { append(node, c); continue; }
      node.appendChild(typeof c === "object" ? c : document.createTextNode(String(c)));
    }
    return node;
  }

  function note(text, cls) {
    return el("div", { class: "note" + (cls ? " " + cls : ""), text: text });
  }

  function section(title, children, id) {
    return el("section", { class: "section", id: id }, [el("h2", { text: title }), children]);
  }

  // A self-contained figure box: title, subtitle, body, legend; data-figure makes it screenshot-able.
  function figureBox(id, title, subtitle) {
    const body = el("div", { class: "fig-body" });
    const legend = el("div", { class: "fig-legend" });
    const root = el("figure", { class: "figure", "data-figure": id }, [
      el("div", { class: "fig-title", text: title }),
      subtitle ? el("div", { class: "fig-sub", text: subtitle }) : null,
      body,
      legend,
    ]);
    return { root, body, legend };
  }

  // ---------------------------------------------------------------------------------------------
  // Formatting

  function isNum(v) {
    return typeof v === "number" && isFinite(v);
  }

  // Significant digits, integers verbatim, exponent only for extreme magnitudes.
  function fmtNum(v, sig) {
    if (v === null || v === undefined) return "—";
    if (typeof v === "boolean") return v ? "yes" : "no";
    if (typeof v !== "number") return String(v);
    if (!isFinite(v)) return "—";
    if (Number.isInteger(v)) return String(v);
    const digits = sig || 3;
    const a = Math.abs(v);
    if (a >= 1e6 || a < 1e-5) return v.toExponential(digits - 1);
    if (a >= Math.pow(10, digits)) return v.toFixed(0);
    return String(Number(v.toPrecision(digits)));
  }

  function fmtMeanSd(m, sd) {
    if (!isNum(m)) return "—";
    return isNum(sd) && sd > 0 ? fmtNum(m) + " ± " + fmtNum(sd, 2) : fmtNum(m);
  }

  function fmtTime(t) {
    return "t = " + (isNum(t) ? t.toFixed(1) : "—") + " s";
  }

  function allNull(arr) {
    if (!Array.isArray(arr)) return true;
    for (const v of arr) if (v !== null && v !== undefined) return false;
    return true;
  }

  // ---------------------------------------------------------------------------------------------
  // Colours (Tableau 10 for series; event classes as the brief fixes them)

  const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
    "#7f7f7f", "#bcbd22", "#17becf"];
  const EVENT_COLOURS = { collision: "#d62728", fault: "#ff7f0e", down: "#7f7f7f", command: "#1f5fd6" };
  const EVENT_CLASSES = ["collision", "fault", "down", "command"];

  // Viridis, 9 stops: perceptually uniform and readable in greyscale print.
  const VIRIDIS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
    [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]];

  function viridis(u) {
    const x = Math.min(1, Math.max(0, u)) * (VIRIDIS.length - 1);
    const i = Math.min(VIRIDIS.length - 2, Math.floor(x));
    const w = x - i;
    const a = VIRIDIS[i];
    const b = VIRIDIS[i + 1];
    return [0, 1, 2].map((k) => Math.round(a[k] + (b[k] - a[k]) * w));
  }

  function rgbCss(c) {
    return "rgb(" + c[0] + "," + c[1] + "," + c[2] + ")";
  }

  function luminance(c) {
    return (0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]) / 255;
  }

  // ---------------------------------------------------------------------------------------------
  // Tables: sortable by clicking a header; null sorts last either way.

  function isMissing(v) {
    return v === null || v === undefined || (typeof v === "number" && !isFinite(v));
  }

  function compareValues(a, b) {
    const an = isMissing(a);
    const bn = isMissing(b);
    if (an || bn) return an === bn ? 0 : an ? 1 : -1;
    if (typeof a === "number" || typeof a === "boolean") return Number(a) - Number(b);
    return String(a).localeCompare(String(b), undefined, { numeric: true });
  }

  // columns: [{label, title, num, value(row) -> sort key, cell(row) -> node|string}]
  function dataTable(columns, rows, opts) {
    const o = opts || {};
    const tbody = el("tbody");
    const state = { col: -1, dir: 1 };
    const ths = columns.map((c, ci) =>
      el("th", { class: c.num ? "num" : null, title: c.title || (o.sortable !== false ? "click to sort" : null),
        onclick: o.sortable === false ? null : () => sortBy(ci) }, c.label));

    function render() {
      const order = rows.map((r, i) => i);
      if (state.col >= 0) {
        const c = columns[state.col];
        order.sort((i, j) => {
          const a = c.value(rows[i]);
          const b = c.value(rows[j]);
          const d = compareValues(a, b);
          return (isMissing(a) || isMissing(b) ? d : d * state.dir) || i - j;   // missing stays last
        });
      }
      tbody.textContent = "";
      for (const i of order) {
        const r = rows[i];
        const attrs = o.rowAttrs ? o.rowAttrs(r, i) : null;
        tbody.appendChild(el("tr", attrs, columns.map((c) => el("td", { class: c.num ? "num" : null }, c.cell(r)))));
      }
      ths.forEach((th, k) => th.setAttribute("aria-sort", k === state.col ? (state.dir > 0 ? "ascending" : "descending") : "none"));
    }

    function sortBy(ci) {
      state.dir = state.col === ci ? -state.dir : 1;
      state.col = ci;
      render();
    }

    render();
    const table = el("table", { class: "data" + (o.className ? " " + o.className : ""), id: o.id },
      [el("thead", null, el("tr", null, ths)), tbody]);
    return el("div", { class: "table-wrap" + (o.tall ? " tall" : "") }, table);
  }
