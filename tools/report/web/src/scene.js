  // report.js, part scene.js: the replay's three.js scene.
  // (web/src/ is joined into one script in one function scope: tools/report/stage_assets.cmake)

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
