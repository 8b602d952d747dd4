/**
 * The list of stored runs (one card each) with their actions. Rename is edited in place; delete asks inline
 * ("Delete? Yes / No") rather than through a modal dialog, so it cannot be clicked through by
 * accident and stays scriptable.
 */
import type { RunSummary } from '../store/run-store.ts';
import { formatDate, formatFitness } from '../model/format.ts';

export interface RowActions {
  open(r: RunSummary): void;
  replay(r: RunSummary): void;
  resume(r: RunSummary): void;
  exportRun(r: RunSummary): void;
  /** Copies the address that opens this stored copy (in this browser only). */
  link(r: RunSummary): void;
  rename(r: RunSummary, name: string): Promise<void>;
  remove(r: RunSummary): Promise<void>;
}

/** A stored "running" run that no tab evolves was interrupted (a closed tab, a crash): incomplete. */
const STATUS_TEXT: Record<RunSummary['status'], string> = {
  running: 'incomplete',
  stopped: 'stopped',
  complete: 'complete',
};

/**
 * `liveId`: the run this tab is evolving right now. Its card says "running" whatever its stored
 * status (a resumed run is stored as stopped until its next generation is written).
 */
export function renderRunsTable(
  doc: Document,
  runs: RunSummary[],
  actions: RowActions,
  openId: string | null = null,
  liveId: string | null = null,
): HTMLElement {
  if (runs.length === 0) {
    const p = doc.createElement('p');
    p.className = 'runs-empty';
    p.textContent = 'No stored runs yet. Press Evolve, or import a run file.';
    return p;
  }
  // A list of cards rather than a wide table: the panel is often a narrow side column.
  const list = doc.createElement('ul');
  list.className = 'runs-cards';
  list.dataset.testid = 'runs-table';
  for (const r of runs) {
    const li = row(doc, r, actions, r.id === liveId);
    if (r.id === openId) li.classList.add('run-open');
    list.append(li);
  }
  return list;
}

function button(doc: Document, label: string, title: string, onClick: () => void): HTMLButtonElement {
  const b = doc.createElement('button');
  b.type = 'button';
  b.textContent = label;
  b.title = title;
  b.addEventListener('click', onClick);
  return b;
}

function field(doc: Document, label: string, value: string, testid?: string): HTMLElement {
  const span = doc.createElement('span');
  span.className = 'run-field';
  const k = doc.createElement('span');
  k.className = 'run-field-label';
  k.textContent = label;
  const v = doc.createElement('span');
  v.textContent = value;
  if (testid) v.dataset.testid = testid;
  span.append(k, v);
  return span;
}

function row(doc: Document, r: RunSummary, actions: RowActions, live: boolean): HTMLLIElement {
  const li = doc.createElement('li');
  li.className = 'run-card';
  li.dataset.runId = r.id;
  li.dataset.testid = 'run-row';
  const head = doc.createElement('div');
  head.className = 'run-card-head';
  const name = doc.createElement('span');
  name.className = 'run-name';
  name.textContent = r.name;
  name.title = r.name;
  const status = doc.createElement('span');
  status.className = 'run-status';
  status.dataset.testid = 'run-status';
  status.dataset.status = live ? 'live' : r.status;
  status.textContent = live ? 'running' : STATUS_TEXT[r.status];
  if (live) status.title = 'Being evolved in this tab now';
  head.append(name, status);
  const meta = doc.createElement('div');
  meta.className = 'run-meta';
  const date = field(doc, 'date', formatDate(r.createdAt));
  date.title = r.createdAt;
  meta.append(
    date,
    field(doc, 'task', r.task),
    field(doc, 'encoding', r.encoding),
    field(doc, 'gens', String(r.generations), 'run-generations'),
    field(doc, 'best', formatFitness(r.best), 'run-best'),
  );
  const act = doc.createElement('div');
  act.className = 'run-actions';
  li.append(head, meta, act);

  const normal = (): void => {
    act.replaceChildren(
      button(doc, 'Open', "Show this run's generations and fitness chart", () => actions.open(r)),
      button(doc, 'Replay', 'Re-simulate candidates of this run and compare with the recorded fitness', () =>
        actions.replay(r),
      ),
      ...(r.status === 'complete'
        ? []
        : [button(doc, 'Resume', 'Continue evolving from the last completed generation', () => actions.resume(r))]),
      button(doc, 'Export', 'Download the run file (the same JSON format npm run headless writes)', () =>
        actions.exportRun(r),
      ),
      button(
        doc,
        'Link',
        "Copy a link to this run's copy in this browser (it opens only here; to share the run, export it)",
        () => actions.link(r),
      ),
      button(doc, 'Rename', 'Rename this run', renaming),
      button(doc, 'Delete', "Delete this run from the browser's storage", confirming),
    );
    const replay = act.children[1] as HTMLButtonElement;
    if (r.generations === 0) {
      replay.disabled = true;
      replay.title = 'No completed generation to replay yet';
    }
  };

  const renaming = (): void => {
    const input = doc.createElement('input');
    input.type = 'text';
    input.value = r.name;
    input.maxLength = 200;
    input.setAttribute('aria-label', 'New name');
    const save = async () => {
      if (input.value.trim() === r.name) {
        normal();
        return;
      }
      await actions.rename(r, input.value);
    };
    input.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') void save();
      if (e.key === 'Escape') normal();
    });
    act.replaceChildren(
      input,
      button(doc, 'Save', 'Save the new name', () => void save()),
      button(doc, 'Cancel', 'Keep the old name', normal),
    );
    input.focus();
    input.select();
  };

  const confirming = (): void => {
    const q = doc.createElement('span');
    q.className = 'run-confirm';
    q.textContent = `Delete "${r.name}"? `;
    act.replaceChildren(
      q,
      button(doc, 'Yes, delete', 'Delete this run and all its generations', () => void actions.remove(r)),
      button(doc, 'No', 'Keep this run', normal),
    );
  };

  normal();
  return li;
}
