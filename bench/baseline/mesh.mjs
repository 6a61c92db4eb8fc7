// The JavaScript baseline's mesher: Naive Surface Nets as the fast-surface-nets crate does it
// (a vertex per grid cell whose corners change sign, at the mean of the edge crossings; a quad
// per sign-changing grid edge), then scene coordinates and exact normals ∇f/|∇f| from the
// dual-number gradient, as rust/core/src/mesh.rs does. Float32Array field, typed-array output.
// Never used by the app.

// Corner i of a cell is at (i & 1, (i >> 1) & 1, (i >> 2) & 1); the 12 edges as corner pairs.
const EDGES = [0, 1, 0, 2, 0, 4, 1, 3, 1, 5, 2, 3, 2, 6, 3, 7, 4, 5, 4, 6, 5, 7, 6, 7];

function grow(a, need) {
  if (need <= a.length) return a;
  const b = new a.constructor(Math.max(need, 2 * a.length));
  b.set(a);
  return b;
}

export function makeMesher() {
  let field = new Float32Array(0);
  let strideToIndex = new Int32Array(0);
  let grid = new Float32Array(3 * 4096); // vertex positions in grid coordinates
  let cells = new Int32Array(4 * 4096); // x, y, z, stride of each vertex's cell
  let indices = new Uint32Array(6 * 4096);
  const d = new Float32Array(8);
  const jet = new Float64Array(4);

  /** Mesh f = 0 over bounds [[lo], [hi]] with `res` cells per axis. `value(x, y, z)` is f,
   * `grad(x, y, z, out)` writes f, ∇f into out[0..4]. */
  function mesh(value, grad, bounds, res) {
    const n = res + 1;
    const n2 = n * n;
    const [lo, hi] = bounds;
    const sx = (hi[0] - lo[0]) / res;
    const sy = (hi[1] - lo[1]) / res;
    const sz = (hi[2] - lo[2]) / res;
    if (field.length !== n * n2) {
      field = new Float32Array(n * n2);
      strideToIndex = new Int32Array(n * n2);
    }
    let i = 0;
    for (let z = 0; z < n; z++) {
      const pz = lo[2] + sz * z;
      for (let y = 0; y < n; y++) {
        const py = lo[1] + sy * y;
        for (let x = 0; x < n; x++) {
          const v = value(lo[0] + sx * x, py, pz);
          field[i++] = Number.isFinite(v) ? Math.min(Math.max(Math.fround(v), -1e30), 1e30) : 1e30;
        }
      }
    }

    // Vertices: one per cell with a sign change.
    let nv = 0;
    for (let z = 0; z < n - 1; z++) {
      for (let y = 0; y < n - 1; y++) {
        for (let x = 0; x < n - 1; x++) {
          const s = x + n * (y + n * z);
          let neg = 0;
          for (let c = 0; c < 8; c++) {
            const v = field[s + (c & 1) + n * ((c >> 1) & 1) + n2 * ((c >> 2) & 1)];
            d[c] = v;
            if (v < 0) neg++;
          }
          if (neg === 0 || neg === 8) {
            strideToIndex[s] = -1;
            continue;
          }
          let cx = 0;
          let cy = 0;
          let cz = 0;
          let count = 0;
          for (let e = 0; e < 24; e += 2) {
            const c1 = EDGES[e];
            const c2 = EDGES[e + 1];
            const d1 = d[c1];
            const d2 = d[c2];
            if (d1 < 0 !== d2 < 0) {
              const t = d1 / (d1 - d2);
              cx += (1 - t) * (c1 & 1) + t * (c2 & 1);
              cy += (1 - t) * ((c1 >> 1) & 1) + t * ((c2 >> 1) & 1);
              cz += (1 - t) * ((c1 >> 2) & 1) + t * ((c2 >> 2) & 1);
              count++;
            }
          }
          grid = grow(grid, 3 * nv + 3);
          cells = grow(cells, 4 * nv + 4);
          grid[3 * nv] = x + cx / count;
          grid[3 * nv + 1] = y + cy / count;
          grid[3 * nv + 2] = z + cz / count;
          cells[4 * nv] = x;
          cells[4 * nv + 1] = y;
          cells[4 * nv + 2] = z;
          cells[4 * nv + 3] = s;
          strideToIndex[s] = nv++;
        }
      }
    }

    // Quads: one per sign-changing edge, between the four cells around it.
    let ni = 0;
    const dist2 = (a, b) => {
      const dx = grid[3 * a] - grid[3 * b];
      const dy = grid[3 * a + 1] - grid[3 * b + 1];
      const dz = grid[3 * a + 2] - grid[3 * b + 2];
      return dx * dx + dy * dy + dz * dz;
    };
    function quad(p1, p2, bs, cs) {
      const n1 = field[p1] < 0;
      const n2n = field[p2] < 0;
      if (n1 === n2n) return;
      const negativeFace = !n1;
      const v1 = strideToIndex[p1];
      const v2 = strideToIndex[p1 - bs];
      const v3 = strideToIndex[p1 - cs];
      const v4 = strideToIndex[p1 - bs - cs];
      indices = grow(indices, ni + 6);
      let q;
      if (dist2(v1, v4) < dist2(v2, v3))
        q = negativeFace ? [v1, v4, v2, v1, v3, v4] : [v1, v2, v4, v1, v4, v3];
      else q = negativeFace ? [v2, v3, v4, v2, v1, v3] : [v2, v4, v3, v2, v3, v1];
      indices.set(q, ni);
      ni += 6;
    }
    for (let v = 0; v < nv; v++) {
      const x = cells[4 * v];
      const y = cells[4 * v + 1];
      const z = cells[4 * v + 2];
      const s = cells[4 * v + 3];
      if (y !== 0 && z !== 0 && x !== n - 2) quad(s, s + 1, n, n2);
      if (x !== 0 && z !== 0 && y !== n - 2) quad(s, s + n, n2, 1);
      if (x !== 0 && y !== 0 && z !== n - 2) quad(s, s + n2, 1, n);
    }

    // Scene coordinates and exact normals.
    const positions = new Float32Array(3 * nv);
    const normals = new Float32Array(3 * nv);
    for (let v = 0; v < nv; v++) {
      const px = lo[0] + sx * grid[3 * v];
      const py = lo[1] + sy * grid[3 * v + 1];
      const pz = lo[2] + sz * grid[3 * v + 2];
      grad(px, py, pz, jet);
      let l = Math.hypot(jet[1], jet[2], jet[3]);
      if (!(l > 0) || !Number.isFinite(l)) {
        // Outside the domain of the gradient: the field's central difference at the cell.
        const s = cells[4 * v + 3];
        jet[1] = field[s + 1] - field[s];
        jet[2] = field[s + n] - field[s];
        jet[3] = field[s + n2] - field[s];
        l = Math.hypot(jet[1], jet[2], jet[3]) || 1;
      }
      positions[3 * v] = px;
      positions[3 * v + 1] = py;
      positions[3 * v + 2] = pz;
      normals[3 * v] = jet[1] / l;
      normals[3 * v + 1] = jet[2] / l;
      normals[3 * v + 2] = jet[3] / l;
    }
    return { positions, normals, indices: indices.slice(0, ni) };
  }

  return { mesh };
}
