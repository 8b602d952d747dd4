/**
 * The one platform global the page's DOM-free model (src/app/model) uses: every target has it
 * (browsers, workers, Node 20), but its type lives in the DOM (or Node) library, which the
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
