// The preset scenes: the scene files of tests/fixtures/presets/ (shared with the CLI and the
// tests), bundled at build time. A scene file has no name field, so labels live here.
const files = import.meta.glob('../../../tests/fixtures/presets/*.json', { eager: true, import: 'default' });

const LABELS = {
  'sphere-plane': 'Sphere ∩ plane (circle)',
  viviani: "Viviani's curve (sphere ∩ cylinder)",
  helix: 'Helix (cylinder ∩ helicoid)',
  'torus-plane': 'Torus ∩ plane',
  'crossing-cylinders': 'Two crossing cylinders (singular)',
  'ellipsoid-plane': 'Ellipsoid ∩ plane',
  'arm-24fps': "The paper's arm experiment at 24 fps",
};
const ORDER = Object.keys(LABELS);

/** One line per preset: what to look at. */
export const NOTES = {
  'sphere-plane':
    'The speed ramps up: the velocity samples spread out along the circle while the linear ones stay evenly spaced.',
  viviani:
    'The curve crosses itself at (2, 0, 0), where sphere and cylinder touch (σ = 0): the motion goes straight through on its own branch.',
  helix:
    'An open curve: the box holds the stretch the motion covers. Try Method taylor and watch it drift off.',
  'torus-plane': 'Two components: the motion stays on the one through the start; the other is drawn grey.',
  'crossing-cylinders':
    'Two ellipses meet at two singular points (yellow); the exact method keeps to the incoming ellipse.',
  'ellipsoid-plane':
    'Curvature changes along the ellipse: watch the c arrow (red) grow where it turns tightly.',
  'arm-24fps': "The paper's experiment: 24 frames per second, the arm's hand on every velocity sample.",
};

/** [{name, label, scene}] in display order; `name` is the file name without .json. */
export const PRESETS = Object.entries(files)
  .map(([path, scene]) => {
    const name = path
      .split('/')
      .pop()
      .replace(/\.json$/, '');
    return { name, label: LABELS[name] ?? name, note: NOTES[name] ?? '', scene };
  })
  .sort((a, b) => {
    const ia = ORDER.indexOf(a.name);
    const ib = ORDER.indexOf(b.name);
    return (ia < 0 ? 1e9 : ia) - (ib < 0 ? 1e9 : ib) || a.name.localeCompare(b.name);
  });

export const DEFAULT_PRESET = 'sphere-plane';

/** A deep copy of a preset's scene (presets are never mutated). */
export function presetScene(name) {
  const p = PRESETS.find((x) => x.name === name) ?? PRESETS.find((x) => x.name === DEFAULT_PRESET);
  return structuredClone(p.scene);
}
