// The compositor's copies of the scene's materials (compositor.js): the same shading, patched.
//
// - peelOf(mat): a transparent material's peeling copy, for the static cache's layers L₁…L₄: an
//   opaque write (no blending) of colour, alpha, depth and draw rank into a float texel, dropping
//   fragments behind B (the static opaque depth) or not behind the previous layer.
// - layeredOf(mat): a moving object's copy for playback: its colour as the plain material makes
//   it, then the peeled layers in front of the fragment blended over it in their draw order (the
//   surfaces in front of an arm). Shading the layers in the moving objects' own fragments reads
//   them only where a moving object is (a quad over the moving objects' box read M there too,
//   and the layers under every covered pixel once more, much of a playback frame's cost).
//
// Each copy is made once per material and follows the original's colour, opacity and side at
// every use; its program is compiled after the first frame (compositor.js warmPlayback).
import * as THREE from 'three';
import { LAYERED } from './shaders.js';

/** The peeling copies' uniforms (set per layer by compositor.js). */
export const peelUniforms = {
  tPeelPrev: { value: null },
  tPeelOpaque: { value: null },
  uPeelFirst: { value: true },
};

/** The layered copies' uniforms: the view's peeled layers and where the view's pixel (0, 0) is
 * in the target drawn into (the canvas: the view's origin; a view-sized target: 0, 0). */
export const layerUniforms = {
  tLayers: { value: [] },
  uLayerOrigin: { value: new THREE.Vector2() },
};

/** `mat`'s colour, opacity and side onto its copy `p`. */
function follow(p, mat) {
  p.color.copy(mat.color);
  p.opacity = mat.opacity;
  p.side = mat.side;
  return p;
}

/** `mat`'s copy in `cache`, made once: a clone given `patch(copy)` (its onBeforeCompile) and the
 * program key `key`. */
function copyOf(cache, mat, key, patch) {
  let p = cache.get(mat);
  if (!p) {
    p = mat.clone();
    patch(p);
    p.customProgramCacheKey = () => key;
    cache.set(mat, p);
  }
  return p;
}

const peels = new WeakMap();
export function peelOf(mat) {
  const p = copyOf(peels, mat, 'velocurve-peel', (p) => {
    p.userData.rank = { value: 0 };
    p.onBeforeCompile = (shader) => {
      Object.assign(shader.uniforms, peelUniforms, { uPeelRank: p.userData.rank });
      shader.fragmentShader = shader.fragmentShader.replace(
        'void main() {',
        `uniform sampler2D tPeelPrev; uniform sampler2D tPeelOpaque; uniform bool uPeelFirst;
uniform float uPeelRank;
void main() {
  ivec2 peelP = ivec2(gl_FragCoord.xy);
  if (gl_FragCoord.z >= texelFetch(tPeelOpaque, peelP, 0).x) discard;
  vec4 peelPrev = texelFetch(tPeelPrev, peelP, 0);
  if (!uPeelFirst && (peelPrev.y <= 0.0 || gl_FragCoord.z <= peelPrev.z)) discard;`,
      );
      // Pack colour (as the canvas would hold it), alpha and depth into the float texel.
      const end = shader.fragmentShader.lastIndexOf('}');
      shader.fragmentShader =
        shader.fragmentShader.slice(0, end) +
        `  vec3 peelC = floor(clamp(gl_FragColor.rgb, 0.0, 1.0) * 255.0 + 0.5);
  gl_FragColor = vec4(dot(peelC, vec3(65536.0, 256.0, 1.0)), gl_FragColor.a, gl_FragCoord.z,
    2.0 * uPeelRank + (gl_FrontFacing ? 1.0 : 0.0));
}`;
    };
  });
  follow(p, mat);
  p.transparent = false;
  p.blending = THREE.NoBlending;
  p.depthWrite = true;
  p.depthTest = true;
  return p;
}

const layered = new WeakMap();
export function layeredOf(mat) {
  const p = copyOf(layered, mat, 'velocurve-layered', (p) => {
    p.onBeforeCompile = (shader) => {
      Object.assign(shader.uniforms, layerUniforms);
      shader.fragmentShader = shader.fragmentShader.replace('void main() {', `${LAYERED}\nvoid main() {`);
      // The colour as the canvas would hold it (three.js's last step), under the layers.
      const end = shader.fragmentShader.lastIndexOf('}');
      shader.fragmentShader =
        shader.fragmentShader.slice(0, end) +
        '  gl_FragColor.rgb = underLayers(gl_FragColor.rgb, gl_FragCoord.z);\n}';
    };
  });
  return follow(p, mat);
}

/** Run `fn` with the materials of `objects` swapped for `variant(material, object)`. */
export function withVariants(objects, variant, fn) {
  const swapped = objects.map((o) => [o, o.material]);
  for (const o of objects) o.material = variant(o.material, o);
  try {
    return fn();
  } finally {
    for (const [o, m] of swapped) o.material = m;
  }
}
