/**
 * "Drive": the figure walked on the shown clip's motion graph toward a target typed as x, z
 * (docs/synthesis.md §9), or at random. The status says how it went; the panel's data
 * attributes hold where the root ended (`data-root-x`, `data-root-z`, metres) and whether the
 * target was reached (`data-reached`). While the walk is shown, the figure's floor marks its
 * target (the walk's root trail is the figure's own). The walk itself is src/app/drive.ts's.
 */
import type { DriveExportKind, DriveJob, DriveState } from '../app/drive';
import { DEFAULT_DRIVE, readDriveSettings, type DriveOutcome } from '../app/drive';
import type { AppStore } from '../app/store';
import { playedAt } from '../synthesis/record';
import { downloadBlob } from './download';
import type { StickFigure } from './figure';
import { mountGraphView } from './graphView';
import { mountTransitionMap } from './transitionMap';

const EXPORTS: { kind: DriveExportKind; label: string; title: string }[] = [
  { kind: 'amc', label: 'AMC', title: 'The synthesized motion as AMC (on the clip’s ASF skeleton)' },
  { kind: 'asf', label: 'ASF', title: 'The skeleton the AMC is written on' },
  { kind: 'bvh', label: 'BVH', title: 'The synthesized motion as BVH' },
  { kind: 'paths-json', label: 'paths JSON', title: 'The path sequence played: edge, states, file frames, backward, mirrored' },
];

export interface DrivePanel {
  /** Draws a state of the drive job. */
  show(s: DriveState): void;
}

/** `figure`: where the target is marked while the walk toward it is shown, and where a click on the floor sets one. */
export function mountDrivePanel(container: HTMLElement, job: DriveJob, store: AppStore, figure: Pick<StickFigure, 'setMarker' | 'onFloorPick'>): DrivePanel {
  const d = DEFAULT_DRIVE;
  container.innerHTML = `
    <h2 class="panel-title" id="drive-title">Drive <span class="muted">(walk the figure on the motion graph)</span></h2>
    <form class="drive-form" data-testid="synth-target" aria-labelledby="drive-title" novalidate>
      <label>target x (m) <input name="x" inputmode="decimal" size="5" value="${d.target[0]}" data-testid="synth-x"></label>
      <label>z (m) <input name="z" inputmode="decimal" size="5" value="${d.target[1]}" data-testid="synth-z"></label>
      <label title="Length scale ℓ of the Markov weights, β_m = 1/ℓ²">β_m length (m) <input name="lengthScale" inputmode="decimal" size="4" value="${d.lengthScale_m}" data-testid="synth-beta"></label>
      <label>seed <input name="seed" inputmode="numeric" size="4" value="${d.seed}" data-testid="synth-seed"></label>
      <label title="The largest steering turn added to a path">max turn (°) <input name="maxTurn" inputmode="decimal" size="4" value="${d.maxTurnDeg}" data-testid="synth-max-turn"></label>
      <label class="check"><input type="checkbox" name="random" data-testid="synth-random"> random walk</label>
      <button type="submit" class="primary" data-testid="synth-go">Go</button>
      <button type="button" data-testid="synth-stop" disabled>Stop</button>
    </form>
    <p class="drive-status" data-testid="synth-status" role="status" aria-live="polite"></p>
    <div class="drive-views"><div class="drive-p"></div><div class="drive-graph" hidden title="The source’s motion graph (racemised): the path being played is lit"></div></div>
    <p class="drive-exports">Download: ${EXPORTS.map((e) => `<button type="button" data-drive-export="${e.kind}" data-testid="synth-export-${e.kind}" title="${e.title}" disabled>${e.label}</button>`).join(' ')}</p>`;
  const form = container.querySelector<HTMLFormElement>('form')!;
  const field = (name: string) => form.elements.namedItem(name) as HTMLInputElement;
  const status = container.querySelector<HTMLParagraphElement>('[data-testid="synth-status"]')!;
  const go = container.querySelector<HTMLButtonElement>('[data-testid="synth-go"]')!;
  const stop = container.querySelector<HTMLButtonElement>('[data-testid="synth-stop"]')!;
  const pMap = mountTransitionMap(container.querySelector<HTMLElement>('.drive-p')!);
  const exportButtons = [...container.querySelectorAll<HTMLButtonElement>('[data-drive-export]')];
  const graphHost = container.querySelector<HTMLElement>('.drive-graph')!;
  const graphView = mountGraphView(graphHost, { drawingOnly: 'synth-graph', svgButton: false });
  graphView.setRacemic(true);
  let graphOf: DriveOutcome | null = null;

  /**
   * While the walk's clip is shown, the path under the time cursor is lit on the source's graph
   * and its row marked on P (the panel carries it as data-current-path, the model's index, and
   * data-current-edge, the lit state or path); otherwise P marks the row of the path played last.
   */
  const follow = () => {
    const o = job.state.last;
    if (o !== graphOf) {
      graphOf = o;
      graphView.setAnalysis(o?.analysis ?? null);
      graphHost.hidden = !o;
    }
    const at = o && store.state.currentId === o.clip.id ? playedAt(o.recording.played, store.state.cursor) : null;
    const lit = at ? at.path.path.edgeId ?? at.path.path.from : null;
    graphView.setLit(lit ?? '');
    pMap.draw(o ? { ...o.transitions, row: at ? at.path.path.index : o.transitions.row } : null);
    if (at) { container.dataset.currentPath = String(at.path.path.index); container.dataset.currentEdge = lit!; } else { delete container.dataset.currentPath; delete container.dataset.currentEdge; }
  };
  store.subscribe((st, prev) => { if (st.cursor !== prev.cursor || st.currentId !== prev.currentId) follow(); });

  const mark = () => {
    const o = job.state.last;
    figure.setMarker(o && !o.settings.random && store.state.currentId === o.clip.id ? o.settings.target : null);
  };
  store.subscribe((st, prev) => { if (st.currentId !== prev.currentId) mark(); });

  const show = (s: DriveState) => {
    status.textContent = s.text;
    container.dataset.state = s.phase;
    const running = s.phase === 'running';
    go.disabled = running;
    stop.disabled = !running;
    const o = s.last;
    if (o) {
      container.dataset.rootX = o.root[0].toFixed(4);
      container.dataset.rootZ = o.root[1].toFixed(4);
      container.dataset.reached = String(o.reached);
      container.dataset.clip = o.clip.name;
    }
    follow();
    for (const b of exportButtons) b.disabled = running || !job.canExport(b.dataset.driveExport as DriveExportKind);
    mark();
  };

  form.addEventListener('submit', (e) => {
    e.preventDefault();
    for (const n of ['x', 'z', 'lengthScale', 'seed', 'maxTurn']) field(n).removeAttribute('aria-invalid');
    let settings;
    try {
      settings = readDriveSettings({
        x: field('x').value, z: field('z').value, lengthScale: field('lengthScale').value, seed: field('seed').value, maxTurn: field('maxTurn').value,
      }, field('random').checked);
    } catch (err) {
      const bad = ['x', 'z', 'lengthScale', 'seed', 'maxTurn'].find((n) => {
        const label = { x: 'target x', z: 'target z', lengthScale: 'β_m', seed: 'seed', maxTurn: 'max turn' }[n]!;
        return err instanceof Error && err.message.includes(`${label} expects`);
      });
      if (bad) { field(bad).setAttribute('aria-invalid', 'true'); field(bad).focus(); }
      job.refuse(err);
      return;
    }
    void job.run(settings);
  });
  stop.addEventListener('click', () => job.stop());
  // A click on the figure's floor sets the target there and goes (unless a walk is under way).
  figure.onFloorPick((x, z) => {
    if (job.state.phase === 'running') return;
    field('x').value = x.toFixed(2);
    field('z').value = z.toFixed(2);
    field('random').checked = false;
    form.requestSubmit();
  });
  for (const b of exportButtons) {
    b.addEventListener('click', () => {
      const f = job.exportFile(b.dataset.driveExport as DriveExportKind);
      if (f) downloadBlob(new Blob([f.text], { type: f.mime }), f.name);
    });
  }
  show(job.state);
  return { show };
}
