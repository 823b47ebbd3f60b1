/**
 * Opening files: the "Open files…" button and its hidden input, and a drop anywhere on the
 * page (with an overlay while files are dragged over it). Videos go to the camera panel, the
 * rest to the loader; a drop the camera panel's own zone took is left alone.
 */
export interface FileTargets {
  openFiles(files: File[]): void;
  openVideo(file: File): void;
}

export interface FileElements {
  button: HTMLElement;
  input: HTMLInputElement;
  overlay: HTMLElement;
}

export const isVideo = (f: File) => f.type.startsWith('video/') || /\.(mp4|webm|mov|mkv|ogv|m4v)$/i.test(f.name);

export function bindFileOpening(win: Window, el: FileElements, to: FileTargets): void {
  el.input.addEventListener('change', () => {
    const files = [...(el.input.files ?? [])];
    el.input.value = '';
    to.openFiles(files);
  });
  el.button.addEventListener('click', () => el.input.click());

  let dragDepth = 0;
  const hasFiles = (ev: DragEvent) => [...(ev.dataTransfer?.types ?? [])].includes('Files');
  win.addEventListener('dragenter', (ev) => { if (!hasFiles(ev)) return; ev.preventDefault(); dragDepth++; el.overlay.hidden = false; });
  win.addEventListener('dragover', (ev) => { if (!hasFiles(ev)) return; ev.preventDefault(); ev.dataTransfer!.dropEffect = 'copy'; });
  win.addEventListener('dragleave', () => { dragDepth = Math.max(0, dragDepth - 1); if (dragDepth === 0) el.overlay.hidden = true; });
  win.addEventListener('drop', (ev) => {
    dragDepth = 0;
    el.overlay.hidden = true;
    // The camera panel's own drop zone may have taken it already.
    if (!hasFiles(ev) || ev.defaultPrevented) return;
    ev.preventDefault();
    const files = [...(ev.dataTransfer?.files ?? [])];
    const video = files.find(isVideo);
    if (video) to.openVideo(video);
    to.openFiles(files.filter((f) => !isVideo(f)));
  });
}
