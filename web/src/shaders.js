// The compositor's GLSL (compositor.js): the quad's vertex shader, the copy, the depth fill and
// the composite of the moving objects under the depth-peeled layers.

/** Depth-peeled layers of the transparent static objects kept per view. */
export const PEELS = 4;

export const QUAD_VERTEX =
  'varying vec2 vUv; void main() { vUv = uv; gl_Position = vec4(position.xy, 0.0, 1.0); }';

export const COPY = `uniform sampler2D tSrc; varying vec2 vUv;
void main() { gl_FragColor = texture2D(tSrc, vUv); }`;

// Depth of B into the bound target's depth buffer (colour untouched).
export const DEPTH_FILL = `uniform sampler2D tDepth; uniform vec2 uOrigin;
void main() { gl_FragDepth = texelFetch(tDepth, ivec2(gl_FragCoord.xy - uOrigin), 0).x; }`;

// The moving objects' colour (M) under the peeled layers nearer than them, with M's coverage as
// alpha (blended over A). A layer texel: (colour as r·65536 + g·256 + b, alpha, depth, –).
export const COMPOSITE = `uniform sampler2D tM; uniform sampler2D tMDepth; uniform sampler2D tL[${PEELS}];
uniform vec2 uOrigin;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy - uOrigin);
  vec4 m = texelFetch(tM, p, 0);
  if (m.a <= 0.0) discard;
  float dm = texelFetch(tMDepth, p, 0).x;
  // The layers in front of M, in draw order: sort key rank + ½(1 − depth) (far first on a tie).
  vec4 l[${PEELS}];
  float k[${PEELS}];
${Array.from(
  { length: PEELS },
  (_, i) => `  l[${i}] = texelFetch(tL[${i}], p, 0);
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
  .join('')}  vec3 c = m.rgb / m.a;
${Array.from(
  { length: PEELS },
  (
    _,
    i,
  ) => `  if (k[${i}] < 1e8) c = mix(c, mod(floor(l[${i}].x / vec3(65536.0, 256.0, 1.0)), 256.0) / 255.0, l[${i}].y);
`,
).join('')}  gl_FragColor = vec4(c, m.a);
}`;
