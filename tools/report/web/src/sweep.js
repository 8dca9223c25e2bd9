  // report.js, part sweep.js: the sweep page: results table, plots against each axis, heatmaps.
  // (web/src/ is joined into one script in one function scope: tools/report/stage_assets.cmake)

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
        { label: measure.short || measure.label, size: Y_AXIS_SIZE, grid: { stroke: "#eee" }, values: (u, vals) => vals.map((v) => fmtNum(v, 3)) },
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
