// The compositor's drawing primitives over one renderer, scene and camera: a full-screen quad
// and its materials (copy, depth fill, over), and the three moves every path is made of —
// render a layer mask into a target, draw a quad, copy a target onto the canvas.
import * as THREE from 'three';
import { QUAD_VERTEX, COPY, DEPTH_FILL, OVER } from './shaders.js';

const CLEAR_NONE = new THREE.Color(0, 0, 0);

function quadMaterial(fragmentShader, uniforms, extra = {}) {
  return new THREE.ShaderMaterial({
    uniforms,
    vertexShader: QUAD_VERTEX,
    fragmentShader,
    depthTest: false,
    depthWrite: false,
    ...extra,
  });
}

/**
 * The kit: `ortho` and `quad` (the full-screen quad), `copyMat` (a texture copied), `fillQuad`
 * with `fillMat` (a depth texture written into the depth buffer, colour untouched: in the scene,
 * hidden but while the moving objects are drawn), `overMat` (M over A by its coverage), and
 * `clear.hex` (the canvas's clear colour, restored after a transparent clear).
 */
export function createDrawKit(renderer, scene, camera) {
  const ortho = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
  const quad = new THREE.Mesh(new THREE.PlaneGeometry(2, 2));
  quad.frustumCulled = false;
  const copyMat = quadMaterial(COPY, { tSrc: { value: null } });
  const fillMat = quadMaterial(
    DEPTH_FILL,
    { tDepth: { value: null }, uOrigin: { value: new THREE.Vector2() } },
    { depthTest: true, depthWrite: true, depthFunc: THREE.AlwaysDepth, colorWrite: false },
  );
  const fillQuad = new THREE.Mesh(quad.geometry, fillMat);
  fillQuad.frustumCulled = false;
  fillQuad.renderOrder = -1e9;
  fillQuad.visible = false;
  scene.add(fillQuad);
  const overMat = quadMaterial(
    OVER,
    { tM: { value: null }, uOrigin: { value: new THREE.Vector2() } },
    { transparent: true, blending: THREE.NormalBlending },
  );
  const clear = { hex: 0x000000 };

  /** Draw the quad with `material` into the bound target, without clearing. */
  function drawQuad(material) {
    quad.material = material;
    const auto = renderer.autoClear;
    renderer.autoClear = false;
    renderer.render(quad, ortho);
    renderer.autoClear = auto;
  }

  /** Clear the bound target to nothing (transparent black), then restore the clear colour. */
  function clearToNothing() {
    renderer.setClearColor(CLEAR_NONE, 0);
    renderer.clear();
    renderer.setClearColor(clear.hex, 1);
  }

  /** Render `layersMask` of the scene into `rt`, cleared to the clear colour (or to nothing). */
  function renderInto(rt, layersMask, { transparentClear = false } = {}) {
    renderer.setRenderTarget(rt);
    if (transparentClear) renderer.setClearColor(CLEAR_NONE, 0);
    renderer.clear();
    camera.layers.mask = layersMask;
    const auto = renderer.autoClear;
    renderer.autoClear = false;
    renderer.render(scene, camera);
    renderer.autoClear = auto;
    if (transparentClear) renderer.setClearColor(clear.hex, 1);
  }

  /** Copy `rt`'s colour into view rect `r` (canvas pixels, GL origin) of the canvas. */
  function toCanvas(rt, r) {
    renderer.setRenderTarget(null);
    renderer.setViewport(r.x, r.y, r.w, r.h);
    renderer.setScissor(r.x, r.y, r.w, r.h);
    copyMat.uniforms.tSrc.value = rt.texture;
    drawQuad(copyMat);
  }

  return {
    renderer,
    scene,
    camera,
    ortho,
    quad,
    copyMat,
    fillMat,
    fillQuad,
    overMat,
    clear,
    drawQuad,
    clearToNothing,
    renderInto,
    toCanvas,
  };
}
