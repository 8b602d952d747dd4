/**
 * The page's entry (index.html): its styles, then the page itself (mount-page.ts), whose test
 * hook becomes window.__ragdoll.
 */
import './styles.css';
import { mountPage } from './mount-page.ts';

window.__ragdoll = mountPage(document);
