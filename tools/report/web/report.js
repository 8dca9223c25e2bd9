/* FLIP report page (flip report). Plain ES2019 script, no modules: the report is opened from disk
 * (file://), where module scripts and fetch are blocked. Data comes from window.FLIP_REPORT (set by
 * the page's <page>.data.js); globals THREE (r111), THREE.OrbitControls and uPlot (1.6.32) come from
 * assets/. The file layout and data format are docs/report.md ("Files"): kinds run / sweep / index,
 * flipReport / flipReplay, data-figure ids. */
(function () {
  "use strict";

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

  // ---------------------------------------------------------------------------------------------
  // uPlot helpers

  const plots = [];          // every uPlot with its holder, resized together
  const X_AXIS_SIZE = 44;
  const Y_AXIS_SIZE = 64;    // fixed so stacked time plots share one x pixel grid

  function plotWidth(holder) {
    return Math.max(280, Math.floor(holder.clientWidth || 800));
  }

  function uplotAvailable() {
    return typeof window.uPlot === "function";
  }

  // Vertical event lines on the time axis, dashed so they never read as data.
  function eventsPlugin(events) {
    const marks = [];
    const seen = new Set();
    for (const e of events || []) {
      if (!isNum(e.t)) continue;
      const key = e.t.toFixed(3) + e.class;
      if (seen.has(key)) continue;
      seen.add(key);
      marks.push({ t: e.t, colour: EVENT_COLOURS[e.class] || "#444" });
    }
    return {
      hooks: {
        draw: [(u) => {
          if (!marks.length) return;
          const ctx = u.ctx;
          const px = uPlot.pxRatio || 1;
          const top = u.bbox.top;
          const bottom = u.bbox.top + u.bbox.height;
          ctx.save();
          ctx.lineWidth = 1.25 * px;
          ctx.setLineDash([4 * px, 3 * px]);
          ctx.globalAlpha = 0.8;
          for (const m of marks) {
            const x = u.valToPos(m.t, "x", true);
            if (x < u.bbox.left - 0.5 || x > u.bbox.left + u.bbox.width + 0.5) continue;
            ctx.strokeStyle = m.colour;
            ctx.beginPath();
            ctx.moveTo(x, top);
            ctx.lineTo(x, bottom);
            ctx.stroke();
          }
          ctx.restore();
        }],
      },
    };
  }

  // The replay's current time on the time plots, once the user has moved it: a positioned element
  // over each plot, so following the replay never redraws a plot canvas.
  const replayMarker = { t: null };
  const markers = [];

  function addReplayMarker(u) {
    const line = el("div", { class: "replay-marker" });
    u.over.appendChild(line);
    markers.push({ u, line });
  }

  function placeMarker(mk) {
    const t = replayMarker.t;
    const x = isNum(t) ? mk.u.valToPos(t, "x") : -1;
    const inside = x >= 0 && x <= mk.u.over.clientWidth;
    mk.line.style.display = inside ? "block" : "none";
    if (inside) mk.line.style.transform = "translateX(" + x.toFixed(1) + "px)";
  }

  function placeMarkers() {
    for (const mk of markers) placeMarker(mk);
  }

  function markerHooksPlugin() {
    const follow = (u) => { for (const mk of markers) if (mk.u === u) placeMarker(mk); };
    return { hooks: { setScale: [follow], setSize: [follow] } };
  }

  // Error bars (±sd) for every visible series, drawn in the series colour.
  function errorBarsPlugin(sds, colours) {
    return {
      hooks: {
        draw: [(u) => {
          const ctx = u.ctx;
          const px = uPlot.pxRatio || 1;
          const cap = 4 * px;
          ctx.save();
          ctx.lineWidth = 1.25 * px;
          for (let s = 1; s < u.series.length; s++) {
            if (!u.series[s].show || !sds[s - 1]) continue;
            ctx.strokeStyle = colours[s - 1];
            const ys = u.data[s];
            for (let i = 0; i < ys.length; i++) {
              const m = ys[i];
              const sd = sds[s - 1][i];
              if (!isNum(m) || !isNum(sd) || sd <= 0) continue;
              const x = u.valToPos(u.data[0][i], "x", true);
              const y0 = u.valToPos(m - sd, "y", true);
              const y1 = u.valToPos(m + sd, "y", true);
              ctx.beginPath();
              ctx.moveTo(x, y0);
              ctx.lineTo(x, y1);
              ctx.moveTo(x - cap, y0);
              ctx.lineTo(x + cap, y0);
              ctx.moveTo(x - cap, y1);
              ctx.lineTo(x + cap, y1);
              ctx.stroke();
            }
          }
          ctx.restore();
        }],
      },
    };
  }

  // Legend markers dashed like their series (uPlot draws them solid by default).
  function legendDash(u, i) {
    return u.series[i].dash && u.series[i].dash.length ? "dashed" : "solid";
  }

  // Marks the figure drawn on uPlot's first draw (it commits in a microtask).
  function drawnPlugin(done) {
    return { hooks: { draw: [() => done()] } };
  }

  function resizePlots() {
    for (const p of plots) {
      const w = plotWidth(p.holder);
      if (Math.abs(w - p.u.width) > 1) p.u.setSize({ width: w, height: p.u.height });
    }
  }

  // Legend chips for the event classes present, inside the figure so screenshots carry them.
  function eventLegend(events) {
    const counts = {};
    for (const e of events || []) counts[e.class] = (counts[e.class] || 0) + 1;
    const present = EVENT_CLASSES.filter((c) => counts[c]);
    if (!present.length) return null;
    return el("div", { class: "event-legend" }, [el("span", { class: "muted", text: "events:" })].concat(
      present.map((c) => el("span", { class: "chip" }, [
        el("span", { class: "swatch dashed", style: "border-color:" + EVENT_COLOURS[c] }), c + " (" + counts[c] + ")"]))));
  }

  // ---------------------------------------------------------------------------------------------
  // Run page: time plots

  const timeGroup = [];      // uPlots over sim time, zoomed together
  let syncingZoom = false;

  function syncZoomHook(u, key) {
    if (key !== "x" || syncingZoom || !built) return;
    syncingZoom = true;
    for (const o of timeGroup) {
      if (o !== u) o.setScale("x", { min: u.scales.x.min, max: u.scales.x.max });
    }
    syncingZoom = false;
  }

  // spec: {id, title, sub, x, yLabel, series: [{label, data, colour, dash, width}], events}
  function timePlot(spec) {
    const fig = figureBox(spec.id, spec.title, spec.sub);
    const x = spec.x || [];
    for (const s of spec.series) {
      if (!allNull(s.data) && s.data.length !== x.length) {
        recordError("plot " + spec.id, s.label + " has " + s.data.length + " values for " + x.length + " times");
      }
    }
    const usable = spec.series.filter((s) => !allNull(s.data) && s.data.length === x.length);
    const missing = spec.series.filter((s) => usable.indexOf(s) < 0 && !s.constant);
    if (!uplotAvailable()) {
      fig.body.appendChild(note("uPlot did not load (assets/uPlot.iife.min.js); no plot."));
      return fig.root;
    }
    if (!x.length || usable.every((s) => s.constant)) {
      fig.body.appendChild(note("no values recorded"));
      return fig.root;
    }
    const done = expectDrawn(spec.id);
    const opts = {
      width: 800,
      height: spec.height || 230,
      scales: { x: { time: false } },
      series: [{ label: "sim time (s)", value: (u, v) => (isNum(v) ? v.toFixed(2) + " s" : "—") }].concat(
        usable.map((s) => ({
          label: s.label, stroke: s.colour, width: s.width || 1.5, dash: s.dash, spanGaps: false,
          points: { show: false }, value: (u, v) => (isNum(v) ? fmtNum(v, 4) : "—"),
        }))),
      axes: [
        { label: "sim time (s)", size: X_AXIS_SIZE, grid: { stroke: "#eee" } },
        { label: spec.yLabel, size: Y_AXIS_SIZE, grid: { stroke: "#eee" }, values: (u, vals) => vals.map((v) => fmtNum(v, 3)) },
      ],
      cursor: { sync: { key: "flip-time" }, drag: { x: true, y: false } },
      legend: { live: true, markers: { dash: legendDash } },
      plugins: [eventsPlugin(spec.events), markerHooksPlugin(), drawnPlugin(done)],
      hooks: { setScale: [syncZoomHook] },
    };
    if (spec.yMin !== undefined) {
      opts.scales.y = { range: (u, lo, hi) => uPlot.rangeNum(Math.min(spec.yMin, lo), hi, 0.1, true) };
    }
    const data = [x].concat(usable.map((s) => s.data));
    const u = new uPlot(opts, data, fig.body);
    plots.push({ u, holder: fig.body });
    timeGroup.push(u);
    addReplayMarker(u);
    seekOnClick(u);
    append(fig.legend, [
      eventLegend(spec.events),
      missing.length ? el("div", { class: "muted small", text: missing.map((s) => s.label).join(", ") + ": no values recorded" }) : null,
    ]);
    return fig.root;
  }

  // Clicking a time plot (not dragging a zoom box) moves the replay there.
  function seekOnClick(u) {
    let down = null;
    u.over.addEventListener("mousedown", (e) => { down = [e.clientX, e.clientY]; });
    u.over.addEventListener("click", (e) => {
      if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 3) return;
      const t = u.posToVal(u.cursor.left, "x");
      if (window.flipReplay && window.flipReplay.frames > 0 && isNum(t)) window.flipReplay.setTime(t);
    });
  }

  function constantSeries(n, v) {
    const a = new Array(n);
    for (let i = 0; i < n; i++) a[i] = v;
    return a;
  }

  function runPlots(R) {
    const s = R.series || {};
    const t = s.t || [];
    const ev = R.events || [];
    const info = R.info || {};
    const cd = isNum(info.collision_distance_m) ? info.collision_distance_m : null;
    const pl = R.planning || {};
    const nw = R.network || {};
    const bucket = isNum(R.planning_bucket_s) ? R.planning_bucket_s : null;
    const specs = [
      { id: "e_dist", title: "Formation error e_dist", yLabel: "e_dist (m)", x: t, events: ev,
        sub: "distance to the desired formation at its optimal alignment (FLIP Eq. 1); all agents and normal agents only",
        series: [
          { label: "all agents", data: s.e_dist, colour: PALETTE[0], width: 1.75 },
          { label: "normal agents", data: s.e_dist_normal, colour: PALETTE[4], width: 1.5, dash: [6, 3] }] },
      { id: "laplacian", title: "Normalized-Laplacian formation distance", yLabel: "Laplacian distance (–)", x: t, events: ev,
        sub: "Quan et al. (ICRA 2022), dimensionless",
        series: [{ label: "Laplacian distance", data: s.laplacian, colour: PALETTE[5], width: 1.75 }] },
      { id: "distances", title: "Minimum distances", yLabel: "distance (m)", x: t, events: ev, yMin: 0,
        sub: "closest agent pair (centre to centre) and closest agent to an obstacle (clearance); dashed: collision limits",
        series: [
          { label: "min agent–agent distance", data: s.min_agent_distance_m, colour: PALETTE[0], width: 1.75 },
          { label: "agent contact 2r = " + fmtNum(cd) + " m", data: cd === null ? null : constantSeries(t.length, cd),
            colour: PALETTE[0], dash: [6, 4], width: 1, constant: true },
          { label: "min obstacle clearance", data: s.min_obstacle_clearance_m, colour: PALETTE[2], width: 1.75 },
          { label: "obstacle contact 0 m", data: constantSeries(t.length, 0), colour: PALETTE[2], dash: [6, 4], width: 1, constant: true }] },
      { id: "planning", title: "Planning time", yLabel: "planning time (ms)", x: pl.t, events: ev, yMin: 0,
        sub: "over all agents' plans" + (bucket ? " per " + fmtNum(bucket) + " s bucket" : "") + " (wall time)",
        series: [
          { label: "mean", data: pl.mean_ms, colour: PALETTE[0], width: 1.75 },
          { label: "max", data: pl.max_ms, colour: PALETTE[9], width: 1.25 }] },
      { id: "network", title: "Network impairments (cumulative)", yLabel: "count", x: nw.t, events: ev, yMin: 0,
        sub: "all processes: datagrams dropped and delayed by the impairment layer, samples rejected",
        series: [
          { label: "datagrams dropped", data: nw.dropped, colour: PALETTE[4], width: 1.75 },
          { label: "datagrams delayed", data: nw.delayed, colour: PALETTE[5], width: 1.5 },
          { label: "samples rejected", data: nw.rejected, colour: PALETTE[9], width: 1.5, dash: [6, 3] }] },
    ];
    return el("div", { class: "plot-stack" }, specs.map((spec) => guarded("plot " + spec.id, () => timePlot(spec))));
  }

  // One broken section shows its error instead of taking the page down.
  function guarded(where, fn) {
    try {
      return fn();
    } catch (err) {
      return note(recordError(where, err), "error");
    }
  }

  // ---------------------------------------------------------------------------------------------
  // Run page: header, cards, events, agents

  function header(title, lines, up, kindLabel) {
    return el("header", { class: "page-header" }, [
      el("div", { class: "crumbs" }, [
        up ? el("a", { href: up, class: "up", text: "↑ up" }) : null,
        el("span", { class: "kind", text: kindLabel }),
      ]),
      el("h1", { text: title }),
      el("div", { class: "meta" }, lines.filter(Boolean).map((l) => el("div", null, l))),
    ]);
  }

  function codeLine(label, value) {
    if (value === null || value === undefined || value === "") return null;
    return [el("span", { class: "muted", text: label + " " }), el("code", { text: String(value) })];
  }

  function infoChips(info) {
    const items = [
      ["method", info.method], ["agents", info.agents], ["radius", isNum(info.radius_m) ? fmtNum(info.radius_m) + " m" : null],
      ["map", info.map], ["network", info.network], ["seed", info.seed],
      ["duration", isNum(info.duration_s) ? fmtNum(info.duration_s) + " s" : null],
      ["abnormal", Array.isArray(info.abnormal_agents) && info.abnormal_agents.length ? info.abnormal_agents.join(", ") : null],
    ];
    return el("div", { class: "chips" }, items.filter((i) => i[1] !== null && i[1] !== undefined && i[1] !== "")
      .map((i) => el("span", { class: "chip info" }, [el("span", { class: "muted", text: i[0] + " " }), String(i[1])])));
  }

  function card(label, value, sub, cls) {
    return el("div", { class: "card" + (cls ? " " + cls : "") }, [
      el("div", { class: "card-label", text: label }),
      el("div", { class: "card-value", text: value }),
      sub ? el("div", { class: "card-sub", text: sub }) : null,
    ]);
  }

  function pair(a, b, unit) {
    if (!isNum(a) && !isNum(b)) return "—";
    return fmtNum(a) + " / " + fmtNum(b) + (unit ? " " + unit : "");
  }

  function summaryCards(S, info) {
    const n = isNum(S.agents) ? S.agents : info.agents;
    const reached = S.agents_reached_goal;
    const co = isNum(S.collisions_obstacle) ? S.collisions_obstacle : null;
    const ca = isNum(S.collisions_agent) ? S.collisions_agent : null;
    const coll = co === null && ca === null ? null : (co || 0) + (ca || 0);
    const planMean = S.t_plan_mean_ms;
    return el("div", { class: "cards" }, [
      card("agents at goal", isNum(reached) ? reached + " / " + fmtNum(n) : "—", null,
        isNum(reached) && isNum(n) && reached < n ? "warn" : null),
      card("collisions", fmtNum(coll), "obstacle " + fmtNum(co) + " · agent " + fmtNum(ca),
        coll === null ? null : coll > 0 ? "bad" : "good"),
      card("e_dist all", pair(S.e_dist_mean, S.e_dist_final, "m"), "mean / final"),
      card("e_dist normal", pair(S.e_dist_normal_mean, S.e_dist_normal_final, "m"), "mean / final"),
      card("planning time", isNum(planMean) ? fmtMeanSd(planMean, S.t_plan_std_ms) + " ms" : "—",
        "mean ± sd" + (isNum(S.plans) ? " over " + S.plans + " plans" : "")),
      card("plan failures", fmtNum(S.plan_failures), isNum(S.plans) ? "of " + S.plans + " plans" : null,
        S.plan_failures > 0 ? "warn" : null),
      card("messages", [S.messages_dropped, S.messages_delayed, S.samples_rejected].map((v) => fmtNum(v)).join(" / "),
        "dropped / delayed / rejected"),
      card("min distances", pair(S.min_agent_distance_m, S.min_obstacle_clearance_m, "m"), "agent–agent / obstacle clearance"),
      card("real-time factor", isNum(S.real_time_factor) ? S.real_time_factor.toFixed(2) : "—", "sim time / wall time"),
      card("sim duration", isNum(S.sim_duration_s) ? fmtNum(S.sim_duration_s, 4) + " s" : "—",
        isNum(S.wall_duration_s) ? "wall " + fmtNum(S.wall_duration_s, 4) + " s" : null),
    ]);
  }

  // Every key of summary.json, folded away: the cards show the headline ones.
  function summaryDetails(S) {
    const keys = S && typeof S === "object" ? Object.keys(S).sort() : [];
    if (!keys.length) return null;
    return el("details", { class: "summary-all" }, [
      el("summary", { text: "all " + keys.length + " summary values (summary.json)" }),
      el("div", { class: "kv" }, keys.map((k) => el("div", { class: "kv-row" }, [
        el("span", { class: "muted", text: k }), el("span", { class: "kv-v", text: fmtNum(S[k], 6) })]))),
    ]);
  }

  function eventsTable(events) {
    if (!events || !events.length) return note("no events recorded");
    const rows = events.slice().sort((a, b) => compareValues(a.t, b.t));
    const cols = [
      { label: "t (s)", num: true, value: (e) => e.t, cell: (e) => (isNum(e.t) ? e.t.toFixed(2) : "—") },
      { label: "kind", value: (e) => e.kind, cell: (e) => el("span", { class: "chip" }, [
        el("span", { class: "swatch", style: "background:" + (EVENT_COLOURS[e.class] || "#444") }), e.kind]) },
      { label: "agents", value: (e) => (e.agents && e.agents.length ? e.agents[0] : null),
        cell: (e) => (e.agents && e.agents.length ? e.agents.join(", ") : "—") },
      { label: "label", value: (e) => e.label, cell: (e) => e.label || "" },
    ];
    return el("div", null, [
      dataTable(cols, rows, {
        className: "events", tall: true,
        rowAttrs: (e) => ({ class: "clickable ev-" + e.class, title: "show in the replay",
          onclick: () => { if (window.flipReplay && window.flipReplay.frames > 0) window.flipReplay.setTime(Math.max(0, e.t - 1)); } }),
      }),
      el("div", { class: "muted small", text: events.length + " events; click a row to show it in the replay" }),
    ]);
  }

  function agentsTable(agents, info) {
    if (!agents || !Array.isArray(agents.columns) || !agents.columns.length || !agents.rows || !agents.rows.length) {
      return note("no per-agent data recorded");
    }
    const abnormal = new Set(info.abnormal_agents || []);
    const reachedCol = agents.columns.indexOf("reached_goal");
    const sample = agents.rows[0];
    const cols = agents.columns.map((name, ci) => ({
      label: name, num: typeof sample[ci] === "number",
      value: (r) => r[ci],
      cell: (r) => fmtNum(r[ci], 4),
    }));
    return el("div", null, [
      dataTable(cols, agents.rows, {
        className: "agents", tall: true,
        rowAttrs: (r) => ({ class: [abnormal.has(r[0]) ? "abnormal" : null, reachedCol >= 0 && (r[reachedCol] === false || r[reachedCol] === 0) ? "missed" : null]
          .filter(Boolean).join(" ") || null }),
      }),
      el("div", { class: "muted small", text: agents.rows.length + " agents; orange mark: abnormal agent; red row: goal not reached; click a header to sort" }),
    ]);
  }

  function renderRun(R, app) {
    const info = R.info || {};
    append(app, header(R.title || R.id || "run", [
      codeLine("run", R.id), codeLine("dir", R.run_dir),
      R.generated_utc ? el("span", { class: "muted", text: "generated " + R.generated_utc }) : null,
    ], R.up, "run"));
    append(app, infoChips(info));
    append(app, guarded("summary", () => summaryCards(R.summary || {}, info)));
    append(app, guarded("summary values", () => summaryDetails(R.summary)));
    append(app, section("Over time", [
      el("p", { class: "hint", text: "Drag to zoom (all plots follow), double-click to reset, click to move the replay there." }),
      runPlots(R)]));
    append(app, section("Events", guarded("events", () => eventsTable(R.events))));
    append(app, section("3D replay", guarded("replay", () => replaySection(R.replay))));
    append(app, section("Agents", guarded("agents", () => agentsTable(R.agents, info))));
  }

  // ---------------------------------------------------------------------------------------------
  // Replay: data model

  function decodeBase64(str, Type) {
    const bin = atob(str || "");
    const n = bin.length;
    const bytes = new Uint8Array(n);
    for (let i = 0; i < n; i++) bytes[i] = bin.charCodeAt(i);
    if (Type === Uint8Array) return bytes;
    return new Type(bytes.buffer, 0, Math.floor(n / Type.BYTES_PER_ELEMENT));
  }

  function replayModel(rp) {
    const F = rp.frames | 0;
    const N = rp.agents | 0;
    if (F < 1 || N < 1 || !Array.isArray(rp.t) || rp.t.length !== F) throw new Error("replay: frames/agents/t disagree");
    const pos = decodeBase64(rp.positions, Float32Array);
    if (pos.length !== F * N * 3) throw new Error("replay: positions hold " + pos.length + " floats, expected " + F * N * 3);
    let flags = rp.flags ? decodeBase64(rp.flags, Uint8Array) : null;
    if (flags && flags.length !== F * N) flags = null;
    let ghost = rp.ghost ? decodeBase64(rp.ghost, Float32Array) : null;
    if (ghost && ghost.length !== F * N * 3) ghost = null;
    const t = Float64Array.from(rp.t, (v) => (isNum(v) ? v : 0));
    const collisions = (rp.collisions || []).filter((c) => isNum(c.t) && Array.isArray(c.position) && c.position.every(isNum));
    return {
      F, N, t, pos, flags, ghost, collisions,
      t0: t[0], t1: t[F - 1],
      radius: isNum(rp.radius_m) && rp.radius_m > 0 ? rp.radius_m : 0.15,
      trailS: isNum(rp.trail_s) && rp.trail_s > 0 ? rp.trail_s : 0,
      bounds: replayBounds(rp.bounds, pos),
      obstacles: rp.obstacles || {},
    };
  }

  // The map's bounds, or the positions' extent when the map gave none.
  function replayBounds(b, pos) {
    if (b && Array.isArray(b.min) && Array.isArray(b.max) && b.min.every(isNum) && b.max.every(isNum)) return b;
    const min = [Infinity, Infinity, Infinity];
    const max = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < pos.length; i++) {
      const v = pos[i];
      if (v !== v) continue;
      const k = i % 3;
      if (v < min[k]) min[k] = v;
      if (v > max[k]) max[k] = v;
    }
    if (!isFinite(min[0])) return { min: [-1, -1, 0], max: [1, 1, 1] };
    return { min: [min[0] - 1, min[1] - 1, Math.min(0, min[2])], max: [max[0] + 1, max[1] + 1, max[2] + 1] };
  }

  // Frame i with t[i] <= time < t[i+1] (binary search), written into out = {i, w}.
  function locateFrame(m, time, out) {
    const t = m.t;
    if (time <= t[0] || m.F === 1) { out.i = 0; out.w = 0; return out; }
    if (time >= t[m.F - 1]) { out.i = m.F - 1; out.w = 0; return out; }
    let lo = 0;
    let hi = m.F - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (t[mid] <= time) lo = mid; else hi = mid;
    }
    const dt = t[hi] - t[lo];
    out.i = lo;
    out.w = dt > 0 ? (time - t[lo]) / dt : 0;
    return out;
  }

  // Interpolated position of agent a from array arr (positions or ghost) into out[o..o+2];
  // returns false when the agent is absent (NaN) in both neighbouring frames.
  function interpAgent(m, arr, loc, a, out, o) {
    const N3 = m.N * 3;
    const b0 = loc.i * N3 + a * 3;
    const b1 = (loc.i + 1 < m.F ? loc.i + 1 : loc.i) * N3 + a * 3;
    const x0 = arr[b0];
    const x1 = arr[b1];
    const ok0 = x0 === x0;
    const ok1 = x1 === x1;
    if (!ok0 && !ok1) return false;
    if (ok0 && ok1 && loc.w > 0) {
      const w = loc.w;
      out[o] = x0 + (x1 - x0) * w;
      out[o + 1] = arr[b0 + 1] + (arr[b1 + 1] - arr[b0 + 1]) * w;
      out[o + 2] = arr[b0 + 2] + (arr[b1 + 2] - arr[b0 + 2]) * w;
    } else {
      const b = ok0 ? b0 : b1;
      out[o] = arr[b];
      out[o + 1] = arr[b + 1];
      out[o + 2] = arr[b + 2];
    }
    return true;
  }

  // ---------------------------------------------------------------------------------------------
  // Replay: controller (time, play state, DOM controls); works with or without WebGL.

  const SPEEDS = [0.25, 0.5, 1, 2, 4, 8];

  function replayController(m, view, ui) {
    const api = {
      time: m.t0, playing: false, speed: 1, frame: 0, frames: m.F,
      stats: { rendered: 0, fps: 0, renderMs: 0 },
      play, pause, setTime, setSpeed,
      toggle: () => (api.playing ? pause() : play()),
    };
    const loc = { i: 0, w: 0 };
    let lastWall = 0;
    let scheduled = false;
    let lastLabel = NaN;
    let dragging = false;      // while the slider is held, playback does not move its thumb
    let fpsT0 = 0;
    let fpsN = 0;

    function play() {
      if (api.time >= m.t1) api.time = m.t0;     // at the end, play starts over
      api.playing = true;
      lastWall = performance.now();
      ui.play.textContent = "❚❚ Pause";
      ui.play.setAttribute("aria-pressed", "true");
      fpsT0 = lastWall;
      fpsN = 0;
      request();
    }

    function pause() {
      api.playing = false;
      ui.play.textContent = "▶ Play";
      ui.play.setAttribute("aria-pressed", "false");
      request();
    }

    function setTime(t) {
      if (!isNum(t)) return;
      api.time = Math.min(m.t1, Math.max(m.t0, t));
      lastWall = performance.now();
      replayMarker.t = api.time;
      request();
    }

    function setSpeed(s) {
      const v = Number(s);
      if (!isNum(v) || v <= 0) return;
      api.speed = v;
      ui.speed.value = String(v);
    }

    function request() {
      if (scheduled) return;
      scheduled = true;
      requestAnimationFrame(frame);
    }

    function frame(now) {
      scheduled = false;
      if (api.playing) {
        api.time += (Math.max(0, now - lastWall) / 1000) * api.speed;
        lastWall = now;
        if (api.time >= m.t1) {
          api.time = m.t1;
          pause();
        }
        replayMarker.t = api.time;
      }
      const more = draw(now);
      if (api.playing) {
        countFps(now);
        request();
      } else if (more) {
        setTimeout(request, 80);     // paused but flashing: a few frames a second suffice
      }
    }

    function countFps(now) {
      fpsN++;
      if (now - fpsT0 >= 1000) {
        api.stats.fps = (fpsN * 1000) / (now - fpsT0);
        fpsN = 0;
        fpsT0 = now;
      }
    }

    // Updates the scene and the labels; returns true while something flashes.
    function draw(now) {
      locateFrame(m, api.time, loc);
      api.frame = loc.i;
      const tenths = Math.round(api.time * 10);       // the label shows 0.1 s; format only on change
      if (tenths !== lastLabel) {
        lastLabel = tenths;
        const label = fmtTime(api.time);
        ui.time.textContent = label;
        ui.overlay.textContent = label;
        if (!dragging) ui.slider.value = String(api.time);
        placeMarkers();
      }
      let more = false;
      if (view) {
        const t0 = performance.now();
        more = view.update(api.time, loc, now);
        api.stats.renderMs = performance.now() - t0;
        api.stats.rendered++;
      }
      return more;
    }

    ui.play.addEventListener("click", () => api.toggle());
    ui.speed.addEventListener("change", () => setSpeed(ui.speed.value));
    ui.slider.addEventListener("input", () => setTime(Number(ui.slider.value)));
    ui.slider.addEventListener("pointerdown", () => { dragging = true; });
    window.addEventListener("pointerup", () => { dragging = false; });
    document.addEventListener("keydown", (e) => {
      if (e.key !== " " || e.target !== document.body) return;
      e.preventDefault();
      api.toggle();
    });
    api.drawNow = () => draw(performance.now());
    api.request = request;
    api.benchmark = (n) => benchmark(n || 100);
    return api;

    // Draws n frames across the whole run back to back, waiting for the GPU after each (when there
    // is one), so the cost of a frame can be measured without the display's frame rate.
    function benchmark(n) {
      const wasPlaying = api.playing;
      const t = api.time;
      api.playing = false;
      const start = performance.now();
      let cpu = 0;
      for (let k = 0; k < n; k++) {
        api.time = m.t0 + ((m.t1 - m.t0) * k) / Math.max(1, n - 1);
        draw(performance.now());
        cpu += api.stats.renderMs;
        if (view && view.finish) view.finish();
      }
      const total = performance.now() - start;
      api.time = t;
      api.playing = wasPlaying;
      request();
      // cpu: buffer updates plus the render call's JavaScript side, without waiting for the GPU
      return { frames: n, ms_per_frame: total / n, cpu_ms_per_frame: cpu / n, fps: (1000 * n) / total };
    }
  }

  function replayControls(m) {
    const play = el("button", { id: "replay-play", type: "button", "aria-pressed": "false", text: "▶ Play" });
    const speed = el("select", { id: "replay-speed", title: "playback speed" },
      SPEEDS.map((s) => el("option", { value: String(s), selected: s === 1, text: s + "×" })));
    const slider = el("input", { id: "replay-slider", type: "range", min: String(m.t0), max: String(m.t1),
      step: "any", value: String(m.t0), "aria-label": "replay time" });
    const time = el("span", { id: "replay-time", class: "replay-time", text: fmtTime(m.t0) });
    return { play, speed, slider, time };
  }

  // Software WebGL (SwiftShader, llvmpipe: headless Chromium, a machine without a GPU) spends two
  // thirds of a frame on multisampling (120 agents: 58 ms a frame with it, 20 ms without), so it
  // draws without; a GPU draws antialiased.
  function softwareWebGL() {
    try {
      const probe = document.createElement("canvas").getContext("webgl");
      const info = probe && probe.getExtension("WEBGL_debug_renderer_info");
      const name = info ? String(probe.getParameter(info.UNMASKED_RENDERER_WEBGL)) : "";
      return /swiftshader|llvmpipe|softpipe|software/i.test(name);
    } catch (e) {
      return false;
    }
  }

  function webglContext(canvas) {
    const attrs = { antialias: !softwareWebGL(), alpha: false, preserveDrawingBuffer: true, powerPreference: "high-performance" };
    try {
      return canvas.getContext("webgl", attrs) || canvas.getContext("experimental-webgl", attrs);
    } catch (e) {
      return null;
    }
  }

  // Without a replay the API still exists (frames 0), so scripted checks need no special case.
  function replayStub() {
    const noop = () => {};
    return { time: 0, playing: false, speed: 1, frame: 0, frames: 0, play: noop, pause: noop, setTime: noop, setSpeed: noop };
  }

  function replaySection(rp) {
    window.flipReplay = replayStub();
    if (!rp) return note("no positions recorded");
    const m = replayModel(rp);
    const fig = figureBox("replay", "3D replay",
      m.N + " agents, " + m.F + (m.F === 1 ? " frame" : " frames") + " over " + fmtNum(m.t1 - m.t0, 4) + " s" +
      (m.trailS ? "; trails: last " + fmtNum(m.trailS) + " s" : "") + "; drag to orbit, wheel to zoom, right-drag to pan");
    fig.root.classList.add("replay-figure");
    const view = el("div", { class: "replay-view" });
    const overlay = el("div", { class: "replay-overlay", text: fmtTime(m.t0) });
    fig.body.appendChild(view);
    const ui = replayControls(m);
    ui.overlay = overlay;
    const done = expectDrawn("replay");
    let scene = null;
    const canvas = el("canvas", { class: "replay-canvas" });
    const gl = typeof window.THREE === "object" && THREE.WebGLRenderer ? webglContext(canvas) : null;
    if (gl) {
      view.appendChild(canvas);
      scene = guarded("replay scene", () => replayScene(m, canvas, gl, view));
      if (scene && scene.nodeType) {     // guarded returned an error note
        view.appendChild(scene);
        scene = null;
      }
    } else {
      view.appendChild(note(typeof window.THREE !== "object"
        ? "three.js did not load (assets/three.min.js); no 3D view. The controls still move the time."
        : "WebGL is not available in this browser; no 3D view. The controls still move the time.", "webgl-off"));
    }
    view.appendChild(overlay);
    if (scene) fig.legend.appendChild(replayLegend(m));
    const api = replayController(m, scene, ui);
    window.flipReplay = api;
    if (scene) scene.onChange = api.request;
    const toggles = scene ? scene.toggles() : [];
    const controls = el("div", { class: "replay-controls" }, [ui.play, ui.speed, ui.slider, ui.time].concat(toggles));
    // The first frame waits for layout (the canvas needs its width); ready waits for it.
    requestAnimationFrame(() => {
      guarded("replay first frame", () => {
        if (scene) scene.resize();
        api.drawNow();
      });
      done();
    });
    return el("div", null, [fig.root, controls]);
  }

  // OR of every flag byte: which agent states the run shows at all.
  function flagsSeen(m) {
    let seen = 0;
    if (!m.flags) return 0;
    for (let i = 0; i < m.flags.length && seen !== 7; i++) seen |= m.flags[i];
    return seen & 7;
  }

  function replayLegend(m) {
    const seen = flagsSeen(m);
    const items = [["dot", "#1f77b4", "normal agent"]];
    if (seen & 1) items.push(["dot", "#ff7f0e", "abnormal"]);
    if (seen & 2) items.push(["dot", "#9a9a9a", "down"]);
    if (seen & 4) items.push(["dot", "#d62728", "colliding (flashes)"]);
    if (m.ghost) items.push(["ring", "#2ca02c", "desired formation"]);
    if (m.trailS) items.push(["line", "#1f77b4", "trail"]);
    const o = m.obstacles;
    if ((o.cylinders && o.cylinders.length) || (o.boxes && o.boxes.length)) items.push(["square", "#8d7767", "obstacle"]);
    if (o.rings && o.rings.length) items.push(["square", "#7e57c2", "ring"]);
    if (o.voxels && o.voxels.count) {
      const stride = Math.max(1, Math.ceil(o.voxels.count / MAX_VOXELS));
      items.push(["square", "#90a4ae", "occupied voxel (" + fmtNum(o.voxels.size) + " m" +
        (stride > 1 ? "; every " + stride + "th of " + o.voxels.count + " shown" : "") + ")"]);
    }
    if (m.collisions.length) items.push(["burst", "#d62728", "collision (" + m.collisions.length + ")"]);
    items.push(["text", "", "floor grid " + gridStep(m.bounds) + " m; axes x red, y green, z blue (" + axisLength(m.bounds) + " m)"]);
    return el("div", { class: "replay-legend" }, items.map((it) => el("span", { class: "chip" }, [
      it[0] === "text" ? null : el("span", { class: "sym " + it[0], style: "--c:" + it[1] }), it[2]])));
  }

  // ---------------------------------------------------------------------------------------------
  // Replay: three.js scene. World is z-up (camera.up = +z); no per-frame allocation.

  const COL = {
    normal: [0x1f / 255, 0x77 / 255, 0xb4 / 255], abnormal: [1, 0x7f / 255, 0x0e / 255],
    down: [0x9a / 255, 0x9a / 255, 0x9a / 255], red: [0xd6 / 255, 0x27 / 255, 0x28 / 255], white: [1, 1, 1],
  };
  const MAX_VOXELS = 40000;
  const MAX_TRAIL_SEGMENTS = 30;

  function replayScene(m, canvas, gl, holder) {
    const renderer = new THREE.WebGLRenderer({ canvas, context: gl, antialias: gl.getContextAttributes().antialias,
      preserveDrawingBuffer: true });
    renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    renderer.setClearColor(0xffffff, 1);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xffffff);
    const world = new THREE.Group();
    scene.add(world);
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 0.65);
    sun.position.set(-0.4, -0.8, 1);
    scene.add(sun);

    const b = m.bounds;
    const camera = new THREE.PerspectiveCamera(40, 16 / 9, 0.01, 1000);
    camera.up.set(0, 0, 1);      // before OrbitControls, which captures up at construction
    const controls = new THREE.OrbitControls(camera, canvas);
    controls.enableKeys = false;
    controls.enableDamping = false;
    let userMoved = false;
    controls.addEventListener("start", () => { userMoved = true; });
    frameCamera(camera, controls, b);

    addFloor(world, b);
    addObstacles(world, m.obstacles);
    const agents = agentMeshes(m);
    world.add(agents.mesh);
    const trails = m.trailS ? trailLines(m) : null;
    if (trails) world.add(trails.lines);
    const ghost = m.ghost ? ghostPoints(m) : null;
    if (ghost) world.add(ghost.points);
    const bursts = m.collisions.length ? burstMeshes(m) : null;
    if (bursts) world.add(bursts.mesh);

    const self = {
      onChange: null, sizeFactor: 1, showTrails: true, showGhost: true,
      update, resize, toggles,
      finish: () => { const px = new Uint8Array(4); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); },
    };
    controls.addEventListener("change", () => self.onChange && self.onChange());
    widthListeners.push(() => { resize(); if (self.onChange) self.onChange(); });

    // Until the user moves the camera, the view is refitted to the map and the canvas is made no
    // taller than the fitted map needs (a long flat map should not leave white bands).
    function resize() {
      const w = Math.max(300, holder.clientWidth);
      const h0 = Math.round(Math.min(w * 9 / 16, Math.max(360, window.innerHeight * 0.7)));
      let h = h0;
      if (!userMoved) {
        camera.aspect = w / h0;
        const ext = frameCamera(camera, controls, b);
        h = Math.round(Math.max(w * 0.36, Math.min(h0, (h0 * (ext[1] - ext[0])) / 1.88 + 24)));
        camera.aspect = w / h;
        frameCamera(camera, controls, b);
      }
      renderer.setSize(w, h, true);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }

    // Writes every dynamic buffer for this time, renders, and says whether a flash needs frames.
    function update(time, loc, now) {
      const flash = Math.floor(now / 160) % 2;
      const colliding = agents.write(time, loc, flash, self.sizeFactor);
      if (trails) { trails.lines.visible = self.showTrails; if (self.showTrails) trails.write(time, loc, agents); }
      if (ghost) { ghost.points.visible = self.showGhost; if (self.showGhost) ghost.write(loc); }
      if (bursts) bursts.write(time);     // a burst is static while paused: no extra frames
      renderer.render(scene, camera);
      return colliding;
    }

    function toggles() {
      const boxes = [];
      if (trails) boxes.push(toggle("trails", true, (v) => { self.showTrails = v; })) ;
      if (ghost) boxes.push(toggle("desired formation", true, (v) => { self.showGhost = v; }));
      const size = el("select", { title: "draw agents larger than their radius" }, [1, 2, 4, 8].map((s) =>
        el("option", { value: String(s), text: "agents " + s + "× radius" })));
      size.addEventListener("change", () => { self.sizeFactor = Number(size.value); if (self.onChange) self.onChange(); });
      boxes.push(size);
      const reset = el("button", { type: "button", text: "reset view", onclick: () => {
        userMoved = false; resize(); if (self.onChange) self.onChange(); } });
      boxes.push(reset);
      return boxes;
    }

    function toggle(label, on, set) {
      const box = el("input", { type: "checkbox", checked: on });
      box.addEventListener("change", () => { set(box.checked); if (self.onChange) self.onChange(); });
      return el("label", { class: "toggle" }, [box, " " + label]);
    }

    return self;
  }

  // Looks at the bounds' centre from the -y side, a little from -x and above, at the smallest
  // distance where all eight corners of the box project inside the view (bisection).
  function frameCamera(camera, controls, b) {
    const c = new THREE.Vector3((b.min[0] + b.max[0]) / 2, (b.min[1] + b.max[1]) / 2, (b.min[2] + b.max[2]) / 2);
    const size = new THREE.Vector3(b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]);
    const r = Math.max(1, size.length() / 2);
    const dir = new THREE.Vector3(-0.25, -1, 0.55).normalize();
    const corner = new THREE.Vector3();
    const fits = (d) => {
      placeCamera(camera, c, dir, d, r);
      for (let k = 0; k < 8; k++) {
        corner.set(k & 1 ? b.max[0] : b.min[0], k & 2 ? b.max[1] : b.min[1], k & 4 ? b.max[2] : b.min[2]).project(camera);
        if (Math.abs(corner.x) > 0.94 || Math.abs(corner.y) > 0.94 || corner.z > 1) return false;
      }
      return true;
    };
    let lo = r * 0.3;
    let hi = r * 6;
    for (let k = 0; k < 30; k++) {
      const mid = (lo + hi) / 2;
      if (fits(mid)) hi = mid; else lo = mid;
    }
    placeCamera(camera, c, dir, hi, r);
    controls.target.copy(c);
    controls.update();
    let y0 = 1;
    let y1 = -1;
    for (let k = 0; k < 8; k++) {
      corner.set(k & 1 ? b.max[0] : b.min[0], k & 2 ? b.max[1] : b.min[1], k & 4 ? b.max[2] : b.min[2]).project(camera);
      y0 = Math.min(y0, corner.y);
      y1 = Math.max(y1, corner.y);
    }
    return [y0, y1];     // the box's vertical extent in normalised device coordinates
  }

  function placeCamera(camera, c, dir, d, r) {
    camera.position.copy(c).addScaledVector(dir, d);
    camera.near = Math.max(0.01, d / 500);
    camera.far = d + r * 20;
    camera.lookAt(c);
    camera.updateProjectionMatrix();
    camera.updateMatrixWorld();
  }

  // Floor grid spacing: 1 m, coarser for big maps so the lines stay apart.
  function gridStep(b) {
    const span = Math.max(b.max[0] - b.min[0], b.max[1] - b.min[1]);
    return span > 200 ? 10 : span > 80 ? 5 : 1;
  }

  // Floor grid at min z, the bounds' box and an axis triad at the min corner.
  function addFloor(world, b) {
    const step = gridStep(b);
    const z = b.min[2];
    const v = [];
    for (let x = Math.ceil(b.min[0] / step) * step; x <= b.max[0] + 1e-9; x += step) v.push(x, b.min[1], z, x, b.max[1], z);
    for (let y = Math.ceil(b.min[1] / step) * step; y <= b.max[1] + 1e-9; y += step) v.push(b.min[0], y, z, b.max[0], y, z);
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(v, 3));
    world.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0xdedede })));
    const box = new THREE.Box3(new THREE.Vector3().fromArray(b.min), new THREE.Vector3().fromArray(b.max));
    world.add(new THREE.Box3Helper(box, new THREE.Color(0xb8b8b8)));
    const axes = new THREE.AxesHelper(axisLength(b));
    axes.position.set(b.min[0], b.min[1], z);
    world.add(axes);
  }

  // The axis triad's length: a round 1/2/5 m value near a twentieth of the map.
  function axisLength(b) {
    const span = Math.max(b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]);
    const raw = Math.max(1, span / 15);
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / p;
    return (m < 2 ? 1 : m < 5 ? 2 : 5) * p;
  }

  function addObstacles(world, o) {
    const cyl = (o.cylinders || []).filter((c) => Array.isArray(c) && c.length >= 5 && c.every(isNum));
    if (cyl.length) world.add(cylinderMesh(cyl));
    const rings = (o.rings || []).filter((r) => Array.isArray(r) && r.length >= 8 && r.every(isNum));
    for (const r of rings) world.add(ringMesh(r));
    const boxes = (o.boxes || []).filter((x) => Array.isArray(x) && x.length >= 6 && x.every(isNum));
    if (boxes.length) world.add(boxMesh(boxes));
    if (o.voxels && o.voxels.count > 0 && o.voxels.centers) world.add(voxelMesh(o.voxels));
  }

  function lambert(color, extra) {
    return new THREE.MeshLambertMaterial(Object.assign({ color }, extra || {}));
  }

  // Unit cylinder along z (CylinderGeometry is along y), instanced, scaled to radius and height.
  function cylinderMesh(cyl) {
    const geo = new THREE.CylinderBufferGeometry(1, 1, 1, 24, 1);
    geo.rotateX(Math.PI / 2);
    const mesh = new THREE.InstancedMesh(geo, lambert(0x8d7767), cyl.length);
    const mat = new THREE.Matrix4();
    cyl.forEach((c, i) => {
      const h = Math.max(1e-3, c[4] - c[3]);
      mat.makeScale(c[2], c[2], h);
      mat.setPosition(c[0], c[1], (c[3] + c[4]) / 2);
      mesh.setMatrixAt(i, mat);
    });
    mesh.instanceMatrix.needsUpdate = true;
    mesh.frustumCulled = false;     // r111 culls instanced meshes by the base geometry's sphere
    return mesh;
  }

  // An elliptic centre line in the y-z plane; a tube along it keeps the tube radius exact
  // (a non-uniformly scaled torus would not).
  function EllipseYZ(hw, hh) {
    THREE.Curve.call(this);
    this.hw = hw;
    this.hh = hh;
  }
  function ellipseCurveClass() {
    if (EllipseYZ.prototype instanceof THREE.Curve) return EllipseYZ;
    EllipseYZ.prototype = Object.create(THREE.Curve.prototype);
    EllipseYZ.prototype.constructor = EllipseYZ;
    EllipseYZ.prototype.getPoint = function (u, target) {
      const p = target || new THREE.Vector3();
      const a = 2 * Math.PI * u;
      return p.set(0, this.hw * Math.cos(a), this.hh * Math.sin(a));
    };
    return EllipseYZ;
  }

  // ring: [cx, cy, cz, half_width, half_height, tube_r, yaw, tilt]; tilt about y, then yaw about z.
  function ringMesh(r) {
    const Curve = ellipseCurveClass();
    const geo = new THREE.TubeBufferGeometry(new Curve(r[3], r[4]), 64, Math.max(0.01, r[5]), 8, true);
    const mesh = new THREE.Mesh(geo, lambert(0x7e57c2));
    mesh.position.set(r[0], r[1], r[2]);
    mesh.rotation.set(0, r[7], r[6], "ZYX");     // R = Rz(yaw) * Ry(tilt)
    return mesh;
  }

  function boxMesh(boxes) {
    const mesh = new THREE.InstancedMesh(new THREE.BoxBufferGeometry(1, 1, 1), lambert(0xa1887f), boxes.length);
    const mat = new THREE.Matrix4();
    boxes.forEach((x, i) => {
      mat.makeScale(Math.max(1e-3, x[3] - x[0]), Math.max(1e-3, x[4] - x[1]), Math.max(1e-3, x[5] - x[2]));
      mat.setPosition((x[0] + x[3]) / 2, (x[1] + x[4]) / 2, (x[2] + x[5]) / 2);
      mesh.setMatrixAt(i, mat);
    });
    mesh.instanceMatrix.needsUpdate = true;
    mesh.frustumCulled = false;
    return mesh;
  }

  // Voxels as instanced cubes; above MAX_VOXELS an even subsample keeps the frame rate.
  function voxelMesh(vx) {
    const centers = decodeBase64(vx.centers, Float32Array);
    const count = Math.min(vx.count | 0, Math.floor(centers.length / 3));
    const stride = Math.max(1, Math.ceil(count / MAX_VOXELS));
    const shown = Math.ceil(count / stride);
    const s = isNum(vx.size) && vx.size > 0 ? vx.size : 0.1;
    const mesh = new THREE.InstancedMesh(new THREE.BoxBufferGeometry(s, s, s), lambert(0x90a4ae), shown);
    const mat = new THREE.Matrix4();
    let k = 0;
    for (let i = 0; i < count && k < shown; i += stride, k++) {
      mat.makeTranslation(centers[3 * i], centers[3 * i + 1], centers[3 * i + 2]);
      mesh.setMatrixAt(k, mat);
    }
    mesh.count = k;
    mesh.instanceMatrix.needsUpdate = true;
    mesh.frustumCulled = false;
    return mesh;
  }

  // Agents: one InstancedMesh of unit spheres; per-instance colour through an instanced "color"
  // attribute, which r111's vertexColors path reads (r111 has no setColorAt).
  function agentMeshes(m) {
    const N = m.N;
    const geo = new THREE.SphereBufferGeometry(1, 14, 10);   // agents are a few pixels wide
    const colour = new THREE.InstancedBufferAttribute(new Float32Array(N * 3), 3);
    colour.setUsage(THREE.DynamicDrawUsage);
    geo.setAttribute("color", colour);
    const mesh = new THREE.InstancedMesh(geo, new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors }), N);
    mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    mesh.frustumCulled = false;
    const cur = new Float32Array(N * 3);      // current positions, read by the trails
    const present = new Uint8Array(N);
    const state = new Uint8Array(N);          // 0 normal, 1 abnormal, 2 down, 3 colliding
    const M = mesh.instanceMatrix.array;
    const C = colour.array;

    function write(time, loc, flash, sizeFactor) {
      const fi = loc.w < 0.5 || loc.i + 1 >= m.F ? loc.i : loc.i + 1;   // flags from the nearer frame
      const s = m.radius * sizeFactor;
      let colliding = false;
      for (let a = 0; a < N; a++) {
        const ok = interpAgent(m, m.pos, loc, a, cur, 3 * a);
        present[a] = ok ? 1 : 0;
        const f = m.flags ? m.flags[fi * N + a] : 0;
        const st = f & 4 ? 3 : f & 2 ? 2 : f & 1 ? 1 : 0;
        state[a] = st;
        if (st === 3 && ok) colliding = true;
        writeMatrix(M, a * 16, ok ? s : 0, cur[3 * a], cur[3 * a + 1], cur[3 * a + 2]);
        const c = st === 3 ? (flash ? COL.white : COL.red) : st === 2 ? COL.down : st === 1 ? COL.abnormal : COL.normal;
        C[3 * a] = c[0];
        C[3 * a + 1] = c[1];
        C[3 * a + 2] = c[2];
      }
      mesh.instanceMatrix.needsUpdate = true;
      colour.needsUpdate = true;
      return colliding;
    }

    return { mesh, write, cur, present, state };
  }

  // Uniform scale s and translation into a column-major 4x4 at offset o (no Matrix4 per agent).
  function writeMatrix(M, o, s, x, y, z) {
    M[o] = s; M[o + 1] = 0; M[o + 2] = 0; M[o + 3] = 0;
    M[o + 4] = 0; M[o + 5] = s; M[o + 6] = 0; M[o + 7] = 0;
    M[o + 8] = 0; M[o + 9] = 0; M[o + 10] = s; M[o + 11] = 0;
    M[o + 12] = x; M[o + 13] = y; M[o + 14] = z; M[o + 15] = 1;
  }

  // Trails: one LineSegments for all agents. Samples are frames on a fixed grid (multiples of a
  // decimation step) so the polyline does not shimmer while playing; colour fades to white with age.
  function trailLines(m) {
    const N = m.N;
    const dt = m.F > 1 ? (m.t1 - m.t0) / (m.F - 1) : 1;
    const span = Math.max(1, Math.ceil(m.trailS / Math.max(dt, 1e-6)));
    const step = Math.max(1, Math.ceil(span / MAX_TRAIL_SEGMENTS));
    const segs = Math.ceil(span / step) + 2;
    const verts = N * segs * 2;
    const posAttr = new THREE.BufferAttribute(new Float32Array(verts * 3), 3);
    const colAttr = new THREE.BufferAttribute(new Float32Array(verts * 3), 3);
    posAttr.setUsage(THREE.DynamicDrawUsage);
    colAttr.setUsage(THREE.DynamicDrawUsage);
    const geo = new THREE.BufferGeometry();
    geo.setAttribute("position", posAttr);
    geo.setAttribute("color", colAttr);
    const lines = new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors }));
    lines.frustumCulled = false;
    const P = posAttr.array;
    const C = colAttr.array;
    const N3 = N * 3;

    function write(time, loc, agents) {
      const cur = agents.cur;
      const j0 = Math.floor(loc.i / step) * step;
      for (let a = 0; a < N; a++) {
        const c = agents.state[a] === 2 ? COL.down : agents.state[a] === 1 ? COL.abnormal : COL.normal;
        let v = a * segs * 2;
        const vEnd = v + segs * 2;
        if (agents.present[a]) {
          let px = cur[3 * a], py = cur[3 * a + 1], pz = cur[3 * a + 2], page = 0;
          for (let j = j0; j >= 0 && v < vEnd; j -= step) {
            const age = time - m.t[j];
            if (age > m.trailS) break;
            const o = j * N3 + 3 * a;
            const x = m.pos[o];
            if (x !== x) break;
            writeVertex(P, C, v++, px, py, pz, c, page / m.trailS);
            writeVertex(P, C, v++, x, m.pos[o + 1], m.pos[o + 2], c, age / m.trailS);
            px = x; py = m.pos[o + 1]; pz = m.pos[o + 2]; page = age;
          }
        }
        for (; v < vEnd; v++) writeVertex(P, C, v, 0, 0, -1e6, COL.white, 1);   // unused: far below, white
      }
      posAttr.needsUpdate = true;
      colAttr.needsUpdate = true;
    }

    return { lines, write };
  }

  function writeVertex(P, C, v, x, y, z, c, fade) {
    const k = Math.min(1, Math.max(0, fade)) * 0.9;
    P[3 * v] = x; P[3 * v + 1] = y; P[3 * v + 2] = z;
    C[3 * v] = c[0] + (1 - c[0]) * k;
    C[3 * v + 1] = c[1] + (1 - c[1]) * k;
    C[3 * v + 2] = c[2] + (1 - c[2]) * k;
  }

  // A soft disc texture so ghost points are round (points are squares otherwise).
  function discTexture() {
    const c = document.createElement("canvas");
    c.width = c.height = 64;
    const g = c.getContext("2d");
    g.beginPath();
    g.arc(32, 32, 26, 0, 2 * Math.PI);
    g.fillStyle = "#fff";
    g.fill();
    g.lineWidth = 6;
    g.strokeStyle = "rgba(255,255,255,0.5)";
    g.stroke();
    return new THREE.CanvasTexture(c);
  }

  // Desired formation: translucent round points; absent entries are compacted away (drawRange).
  function ghostPoints(m) {
    const N = m.N;
    const attr = new THREE.BufferAttribute(new Float32Array(N * 3), 3);
    attr.setUsage(THREE.DynamicDrawUsage);
    const geo = new THREE.BufferGeometry();
    geo.setAttribute("position", attr);
    const points = new THREE.Points(geo, new THREE.PointsMaterial({
      color: 0x2ca02c, size: 7, sizeAttenuation: false, transparent: true, opacity: 0.5,
      depthWrite: false, map: discTexture(), alphaTest: 0.2,
    }));
    points.frustumCulled = false;
    points.renderOrder = 2;
    const P = attr.array;

    function write(loc) {
      let k = 0;
      for (let a = 0; a < N; a++) {
        if (interpAgent(m, m.ghost, loc, a, P, 3 * k)) k++;
      }
      geo.setDrawRange(0, k);
      attr.needsUpdate = true;
    }

    return { points, write };
  }

  // Collisions: a translucent red sphere that swells and fades out over ~1 s around the event.
  const BURST_HALF_S = 0.5;
  function burstMeshes(m) {
    const C = m.collisions.length;
    const mesh = new THREE.InstancedMesh(new THREE.SphereBufferGeometry(1, 16, 12),
      new THREE.MeshBasicMaterial({ color: 0xd62728, transparent: true, opacity: 0.35, depthWrite: false }), C);
    mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    mesh.frustumCulled = false;
    mesh.renderOrder = 3;
    const M = mesh.instanceMatrix.array;

    function write(time) {
      let any = false;
      for (let k = 0; k < C; k++) {
        const c = m.collisions[k];
        const d = Math.abs(time - c.t);
        const on = d <= BURST_HALF_S;
        if (on) any = true;
        const s = on ? m.radius * (2 + 6 * (1 - d / BURST_HALF_S)) : 0;
        writeMatrix(M, k * 16, s, c.position[0], c.position[1], c.position[2]);
      }
      mesh.instanceMatrix.needsUpdate = true;
      return any;
    }

    return { mesh, write };
  }

  // ---------------------------------------------------------------------------------------------
  // Sweep page

  // Axis values compare as text, so 0.1 in a cell matches "0.1" in the axis list.
  function valueKey(v) {
    return String(v);
  }

  function axisIndex(axis, v) {
    const k = valueKey(v);
    for (let i = 0; i < axis.values.length; i++) if (valueKey(axis.values[i]) === k) return i;
    return -1;
  }

  function comboLabel(axes, cell) {
    return axes.map((a) => a.label + "=" + fmtAxisValue(cell.axes[a.key])).join(", ");
  }

  function fmtAxisValue(v) {
    return typeof v === "number" ? fmtNum(v, 4) : String(v);
  }

  function runsByCell(S) {
    const by = new Map();
    for (const r of S.runs || []) {
      if (!by.has(r.cell)) by.set(r.cell, []);
      by.get(r.cell).push(r);
    }
    return by;
  }

  function statusClass(status) {
    return status === "ok" ? "st-ok" : status === "not_run" || status === "skipped" ? "st-skip" : "st-bad";
  }

  function runLinks(runs) {
    if (!runs || !runs.length) return "—";
    return el("span", { class: "run-links" }, runs.map((r) => {
      const text = "s" + (r.seed !== undefined && r.seed !== null ? r.seed : "?");
      const title = r.id + ": " + r.status;
      return r.href
        ? el("a", { href: r.href, class: statusClass(r.status), title, text })
        : el("span", { class: statusClass(r.status), title, text });
    }));
  }

  function sweepTable(S) {
    const byCell = runsByCell(S);
    const cols = [
      { label: "cell", num: true, value: (c) => c.cell, cell: (c) => String(c.cell) },
      { label: "label", value: (c) => c.label, cell: (c) => c.label || "" },
      { label: "ok / runs", num: true, value: (c) => (c.runs ? c.ok / c.runs : null),
        cell: (c) => el("span", { class: c.ok < c.runs ? (c.ok === 0 ? "st-bad" : "st-warn") : "st-ok", text: c.ok + " / " + c.runs }) },
      { label: "runs", value: (c) => c.cell, cell: (c) => runLinks(byCell.get(c.cell)) },
    ].concat((S.measures || []).map((m) => ({
      label: m.label, title: m.key + " (mean ± sd over ok runs; click to sort)", num: true,
      value: (c) => (c.mean ? c.mean[m.key] : null),
      cell: (c) => fmtMeanSd(c.mean && c.mean[m.key], c.sd && c.sd[m.key]),
    })));
    return dataTable(cols, S.cells || [], { id: "sweep-table", className: "sweep",
      rowAttrs: (c) => ({ "data-cell": String(c.cell) }) });
  }

  function runsTable(S) {
    const cellLabel = new Map((S.cells || []).map((c) => [c.cell, c.label]));
    const cols = [
      { label: "run", value: (r) => r.id, cell: (r) => (r.href ? el("a", { href: r.href, text: r.id }) : r.id) },
      { label: "cell", num: true, value: (r) => r.cell, cell: (r) => String(r.cell) },
      { label: "label", value: (r) => cellLabel.get(r.cell), cell: (r) => cellLabel.get(r.cell) || "" },
      { label: "seed", num: true, value: (r) => r.seed, cell: (r) => fmtNum(r.seed) },
      { label: "status", value: (r) => r.status, cell: (r) => el("span", { class: statusClass(r.status), text: r.status }) },
    ].concat((S.measures || []).map((m) => ({
      label: m.label, title: m.key, num: true,
      value: (r) => (r.values ? r.values[m.key] : null),
      cell: (r) => fmtNum(r.values ? r.values[m.key] : null, 4),
    })));
    return dataTable(cols, S.runs || [], { className: "runs", tall: true });
  }

  // Lines of one measure against one axis: one line per combination of the other axes.
  function sweepSeries(S, measure, ai) {
    const axis = S.axes[ai];
    const others = S.axes.filter((a, k) => k !== ai);
    const nx = axis.values.length;
    const groups = new Map();
    for (const c of S.cells || []) {
      const xi = axisIndex(axis, c.axes ? c.axes[axis.key] : undefined);
      if (xi < 0) continue;
      const key = others.map((o) => axisIndex(o, c.axes[o.key])).join("|");
      if (!groups.has(key)) {
        groups.set(key, { key, order: others.map((o) => axisIndex(o, c.axes[o.key])),
          label: others.length ? comboLabel(others, c) : "cell mean",
          mean: new Array(nx).fill(null), sd: new Array(nx).fill(null) });
      }
      const g = groups.get(key);
      const m = c.mean ? c.mean[measure.key] : null;
      if (c.ok > 0 && isNum(m)) {
        g.mean[xi] = m;
        g.sd[xi] = c.sd && isNum(c.sd[measure.key]) ? c.sd[measure.key] : null;
      }
    }
    const list = Array.from(groups.values()).sort((a, b) => {
      for (let k = 0; k < a.order.length; k++) if (a.order[k] !== b.order[k]) return a.order[k] - b.order[k];
      return 0;
    });
    return { axis, others, list };
  }

  // x positions: the numeric values ascending, or the indices of a categorical axis.
  function sweepX(axis) {
    const idx = axis.values.map((v, i) => i);
    if (axis.numeric) idx.sort((i, j) => axis.values[i] - axis.values[j]);
    const xs = idx.map((i) => (axis.numeric ? Number(axis.values[i]) : i));
    return { idx, xs };
  }

  function sweepPlot(S, measure, ai) {
    const ser = sweepSeries(S, measure, ai);
    const axis = ser.axis;
    const id = "sweep-" + measure.key + "-" + axis.key;
    const fig = figureBox(id, measure.label + " vs " + axis.label,
      "point: cell mean over ok runs; bar: ±1 sd" + (ser.others.length ? "; one line per " + ser.others.map((o) => o.label).join(" × ") : ""));
    if (!uplotAvailable()) {
      fig.body.appendChild(note("uPlot did not load; no plot."));
      return fig.root;
    }
    if (ser.list.every((g) => allNull(g.mean))) {
      fig.body.appendChild(note("no values for this measure"));
      return fig.root;
    }
    const sx = sweepX(axis);
    const colours = ser.list.map((g, k) => PALETTE[k % PALETTE.length]);
    const ys = ser.list.map((g) => sx.idx.map((i) => g.mean[i]));
    const sds = ser.list.map((g) => sx.idx.map((i) => g.sd[i]));
    const done = expectDrawn(id);
    const opts = {
      width: 560, height: 300,
      scales: { x: { time: false, range: () => xRange(axis, sx.xs) }, y: { range: () => yRangeWithBars(ys, sds) } },
      series: [{ label: axis.label, value: (u, v) => fmtX(axis, v) }].concat(ser.list.map((g, k) => ({
        label: g.label, stroke: colours[k], width: 1.75, spanGaps: false,
        dash: k >= PALETTE.length ? [6, 3] : undefined,      // past ten lines the colours repeat
        points: { show: true, size: 7, fill: colours[k] },
        value: (u, v) => fmtNum(v, 4),
      }))),
      axes: [
        { label: axis.label + (axis.numeric ? "" : ""), size: X_AXIS_SIZE, grid: { stroke: "#eee" },
          splits: () => sx.xs, values: (u, splits) => splits.map((v) => fmtX(axis, v)) },
        { label: measure.label, size: Y_AXIS_SIZE, grid: { stroke: "#eee" }, values: (u, vals) => vals.map((v) => fmtNum(v, 3)) },
      ],
      cursor: { drag: { x: false, y: false } },
      legend: { live: true, markers: { dash: legendDash } },
      plugins: [errorBarsPlugin(sds, colours), drawnPlugin(done)],
    };
    const u = new uPlot(opts, [sx.xs].concat(ys), fig.body);
    plots.push({ u, holder: fig.body });
    return fig.root;
  }

  function fmtX(axis, v) {
    if (!isNum(v)) return "—";
    if (axis.numeric) return fmtNum(v, 4);
    const i = Math.round(v);
    return i >= 0 && i < axis.values.length && Math.abs(v - i) < 1e-9 ? String(axis.values[i]) : "";
  }

  function xRange(axis, xs) {
    if (!axis.numeric) return [-0.5, xs.length - 0.5];
    const lo = Math.min.apply(null, xs);
    const hi = Math.max.apply(null, xs);
    const pad = hi > lo ? (hi - lo) * 0.06 : Math.max(1, Math.abs(lo) * 0.1);
    return [lo - pad, hi + pad];
  }

  function yRangeWithBars(ys, sds) {
    let lo = Infinity;
    let hi = -Infinity;
    ys.forEach((y, k) => y.forEach((v, i) => {
      if (!isNum(v)) return;
      const sd = isNum(sds[k][i]) ? sds[k][i] : 0;
      lo = Math.min(lo, v - sd);
      hi = Math.max(hi, v + sd);
    }));
    if (!isFinite(lo)) return [0, 1];
    if (lo >= 0 && lo < (hi - lo) * 0.5) lo = 0;       // non-negative measures start at zero
    if (hi === lo) { hi += Math.abs(hi) * 0.1 || 1; lo -= Math.abs(lo) * 0.1 || 0; }
    return uPlot.rangeNum(lo, hi, 0.08, true);
  }

  // ----- heatmap (canvas): first axis across, second axis down (numeric ascending upwards).

  // A numeric axis with its values ascending (the grid and its labels then read in order).
  function sortedAxis(axis) {
    if (!axis.numeric) return axis;
    return Object.assign({}, axis, { values: axis.values.slice().sort((a, b) => a - b) });
  }

  function heatGrid(S, measure) {
    const ax = sortedAxis(S.axes[0]);
    const ay = sortedAxis(S.axes[1]);
    const byCell = runsByCell(S);
    const nx = ax.values.length;
    const ny = ay.values.length;
    const acc = [];
    for (let j = 0; j < ny; j++) {
      acc.push([]);
      for (let i = 0; i < nx; i++) acc[j].push({ sum: 0, n: 0, ok: 0, runs: 0, href: null, cells: [] });
    }
    for (const c of S.cells || []) {
      const i = axisIndex(ax, c.axes[ax.key]);
      const j = axisIndex(ay, c.axes[ay.key]);
      if (i < 0 || j < 0) continue;
      const a = acc[j][i];
      a.cells.push(c.cell);
      a.ok += c.ok;
      a.runs += c.runs;
      const m = c.mean ? c.mean[measure.key] : null;
      if (c.ok > 0 && isNum(m)) { a.sum += m; a.n++; }
      if (!a.href) {
        const first = (byCell.get(c.cell) || []).find((r) => r.href && r.status === "ok") ||
          (byCell.get(c.cell) || []).find((r) => r.href);
        if (first) a.href = first.href;
      }
    }
    return { ax, ay, nx, ny, acc: acc.map((row) => row.map((a) => Object.assign(a, { v: a.n ? a.sum / a.n : null }))) };
  }

  function heatmap(S, measure) {
    const id = "heatmap-" + measure.key;
    const G = heatGrid(S, measure);
    const averaged = S.axes.length > 2 ? "; averaged over " + S.axes.slice(2).map((a) => a.label).join(", ") : "";
    const fig = figureBox(id, measure.label + ": " + G.ax.label + " × " + G.ay.label,
      "cell mean over ok runs" + averaged + "; click a cell to open its first run");
    const canvas = el("canvas", { class: "heatmap" });
    fig.body.appendChild(canvas);
    const done = expectDrawn(id);
    const hm = { canvas, G, measure, layout: null, holder: fig.body };
    heatmaps.push(hm);
    canvas.addEventListener("mousemove", (e) => heatHover(hm, e));
    canvas.addEventListener("click", (e) => {
      const a = heatCellAt(hm, e);
      if (a && a.href) window.location.href = a.href;
    });
    requestAnimationFrame(() => {
      guarded("heatmap " + measure.key, () => drawHeatmap(hm));
      done();
    });
    return fig.root;
  }

  const heatmaps = [];

  function heatRange(G) {
    let lo = Infinity;
    let hi = -Infinity;
    for (const row of G.acc) for (const a of row) if (isNum(a.v)) { lo = Math.min(lo, a.v); hi = Math.max(hi, a.v); }
    return isFinite(lo) ? [lo, hi] : null;
  }

  function drawHeatmap(hm) {
    const G = hm.G;
    const px = window.devicePixelRatio || 1;
    const W = Math.max(320, Math.floor(hm.holder.clientWidth || 600));
    const font = "12px system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif";
    const ctx0 = hm.canvas.getContext("2d");
    ctx0.font = font;
    const yLabels = G.ay.values.map((v) => fmtAxisValue(v));
    const labelW = Math.max.apply(null, yLabels.map((s) => ctx0.measureText(s).width).concat([20]));
    const L = { left: 28 + labelW + 10, right: 96, top: 8, bottom: 52 };
    const cw = (W - L.left - L.right) / G.nx;
    const ch = Math.max(40, Math.min(56, cw * 0.6));
    const H = Math.round(L.top + ch * G.ny + L.bottom);
    hm.canvas.width = Math.round(W * px);
    hm.canvas.height = Math.round(H * px);
    hm.canvas.style.width = W + "px";
    hm.canvas.style.height = H + "px";
    const ctx = hm.canvas.getContext("2d");
    ctx.setTransform(px, 0, 0, px, 0, 0);
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, W, H);
    ctx.font = font;
    const range = heatRange(G);
    const rowOf = (j) => (G.ay.numeric ? G.ny - 1 - j : j);    // numeric y grows upwards
    hm.layout = { L, cw, ch, rowOf };
    for (let j = 0; j < G.ny; j++) {
      for (let i = 0; i < G.nx; i++) heatCell(ctx, G.acc[j][i], L.left + i * cw, L.top + rowOf(j) * ch, cw, ch, range);
    }
    heatAxes(ctx, G, L, cw, ch, rowOf, yLabels);
    heatColourBar(ctx, range, W - L.right + 18, L.top, Math.max(ch * G.ny, 60));
  }

  function heatCell(ctx, a, x, y, w, h, range) {
    if (!isNum(a.v) || !range) {
      ctx.fillStyle = "#f1f1f1";
      ctx.fillRect(x + 1, y + 1, w - 2, h - 2);
      ctx.fillStyle = "#888";
      ctx.textAlign = "center";
      ctx.textBaseline = "middle";
      ctx.fillText(a.runs ? "no ok run" : "n/a", x + w / 2, y + h / 2);
      return;
    }
    const u = range[1] > range[0] ? (a.v - range[0]) / (range[1] - range[0]) : 0.5;
    const c = viridis(u);
    ctx.fillStyle = rgbCss(c);
    ctx.fillRect(x + 1, y + 1, w - 2, h - 2);
    ctx.fillStyle = luminance(c) > 0.55 ? "#111" : "#fff";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.font = "600 13px system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif";
    ctx.fillText(fmtNum(a.v, 3), x + w / 2, y + h / 2 - (a.ok < a.runs ? 6 : 0));
    if (a.ok < a.runs) {
      ctx.font = "11px system-ui, sans-serif";
      ctx.fillText(a.ok + "/" + a.runs + " ok", x + w / 2, y + h / 2 + 9);
    }
    ctx.font = "12px system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif";
  }

  function heatAxes(ctx, G, L, cw, ch, rowOf, yLabels) {
    ctx.fillStyle = "#333";
    ctx.textBaseline = "top";
    ctx.textAlign = "center";
    G.ax.values.forEach((v, i) => ctx.fillText(fmtAxisValue(v), L.left + (i + 0.5) * cw, L.top + ch * G.ny + 6));
    ctx.font = "600 12px system-ui, sans-serif";
    ctx.fillText(G.ax.label, L.left + (cw * G.nx) / 2, L.top + ch * G.ny + 28);
    ctx.font = "12px system-ui, sans-serif";
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    yLabels.forEach((s, j) => ctx.fillText(s, L.left - 8, L.top + (rowOf(j) + 0.5) * ch));
    ctx.save();
    ctx.translate(12, L.top + (ch * G.ny) / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = "center";
    ctx.font = "600 12px system-ui, sans-serif";
    ctx.fillText(G.ay.label, 0, 0);
    ctx.restore();
  }

  function heatColourBar(ctx, range, x, y, h) {
    if (!range) return;
    const w = 14;
    if (range[1] === range[0]) {       // one value everywhere: one colour, one label
      ctx.fillStyle = rgbCss(viridis(0.5));
      ctx.fillRect(x, y, w, h);
      ctx.fillStyle = "#333";
      ctx.textAlign = "left";
      ctx.textBaseline = "middle";
      ctx.font = "11px system-ui, sans-serif";
      ctx.fillText("all " + fmtNum(range[0], 3), x + w + 6, y + h / 2);
      return;
    }
    for (let k = 0; k < h; k++) {
      ctx.fillStyle = rgbCss(viridis(1 - k / (h - 1)));
      ctx.fillRect(x, y + k, w, 1.5);
    }
    ctx.strokeStyle = "#999";
    ctx.lineWidth = 1;
    ctx.strokeRect(x + 0.5, y + 0.5, w, h);
    ctx.fillStyle = "#333";
    ctx.textAlign = "left";
    ctx.textBaseline = "middle";
    ctx.font = "11px system-ui, sans-serif";
    const ticks = range[1] > range[0] ? 4 : 0;
    for (let k = 0; k <= ticks; k++) {
      const v = range[0] + ((range[1] - range[0]) * k) / Math.max(1, ticks);
      const yy = y + h - (h * k) / Math.max(1, ticks);
      ctx.fillRect(x + w, yy, 4, 1);
      ctx.fillText(fmtNum(v, 3), x + w + 7, yy);
    }
  }

  function heatCellAt(hm, e) {
    if (!hm.layout) return null;
    const r = hm.canvas.getBoundingClientRect();
    const x = e.clientX - r.left;
    const y = e.clientY - r.top;
    const L = hm.layout.L;
    const i = Math.floor((x - L.left) / hm.layout.cw);
    const row = Math.floor((y - L.top) / hm.layout.ch);
    if (i < 0 || i >= hm.G.nx || row < 0 || row >= hm.G.ny) return null;
    const j = hm.G.ay.numeric ? hm.G.ny - 1 - row : row;
    return Object.assign({ i, j }, hm.G.acc[j][i]);
  }

  function heatHover(hm, e) {
    const a = heatCellAt(hm, e);
    hm.canvas.style.cursor = a && a.href ? "pointer" : "default";
    hm.canvas.title = a ? hm.G.ax.label + "=" + fmtAxisValue(hm.G.ax.values[a.i]) + ", " + hm.G.ay.label + "=" +
      fmtAxisValue(hm.G.ay.values[a.j]) + ": " + fmtNum(a.v, 4) + " (" + a.ok + "/" + a.runs + " ok)" : "";
  }

  function renderSweep(S, app) {
    const runs = S.runs || [];
    const ok = runs.filter((r) => r.status === "ok").length;
    append(app, header(S.title || "sweep", [
      codeLine("dir", S.sweep_dir),
      el("span", null, (S.cells || []).length + " cells, " + runs.length + " runs (" + ok + " ok)"),
      S.generated_utc ? el("span", { class: "muted", text: "generated " + S.generated_utc }) : null,
    ], S.up, "sweep"));
    const axes = (S.axes || []).filter((a) => a && Array.isArray(a.values));
    S.axes = axes;
    append(app, el("div", { class: "chips" }, axes.map((a) => el("span", { class: "chip info" }, [
      el("span", { class: "muted", text: a.label + " " }), a.values.map(fmtAxisValue).join(", ")]))));
    append(app, section("Cells", [guarded("sweep table", () => sweepTable(S)),
      el("div", { class: "muted small", text: "mean ± sd over the cell's ok runs; s1, s2, …: the runs by seed (links open their pages)" })]));
    const measures = S.measures || [];
    if (axes.length >= 2) {
      append(app, section("Heatmaps", el("div", { class: "plot-grid" },
        measures.map((m) => guarded("heatmap " + m.key, () => heatmap(S, m))))));
    }
    if (axes.length) {
      const figs = [];
      for (const m of measures) axes.forEach((a, ai) => figs.push(guarded("sweep plot " + m.key, () => sweepPlot(S, m, ai))));
      append(app, section("Measures against the axes", el("div", { class: "plot-grid" }, figs)));
    } else {
      append(app, note("this sweep has no axes"));
    }
    append(app, section("Runs", guarded("runs table", () => runsTable(S))));
  }

  // ---------------------------------------------------------------------------------------------
  // Index page

  function renderIndex(I, app) {
    const entries = I.entries || [];
    append(app, header(I.title || "FLIP report", [
      el("span", null, entries.length + " entries"),
      I.generated_utc ? el("span", { class: "muted", text: "generated " + I.generated_utc }) : null,
    ], I.up || null, "overview"));
    if (!entries.length) {
      append(app, note("no entries"));
      return;
    }
    const cols = [
      { label: "kind", value: (e) => e.kind, cell: (e) => el("span", { class: "chip kind-" + e.kind, text: e.kind }) },
      { label: "title", value: (e) => e.title, cell: (e) => (e.href ? el("a", { href: e.href, text: e.title || e.href }) : e.title || "") },
      { label: "summary", value: () => null, cell: (e) => summaryPairs(e.summary) },
      { label: "path", value: (e) => e.path, cell: (e) => el("code", { text: e.path || "" }) },
    ];
    append(app, section("Entries", dataTable(cols, entries, { className: "index" })));
  }

  function summaryPairs(s) {
    if (!s || typeof s !== "object") return "";
    return el("span", { class: "pairs" }, Object.keys(s).map((k) =>
      el("span", { class: "pair" }, [el("span", { class: "muted", text: k + " " }), fmtNum(s[k], 4)])));
  }

  // ---------------------------------------------------------------------------------------------
  // Main

  // Figures follow the page width. A ResizeObserver on #app sees every width change (window
  // resize events were not delivered reliably in headless Chromium); one rAF batches them.
  const widthListeners = [];

  function watchWidth(app) {
    let queued = false;
    let lastWidth = app.clientWidth;
    const changed = () => {
      if (queued) return;
      queued = true;
      requestAnimationFrame(() => {
        queued = false;
        if (app.clientWidth === lastWidth) return;
        lastWidth = app.clientWidth;
        for (const fn of widthListeners) guarded("resize", fn);
      });
    };
    if (typeof ResizeObserver === "function") new ResizeObserver(changed).observe(app);
    window.addEventListener("resize", changed);
  }

  function footer(D) {
    return el("footer", { class: "page-footer" }, [
      "FLIP swarm runtime — flip report",
      D && D.generated_utc ? " · generated " + D.generated_utc : "",
      D && D.schema ? " · data schema " + D.schema : "",
    ]);
  }

  function main() {
    const app = document.getElementById("app") || document.body.appendChild(el("div", { id: "app" }));
    app.textContent = "";
    const D = window.FLIP_REPORT;
    try {
      if (!D || typeof D !== "object") {
        append(app, note("No report data: data/<page>.js did not set window.FLIP_REPORT.", "error"));
        report.errors.push("no FLIP_REPORT data");
      } else {
        document.title = D.title ? D.title + " — FLIP report" : "FLIP report";
        if (D.schema !== undefined && D.schema !== 1) append(app, note("data schema " + D.schema + "; this page knows schema 1"));
        if (D.kind === "run") renderRun(D, app);
        else if (D.kind === "sweep") renderSweep(D, app);
        else if (D.kind === "index") renderIndex(D, app);
        else append(app, note("unknown report kind: " + String(D.kind), "error"));
        append(app, footer(D));
      }
    } catch (err) {
      append(app, note(recordError("page", err), "error"));
    }
    resizePlots();
    widthListeners.push(resizePlots, () => heatmaps.forEach((hm) => guarded("heatmap", () => drawHeatmap(hm))));
    watchWidth(app);
    built = true;
    report.timings.built = Math.round(performance.now());
    readyFallback();
    checkReady();
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", main);
  else main();
})();
