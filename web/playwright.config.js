// Browser tests of the editor (docs/editor.md, "Tests"): Debian's chromium, WebGL on SwiftShader,
// the page served from web/dist by serve.mjs. `npm test` (or `make test-editor` at the top).
import { defineConfig } from '@playwright/test';

const port = Number(process.env.WARPKIT_EDITOR_TEST_PORT ?? 8189);
export default defineConfig({
  testDir: 'tests/browser',
  timeout: 120_000,
  workers: 1,
  reporter: [['list']],
  outputDir: '../build/editor-test-results',
  use: {
    baseURL: `http://127.0.0.1:${port}/`,
    viewport: { width: 1024, height: 640 },
    launchOptions: {
      executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
      args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
    },
  },
  webServer: {
    command: `node serve.mjs ${port}`,
    url: `http://127.0.0.1:${port}/`,
    reuseExistingServer: false,
    timeout: 20_000,
  },
});
