/**
 * The side panels that choose what is shown: the loaded clips, and the gallery of synthetic
 * motions (the motifs of chapter 3.4, each with a line on how to read its picture).
 */
import type { PageClip, SynthInfo } from '../app/clipData';

export interface GalleryItem { name: string; title: string; motif: string; reading: string }

export interface Gallery {
  setActive(name: string | null): void;
  /** Offers the shown synthetic motion's files for download, or nothing. */
  setDownloads(synth: SynthInfo | null): void;
}

const esc = (s: string) => s.replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]!);

export function mountGallery(container: HTMLElement, items: readonly GalleryItem[], onPick: (name: string) => void): Gallery {
  const root = document.createElement('div');
  root.className = 'gallery';
  root.innerHTML = `
    <ul class="gallery-list" data-testid="gallery">
      ${items.map((m) => `
        <li>
          <button type="button" class="motion" data-name="${esc(m.name)}" data-testid="demo-${esc(m.name)}" aria-pressed="false">
            <span class="motion-title">${esc(m.title)}</span>
            <span class="motion-motif">${esc(m.motif)}</span>
            <span class="motion-reading">${esc(m.reading)}</span>
          </button>
        </li>`).join('')}
    </ul>
    <p class="downloads" data-testid="downloads" hidden></p>`;
  container.appendChild(root);
  const downloads = root.querySelector<HTMLParagraphElement>('.downloads')!;
  let urls: string[] = [];
  root.addEventListener('click', (ev) => {
    const b = (ev.target as HTMLElement).closest<HTMLButtonElement>('button.motion');
    if (b?.dataset.name) onPick(b.dataset.name);
  });
  return {
    setActive(name) {
      root.querySelectorAll<HTMLButtonElement>('button.motion').forEach((b) => {
        const on = b.dataset.name === name;
        b.classList.toggle('active', on);
        b.setAttribute('aria-pressed', String(on));
      });
    },
    setDownloads(synth) {
      for (const u of urls) URL.revokeObjectURL(u);
      urls = [];
      if (!synth) { downloads.hidden = true; downloads.textContent = ''; return; }
      const link = (text: string, file: string) => {
        const u = URL.createObjectURL(new Blob([text], { type: 'text/plain' }));
        urls.push(u);
        return `<a href="${u}" download="${esc(file)}">${esc(file)}</a>`;
      };
      downloads.hidden = false;
      downloads.innerHTML = `Download as ASF/AMC: ${link(synth.asf, `${synth.name}.asf`)} ${link(synth.amc, `${synth.name}.amc`)}`;
    },
  };
}

/**
 * Names that tell clips apart: a name opened more than once gets its order (“walk.bvh (2)”) and
 * the files it came from (a different skeleton, a different folder's copy).
 */
export function clipLabels(clips: readonly { name: string; files: readonly string[] }[]): { name: string; from: string | null }[] {
  const total = new Map<string, number>();
  for (const c of clips) total.set(c.name, (total.get(c.name) ?? 0) + 1);
  const seen = new Map<string, number>();
  return clips.map((c) => {
    if (total.get(c.name)! < 2) return { name: c.name, from: null };
    const k = (seen.get(c.name) ?? 0) + 1;
    seen.set(c.name, k);
    return { name: `${c.name} (${k})`, from: c.files.length ? `from ${c.files.join(' + ')}` : null };
  });
}

export interface ClipList {
  update(clips: readonly PageClip[], currentId: string | null): void;
}

export function mountClipList(container: HTMLElement, on: { select(id: string): void; remove(id: string): void }): ClipList {
  const root = document.createElement('ul');
  root.className = 'clips';
  root.setAttribute('data-testid', 'clip-list');
  container.appendChild(root);
  root.addEventListener('click', (ev) => {
    const el = (ev.target as HTMLElement).closest<HTMLButtonElement>('button[data-id]');
    if (!el) return;
    if (el.dataset.act === 'remove') on.remove(el.dataset.id!);
    else on.select(el.dataset.id!);
  });
  return {
    update(clips, currentId) {
      if (clips.length === 0) {
        root.innerHTML = '<li class="empty">No files yet: drop CMU .asf + .amc or .bvh files anywhere, or use “Open files”.</li>';
        return;
      }
      const labels = clipLabels(clips);
      root.innerHTML = clips.map((c, k) => `
        <li class="${c.id === currentId ? 'current' : ''}">
          <button type="button" class="clip" data-id="${esc(c.id)}" aria-pressed="${c.id === currentId}" title="${esc(c.files.join(' + '))}">
            <span class="clip-name">${esc(labels[k]!.name)}</span>
            <span class="clip-meta">${c.nFrames} frames · ${c.fps} fps · ${(c.nFrames / c.fps).toFixed(1)} s${c.origin === 'synth' ? ' · synthetic' : ''}${labels[k]!.from ? ` · ${esc(labels[k]!.from!)}` : ''}</span>
          </button>
          <button type="button" class="remove" data-act="remove" data-id="${esc(c.id)}" aria-label="Remove ${esc(labels[k]!.name)}" title="Remove">×</button>
        </li>`).join('');
    },
  };
}
