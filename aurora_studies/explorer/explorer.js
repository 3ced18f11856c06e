// aurora explore: containers in every task's grid, and the episode behind a cell.
// Everything is inline; the page asks the network for nothing.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("explorer-data").textContent);
  const layout = data.layout;
  const $ = (id) => document.getElementById(id);

  // float16 to float32, through a table of all 65,536 values.
  const HALF = new Float32Array(65536);
  for (let h = 0; h < 65536; h++) {
    const sign = h & 0x8000 ? -1 : 1, exponent = (h >> 10) & 0x1f, mantissa = h & 0x3ff;
    HALF[h] = exponent === 0 ? sign * Math.pow(2, -14) * (mantissa / 1024)
      : exponent === 31 ? (mantissa ? NaN : sign * Infinity)
      : sign * Math.pow(2, exponent - 15) * (1 + mantissa / 1024);
  }

  async function decode(payload) {
    const bytes = Uint8Array.from(atob(payload), (c) => c.charCodeAt(0));
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
    const raw = new Uint16Array(await new Response(stream).arrayBuffer());
    const values = new Float32Array(raw.length);
    for (let i = 0; i < raw.length; i++) values[i] = HALF[raw[i]];
    return values;
  }

  const VIRIDIS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function viridis(t) {
    const x = Math.min(Math.max(t, 0), 1) * (VIRIDIS.length - 1), i = Math.min(Math.floor(x), VIRIDIS.length - 2);
    const f = x - i, a = VIRIDIS[i], b = VIRIDIS[i + 1];
    return `rgb(${a.map((v, k) => Math.round(v + f * (b[k] - v))).join(",")})`;
  }

  // ---- the grids -------------------------------------------------------------------
  const taskNames = Object.keys(data.tasks);
  const state = { task: taskNames[0], left: 0, right: data.containers.length > 1 ? 1 : -1, slider: 0, colour: "" };
  // The noisy re-evaluations some container has: the cells can be coloured by their stay.
  const spreadLabels = [...new Set(data.containers.flatMap((c) => Object.keys(c.spread)))].sort();

  function fitnessRange(task) {
    let low = Infinity, high = -Infinity;
    for (const c of data.containers) for (const f of c.fitness[task]) {
      if (f === null) continue;
      low = Math.min(low, f); high = Math.max(high, f);
    }
    return low <= high ? [low, high] : [0, 1];
  }

  function threshold() {  // the minimum performance: a cell shows if its best fitness is above it
    if (state.slider <= 0) return -Infinity;
    const [low, high] = fitnessRange(state.task);
    return low + (high - low) * state.slider / 1000;
  }

  function bestPerCell(container, task, minimum) {
    const best = new Map();
    const cells = container.cells[task], fitness = container.fitness[task];
    for (let i = 0; i < cells.length; i++) {
      if (cells[i] < 0 || fitness[i] === null || !(fitness[i] > minimum)) continue;
      const held = best.get(cells[i]);
      if (held === undefined || fitness[i] > fitness[held]) best.set(cells[i], i);
    }
    return best;
  }

  function cellSize(task) {
    const t = data.tasks[task];
    return Math.max(1, Math.floor(360 / Math.max(t.width, t.height)));
  }

  function drawGrid(side) {
    const index = state[side], panel = $("panel-" + side);
    panel.classList.toggle("hidden", index < 0);
    if (index < 0) return;
    const container = data.containers[index], task = data.tasks[state.task], size = cellSize(state.task);
    const canvas = $("grid-" + side);
    canvas.width = task.width * size; canvas.height = task.height * size;
    const context = canvas.getContext("2d");
    context.fillStyle = "#fff"; context.fillRect(0, 0, canvas.width, canvas.height);
    const [low, high] = fitnessRange(state.task);
    const best = bestPerCell(container, state.task, threshold());
    const spread = state.colour ? container.spread[state.colour] : undefined;
    for (const [cell, member] of best) {
      const column = cell % task.width, row = Math.floor(cell / task.width);
      const stay = spread && spread.stay[state.task] ? spread.stay[state.task][member] : null;
      // By stay, a cell whose member was not re-evaluated this way is grey.
      context.fillStyle = state.colour ? (stay === null || stay === undefined ? "#ccc" : viridis(stay))
        : viridis((container.fitness[state.task][member] - low) / (high - low || 1));
      context.fillRect(column * size, (task.height - 1 - row) * size, size, size);
    }
    context.strokeStyle = "#bbb"; context.strokeRect(0.5, 0.5, canvas.width - 1, canvas.height - 1);
    $("title-" + side).textContent = `${container.label}, seed ${container.seed} (${container.size} policies)`;
    $("axes-" + side).textContent = `across: ${task.x_label}; up: ${task.y_label}`;
    $("count-" + side).textContent = String(best.size);
  }

  function cellAt(side, x, y) {
    const task = data.tasks[state.task], size = cellSize(state.task);
    const column = Math.floor(x / size), row = task.height - 1 - Math.floor(y / size);
    if (column < 0 || row < 0 || column >= task.width || row >= task.height) return -1;
    return row * task.width + column;
  }

  function cellCentre(side, column, row) {  // page coordinates of a cell's centre
    const task = data.tasks[state.task], size = cellSize(state.task);
    const box = $("grid-" + side).getBoundingClientRect();
    return [box.left + (column + 0.5) * size, box.top + (task.height - 1 - row + 0.5) * size];
  }

  function redraw() {
    const f = threshold();
    $("min-fitness-value").textContent = f === -Infinity ? "none (every cell)" : `fitness > ${f.toPrecision(4)}`;
    drawGrid("left"); drawGrid("right");
  }

  // ---- the selected policy ---------------------------------------------------------
  const player = { frames: null, path: null, recorded: null, start: 0, drawn: 0, azimuth: -60, elevation: 25,
    distance: 1.1 };

  function describe(container, member) {
    const episode = container.episode[member];
    const number = (f) => f === null ? "not finite" : f.toPrecision(5);
    const lines = [`${container.label}, seed ${container.seed}: policy ${member} of ${container.size}`,
      "fitness      in the archive" + (episode >= 0 ? "   in the episode shown" : "")];
    for (const task of taskNames) {
      const stored = number(container.fitness[task][member]);
      const again = episode >= 0 ? "   " + number(container.replayed[task][episode]) : "";
      lines.push(`  ${task.padEnd(10)} ${stored.padStart(14)}${again}`);
    }
    lines.push(`descriptor (${container.descriptor[member].length}): [${container.descriptor[member].join(", ")}]`);
    for (const [label, spread] of Object.entries(container.spread)) {
      if (member >= spread.members) continue;
      lines.push(`under ${label} (${spread.samples} samples): stays in its cell / fitness median [q1, q3]`);
      for (const task of taskNames) {
        if (!spread.stay[task]) continue;
        const stay = spread.stay[task][member];
        lines.push(`  ${task.padEnd(10)} ${stay === null ? "?" : (100 * stay).toFixed(0) + " %"}`.padEnd(20) +
          ` ${number(spread.fitness_median[task][member])} [${number(spread.fitness_q1[task][member])}, ` +
          `${number(spread.fitness_q3[task][member])}]`);
      }
    }
    lines.push(`run: ${container.run_dir}`, "reproduce:", "  " + container.command.replace("INDEX", String(member)));
    if (container.episode[member] < 0) {
      lines.push(`episode: not on this page, which keeps ${container.kept}`);
    } else {
      lines.push(`episode: simulated again with ${container.sim} when the page was built`);
      if (container.recorded.length) {
        const apart = container.apart[episode];
        lines.push(`  the run's own path (dashed) ends ${apart === null ? "?" : (100 * apart).toFixed(1)} cm ` +
          "from where this replay ends");
      }
    }
    return lines.join("\n");
  }

  async function select(index, member) {
    const container = data.containers[index];
    explorer.selected = { container: index, member: member };
    $("policy").textContent = describe(container, member);
    const episode = container.episode[member];
    explorer.selected.episode = episode;
    if (episode < 0 || layout.kind === "none") {
      player.frames = null; player.path = null; player.recorded = null; return;
    }
    const values = await decode(container.episodes[episode]);
    const width = layout.kind === "shapes" ? 2 + 6 * layout.capsules + 3 * layout.spheres + 12 * layout.boxes
      + 6 * layout.cylinders + 12 * layout.ellipsoids : 2;
    player.frames = layout.kind === "shapes" ? { values: values, width: width } : null;
    player.path = Array.from({ length: layout.frames }, (_, t) => [values[t * width], values[t * width + 1]]);
    if (container.recorded.length) {
      const own = await decode(container.recorded[episode]);
      player.recorded = Array.from({ length: container.recorded_points }, (_, t) => [own[2 * t], own[2 * t + 1]]);
    } else {
      player.recorded = null;
    }
    explorer.selected.recorded = player.recorded;
    player.start = performance.now();
    drawPath();
  }

  // ---- the 3-D view: a small perspective renderer of capsules, spheres, boxes, cylinders
  // and ellipsoids (a mesh comes as its bounding box) -----
  const viewer = $("viewer"), view = viewer.getContext("2d");
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const unit = (a) => { const n = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / n, a[1] / n, a[2] / n]; };
  const LIGHT = unit([0.4, -0.3, 0.87]);

  function hull(points) {  // the convex hull of 2-D points, in order (Andrew's monotone chain)
    const sorted = points.map((q) => [q[0], q[1]]).sort((a, b) => a[0] - b[0] || a[1] - b[1]);
    const turn = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    const half = (list) => {
      const kept = [];
      for (const q of list) {
        while (kept.length >= 2 && turn(kept[kept.length - 2], kept[kept.length - 1], q) <= 0) kept.pop();
        kept.push(q);
      }
      kept.pop();
      return kept;
    };
    return half(sorted).concat(half(sorted.slice().reverse()));
  }

  function rim(centre, axis, radius) {  // 16 points of the circle about centre, normal to axis
    const n = unit(axis), first = unit(cross(n, Math.abs(n[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0])), second = cross(n, first);
    return Array.from({ length: 16 }, (_, i) => {
      const a = i * Math.PI / 8;
      return centre.map((c, k) => c + radius * (Math.cos(a) * first[k] + Math.sin(a) * second[k]));
    });
  }

  function surface(centre, semiAxes) {  // points over an ellipsoid's surface, its outline their hull
    const points = [];
    for (let i = 0; i <= 8; i++) for (let j = 0; j < 16; j++) {
      const polar = i * Math.PI / 8, around = j * Math.PI / 8;
      const u = [Math.sin(polar) * Math.cos(around), Math.sin(polar) * Math.sin(around), Math.cos(polar)];
      points.push(centre.map((c, k) => c + u[0] * semiAxes[0][k] + u[1] * semiAxes[1][k] + u[2] * semiAxes[2][k]));
    }
    return points;
  }

  function frameAt(time) {  // the shapes' values at a time, between the two nearest frames
    const { values, width } = player.frames, frames = layout.frames;
    const x = Math.min(Math.max(time, 0) / layout.frame_dt, frames - 1);
    const i = Math.max(0, Math.min(Math.floor(x), frames - 2)), f = x - i;
    const out = new Float32Array(width);
    for (let k = 0; k < width; k++) out[k] = values[i * width + k] * (1 - f) + values[(i + 1) * width + k] * f;
    return out;
  }

  function camera(target) {
    const a = player.azimuth * Math.PI / 180, e = player.elevation * Math.PI / 180;
    const eye = [target[0] + player.distance * Math.cos(e) * Math.cos(a),
      target[1] + player.distance * Math.cos(e) * Math.sin(a), target[2] + player.distance * Math.sin(e)];
    const forward = unit(sub(target, eye)), right = unit(cross(forward, [0, 0, 1])), up = cross(right, forward);
    const focal = (viewer.height / 2) / Math.tan(22.5 * Math.PI / 180);
    return {
      eye: eye, forward: forward,
      project(p) {
        const q = sub(p, eye), depth = dot(q, forward);
        return [viewer.width / 2 + focal * dot(q, right) / depth, viewer.height / 2 - focal * dot(q, up) / depth, depth];
      },
      scale(depth) { return focal / depth; },
    };
  }

  function drawScene(time) {
    view.fillStyle = "#d4d4d4"; view.fillRect(0, 0, viewer.width, viewer.height);
    if (!player.frames) return;
    const v = frameAt(time), C = layout.capsules, S = layout.spheres, B = layout.boxes;
    const capsule = (c, e) => [v[2 + c * 6 + e * 3], v[3 + c * 6 + e * 3], v[4 + c * 6 + e * 3]];
    const sphere = (s) => { const o = 2 + C * 6 + s * 3; return [v[o], v[o + 1], v[o + 2]]; };
    const box = (b, k) => { const o = 2 + C * 6 + S * 3 + b * 12 + k * 3; return [v[o], v[o + 1], v[o + 2]]; };
    const Y = layout.cylinders || 0, E = layout.ellipsoids || 0, after = 2 + C * 6 + S * 3 + B * 12;
    const cylinder = (y, e) => { const o = after + y * 6 + e * 3; return [v[o], v[o + 1], v[o + 2]]; };
    const ellipsoid = (n, k) => { const o = after + Y * 6 + n * 12 + k * 3; return [v[o], v[o + 1], v[o + 2]]; };
    let target = [0, 0, 0];
    for (let c = 0; c < C; c++) for (let e = 0; e < 2; e++) target = target.map((t, k) => t + capsule(c, e)[k] / (2 * C));
    if (C === 0 && B > 0) target = box(0, 0);
    const cam = camera(target);
    // The ground: grey lines every 10 cm around the body, drawn where they are in front of the camera.
    view.strokeStyle = "#b0b0b0"; view.lineWidth = 1;
    const x0 = Math.round(target[0] * 10) / 10, y0 = Math.round(target[1] * 10) / 10;
    for (let k = -15; k <= 15; k++) {
      for (const [a, b] of [[[x0 + k / 10, y0 - 1.5, 0], [x0 + k / 10, y0 + 1.5, 0]],
        [[x0 - 1.5, y0 + k / 10, 0], [x0 + 1.5, y0 + k / 10, 0]]]) {
        const p = cam.project(a), q = cam.project(b);
        if (p[2] < 0.05 || q[2] < 0.05) continue;
        view.beginPath(); view.moveTo(p[0], p[1]); view.lineTo(q[0], q[1]); view.stroke();
      }
    }
    const items = [];
    const flat = (p) => [p[0], p[1], 0];
    for (let c = 0; c < C; c++) items.push({ kind: "capsule", a: capsule(c, 0), b: capsule(c, 1), r: layout.capsule_radius[c] });
    for (let s = 0; s < S; s++) items.push({ kind: "sphere", a: sphere(s), r: layout.sphere_radius[s] });
    for (let b = 0; b < B; b++) {
      const centre = box(b, 0), halves = [box(b, 1), box(b, 2), box(b, 3)];
      for (let axis = 0; axis < 3; axis++) for (const sign of [1, -1]) {
        const normal = unit(halves[axis].map((h) => sign * h)), o = [0, 1, 2].filter((k) => k !== axis);
        const faceCentre = centre.map((c, k) => c + sign * halves[axis][k]);
        if (dot(normal, sub(faceCentre, cam.eye)) >= 0) continue;  // faces away
        const corners = [[1, 1], [1, -1], [-1, -1], [-1, 1]].map(([s, t]) =>
          faceCentre.map((c, k) => c + s * halves[o[0]][k] + t * halves[o[1]][k]));
        // The top face (local +z) is lighter, so that upright and upside down differ.
        const colour = axis === 2 && sign === 1 ? [250, 224, 115] : [219, 133, 56];
        items.push({ kind: "face", corners: corners, colour: colour, shade: 0.55 + 0.45 * Math.max(0, dot(normal, LIGHT)) });
      }
      const shadow = [[1, 1], [1, -1], [-1, -1], [-1, 1]].map(([s, t]) =>
        flat(centre.map((c, k) => c + s * halves[0][k] + t * halves[1][k])));
      items.push({ kind: "shadow", corners: shadow });
    }
    // Cylinders and ellipsoids: their outlines are the hulls of points on their surfaces.
    for (let y = 0; y < Y; y++) {
      const a = cylinder(y, 0), b = cylinder(y, 1), axis = sub(b, a), r = layout.cylinder_radius[y];
      const rims = rim(a, axis, r).concat(rim(b, axis, r));
      // The end face towards the camera is drawn over the side.
      const near = dot(axis, sub(b, cam.eye)) < 0 ? rims.slice(16) : rims.slice(0, 16);
      const across = Math.sqrt(Math.max(0, 1 - dot(unit(axis), LIGHT) ** 2));
      items.push({ kind: "solid", centre: a.map((c, k) => (c + b[k]) / 2), points: rims, cap: near,
        colour: [107, 133, 158], shade: 0.55 + 0.45 * across });
      items.push({ kind: "shadow", corners: rims.map(flat), hull: true });
    }
    for (let n = 0; n < E; n++) {
      const points = surface(ellipsoid(n, 0), [ellipsoid(n, 1), ellipsoid(n, 2), ellipsoid(n, 3)]);
      items.push({ kind: "solid", centre: ellipsoid(n, 0), points: points, colour: [128, 158, 102], shade: 0.85 });
      items.push({ kind: "shadow", corners: points.map(flat), hull: true });
    }
    // Shadows first (on the ground), then every shape, the farthest first.
    view.fillStyle = "rgba(90,90,90,0.35)"; view.strokeStyle = "rgba(90,90,90,0.35)"; view.lineCap = "round";
    for (const item of items) {
      if (item.kind === "shadow") {
        const projected = item.corners.map((p) => cam.project(p));
        if (projected.some((p) => p[2] < 0.05)) continue;
        const points = item.hull ? hull(projected) : projected;
        view.beginPath(); points.forEach((p, i) => i ? view.lineTo(p[0], p[1]) : view.moveTo(p[0], p[1])); view.fill();
      } else if (item.kind === "capsule") {
        const p = cam.project(flat(item.a)), q = cam.project(flat(item.b));
        if (p[2] < 0.05 || q[2] < 0.05) continue;
        view.lineWidth = 2 * item.r * cam.scale((p[2] + q[2]) / 2);
        view.beginPath(); view.moveTo(p[0], p[1]); view.lineTo(q[0], q[1]); view.stroke();
      }
    }
    const depthOf = (item) => item.kind === "capsule" ? (cam.project(item.a)[2] + cam.project(item.b)[2]) / 2
      : item.kind === "sphere" ? cam.project(item.a)[2]
      : item.kind === "solid" ? cam.project(item.centre)[2]
      : item.corners.reduce((s, p) => s + cam.project(p)[2], 0) / 4;
    const solid = items.filter((i) => i.kind !== "shadow").map((i) => [depthOf(i), i]).sort((x, y) => y[0] - x[0]);
    for (const [depth, item] of solid) {
      if (depth < 0.05) continue;
      if (item.kind === "capsule") {
        const p = cam.project(item.a), q = cam.project(item.b);
        view.strokeStyle = "rgb(140,84,46)"; view.lineWidth = 2 * item.r * cam.scale(depth);
        view.beginPath(); view.moveTo(p[0], p[1]); view.lineTo(q[0], q[1]); view.stroke();
      } else if (item.kind === "sphere") {
        const p = cam.project(item.a);
        view.fillStyle = "rgb(64,64,72)";
        view.beginPath(); view.arc(p[0], p[1], item.r * cam.scale(depth), 0, 2 * Math.PI); view.fill();
      } else if (item.kind === "solid") {
        const fill = (points, shade) => {
          view.fillStyle = `rgb(${item.colour.map((c) => Math.round(c * shade)).join(",")})`;
          view.beginPath(); points.forEach((p, i) => i ? view.lineTo(p[0], p[1]) : view.moveTo(p[0], p[1]));
          view.closePath(); view.fill();
        };
        fill(hull(item.points.map((p) => cam.project(p))), item.shade);
        if (item.cap) fill(item.cap.map((p) => cam.project(p)), 1);
      } else {
        const points = item.corners.map((p) => cam.project(p)), s = item.shade;
        view.fillStyle = `rgb(${item.colour.map((c) => Math.round(c * s)).join(",")})`;
        view.beginPath(); points.forEach((p, i) => i ? view.lineTo(p[0], p[1]) : view.moveTo(p[0], p[1]));
        view.closePath(); view.fill();
      }
    }
    view.fillStyle = "#333"; view.font = "12px sans-serif";
    view.fillText(`t = ${time.toFixed(2)} s`, 8, 16);
    if (layout.meshes) view.fillText(`a mesh is drawn as its bounding box (${layout.meshes} here)`, 8, 32);
  }

  function drawPath(time) {
    const canvas = $("path"), context = canvas.getContext("2d");
    context.fillStyle = "#fff"; context.fillRect(0, 0, canvas.width, canvas.height);
    if (!player.path) return;
    let [x0, x1, y0, y1] = [-0.5, 0.5, -0.5, 0.5];
    for (const [x, y] of player.path.concat(player.recorded || [])) {
      x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    }
    const span = Math.max(x1 - x0, y1 - y0) * 1.1, cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    const to = ([x, y]) => [canvas.width / 2 + (x - cx) / span * canvas.width, canvas.height / 2 - (y - cy) / span * canvas.height];
    context.strokeStyle = "#eee"; context.lineWidth = 1;
    const step = span > 4 ? 1 : span > 1 ? 0.25 : 0.1;
    for (let g = Math.floor((cx - span) / step) * step; g < cx + span; g += step) {
      const [px] = to([g, 0]); context.beginPath(); context.moveTo(px, 0); context.lineTo(px, canvas.height); context.stroke();
    }
    for (let g = Math.floor((cy - span) / step) * step; g < cy + span; g += step) {
      const [, py] = to([0, g]); context.beginPath(); context.moveTo(0, py); context.lineTo(canvas.width, py); context.stroke();
    }
    if (player.recorded) {  // the run's own path, under the replay's
      context.strokeStyle = "#888"; context.lineWidth = 2; context.setLineDash([5, 4]); context.beginPath();
      player.recorded.forEach((p, i) => { const [px, py] = to(p); i ? context.lineTo(px, py) : context.moveTo(px, py); });
      context.stroke(); context.setLineDash([]);
    }
    context.strokeStyle = "#1f77b4"; context.lineWidth = 2; context.beginPath();
    player.path.forEach((p, i) => { const [px, py] = to(p); i ? context.lineTo(px, py) : context.moveTo(px, py); });
    context.stroke();
    const [sx, sy] = to(player.path[0]);
    context.fillStyle = "#000"; context.fillRect(sx - 3, sy - 3, 6, 6);
    const duration = (layout.frames - 1) * (layout.frame_dt || 0);
    const at = time === undefined || !duration ? player.path.length - 1
      : Math.max(0, Math.min(player.path.length - 1, Math.round(time / layout.frame_dt)));
    const [ex, ey] = to(player.path[at]);
    context.fillStyle = "#d62728"; context.beginPath(); context.arc(ex, ey, 4, 0, 2 * Math.PI); context.fill();
    context.fillStyle = "#555"; context.font = "11px sans-serif";
    context.fillText(`grid: ${step} m; square: start` + (player.recorded ? "; dashed: the run's own path" : ""),
      6, canvas.height - 6);
  }

  function animate(now) {
    requestAnimationFrame(animate);
    if (!player.frames) { if (layout.kind === "shapes") drawScene(0); return; }
    const duration = (layout.frames - 1) * layout.frame_dt;
    // A frame's timestamp can precede the click that started the episode: never before 0.
    const time = Math.max(0, (now - player.start) / 1000) % (duration + 0.5);
    drawScene(Math.min(time, duration));
    drawPath(Math.min(time, duration));
    explorer.framesDrawn += 1;
  }

  // ---- wiring ----------------------------------------------------------------------
  function fillSelect(select, withNone) {
    select.innerHTML = "";
    if (withNone) select.add(new Option("none", "-1"));
    data.containers.forEach((c, i) => select.add(new Option(`${c.label}, seed ${c.seed}`, String(i))));
  }
  taskNames.forEach((t) => $("task").add(new Option(t, t)));
  fillSelect($("left"), false); fillSelect($("right"), true);
  $("left").value = String(state.left); $("right").value = String(state.right);
  spreadLabels.forEach((label) => $("colour").add(new Option(`stay under ${label}`, label)));
  $("colour").disabled = !spreadLabels.length;
  $("colour").addEventListener("change", (e) => { state.colour = e.target.value; redraw(); });
  $("task").addEventListener("change", (e) => { state.task = e.target.value; redraw(); });
  $("left").addEventListener("change", (e) => { state.left = Number(e.target.value); redraw(); });
  $("right").addEventListener("change", (e) => { state.right = Number(e.target.value); redraw(); });
  $("min-fitness").addEventListener("input", (e) => { state.slider = Number(e.target.value); redraw(); });
  for (const side of ["left", "right"]) {
    $("grid-" + side).addEventListener("click", (event) => {
      const cell = cellAt(side, event.offsetX, event.offsetY);
      if (cell < 0) return;
      const member = bestPerCell(data.containers[state[side]], state.task, threshold()).get(cell);
      if (member !== undefined) select(state[side], member);
    });
  }
  viewer.addEventListener("pointermove", (event) => {
    if (!event.buttons) return;
    player.azimuth -= event.movementX * 0.4;
    player.elevation = Math.min(85, Math.max(5, player.elevation + event.movementY * 0.3));
  });
  viewer.addEventListener("wheel", (event) => {
    event.preventDefault();
    player.distance = Math.min(6, Math.max(0.3, player.distance * Math.exp(event.deltaY * 0.001)));
  }, { passive: false });

  const notes = $("notes");
  const note = (text) => { const li = document.createElement("li"); li.textContent = text; notes.appendChild(li); };
  note(`source: ${data.source}; ${data.containers.length} container(s). Cells are coloured by the best fitness ` +
    "in the chosen task; the slider hides the cells whose best fitness is at or below the minimum performance.");
  for (const c of data.containers) note(`${c.label}, seed ${c.seed}: episodes of ${c.kept}`);
  if (spreadLabels.length) {
    note("colour: stay colours a cell by the share of its member's noisy re-evaluations (aurora reevaluate " +
      "--noise) that land in that cell, 0 (purple) to 1 (yellow); grey: not re-evaluated. The policy panel " +
      "gives each re-evaluated member's spread.");
  }
  if (data.replay.scored) {
    const by = data.replay.own_simulator ? "by each run's own simulator and evaluation program"
      : `by --sim ${data.sim}, a cross-simulator replay: not the runs' own simulation`;
    note(`The episodes are simulated again when the page is built, ${by}. ${data.replay.identical} of ` +
      `${data.replay.scored} reproduce their run task's fitness bit for bit, ${data.replay.agreeing} to within ` +
      `${data.replay.tolerance}; the panel gives both numbers.`);
  }
  if (data.containers.some((c) => c.recorded.length)) {
    note("Where a run kept its members' observations (AURORA), the path panel also draws, dashed, the path " +
      "the run's own simulation recorded, and the panel says how far from its end the replay ended.");
  }
  if (layout.kind === "path") {
    viewer.classList.add("hidden");
    $("no-view").classList.remove("hidden");
    $("no-view").textContent = "No 3-D view: the simulator cannot draw its body (it is not Drawable). " +
      "The path shows where the policy took it.";
  } else if (layout.kind === "none") {
    viewer.classList.add("hidden");
    $("no-view").classList.remove("hidden");
    $("no-view").textContent = "No episodes on this page: its containers hold no policies.";
  }

  window.explorer = { data: data, threshold: threshold, cellCentre: cellCentre, select: select, framesDrawn: 0,
    selected: null, shownCells: (side) => Number($("count-" + side).textContent), state: state, redraw: redraw };
  redraw();
  requestAnimationFrame(animate);
  window.explorer.ready = true;
})();
