  // report.js, part main.js: the index page and the entry point; closes the function scope.
  // (web/src/ is joined into one script in one function scope: tools/report/stage_assets.cmake)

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
