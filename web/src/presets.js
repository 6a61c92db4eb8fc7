// The preset scenes: the scene files of tests/fixtures/presets/ (shared with the CLI and the
// tests), bundled at build time. A scene file has no name field, so labels live here.
const files = import.meta.glob('../../tests/fixtures/presets/*.json', { eager: true, import: 'default' });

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

/** [{name, label, scene}] in display order; `name` is the file name without .json. */
export const PRESETS = Object.entries(files)
  .map(([path, scene]) => {
    const name = path
      .split('/')
      .pop()
      .replace(/\.json$/, '');
    return { name, label: LABELS[name] ?? name, scene };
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
