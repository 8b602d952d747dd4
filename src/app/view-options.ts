/**
 * The live view's "Layout" and "Show" menus (index.html #layout, #show-set): how the candidates
 * are placed (lanes by default: one pile at the start cannot be told apart or clicked one by one)
 * and which are drawn. `?layout=` and `?show=` set them on load (for links and benchmarks);
 * otherwise the last choice in this browser is kept.
 */
import { isLayout, isShowSet, type Layout, type ShowSet } from './model/layout.ts';

export interface LayoutTarget {
  setLayout(layout: Layout): void;
  setShow(show: ShowSet): void;
}

const KEY = 'ragdoll-ga.view-options';

function stored(): { layout?: string; show?: string } {
  try {
    return JSON.parse(localStorage.getItem(KEY) ?? '{}') as { layout?: string; show?: string };
  } catch {
    return {};
  }
}

export function mountViewOptions(
  layoutSelect: HTMLSelectElement,
  showSelect: HTMLSelectElement,
  view: LayoutTarget | null,
): void {
  const params = new URLSearchParams(location.search);
  const saved = stored();
  const layout = params.get('layout') ?? saved.layout ?? '';
  const show = params.get('show') ?? saved.show ?? '';
  if (isLayout(layout)) layoutSelect.value = layout;
  if (isShowSet(show)) showSelect.value = show;
  const apply = () => {
    const l = layoutSelect.value,
      s = showSelect.value;
    if (isLayout(l)) view?.setLayout(l);
    if (isShowSet(s)) view?.setShow(s);
  };
  const save = () => {
    try {
      localStorage.setItem(KEY, JSON.stringify({ layout: layoutSelect.value, show: showSelect.value }));
    } catch {
      /* private mode: not kept */
    }
  };
  for (const el of [layoutSelect, showSelect]) {
    el.disabled = view === null;
    el.addEventListener('change', () => {
      apply();
      save();
    });
  }
  apply();
}
