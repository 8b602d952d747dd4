// Firefox ESR driven by puppeteer-core over WebDriver BiDi (Playwright cannot drive a stock
// Firefox): import a run file into the page and replay one candidate.
import puppeteer, { type Page as PPage } from 'puppeteer-core';

export const FIREFOX = process.env.FIREFOX_PATH || '/usr/bin/firefox-esr';

/** The system Firefox ESR, headless, over WebDriver BiDi: every Firefox spec starts it this way. */
export function launchFirefox() {
  return puppeteer.launch({ browser: 'firefox', executablePath: FIREFOX, headless: true, protocol: 'webDriverBiDi' });
}

export interface Verdict {
  state: string;
  badge: string;
  recorded: string;
  replayed: string;
  hash: string;
}

/** Imports a run file's text into a fresh Firefox page and replays candidate c of generation g: its verdict. */
export async function firefoxReplay(
  baseURL: string,
  fileName: string,
  text: string,
  g: number,
  c: number,
): Promise<Verdict & { version: string }> {
  const browser = await launchFirefox();
  try {
    const version = await browser.version();
    const page: PPage = await browser.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(baseURL, { waitUntil: 'load' });
    await page.waitForSelector('[data-testid="import-run"]');
    // The file input, fed the way a file picker does (a File in input.files, then "change").
    await page.evaluate(
      (name, body) => {
        const input = document.querySelector<HTMLInputElement>('[data-testid="import-run"]')!;
        const dt = new DataTransfer();
        dt.items.add(new File([body], name, { type: 'application/json' }));
        input.files = dt.files;
        input.dispatchEvent(new Event('change', { bubbles: true }));
      },
      fileName,
      text,
    );
    await page.waitForFunction(() => document.querySelectorAll('[data-testid="run-row"]').length === 1, {
      timeout: 60_000,
    });
    await page.evaluate(() => {
      const b = Array.from(document.querySelectorAll<HTMLButtonElement>('[data-testid="run-row"] button')).find(
        (x) => x.textContent === 'Replay',
      );
      b!.click();
    });
    await page.waitForSelector('[data-testid="replay-candidate"] option');
    await page.select('[data-testid="replay-generation"]', String(g));
    await page.select('[data-testid="replay-candidate"]', String(c));
    await page.waitForFunction(
      (want: string) => {
        const s = document.querySelector<HTMLElement>('[data-testid="replay-badge"]')?.dataset.state;
        const v = document.querySelector<HTMLSelectElement>('[data-testid="replay-candidate"]')?.value;
        return v === want && (s === 'reproduced' || s === 'diverged' || s === 'error');
      },
      { timeout: 240_000, polling: 200 },
      String(c),
    );
    const v = await page.evaluate(() => {
      const t = (id: string) => document.querySelector(`[data-testid="${id}"]`)?.textContent ?? '';
      return {
        state: document.querySelector<HTMLElement>('[data-testid="replay-badge"]')!.dataset.state ?? '',
        badge: t('replay-badge'),
        recorded: t('recorded-fitness'),
        replayed: t('replayed-fitness'),
        hash: t('replayed-hash'),
      };
    });
    if (errors.length) throw new Error(`Firefox page errors: ${errors.join('; ')}`);
    return { ...v, version };
  } finally {
    await browser.close();
  }
}
