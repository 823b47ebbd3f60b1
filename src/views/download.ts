/** Saves a blob under a file name through a temporary link (no network). */
export function downloadBlob(blob: Blob, name: string): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.style.display = 'none';
  document.body.appendChild(a);
  a.click();
  a.remove();
  // Long enough for the download to start; the URL is then dropped.
  setTimeout(() => URL.revokeObjectURL(url), 30_000);
}
