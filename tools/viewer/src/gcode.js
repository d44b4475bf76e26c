// Parses isolayer G*-code (DESIGN.md, "G*-code (contract)") into print and travel segments.
// G-code is modal: a word left off keeps its last value. E is absolute (M82) unless M83 says
// relative; G92 sets it. A G1 move that feeds filament (dE > 0) prints; G0 and every G1 that
// feeds none (retract, lift, unretract) is a travel.

// `; process.<key> = <value>` header comments carry the parameters in force.
function headerParameters(lines) {
  const params = {};
  for (const line of lines) {
    const m = /^;\s*process\.([A-Za-z0-9_]+)\s*=\s*([-+0-9.eE]+)/.exec(line);
    if (m) params[m[1]] = Number(m[2]);
  }
  return params;
}

// `;LAYER:<k> DELTA:<mm> PATCH:<p> PASS:<j>/<n>`
function layerMarker(line) {
  const m = /^;LAYER:\s*(-?\d+)(.*)$/.exec(line);
  if (!m) return null;
  const field = (name) => {
    const f = new RegExp(name + ":\\s*([-+0-9.eE]+)(?:/(\\d+))?").exec(m[2]);
    return f ? f : null;
  };
  const delta = field("DELTA"), patch = field("PATCH"), pass = field("PASS");
  return {
    k: Number(m[1]),
    delta: delta ? Number(delta[1]) : NaN,
    patch: patch ? Number(patch[1]) : -1,
    pass: pass ? Number(pass[1]) : 1,
    passes: pass && pass[2] ? Number(pass[2]) : 1,
  };
}

// The nozzle axis: the rotation vector (I, J, K) = unit axis · angle applied to +Z (Rodrigues).
export function axisFromRotationVector(i, j, k) {
  const angle = Math.hypot(i, j, k);
  if (angle < 1e-12) return [0, 0, 1];
  const [ux, uy, uz] = [i / angle, j / angle, k / angle];
  const c = Math.cos(angle), s = Math.sin(angle);
  // v = z cos + (u × z) sin + u (u · z)(1 - cos), with z = (0, 0, 1)
  return [uy * s + ux * uz * (1 - c), -ux * s + uy * uz * (1 - c), c + uz * uz * (1 - c)];
}

// Thickness from the material feed, Eq. 12 solved for τ: τ = ΔE · π r_m² / (s_d · Δs).
export function thicknessFromFeed(dE, ds, filamentDiameter, stepOver) {
  const r = filamentDiameter / 2;
  return (dE * Math.PI * r * r) / (stepOver * ds);
}

// `wanted`: G*-code line numbers (1-based) whose move the caller needs (the marks beside the
// G*-code name moves by line): each gets {from, to, layer, block} in the result's `at`.
export function parseGstar(text, wanted = new Set()) {
  const lines = text.split(/\r?\n/);
  const params = headerParameters(lines);
  const canThickness = params.filament_diameter_mm > 0 && params.step_over_mm > 0;
  const state = { X: 0, Y: 0, Z: 0, I: 0, J: 0, K: 0, E: 0 };
  let relativeE = false;
  const layers = [];  // distinct k in order of first appearance
  const layerOrdinal = new Map();
  let current = -1;  // ordinal of the layer open now (-1 before the first marker)
  let width = params.step_over_mm;  // the bead width of the open block: s_d, or its ;WIDTH: line (thin walls)
  const prints = [], travels = [];
  const blocks = [];  // every ;LAYER: line in order: {k, patch, pass, passes, line, layer (ordinal)}
  const at = new Map();
  let number = 0;
  for (const raw of lines) {
    const line = raw.trim();
    ++number;
    if (wanted.has(number)) {
      const here = [state.X, state.Y, state.Z];
      at.set(number, { from: here, to: here, layer: current, block: blocks.length - 1 });  // a move below replaces it
    }
    if (line.startsWith(";")) {
      const w = /^;WIDTH:\s*([-+0-9.eE]+)/.exec(line);
      if (w) width = Number(w[1]);
      const marker = layerMarker(line);
      if (marker) {
        width = params.step_over_mm;
        if (!layerOrdinal.has(marker.k)) {
          layerOrdinal.set(marker.k, layers.length);
          layers.push({ k: marker.k, delta: marker.delta, markers: 0 });
        }
        current = layerOrdinal.get(marker.k);
        layers[current].markers += 1;
        blocks.push({ k: marker.k, patch: marker.patch, pass: marker.pass, passes: marker.passes, line: number, layer: current });
      }
      continue;
    }
    const code = line.split(";")[0].trim().toUpperCase();
    if (code === "M82") relativeE = false;
    if (code === "M83") relativeE = true;
    const words = {};
    for (const m of code.matchAll(/([A-Z])\s*([-+]?(?:\d+\.?\d*|\.\d+))/g)) words[m[1]] = Number(m[2]);
    if (words.G === 92) {
      if ("E" in words) state.E = words.E;
      continue;
    }
    if (words.G !== 0 && words.G !== 1) continue;
    const from = [state.X, state.Y, state.Z];
    for (const w of ["X", "Y", "Z", "I", "J", "K"]) if (w in words) state[w] = words[w];
    let dE = 0;
    if ("E" in words) {
      dE = relativeE ? words.E : words.E - state.E;
      state.E = relativeE ? state.E + words.E : words.E;
    }
    const to = [state.X, state.Y, state.Z];
    if (wanted.has(number)) at.set(number, { from, to, layer: current, block: blocks.length - 1 });
    const ds = Math.hypot(to[0] - from[0], to[1] - from[1], to[2] - from[2]);
    if (words.G === 1 && dE > 0 && ds > 0) {
      prints.push({
        from, to, layer: current, dE, ds,
        axis: axisFromRotationVector(state.I, state.J, state.K),
        thickness: canThickness ? thicknessFromFeed(dE, ds, params.filament_diameter_mm, width) : NaN,
      });
    } else if (ds > 0) {
      travels.push({ from, to, layer: current });
    }
  }
  return { params, canThickness, layers, blocks, prints, travels, at, extruded: state.E };
}
