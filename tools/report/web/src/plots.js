  // report.js, part plots.js: uPlot helpers and the run page's time plots.
  // (web/src/ is joined into one script in one function scope: tools/report/stage_assets.cmake)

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
