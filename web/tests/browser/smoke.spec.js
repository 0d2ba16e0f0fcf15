import { test, expect } from '@playwright/test';
test('loads', async ({ page }) => {
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => console.log('console:', m.text()));
  await page.goto('/');
  await page.evaluate(() => window.warpkit.ready);
  const n = await page.evaluate(async () => (await window.warpkit.positions()).length);
  console.log('positions', n);
  await page.screenshot({ path: '/tmp/smoke.png' });
  expect(errors).toEqual([]);
});
