// ESLint (flat config): the recommended rules of ESLint for the .mjs
// scripts, tests, benches and the command line, and of typescript-eslint for
// the front end. `npm test` runs it (the "lint" check); generated code is ignored.
import js from '@eslint/js';
import globals from 'globals';
import tseslint from 'typescript-eslint';

export default tseslint.config(
  {
    ignores: [
      'node_modules/',
      'build/',
      'dist/',
      'target/',
      'docs/',
      'test-results/',
      'playwright-report/',
      'third_party/',
      'wasm-core/',
      'web/src/core/pkg/',
      'web/src/ui/styles.ts',
      'examples/**/dist/',
      'examples/**/node_modules/',
    ],
  },
  {
    files: ['**/*.mjs', '**/*.js'],
    ...js.configs.recommended,
    languageOptions: { ecmaVersion: 2023, sourceType: 'module', globals: { ...globals.node, ...globals.browser } },
  },
  ...tseslint.configs.recommended.map((c) => ({ ...c, files: ['web/src/**/*.ts'] })),
  {
    files: ['web/src/**/*.ts'],
    languageOptions: { globals: { ...globals.browser, ...globals.worker } },
    rules: {
      // Unused names are the type checker's job (noUnusedLocals); a leading _ marks one kept on purpose.
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_', varsIgnorePattern: '^_' }],
    },
  },
);
