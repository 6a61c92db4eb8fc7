// The compositor's GLSL (compositor.js): the quad's vertex shader, the copy, the depth fill and
// the moving objects over the static layer, and their colour under the depth-peeled layers.

/** Depth-peeled layers of the transparent static objects kept per view. */
export const PEELS = 4;

export const QUAD_VERTEX =
  'varying vec2 vUv; void main() { vUv = uv; gl_Position = vec4(position.xy, 0.0, 1.0); }';

export const COPY = `uniform sampler2D tSrc; varying vec2 vUv;
void main() { gl_FragColor = texture2D(tSrc, vUv); }`;

// Depth of B into the bound target's depth buffer (colour untouched).
export const DEPTH_FILL = `uniform sampler2D tDepth; uniform vec2 uOrigin;
void main() { gl_FragDepth = texelFetch(tDepth, ivec2(gl_FragCoord.xy - uOrigin), 0).x; }`;

// M (the moving objects, drawn under the layers in front of them: LAYERED) over A: its
// colour with its coverage as alpha.
export const OVER = `uniform sampler2D tM; uniform vec2 uOrigin;
void main() {
  vec4 m = texelFetch(tM, ivec2(gl_FragCoord.xy - uOrigin), 0);
  if (m.a <= 0.0) discard;
  gl_FragColor = vec4(m.rgb / m.a, m.a);
}`;

// underLayers(c, depth): colour c of a moving object's fragment at `depth` under the peeled
// layers in front of it, blended in draw order (variants.js layeredOf). A layer texel: (colour
// as r·65536 + g·256 + b, as the canvas holds it; alpha; depth; draw rank). Reading a layer only
// where the one before is in front (exact: peeling leaves the layers after an empty one empty)
// made it slower in SwiftShader (README): all are read.
export const LAYERED = `uniform sampler2D tLayers[${PEELS}]; uniform vec2 uLayerOrigin;
vec3 underLayers(vec3 c, float dm) {
  c = clamp(c, 0.0, 1.0);
  ivec2 p = ivec2(gl_FragCoord.xy - uLayerOrigin);
  // The layers in front, in draw order: sort key rank + ½(1 − depth) (far first on a tie).
  vec4 l[${PEELS}];
  float k[${PEELS}];
${Array.from(
  { length: PEELS },
  (_, i) => `  l[${i}] = texelFetch(tLayers[${i}], p, 0);
  k[${i}] = l[${i}].y > 0.0 && l[${i}].z < dm ? l[${i}].w + 0.5 * (1.0 - l[${i}].z) : 1e9;
`,
).join('')}${[
  [0, 1],
  [2, 3],
  [0, 2],
  [1, 3],
  [1, 2],
]
  .map(
    ([a, b]) => `  if (k[${b}] < k[${a}]) {
    vec4 tl = l[${a}]; l[${a}] = l[${b}]; l[${b}] = tl;
    float tk = k[${a}]; k[${a}] = k[${b}]; k[${b}] = tk;
  }
`,
  )
  .join('')}${Array.from(
  { length: PEELS },
  (
    _,
    i,
  ) => `  if (k[${i}] < 1e8) c = mix(c, mod(floor(l[${i}].x / vec3(65536.0, 256.0, 1.0)), 256.0) / 255.0, l[${i}].y);
`,
).join('')}  return c;
}`;
