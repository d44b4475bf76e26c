// What the page shows beside the G*-code (issues 15 and 16): the layer method and the points
// whose nozzle axis the head clearance turned (window.ISOLAYER_PLAN, put in by write_viewer),
// and the head collisions the verifier found (window.ISOLAYER_VERIFY, from the script the verify
// stage writes beside the page). The verifier's script names the G*-code it judged by its hash:
// it is shown only for the G*-code this page carries.

// What each layer method is (slice.layers).
export const kLayerMethods = {
  volume: "volume layers (iso-surfaces of the geodesic distance inside the solid)",
  surface: "surface layers (the paper's harmonic surfaces of the surface field)",
};

export function methodText(method) {
  return method ? kLayerMethods[method] ?? `${method} layers` : "layer method not recorded";
}

// Loads the script `src` beside the page; resolves to whether it loaded.
export function loadScript(src) {
  return new Promise((resolve) => {
    if (!src) return resolve(false);
    const s = document.createElement("script");
    s.src = src;
    s.onload = () => resolve(true);
    s.onerror = () => resolve(false);
    document.head.appendChild(s);
  });
}

// The verifier's findings for this G*-code: {status: "verified" | "stale" | "none", ...}.
export function verifyFor(plan, loaded, verify) {
  if (!loaded || !verify) return { status: "none", collisions: [] };
  if (!plan || verify.gcode_hash !== plan.gcode_hash) return { status: "stale", collisions: [] };
  const c = verify.collisions ?? { line: [] };
  const collisions = c.line.map((line, i) => ({ line, point: c.point[i], print: c.print[i] === 1, hitBlock: c.hit_block[i] }));
  return { status: "verified", passed: verify.passed, failures: verify.failures ?? [], collisions };
}

// The clearance marks of the plan: [{line, angle}].
export function clearanceMarks(plan) {
  const c = plan?.clearance;
  return c ? c.lines.map((line, i) => ({ line, angle: c.angles[i] })) : [];
}

// `marks` (each with a `line`) placed by the parsed G*-code's moves (parsed.at): each gets the
// move's end point `to` and its layer ordinal; those whose line holds no move are dropped and
// counted. Sorted by layer, so that "layers up to s" is a prefix (`prefix[s]`).
export function placeMarks(marks, parsed, layerCount) {
  const placed = [];
  let missing = 0;
  for (const m of marks) {
    const move = parsed.at.get(m.line);
    if (!move || move.layer < 0) {
      ++missing;
      continue;
    }
    placed.push({ ...m, ...move });
  }
  placed.sort((a, b) => a.layer - b.layer || a.line - b.line);
  const prefix = new Array(Math.max(layerCount, 1)).fill(0);
  placed.forEach((m, i) => (prefix[m.layer] = i + 1));
  for (let s = 1; s < prefix.length; ++s) prefix[s] = Math.max(prefix[s], prefix[s - 1]);
  return { marks: placed, prefix, missing };
}

// `;LAYER:` block b as text: "layer k patch p pass j/n".
export function blockText(blocks, b) {
  const x = blocks[b];
  return x ? `layer ${x.k} patch ${x.patch} pass ${x.pass}/${x.passes}` : "?";
}

// One line of the collision list.
export function collisionText(c, blocks) {
  const hits = c.hitBlock < 0 ? "the plate" : c.hitBlock === c.block ? "its own pass" : blockText(blocks, c.hitBlock);
  return `${blockText(blocks, c.block)}, line ${c.line}: ${c.print ? "print" : "travel"} move hits ${hits}`;
}
