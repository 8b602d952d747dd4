/**
 * What the address bar says is on screen, and back: the page's own query parameters (`watch`,
 * `play`, `run`, `stored`, `walker`, `g`, `c`). The page writes the address whenever what it
 * shows changes (a history entry per change, so Back undoes it) and opens an address as it reads
 * it, so a copied address opens what was on screen. Other parameters (`quality`, `fps`,
 * `layout`, `show`) are the page's options: kept as they are. Pure: no DOM, no location.
 */

/** What is on screen. `g`, `c`: the generation and candidate a replay shows (undefined: the run's best). */
export type PageAddress =
  | { kind: 'page' }
  /** A run shipped with the page (index.html's "Watch" links); `play`: play mode on it. */
  | { kind: 'watch'; key: string; play: boolean; g?: number; c?: number }
  /** A run file at an address (imported into this browser's library once, replayed from there). */
  | { kind: 'run'; url: string; g?: number; c?: number }
  /** A run in this browser's library (a link for the same browser). */
  | { kind: 'stored'; id: string; g?: number; c?: number }
  /** A self-contained walker link (model/walker-link.ts): the payload as it stands in the address. */
  | { kind: 'walker'; payload: string };

/** The parameters this module reads and writes; every other one is left alone. */
export const ADDRESS_PARAMS = ['watch', 'play', 'run', 'stored', 'walker', 'g', 'c'] as const;

export interface ParsedAddress {
  address: PageAddress;
  /** What could not be read, in words (a bad g or c, two kinds at once); empty when all was read. */
  problems: string[];
}

/** A generation or candidate number: a whole number >= 0 written plainly, or undefined with a problem. */
function index(params: URLSearchParams, name: 'g' | 'c', what: string, problems: string[]): number | undefined {
  const v = params.get(name);
  if (v === null || v === '') return undefined;
  if (!/^\d{1,9}$/.test(v)) {
    problems.push(`${name}=${v.slice(0, 40)} is not a ${what} number (a whole number from 0): the best is shown`);
    return undefined;
  }
  return Number(v);
}

/** Reads a query string (location.search, with or without its "?"). */
export function parseAddress(search: string): ParsedAddress {
  const params = new URLSearchParams(search);
  const problems: string[] = [];
  const kinds = (['walker', 'run', 'stored', 'watch'] as const).filter((k) => params.get(k));
  if (kinds.length > 1)
    problems.push(`the address names ${kinds.map((k) => `${k}=`).join(' and ')}: only ${kinds[0]}= is opened`);
  const g = index(params, 'g', 'generation', problems);
  const c = index(params, 'c', 'candidate', problems);
  const at = { ...(g !== undefined ? { g } : {}), ...(c !== undefined ? { c } : {}) };
  switch (kinds[0]) {
    case 'walker':
      return { address: { kind: 'walker', payload: params.get('walker')! }, problems };
    case 'run':
      return { address: { kind: 'run', url: params.get('run')!, ...at }, problems };
    case 'stored':
      return { address: { kind: 'stored', id: params.get('stored')!, ...at }, problems };
    case 'watch':
      return { address: { kind: 'watch', key: params.get('watch')!, play: params.has('play'), ...at }, problems };
    default:
      return { address: { kind: 'page' }, problems };
  }
}

/**
 * The query string for `address` (with its "?", or "" when there is nothing to say), keeping
 * the other parameters of `current` (the page's options) in their order.
 */
export function formatAddress(address: PageAddress, current = ''): string {
  const params = new URLSearchParams(current);
  for (const p of ADDRESS_PARAMS) params.delete(p);
  const at = (a: { g?: number; c?: number }) => {
    if (a.g !== undefined) params.set('g', String(a.g));
    if (a.c !== undefined) params.set('c', String(a.c));
  };
  switch (address.kind) {
    case 'page':
      break;
    case 'watch':
      params.set('watch', address.key);
      if (address.play) params.set('play', '');
      at(address);
      break;
    case 'run':
      params.set('run', address.url);
      at(address);
      break;
    case 'stored':
      params.set('stored', address.id);
      at(address);
      break;
    case 'walker':
      params.set('walker', address.payload);
      break;
    default: {
      const never: never = address;
      throw new Error(`unknown address ${JSON.stringify(never)}`);
    }
  }
  // "play" carries no value: written bare (?watch=course&play), as index.html's link has it.
  const s = params.toString().replace(/(^|&)play=(?=&|$)/, '$1play');
  return s ? `?${s}` : '';
}

/** The same address (what a replay shows at the same place): no history entry needed to go there. */
export function sameAddress(a: PageAddress, b: PageAddress): boolean {
  return formatAddress(a) === formatAddress(b);
}

/** The same run (another candidate of it is a step inside its replay, not a new opening). */
export function sameSource(a: PageAddress, b: PageAddress): boolean {
  const strip = (x: PageAddress): PageAddress =>
    x.kind === 'page' || x.kind === 'walker' ? x : { ...x, g: undefined, c: undefined };
  return formatAddress(strip(a)) === formatAddress(strip(b));
}

/** `address` at generation g, candidate c (a walker link shows one candidate: unchanged). */
export function at(address: PageAddress, g: number | undefined, c: number | undefined): PageAddress {
  if (address.kind === 'page' || address.kind === 'walker') return address;
  const { g: _g, c: _c, ...rest } = address;
  return { ...rest, ...(g !== undefined ? { g } : {}), ...(c !== undefined ? { c } : {}) } as PageAddress;
}
