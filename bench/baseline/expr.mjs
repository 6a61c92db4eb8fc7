// The JavaScript baseline's expressions: what a JS developer would write instead of the wasm
// core. Never used by the app.
//
// - compileValue(text, params): the text translated to a JS expression (^ → **, sin → Math.sin,
//   ln → Math.log, pi → Math.PI, …) and compiled once by `new Function`, so V8 JIT-compiles it to
//   straight-line machine code.
// - compileJet(text, params, order): value and gradient (order 1) or value, gradient and Hessian
//   (order 2) by hand-written forward-mode dual numbers, generated as straight-line code (one
//   set of locals per node of the parsed expression) and compiled by `new Function`. Writes
//   out[0] = f, out[1..4] = ∇f, out[4..10] = Hessian [xx, xy, xz, yy, yz, zz].
// Same grammar as rust/core/src/expr/: -x^2 is -(x^2), 2^3^2 is 2^9.

const FUNCS = {
  sin: 'Math.sin',
  cos: 'Math.cos',
  tan: 'Math.tan',
  asin: 'Math.asin',
  acos: 'Math.acos',
  atan: 'Math.atan',
  sinh: 'Math.sinh',
  cosh: 'Math.cosh',
  tanh: 'Math.tanh',
  exp: 'Math.exp',
  ln: 'Math.log',
  log10: 'Math.log10',
  sqrt: 'Math.sqrt',
  abs: 'Math.abs',
  atan2: 'Math.atan2',
  min: 'Math.min',
  max: 'Math.max',
  pow: 'Math.pow',
};

const paramDecl = (params) =>
  Object.entries(params)
    .map(([k, v]) => `const ${k} = ${v};`)
    .join(' ');

/** f(x, y, z) by text translation; throws on text JS cannot take as is (e.g. -x^2). */
export function compileValue(text, params = {}) {
  const js = text
    .replace(/\^/g, '**')
    .replace(/[A-Za-z_][A-Za-z0-9_]*/g, (n) =>
      n in FUNCS ? FUNCS[n] : n === 'pi' ? 'Math.PI' : n === 'e' ? 'Math.E' : n,
    );
  return new Function('x', 'y', 'z', `'use strict'; ${paramDecl(params)} return ${js};`);
}

// ------------------------------------------------------------------ parser → AST

function tokenize(text) {
  const out = [];
  const re = /\s*(?:(\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)|([A-Za-z_][A-Za-z0-9_]*)|(\S))/y;
  let m;
  while (re.lastIndex < text.length && (m = re.exec(text))) {
    if (m[1] !== undefined) out.push({ num: parseFloat(m[1]) });
    else if (m[2] !== undefined) out.push({ name: m[2] });
    else out.push({ sym: m[3] });
  }
  out.push({ end: true });
  return out;
}

function parse(text, params) {
  const t = tokenize(text);
  let i = 0;
  const sym = (c) => t[i].sym === c;
  const expect = (c) => {
    if (!sym(c)) throw new Error(`expected '${c}'`);
    i++;
  };
  function expr() {
    let a = term();
    while (sym('+') || sym('-')) a = { op: t[i++].sym, a, b: term() };
    return a;
  }
  function term() {
    let a = unary();
    while (sym('*') || sym('/')) a = { op: t[i++].sym, a, b: unary() };
    return a;
  }
  function unary() {
    if (sym('-')) {
      i++;
      return { op: 'neg', a: unary() };
    }
    if (sym('+')) {
      i++;
      return unary();
    }
    const a = atom();
    if (sym('^')) {
      i++;
      return { op: '^', a, b: unary() };
    }
    return a;
  }
  function atom() {
    const tok = t[i++];
    if (tok.num !== undefined) return { c: tok.num };
    if (tok.sym === '(') {
      const a = expr();
      expect(')');
      return a;
    }
    if (tok.name !== undefined) {
      const n = tok.name;
      if (sym('(')) {
        i++;
        const args = [expr()];
        while (sym(',')) {
          i++;
          args.push(expr());
        }
        expect(')');
        return { fn: n, args };
      }
      if (n === 'x' || n === 'y' || n === 'z') return { v: 'xyz'.indexOf(n) };
      if (n === 'pi') return { c: Math.PI };
      if (n === 'e') return { c: Math.E };
      if (n in params) return { c: params[n] };
      throw new Error(`unknown variable '${n}'`);
    }
    throw new Error('unexpected token');
  }
  const root = expr();
  if (!t[i].end) throw new Error('trailing input');
  return root;
}

// ------------------------------------------------------------------ dual-number code generation

const H = [
  [0, 0],
  [0, 1],
  [0, 2],
  [1, 1],
  [1, 2],
  [2, 2],
];

/** Straight-line code for f and its derivatives up to `order`. */
export function compileJet(text, params = {}, order = 2) {
  const root = parse(text, params);
  const lines = [];
  let n = 0;
  // A node's result: {c} for a constant, or {v, g: [...names], h: [...names]} with "0" for zeros.
  const isZero = (s) => s === '0';
  const mulS = (a, b) => (isZero(a) || isZero(b) ? '0' : a === '1' ? b : b === '1' ? a : `${a}*${b}`);
  const addS = (...terms) => {
    const t = terms.filter((x) => !isZero(x));
    return t.length ? t.join(' + ') : '0';
  };
  function emit(value, g, h) {
    const k = n++;
    const v = `v${k}`;
    lines.push(`const ${v} = ${value};`);
    const gn = g.map((e, i) => {
      if (isZero(e)) return '0';
      lines.push(`const g${k}_${i} = ${e};`);
      return `g${k}_${i}`;
    });
    const hn =
      order < 2
        ? []
        : h.map((e, i) => {
            if (isZero(e)) return '0';
            lines.push(`const h${k}_${i} = ${e};`);
            return `h${k}_${i}`;
          });
    return { v, g: gn, h: hn };
  }
  const cst = (c) => ({ c: `(${c})` });
  /** f(a) with f' = d1, f'' = d2 (code strings over the locals). */
  function chain1(a, f, d1, d2) {
    const k = n;
    lines.push(`const f${k} = ${f}, d${k} = ${d1}${order > 1 ? `, e${k} = ${d2}` : ''};`);
    const g = a.g.map((x) => mulS(`d${k}`, x));
    const h =
      order < 2 ? [] : H.map(([i, j], q) => addS(mulS(`d${k}`, a.h[q]), mulS(`e${k}`, mulS(a.g[i], a.g[j]))));
    return emit(`f${k}`, g, h);
  }
  /** f(a, b) with partials d = [fa, fb], dd = [faa, fab, fbb]. */
  function chain2(a, b, f, d, dd) {
    const k = n;
    lines.push(`const f${k} = ${f}, da${k} = ${d[0]}, db${k} = ${d[1]};`);
    if (order > 1) lines.push(`const daa${k} = ${dd[0]}, dab${k} = ${dd[1]}, dbb${k} = ${dd[2]};`);
    const g = a.g.map((x, i) => addS(mulS(`da${k}`, x), mulS(`db${k}`, b.g[i])));
    const h =
      order < 2
        ? []
        : H.map(([i, j], q) =>
            addS(
              mulS(`da${k}`, a.h[q]),
              mulS(`db${k}`, b.h[q]),
              mulS(`daa${k}`, mulS(a.g[i], a.g[j])),
              mulS(`dab${k}`, addS(mulS(a.g[i], b.g[j]), mulS(b.g[i], a.g[j]))),
              mulS(`dbb${k}`, mulS(b.g[i], b.g[j])),
            ),
          );
    return emit(`f${k}`, g, h);
  }
  const constant = (x) => x.c !== undefined;
  const lift = (x) => (constant(x) ? { v: x.c, g: ['0', '0', '0'], h: ['0', '0', '0', '0', '0', '0'] } : x);

  function gen(node) {
    if (node.c !== undefined) return cst(node.c);
    if (node.v !== undefined) {
      const g = ['0', '0', '0'];
      g[node.v] = '1';
      return emit('xyz'[node.v], g, ['0', '0', '0', '0', '0', '0']);
    }
    if (node.op === 'neg') {
      const a = gen(node.a);
      if (constant(a)) return cst(`-${a.c}`);
      return emit(
        `-${a.v}`,
        a.g.map((x) => (isZero(x) ? '0' : `-${x}`)),
        a.h.map((x) => (isZero(x) ? '0' : `-${x}`)),
      );
    }
    if (node.op) {
      const a = gen(node.a);
      const b = gen(node.b);
      if (constant(a) && constant(b)) {
        const op = node.op === '^' ? '**' : node.op;
        return cst(`${a.c} ${op} ${b.c}`);
      }
      if (node.op === '^' && constant(b) && Number.isInteger(Function(`return ${b.c}`)())) {
        const m = Function(`return ${b.c}`)();
        const A = a;
        if (m === 2) return chain1(A, `${A.v}*${A.v}`, `2*${A.v}`, '2');
        return chain1(A, `${A.v}**${m}`, `${m}*${A.v}**${m - 1}`, `${m * (m - 1)}*${A.v}**${m - 2}`);
      }
      const [A, B] = [lift(a), lift(b)];
      switch (node.op) {
        case '+':
          return emit(
            `${A.v} + ${B.v}`,
            A.g.map((x, i) => addS(x, B.g[i])),
            A.h.map((x, i) => addS(x, B.h[i])),
          );
        case '-':
          return emit(
            `${A.v} - ${B.v}`,
            A.g.map((x, i) => (isZero(B.g[i]) ? x : `${isZero(x) ? '' : x} - ${B.g[i]}`)),
            A.h.map((x, i) => (isZero(B.h[i] ?? '0') ? x : `${isZero(x) ? '' : x} - ${B.h[i]}`)),
          );
        case '*':
          return chain2(A, B, `${A.v}*${B.v}`, [B.v, A.v], ['0', '1', '0']);
        case '/': {
          const k = n;
          lines.push(`const r${k} = 1 / ${B.v}, q${k} = ${A.v} * r${k};`);
          return chain2(
            A,
            B,
            `q${k}`,
            [`r${k}`, `-q${k}*r${k}`],
            ['0', `-r${k}*r${k}`, `2*q${k}*r${k}*r${k}`],
          );
        }
        case '^':
          return powGeneral(A, B);
      }
    }
    if (node.fn) {
      const args = node.args.map(gen);
      if (args.every(constant)) return cst(`${FUNCS[node.fn]}(${args.map((a) => a.c).join(', ')})`);
      if (node.fn === 'pow') {
        const [a, b] = args;
        if (constant(b) && Number.isInteger(Function(`return ${b.c}`)()))
          return gen({ op: '^', a: node.args[0], b: node.args[1] });
        return powGeneral(lift(a), lift(b));
      }
      if (args.length === 2) {
        const [A, B] = args.map(lift);
        const k = n;
        switch (node.fn) {
          case 'atan2':
            lines.push(`const s${k} = ${A.v}*${A.v} + ${B.v}*${B.v}, t${k} = s${k}*s${k};`);
            return chain2(
              A,
              B,
              `Math.atan2(${A.v}, ${B.v})`,
              [`${B.v}/s${k}`, `-${A.v}/s${k}`],
              [`-2*${A.v}*${B.v}/t${k}`, `(${A.v}*${A.v} - ${B.v}*${B.v})/t${k}`, `2*${A.v}*${B.v}/t${k}`],
            );
          case 'min':
          case 'max': {
            const cmp = node.fn === 'min' ? '<=' : '>=';
            lines.push(`const w${k} = ${A.v} ${cmp} ${B.v};`);
            return chain2(
              A,
              B,
              `w${k} ? ${A.v} : ${B.v}`,
              [`w${k} ? 1 : 0`, `w${k} ? 0 : 1`],
              ['0', '0', '0'],
            );
          }
        }
        throw new Error(`unknown function '${node.fn}'`);
      }
      const a = args[0];
      const x = a.v;
      const k = n;
      switch (node.fn) {
        case 'sin':
          lines.push(`const s${k} = Math.sin(${x}), c${k} = Math.cos(${x});`);
          return chain1(a, `s${k}`, `c${k}`, `-s${k}`);
        case 'cos':
          lines.push(`const s${k} = Math.sin(${x}), c${k} = Math.cos(${x});`);
          return chain1(a, `c${k}`, `-s${k}`, `-c${k}`);
        case 'tan':
          lines.push(`const t${k} = Math.tan(${x}), u${k} = 1 + t${k}*t${k};`);
          return chain1(a, `t${k}`, `u${k}`, `2*t${k}*u${k}`);
        case 'asin':
          lines.push(`const w${k} = 1 - ${x}*${x};`);
          return chain1(a, `Math.asin(${x})`, `1/Math.sqrt(w${k})`, `${x}/(w${k}*Math.sqrt(w${k}))`);
        case 'acos':
          lines.push(`const w${k} = 1 - ${x}*${x};`);
          return chain1(a, `Math.acos(${x})`, `-1/Math.sqrt(w${k})`, `-${x}/(w${k}*Math.sqrt(w${k}))`);
        case 'atan':
          lines.push(`const w${k} = 1 + ${x}*${x};`);
          return chain1(a, `Math.atan(${x})`, `1/w${k}`, `-2*${x}/(w${k}*w${k})`);
        case 'sinh':
          return chain1(a, `Math.sinh(${x})`, `Math.cosh(${x})`, `Math.sinh(${x})`);
        case 'cosh':
          return chain1(a, `Math.cosh(${x})`, `Math.sinh(${x})`, `Math.cosh(${x})`);
        case 'tanh':
          lines.push(`const t${k} = Math.tanh(${x}), u${k} = 1 - t${k}*t${k};`);
          return chain1(a, `t${k}`, `u${k}`, `-2*t${k}*u${k}`);
        case 'exp':
          lines.push(`const x${k} = Math.exp(${x});`);
          return chain1(a, `x${k}`, `x${k}`, `x${k}`);
        case 'ln':
          return chain1(a, `Math.log(${x})`, `1/${x}`, `-1/(${x}*${x})`);
        case 'log10':
          return chain1(a, `Math.log10(${x})`, `1/(${x}*Math.LN10)`, `-1/(${x}*${x}*Math.LN10)`);
        case 'sqrt':
          lines.push(`const s${k} = Math.sqrt(${x});`);
          return chain1(a, `s${k}`, `0.5/s${k}`, `-0.25/(s${k}*${x})`);
        case 'abs':
          return chain1(a, `Math.abs(${x})`, `${x} < 0 ? -1 : 1`, '0');
      }
      throw new Error(`unknown function '${node.fn}'`);
    }
    throw new Error('bad node');
  }
  function powGeneral(A, B) {
    const k = n;
    lines.push(`const p${k} = Math.pow(${A.v}, ${B.v}), l${k} = Math.log(${A.v});`);
    return chain2(
      A,
      B,
      `p${k}`,
      [`${B.v}*p${k}/${A.v}`, `p${k}*l${k}`],
      [`${B.v}*(${B.v} - 1)*p${k}/(${A.v}*${A.v})`, `p${k}/${A.v}*(1 + ${B.v}*l${k})`, `p${k}*l${k}*l${k}`],
    );
  }

  const r = lift(gen(root));
  const outs = [`out[0] = ${r.v};`];
  r.g.forEach((x, i) => outs.push(`out[${1 + i}] = ${x};`));
  if (order > 1) r.h.forEach((x, i) => outs.push(`out[${4 + i}] = ${x};`));
  const body = `'use strict';\n${lines.join('\n')}\n${outs.join('\n')}\nreturn out[0];`;
  return new Function('x', 'y', 'z', 'out', body);
}
