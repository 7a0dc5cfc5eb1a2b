// ESLint for the front end (web/), its browser tests (tests/web/) and the other Node.js tests
// (tests/api/, tests/support/). From the repository root:
//   npx --prefix tests/web eslint --config tests/web/eslint.config.js --max-warnings 0 web tests/web tests/api tests/support
// once tests/web's packages are installed from its lockfile (`npm ci --prefix tests/web`, or any
// run of tests/web/run.sh). The patterns below are relative to the repository root (`basePath`),
// not to wherever ESLint is started or finds this file.
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import js from '@eslint/js';
import globals from 'globals';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');

// Rules that catch real mistakes, beyond the recommended set; none is about style.
const rules = {
  'no-unused-vars': 'error',
  eqeqeq: ['error', 'smart'],
  'no-var': 'error',
  'prefer-const': 'error',
};

export default [
  // npm's packages (three and uPlot, bundled or served from web/node_modules as they are) and the build.
  { basePath: root, ignores: ['**/node_modules/', 'build/'] },
  { basePath: root, ...js.configs.recommended },
  {
    basePath: root,
    files: ['web/**/*.js'],
    languageOptions: { ecmaVersion: 'latest', sourceType: 'module', globals: globals.browser },
    rules,
  },
  {
    // The page's build runs in Node.js, not in the page.
    basePath: root,
    files: ['web/tools/**/*.mjs'],
    languageOptions: { ecmaVersion: 'latest', sourceType: 'module', globals: globals.node },
    rules,
  },
  {
    basePath: root,
    files: ['tests/web/**/*.{js,mjs}'],
    languageOptions: {
      ecmaVersion: 'latest',
      sourceType: 'module',
      // The functions given to page.evaluate run in the page: these are the page's names they use.
      globals: {
        ...globals.node,
        ...Object.fromEntries(['document', 'innerWidth', 'innerHeight', 'devicePixelRatio', 'createImageBitmap', 'OffscreenCanvas'].map((name) => [name, 'readonly'])),
      },
    },
    rules,
  },
  {
    // The Node.js tests of the server's other endpoints (Foxglove, MCAP recordings) and their
    // shared helpers.
    basePath: root,
    files: ['tests/api/**/*.mjs', 'tests/support/**/*.mjs'],
    languageOptions: { ecmaVersion: 'latest', sourceType: 'module', globals: globals.node },
    rules,
  },
];
