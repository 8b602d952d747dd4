import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    include: ['tests/**/*.test.ts'],
    // Real physics episodes take a while on a 2-core machine; these are limits, not speed checks.
    testTimeout: 120_000,
    hookTimeout: 120_000,
  },
});
