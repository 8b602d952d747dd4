/**
 * The platform globals the page's DOM-free model (src/app/model) uses: every target has them
 * (browsers, workers, Node 20), but their types live in the DOM (or Node) library, which the
 * model's compiler fence (tsconfig.model.json) leaves out on purpose. Only the part used.
 */
interface ModelAbortSignal {
  readonly aborted: boolean;
  readonly reason: unknown;
  addEventListener(type: 'abort', listener: () => void, options?: { once?: boolean }): void;
  removeEventListener(type: 'abort', listener: () => void): void;
}
declare class AbortController {
  readonly signal: ModelAbortSignal;
  abort(reason?: unknown): void;
}
type AbortSignal = ModelAbortSignal;
/** The page's address parameters (model/page-address.ts): the part used. */
declare class URLSearchParams {
  constructor(init?: string);
  get(name: string): string | null;
  has(name: string): boolean;
  set(name: string, value: string): void;
  delete(name: string): void;
  toString(): string;
}
