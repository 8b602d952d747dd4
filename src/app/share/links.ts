/**
 * Links that open what was on screen. The address bar follows the replay (model/page-address.ts):
 * a shipped run `?watch=<key>` (its best) or `&g=&c=`, a run file at an address `?run=<url>&g=&c=`,
 * a run in this browser's library `?stored=<id>&g=&c=`, a self-contained walker `?walker=…`
 * (model/walker-link.ts), the plain page when the replay closes. Each change is a history entry,
 * so Back undoes it; an address opened (the page loaded with it, or Back / Forward) shows what it
 * names at once, with what happened (imported, already in the library, refused) in a notice at
 * the top of the replay or of the page. `?run=` stays in the address: a reload finds the run
 * already stored and opens it without importing it again.
 */
import { encodeGenome } from '../../core/runfile/codec.ts';
import type { RunFile } from '../../core/runfile/index.ts';
import { errorText } from '../runs/messages.ts';
import { at, formatAddress, parseAddress, sameAddress, sameSource, type PageAddress } from '../model/page-address.ts';
import { decodeWalkerLink, encodeWalkerLink, walkerLinkWithGenome, walkerRunFile } from '../model/walker-link.ts';
import type { ReplayView } from '../replay/replay-view.ts';
import type { RunStore } from '../store/run-store.ts';
import { fetchRunText, importRunText, nameFromSource } from '../runs/import-run.ts';
import type { EarlyLink } from './early-link.ts';
import type { MessageArea } from '../runs/messages.ts';
import { SHIPPED_RUN_KEYS, SHIPPED_RUNS, shippedRunKey, type ShippedRunKey } from '../runs/watch-walker.ts';
import { toolButton } from '../ui/dom.ts';
import { mountReplayExport } from '../export/replay-export.ts';
import { deflateRaw } from './deflate.ts';
import { createNotice, type Notice } from './notice.ts';

export interface LinkDeps {
  doc: Document;
  replayView(): ReplayView;
  store: RunStore;
  /** The runs panel's message line (imports are reported there too). */
  messages: MessageArea;
  /** The runs listing is read (a stored run's name is known). */
  listed: Promise<void>;
  /** The stored run's name, if the library lists it. */
  storedName(id: string): string | undefined;
  refresh(): Promise<void>;
  /** The link the page was opened by, read before the page was built (early-link.ts). */
  early: EarlyLink | null;
  /** Opens a shipped run's replay (at its best unless g, c are given); with `play`, play mode on it once re-simulated. */
  watch(key: ShippedRunKey, play: boolean, g?: number, c?: number): Promise<void>;
}

export interface Links {
  /** The address a stored run's copy in this browser opens at (the runs list's "Link" button). */
  storedHref(id: string): string;
  readonly notice: Notice;
}

export function mountLinks(deps: LinkDeps): Links {
  const { doc } = deps;
  const win = doc.defaultView!;
  const loc = win.location;
  const notice = createNotice(doc);

  /** What the address says is open (what the page wrote or read last). */
  let current: PageAddress = { kind: 'page' };
  /** While an address is being opened, what it opens replaces the entry instead of adding one. */
  let applying = 0;
  /** The replay is being closed because the address says the page (Back): no entry for that. */
  let closingForAddress = false;
  /** The link each replayed run was opened by (replay id → its address without g, c). */
  const bases = new Map<string, PageAddress>();
  for (const key of SHIPPED_RUN_KEYS) bases.set(SHIPPED_RUNS[key].file, { kind: 'watch', key, play: false });

  const href = (a: PageAddress) => `${loc.pathname}${formatAddress(a, loc.search)}${loc.hash}`;
  const absolute = (a: PageAddress) => new URL(href(a), loc.href).href;
  const write = (a: PageAddress, how: 'push' | 'replace') => {
    const was = current;
    current = a;
    if (formatAddress(a, loc.search) === loc.search) return;
    if (how === 'push' && !sameAddress(was, a)) win.history.pushState(null, '', href(a));
    else win.history.replaceState(null, '', href(a));
  };
  const during = async (f: () => Promise<void>) => {
    applying++;
    try {
      await f();
    } finally {
      applying--;
    }
  };

  /** The address of candidate (g, c) of a replayed run: its base; g and c left out where they are what the base opens anyway. */
  const addressOf = (id: string, run: RunFile, g: number, c: number): PageAddress => {
    const base = bases.get(id) ?? (deps.storedName(id) !== undefined ? { kind: 'stored' as const, id } : null);
    if (!base) return { kind: 'page' };
    if (base.kind === 'watch') {
      const best = run.best[0];
      const play = current.kind === 'watch' && current.key === base.key && current.play;
      return best && best.generation === g && best.candidate === c
        ? { ...base, play }
        : { kind: 'watch', key: base.key, play, g, c };
    }
    return at(base, g, c);
  };

  const view = () => deps.replayView();
  let listening = false;
  const listen = () => {
    if (listening) return;
    listening = true;
    const el = view().el;
    el.addEventListener('replay-select', (e) => {
      const { id, generation, candidate } = (e as CustomEvent<{ id: string; generation: number; candidate: number }>)
        .detail;
      const run = view().shown?.run.run;
      if (!run) return;
      write(addressOf(id, run, generation, candidate), applying ? 'replace' : 'push');
    });
    el.addEventListener('replay-close', () => {
      notice.hide();
      // Closed by a person (Close, Escape) even while an opening is still settling: a new entry.
      if (!closingForAddress) write({ kind: 'page' }, 'push');
    });
    // Play mode on a shipped run says so in the address (&play), and leaving it takes it out.
    const playEl = doc.querySelector<HTMLElement>('[data-testid="play-view"]');
    if (playEl)
      new MutationObserver(() => {
        const open = !playEl.hidden;
        if (current.kind === 'watch' && current.play !== open && !view().el.hidden)
          write({ ...current, play: open }, applying ? 'replace' : 'push');
      }).observe(playEl, { attributes: true, attributeFilter: ['hidden'] });
    mountShareTools(view(), notice, absolute, () => current);
    mountReplayExport(view(), notice);
  };

  const openRun = async (url: string, g?: number, c?: number) => {
    const source = url;
    notice.show('info', `Opening the run file at ${source} …`, view());
    let abs: string;
    try {
      abs = new URL(url, loc.href).href;
    } catch {
      throw new Error(`?run=${url} is not a valid address`);
    }
    // Fetched (and read) before the page was built, when the page was opened by this link.
    const early = deps.early?.run(url);
    const { text, run: read } = early ? await early : { text: await fetchRunText(abs), run: null };
    performance.mark('ragdoll:link-fetched');
    // Read and checked already (what the import checks): the replay opens now, from the file as
    // read, and the import into this browser's runs follows beside it.
    let opened: Promise<void> | null = null;
    if (read) {
      const id = `run-link:${abs}`;
      bases.set(id, { kind: 'run', url });
      // The link's own episode (early-link.ts) plays as it is simulated.
      const motion = (early && (await deps.early!.motion)) ?? undefined;
      opened = view().open({ id, name: nameFromSource(abs) ?? 'a shared run', run: read }, g, c, motion);
    }
    await deps.listed;
    performance.mark('ragdoll:link-listed');
    let outcome: Awaited<ReturnType<typeof importRunText>>;
    try {
      // Already stored (a reload of this link, or the same file imported before): not imported again.
      outcome = await importRunText(deps.store, text, {
        source: abs,
        confirmDuplicate: () => false,
        ...(read ? { parsed: read } : {}),
      });
    } catch (e) {
      if (!opened) throw e;
      const what = `Replayed from the file as read, but not stored in this browser's runs: ${errorText(e)}`;
      deps.messages.show('error', what);
      notice.show('error', what, view());
      return opened;
    }
    const id = outcome.kind === 'imported' ? outcome.id : outcome.duplicateOf[0].id;
    const name = outcome.kind === 'imported' ? outcome.name : outcome.duplicateOf[0].name;
    const n = outcome.run.generations.length;
    const said =
      outcome.kind === 'imported'
        ? `Imported "${name}" (${n} generation${n === 1 ? '' : 's'}) from ${abs} into this browser's runs.`
        : `"${name}" from ${abs} is already in this browser's runs: ${opened ? 'not imported again' : 'opened from there, not imported again'}.`;
    deps.messages.show('success', said);
    await deps.refresh();
    if (!opened) {
      bases.set(id, { kind: 'run', url });
      opened = view().open({ id, name, run: outcome.run }, g, c);
    }
    notice.show('success', said, view());
    await opened;
  };

  const openStored = async (id: string, g?: number, c?: number) => {
    await deps.listed;
    const name = deps.storedName(id);
    if (name === undefined)
      throw new Error(
        `no run "${id.slice(0, 80)}" is stored in this browser (a stored run's link opens only in the browser that stored it; to share a run, export its file)`,
      );
    const run = await deps.store.getRun(id);
    bases.delete(id);
    await view().open({ id, name, run }, g, c);
  };

  const openWalker = async (a: PageAddress & { kind: 'walker' }) => {
    notice.show('info', 'Reading the walker in the link …', view());
    // Read before the page was built, when the page was opened by this link.
    const early = deps.early?.walker(a.payload);
    const link = await (early ?? decodeWalkerLink(a.payload, deflateRaw));
    performance.mark('ragdoll:link-read');
    const run = walkerRunFile(link);
    const id = `walker-link:${link.result.stateHash}`;
    bases.set(id, a);
    const name = link.name || 'a walker from a link';
    await view().open({ id, name, run }, 0, 0, (early && (await deps.early!.motion)) ?? undefined);
    notice.show(
      'success',
      `A walker from a link: its genome, task and engine (${link.engine}) came in the link alone; re-simulated here and checked against the fitness and trajectory hash it carries.`,
      view(),
    );
  };

  /** Shows what `address` names (it is in the address bar already). */
  const open = (address: PageAddress): Promise<void> =>
    during(async () => {
      current = address;
      listen();
      switch (address.kind) {
        case 'page':
          notice.hide();
          if (!view().el.hidden) {
            closingForAddress = true;
            try {
              view().close();
            } finally {
              closingForAddress = false;
            }
          }
          return;
        case 'watch': {
          const key = shippedRunKey(address.key);
          if (!key) {
            write({ kind: 'page' }, 'replace');
            notice.show(
              'error',
              `?watch=${address.key.slice(0, 60)} is not a run this page ships: it has ${SHIPPED_RUN_KEYS.map((k) => `?watch=${k}`).join(', ')}.`,
            );
            return;
          }
          notice.hide();
          await deps.watch(key, address.play, address.g, address.c);
          return;
        }
        case 'run':
          return openRun(address.url, address.g, address.c);
        case 'stored':
          return openStored(address.id, address.g, address.c);
        case 'walker':
          return openWalker(address);
        default: {
          const never: never = address;
          throw new Error(`unknown address ${JSON.stringify(never)}`);
        }
      }
    }).catch((e) => {
      const what =
        address.kind === 'run'
          ? `Import refused: ${errorText(e)}\nStored runs are unchanged.`
          : address.kind === 'walker'
            ? `The walker link cannot be opened: ${errorText(e)}.`
            : `Could not open the link: ${errorText(e)}.`;
      if (address.kind === 'run') deps.messages.show('error', what);
      // Nothing it names is on screen: the address says the page again (a reload does not try again).
      if (!view().el.hidden && view().shown === null) {
        closingForAddress = true;
        try {
          view().close();
        } finally {
          closingForAddress = false;
        }
      }
      write({ kind: 'page' }, 'replace');
      notice.show('error', what);
    });

  performance.mark('ragdoll:link-open');
  const opened = parseAddress(loc.search);
  if (opened.problems.length) notice.show('error', `In the address: ${opened.problems.join('; ')}.`);
  void open(opened.address);
  win.addEventListener('popstate', () => {
    const a = parseAddress(loc.search).address;
    // Another candidate of the run on screen: a step inside the open replay.
    const shown = view().shown;
    if (shown && a.kind !== 'page' && a.kind !== 'walker' && sameSource(a, current) && !view().el.hidden) {
      current = a;
      void during(() => view().open(shown.run, a.g, a.c));
      return;
    }
    void open(a);
  });

  // The header's links open through the address (a history entry), as a shared one would.
  for (const key of SHIPPED_RUN_KEYS) {
    const link = doc.getElementById(`watch-${key}`);
    link?.addEventListener('click', (e) => {
      e.preventDefault();
      const a: PageAddress = { kind: 'watch', key, play: false };
      write(a, 'push');
      void open(a);
    });
  }
  doc.getElementById('play-walker')?.addEventListener('click', (e) => {
    e.preventDefault();
    const a: PageAddress = { kind: 'watch', key: 'course', play: true };
    write(a, 'push');
    void open(a);
  });

  return { storedHref: (id) => absolute({ kind: 'stored', id }), notice };
}

/** Copy link / Copy walker link in the replay's tools row. */
function mountShareTools(
  view: ReplayView,
  notice: Notice,
  absolute: (a: PageAddress) => string,
  current: () => PageAddress,
): void {
  const doc = view.el.ownerDocument;
  const copy = toolButton(
    doc,
    'Copy link',
    'Copy the address of this replay (this run, generation and candidate): opened, it shows this candidate replaying',
    'copy-link',
  );
  const walker = toolButton(
    doc,
    'Copy walker link',
    'Copy a link that carries this candidate itself (genome, task, engine, expected fitness and hash): it replays anywhere, without the run file',
    'copy-walker-link',
  );
  view.tools.append(copy, walker);

  copy.addEventListener('click', () => {
    const a = current();
    if (a.kind === 'page') {
      notice.show(
        'info',
        'This run is not stored or shared anywhere a link could open (it was evolved in this page without the runs library): use "Copy walker link", or export the run file.',
        view,
      );
      return;
    }
    void share(absolute(a), 'Link to this replay');
  });
  walker.addEventListener('click', () => {
    const shown = view.shown;
    if (!shown) return;
    if (!shown.genome) {
      notice.show('info', 'The walker link is made from the re-simulated genome: wait for the check to finish.', view);
      return;
    }
    const link = walkerLinkWithGenome(
      shown.run.run,
      shown.generation,
      shown.candidate,
      `${shown.run.name} · generation ${shown.generation}, candidate ${shown.candidate}`,
      encodeGenome(shown.genome),
    );
    void encodeWalkerLink(link, deflateRaw).then(
      (payload) => share(absolute({ kind: 'walker', payload }), 'Walker link'),
      (e) => notice.show('error', `No walker link: ${errorText(e)}.`, view),
    );
  });

  /** Copies `url` when the clipboard lets the page, and shows it in the notice either way (to copy by hand). */
  async function share(url: string, what: string): Promise<void> {
    let copied = false;
    try {
      await navigator.clipboard.writeText(url);
      copied = true;
    } catch {
      /* no clipboard permission (an insecure origin, a browser setting): shown to copy by hand */
    }
    notice.showLink(
      `${what} ${copied ? 'copied' : '(select it and copy)'} (${url.length.toLocaleString('en')} characters):`,
      url,
      view,
    );
  }
}
