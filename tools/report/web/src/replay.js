  // report.js, part replay.js: the replay's data model and controller (time, play state, controls).
  // (web/src/ is joined into one script in one function scope: tools/report/stage_assets.cmake)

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
