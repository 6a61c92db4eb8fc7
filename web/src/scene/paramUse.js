// Which of a scene's named parameters its expressions use. Only g and q accept expressions
// (the core compiles `surfaces.g` and `surfaces.q` with the params; every other field is a
// number), so a parameter is used when its name is a name token of g or of q. The tokens are
// read as the core's tokenizer reads them (rust/core/src/expr/parse.rs): a name is a letter or
// '_' then letters, digits or '_', so 'r' is not used by 'sqrt' or 'r2'; a number, with its
// exponent, is one token, so 'e5' is not used by '2e5', while '2r' is the number 2 and the name r.

const TOKEN = /(?:[0-9]|\.[0-9])[0-9.]*(?:[eE][+-]?[0-9]+)?|[\p{Alphabetic}_][\p{Alphabetic}\p{N}_]*/gu;

/** The set of names in expression `text` (names of variables, parameters and functions). */
export function namesIn(text) {
  const names = new Set();
  for (const [tok] of String(text ?? '').matchAll(TOKEN)) {
    if (!/^[0-9.]/.test(tok)) names.add(tok);
  }
  return names;
}

/** The names of `scene.params` that g or q uses, as a Set (a parameter in neither changes
 * nothing: it only travels with the scene file). */
export function usedParams(scene) {
  const names = new Set([...namesIn(scene?.surfaces?.g), ...namesIn(scene?.surfaces?.q)]);
  return new Set(Object.keys(scene?.params ?? {}).filter((p) => names.has(p)));
}
