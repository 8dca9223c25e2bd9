  // report.js, part run.js: the run page: header, summary cards, events, agents.
  // (web/src/ is joined into one script in one function scope: tools/report/stage_assets.cmake)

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
