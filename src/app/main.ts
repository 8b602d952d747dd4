/**
 * The page's entry (index.html): its styles, the page's pool and a link's early episode
 * (early-start.ts, imported before the page's parts so it runs first), then the page itself
 * (mount-page.ts), whose test hook becomes window.__ragdoll. A page opened by a walker or run
 * link is built once that link's episode is under way in a worker.
 */
import './styles.css';
import { early, pool } from './early-start.ts';
import { mountPage } from './mount-page.ts';

const mount = () => {
  window.__ragdoll = mountPage(document, { pool, early });
};
if (early) void early.begun.then(mount);
else mount();
