// Runs in the browser, in the test page tests/e2e/bvh.html (served at /__test/, three.js by its
// import map): plays an animation clip with three.js and reads back where a node ends up, for
// bvh.test.mjs and gltf.test.mjs.
import { AnimationMixer, LoopOnce, Vector3 } from 'three';

/** Play `clip` on `root` once, holding its last frame (a looping action would wrap t = duration
 * to frame 0), and return `node`'s world position at each of the clip's key times (those of its
 * first track), flat [x, y, z, …]. */
export function worldPath(root, clip, node) {
  const mixer = new AnimationMixer(root);
  const action = mixer.clipAction(clip);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const path = [];
  const v = new Vector3();
  for (const t of clip.tracks[0].times) {
    mixer.setTime(t);
    root.updateMatrixWorld(true);
    node.getWorldPosition(v);
    path.push(v.x, v.y, v.z);
  }
  mixer.stopAllAction();
  return path;
}
