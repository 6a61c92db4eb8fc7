// render/classify.js: software renderers get the composited pipeline, hardware (and strings that
// hide the GPU) the direct one; the URL's `render` overrides either.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { rendererKind, chooseMode, askedMode } from '../../web/src/render/classify.js';

const SOFTWARE = [
  'ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device (Subzero) (0x0000C0DE)), SwiftShader driver)',
  'Google SwiftShader',
  'SwiftShader',
  'llvmpipe (LLVM 15.0.6, 256 bits)',
  'Mesa/X.org, llvmpipe (LLVM 12.0.0, 256 bits)',
  'ANGLE (Mesa, llvmpipe (LLVM 15.0.7, 256 bits), OpenGL 4.5)',
  'softpipe',
  'Gallium 0.4 on softpipe',
  'ANGLE (Microsoft, Microsoft Basic Render Driver Direct3D11 vs_5_0 ps_5_0, D3D11)',
  'Microsoft Basic Render Driver',
  'GDI Generic',
  'Apple Software Renderer',
  'llvmpipe, or similar', // Firefox's sanitised string for llvmpipe
  'Mesa, lavapipe (LLVM 15.0.6, 256 bits)',
];
const HARDWARE = [
  'ANGLE (NVIDIA, NVIDIA GeForce RTX 3070 (0x00002484) Direct3D11 vs_5_0 ps_5_0, D3D11)',
  'ANGLE (AMD, AMD Radeon RX 6800 XT Direct3D11 vs_5_0 ps_5_0, D3D11)',
  'ANGLE (Intel, Intel(R) UHD Graphics 620 (0x00005917) Direct3D11 vs_5_0 ps_5_0, D3D11)',
  'ANGLE (Apple, ANGLE Metal Renderer: Apple M1, Unspecified Version)',
  'Apple M1',
  'Mali-G78',
  'Adreno (TM) 650',
  'Mesa Intel(R) UHD Graphics 630 (CFL GT2)',
  'NVIDIA GeForce GTX 980/PCIe/SSE2',
];
// Strings that hide the GPU: taken as hardware (see classify.js).
const GENERIC = ['Mozilla', 'Generic Renderer', 'Apple GPU', 'WebKit WebGL', ''];

test('software renderers are told apart from hardware ones by their strings', () => {
  for (const s of SOFTWARE) assert.equal(rendererKind(s), 'software', s);
  for (const s of HARDWARE) assert.equal(rendererKind(s), 'hardware', s);
});

test('strings that hide the GPU (Firefox, Safari, no answer) count as hardware', () => {
  for (const s of GENERIC) assert.equal(rendererKind(s), 'hardware', JSON.stringify(s));
  assert.equal(rendererKind(undefined), 'hardware');
});

test('software → composited, hardware → direct, unless the query asks', () => {
  for (const s of SOFTWARE) assert.equal(chooseMode(s, ''), 'composited', s);
  for (const s of [...HARDWARE, ...GENERIC]) assert.equal(chooseMode(s), 'direct', s);
  assert.equal(chooseMode(SOFTWARE[0], '?render=direct'), 'direct');
  assert.equal(chooseMode(HARDWARE[0], '?render=composited'), 'composited');
  assert.equal(chooseMode(HARDWARE[0], '?embed=1&render=composited'), 'composited');
  // Anything else in the query is no choice.
  assert.equal(chooseMode(SOFTWARE[0], '?render=fast'), 'composited');
  assert.equal(chooseMode(HARDWARE[0], '?render='), 'direct');
  assert.equal(askedMode(new URLSearchParams('render=direct')), 'direct');
  assert.equal(askedMode(null), null);
});
