/**
 * Node side of the mask kernel (tests, bench, CLI): the same workers/wasm/build/masks.wasm the
 * page loads, read from disk.
 */
import { existsSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { masksKernelFromModule, type MasksKernel } from '../camera/masksKernel';

let compiled: WebAssembly.Module | null = null;

/** Path of the built kernel (PP_MASKS_WASM overrides it, e.g. for a hand build). */
export function masksWasmPath(): string {
  return process.env.PP_MASKS_WASM ?? fileURLToPath(new URL('../../workers/wasm/build/masks.wasm', import.meta.url));
}

export function masksModuleNode(): WebAssembly.Module {
  if (!compiled) {
    const path = masksWasmPath();
    if (!existsSync(path)) throw new Error(`${path} is missing: run \`npm run build:wasm\` (it compiles workers/wasm/*.ts)`);
    compiled = new WebAssembly.Module(readFileSync(path));
  }
  return compiled;
}

/** A fresh kernel with its own memory. */
export function loadMasksKernelNode(): MasksKernel {
  return masksKernelFromModule(masksModuleNode());
}
