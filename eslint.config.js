// ESLint: the recommended rules of ESLint and typescript-eslint (without type information, so
// `npm run lint` stays fast), over every program of the repository (docs/architecture.md §4).
import js from '@eslint/js';
import globals from 'globals';
import tseslint from 'typescript-eslint';

export default tseslint.config(
  {
    // AssemblyScript is not TypeScript (i32, f64, load<T>): asc checks it. Build outputs too.
    ignores: ['workers/wasm/**', 'dist/**', 'node_modules/**'],
  },
  js.configs.recommended,
  ...tseslint.configs.recommended,
  {
    files: ['scripts/**/*.mjs', 'eslint.config.js'],
    languageOptions: { globals: globals.node },
  },
  {
    files: ['public/sw.js'],
    languageOptions: { globals: { ...globals.serviceworker, ...globals.browser } },
  },
  {
    rules: {
      // `const { id: _id, ...rest } = x` is how an object without one field is made.
      '@typescript-eslint/no-unused-vars': ['error', { ignoreRestSiblings: true }],
    },
  },
);
