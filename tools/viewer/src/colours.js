// The viridis colour map (perceptually uniform, readable in grey and by colour-blind readers),
// as eleven stops interpolated linearly.
const kStops = [
  [0.267, 0.005, 0.329], [0.283, 0.141, 0.458], [0.254, 0.265, 0.530], [0.207, 0.372, 0.553],
  [0.164, 0.471, 0.558], [0.128, 0.567, 0.551], [0.135, 0.659, 0.518], [0.267, 0.749, 0.441],
  [0.478, 0.821, 0.318], [0.741, 0.873, 0.150], [0.993, 0.906, 0.144],
];

// RGB in [0, 1] for t in [0, 1] (clamped).
export function colourAt(t) {
  const x = Math.min(Math.max(Number.isFinite(t) ? t : 0, 0), 1) * (kStops.length - 1);
  const i = Math.min(Math.floor(x), kStops.length - 2), f = x - i;
  return kStops[i].map((c, k) => c + f * (kStops[i + 1][k] - c));
}

export function gradientCss() {
  const stops = kStops.map((c, i) => `rgb(${c.map((v) => Math.round(255 * v)).join(",")}) ${(100 * i) / (kStops.length - 1)}%`);
  return `linear-gradient(to right, ${stops.join(", ")})`;
}
