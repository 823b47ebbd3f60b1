import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { checkLayers } from '../../scripts/check-layers';
import { PROJECT_ROOT } from '../dataDir';

describe('the layer check', () => {
  it('passes on this repository', () => {
    expect(checkLayers(PROJECT_ROOT)).toEqual([]);
  });

  // A small tree written for the test: one file per case, each import either allowed or not.
  const root = mkdtempSync(join(tmpdir(), 'pp-layers-'));
  afterAll(() => rmSync(root, { recursive: true, force: true }));
  const files: Record<string, string> = {
    'src/lib/util.ts': 'export const one = 1;\n',
    'src/mocap/pose.ts': "import { one } from '../lib/util';\n// import { panel } from '../views/panel';\n/* import '../app/state'; */\nexport const two = one + 1;\n",
    'src/mocap/upward.ts': "import { panel } from '../views/panel';\nexport const up = panel;\n",
    'src/graph/chart.ts': "import { select } from 'd3';\nexport const s = select;\n",
    'src/camera/disk.ts': "import { readFileSync } from 'node:fs';\nexport const r = readFileSync;\n",
    'src/app/state.ts': "import { two } from '../mocap/pose';\nexport const state = { two };\n",
    'src/app/usesNode.ts': "import { k } from '../node/kernel';\nexport const x = k;\n",
    'src/views/panel.ts': "import { state } from '../app/state';\nimport { select } from 'd3';\nexport const panel = [state, select];\n",
    'src/views/drawsWorker.ts': "import '../../workers/host';\n",
    'src/main.ts': "import { panel } from './views/panel';\nconsole.log(panel);\n",
    'src/node/kernel.ts': "import { readFileSync } from 'node:fs';\nimport { two } from '../mocap/pose';\nexport const k = [readFileSync, two];\n",
    'src/cli/run.ts': "import { k } from '../node/kernel';\nimport { state } from '../app/state';\nexport const run = [k, state];\n",
    'src/extra/thing.ts': 'export const thing = 0;\n',
    'workers/host.ts': "import { two } from '../src/mocap/pose';\nimport { state } from '../src/app/state';\nconst u = new URL('./wasm/build/k.wasm', import.meta.url);\nexport { two, state, u };\n",
    'tests/unit/any.test.ts': "import { k } from '../../src/node/kernel';\nimport { panel } from '../../src/views/panel';\nexport const t = [k, panel];\n",
  };
  for (const [path, text] of Object.entries(files)) {
    mkdirSync(dirname(join(root, path)), { recursive: true });
    writeFileSync(join(root, path), text);
  }

  it('finds each import that goes the wrong way, and only those', () => {
    const found = checkLayers(root).map((v) => `${v.file.split('\\').join('/')}:${v.line} ${v.specifier}`).sort();
    expect(found).toEqual([
      'src/app/usesNode.ts:1 ../node/kernel', // Node-only code imported by the page
      'src/camera/disk.ts:1 node:fs', // a Node built-in in domain code
      'src/cli/run.ts:2 ../app/state', // Node code building on the page
      'src/extra/thing.ts:1 ', // a folder in no layer
      'src/graph/chart.ts:1 d3', // a drawing library outside the views
      'src/mocap/upward.ts:1 ../views/panel', // a lower layer importing a higher one
      'src/views/drawsWorker.ts:1 ../../workers/host', // a worker imported instead of started
      'workers/host.ts:2 ../src/app/state', // a worker importing app
    ]);
  });

  it('says which rule an import breaks', () => {
    const byFile = new Map(checkLayers(root).map((v) => [v.file.split('\\').join('/'), v.problem]));
    expect(byFile.get('src/mocap/upward.ts')).toMatch(/mocap is below views/);
    expect(byFile.get('workers/host.ts')).toMatch(/a worker hosts domain code/);
    expect(byFile.get('src/extra/thing.ts')).toMatch(/src\/extra is in no layer/);
  });
});
