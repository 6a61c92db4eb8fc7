// ESLint (flat config), run by `npm test` beside prettier.
//
// For web/src, on top of @eslint/js's recommended rules:
// - no function over 150 lines, counting every line (blank and comment lines too, as
//   ../shared/tools/spans.mjs counts them);
// - no module-level `let`: state lives in named objects, not in module scope;
// - the folders' import rules (FOLDERS below): a folder imports only the folders listed before
//   it, so that the tree reads bottom-up (base → compute → scene → render → view3d → plots → ui →
//   teaching → debug → app; main.js boots and may import any);
// - no import cycle (eslint-plugin-import-x's no-cycle, also across folders).
import js from '@eslint/js';
import globals from 'globals';
import importX from 'eslint-plugin-import-x';

/** The folders of web/src, bottom-up: each may import itself and the folders before it. */
export const FOLDERS = [
  'base',
  'compute',
  'scene',
  'render',
  'view3d',
  'plots',
  'ui',
  'teaching',
  'debug',
  'app',
];

/** no-restricted-imports for a file in `folder`: every later folder is out of bounds. */
function folderRule(folder) {
  const later = FOLDERS.slice(FOLDERS.indexOf(folder) + 1);
  return {
    'no-restricted-imports': [
      'error',
      {
        patterns: later.map((f) => ({
          group: [`../${f}/*`, `**/src/${f}/*`],
          message: `web/src/${folder}/ may not import web/src/${f}/ (see FOLDERS in eslint.config.js)`,
        })),
      },
    ],
  };
}

export default [
  { ignores: ['web/dist/**', 'web/pkg/**', 'web/pkg-extra/**', 'node_modules/**', 'target/**', 'rust/**'] },
  js.configs.recommended,
  {
    files: ['**/*.js', '**/*.mjs'],
    languageOptions: {
      ecmaVersion: 2024,
      sourceType: 'module',
      globals: { ...globals.browser, ...globals.node },
    },
    rules: {
      'no-unused-vars': ['error', { args: 'none', caughtErrors: 'none', ignoreRestSiblings: true }],
    },
  },
  {
    files: ['web/src/**/*.js'],
    languageOptions: { globals: { ...globals.browser, ...globals.worker } },
    plugins: { 'import-x': importX },
    settings: { 'import-x/resolver': { node: { extensions: ['.js'] } } },
    rules: {
      'max-lines-per-function': [
        'error',
        { max: 150, skipBlankLines: false, skipComments: false, IIFEs: true },
      ],
      'no-restricted-syntax': [
        'error',
        {
          selector:
            'Program > VariableDeclaration[kind="let"], Program > ExportNamedDeclaration > VariableDeclaration[kind="let"]',
          message: 'no module-level let: keep state in a named object',
        },
      ],
      'import-x/no-cycle': ['error', { ignoreExternal: true }],
    },
  },
  ...FOLDERS.map((folder) => ({ files: [`web/src/${folder}/**/*.js`], rules: folderRule(folder) })),
];
