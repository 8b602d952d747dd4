/**
 * Renders the control fields (specs in model/form-model.ts) and keeps them validated on every edit:
 * each bad value gets its message inline next to its input, in plain words (model/issue-text.ts), and `onChange` reports whether the
 * whole form is valid (the page disables Evolve while it is not). Hover help is each field's
 * `title`. Under the fields, the run's estimated duration on this machine (model/estimate.ts).
 */
import {
  CUSTOM,
  FIELDS,
  presetValues,
  validateForm,
  type FieldSpec,
  type FormResult,
  type FormValues,
} from './model/form-model.ts';
import { estimateRun, estimateText, type EstimateInputs } from './model/estimate.ts';

const GROUP_TITLES: Record<FieldSpec['group'], string> = { task: 'Task', ga: 'Genetic algorithm', run: 'Run' };

export class ControlsForm {
  private readonly inputs = new Map<string, HTMLInputElement | HTMLSelectElement>();
  private readonly rows = new Map<string, HTMLElement>();
  private readonly errors = new Map<string, HTMLElement>();
  private readonly general: HTMLElement;
  private readonly estimate: HTMLElement;
  /** What the estimate needs besides the form: the measured speed, the playback speed, the cores. */
  private estimateInputs: Omit<EstimateInputs, 'workers'> = { measured: null, speed: 2, cores: 2 };
  private current: FormResult;

  constructor(
    container: HTMLElement,
    initial: FormValues,
    private readonly onChange: (r: FormResult) => void,
  ) {
    const doc = container.ownerDocument;
    for (const group of ['task', 'ga', 'run'] as const) {
      const fs = doc.createElement('fieldset');
      fs.className = `group group-${group}`;
      const legend = doc.createElement('legend');
      legend.textContent = GROUP_TITLES[group];
      fs.append(legend);
      for (const f of FIELDS.filter((x) => x.group === group)) fs.append(this.row(doc, f, initial[f.id] ?? ''));
      container.append(fs);
    }
    this.general = doc.createElement('p');
    this.general.className = 'field-error general-error';
    this.general.setAttribute('role', 'alert');
    this.estimate = doc.createElement('p');
    this.estimate.className = 'run-estimate';
    this.estimate.dataset.testid = 'run-estimate';
    container.append(this.estimate, this.general);
    this.current = this.validate();
  }

  get result(): FormResult {
    return this.current;
  }

  get values(): FormValues {
    const v: FormValues = {};
    for (const [id, el] of this.inputs) v[id] = el.value;
    return v;
  }

  setValues(v: FormValues): void {
    for (const [id, el] of this.inputs) if (v[id] !== undefined) el.value = v[id];
    this.current = this.validate();
  }

  /** A new measured speed, playback speed or core count: the estimate is redone for the same settings. */
  setEstimateInputs(inputs: Partial<Omit<EstimateInputs, 'workers'>>): void {
    this.estimateInputs = { ...this.estimateInputs, ...inputs };
    this.showEstimate(this.current);
  }

  private showEstimate(r: FormResult): void {
    const text =
      r.ok && r.config
        ? estimateText(estimateRun(r.config, { ...this.estimateInputs, workers: r.workers }), this.estimateInputs)
        : '';
    if (this.estimate.textContent !== text) this.estimate.textContent = text;
  }

  /** Locks the fields while a run is in progress (a change would not affect it). */
  setDisabled(disabled: boolean): void {
    for (const el of this.inputs.values()) el.disabled = disabled;
    if (this.resetButton) this.resetButton.disabled = disabled;
  }

  private resetButton: HTMLButtonElement | null = null;
  /** The field edited last: a problem of several fields together (the term mix) is said under it. */
  private edited: string | undefined;

  /** The chosen preset's task and GA settings into the fields (a custom mix keeps what it has). */
  private applyPreset(): void {
    const v = this.values;
    if (v.preset === CUSTOM) return;
    const p = presetValues(v.preset);
    for (const [id, el] of this.inputs) if (id !== 'seed' && id !== 'workers' && p[id] !== undefined) el.value = p[id];
  }

  private row(doc: Document, f: FieldSpec, value: string): HTMLElement {
    const row = doc.createElement('div');
    row.className = `field field-${f.kind}`;
    row.dataset.field = f.id;
    const id = `f-${f.id}`;
    const label = doc.createElement('label');
    label.htmlFor = id;
    label.textContent = f.label;
    label.title = f.help;
    let input: HTMLInputElement | HTMLSelectElement;
    if (f.kind === 'select') {
      const sel = doc.createElement('select');
      for (const o of f.options ?? []) {
        const opt = doc.createElement('option');
        opt.value = o.value;
        opt.textContent = o.label;
        if (o.title) opt.title = o.title;
        sel.append(opt);
      }
      input = sel;
    } else {
      const inp = doc.createElement('input');
      inp.type = 'number';
      inp.inputMode = f.kind === 'int' ? 'numeric' : 'decimal';
      inp.step = String(f.step ?? (f.kind === 'int' ? 1 : 'any'));
      if (f.min !== undefined) inp.min = String(f.min);
      input = inp;
    }
    input.id = id;
    input.name = f.id;
    input.title = f.help;
    input.value = value;
    const err = doc.createElement('span');
    err.className = 'field-error';
    err.id = `e-${f.id}`;
    err.setAttribute('aria-live', 'polite');
    input.setAttribute('aria-describedby', err.id);
    input.addEventListener('input', () => {
      this.edited = f.id;
      this.current = this.validate();
    });
    input.addEventListener('change', () => {
      this.edited = f.id;
      // A task preset brings its own settings: the form then runs what `npm run headless -- --task X` runs.
      if (f.id === 'preset') this.applyPreset();
      this.current = this.validate();
    });
    row.append(label, input, err);
    if (f.id === 'preset') {
      const reset = doc.createElement('button');
      reset.type = 'button';
      reset.className = 'preset-reset';
      reset.textContent = 'Reset to preset';
      reset.title =
        "Put every task and GA setting back to the chosen preset's own (what npm run headless -- --task <preset> runs); seed and workers stay";
      reset.addEventListener('click', () => {
        this.applyPreset();
        this.current = this.validate();
      });
      row.append(reset);
      this.resetButton = reset;
    }
    this.inputs.set(f.id, input);
    this.rows.set(f.id, row);
    this.errors.set(f.id, err);
    return row;
  }

  private validate(): FormResult {
    const v = this.values;
    for (const f of FIELDS) this.rows.get(f.id)!.hidden = !!f.when && !f.when(v);
    const r = validateForm(v, this.edited);
    for (const f of FIELDS) {
      const msg = r.errors[f.id] ?? '';
      const err = this.errors.get(f.id)!;
      err.textContent = msg;
      const input = this.inputs.get(f.id)!;
      input.setAttribute('aria-invalid', msg ? 'true' : 'false');
      this.rows.get(f.id)!.classList.toggle('invalid', !!msg);
    }
    this.general.textContent = r.errors[''] ?? '';
    this.showEstimate(r);
    this.onChange(r);
    return r;
  }
}
