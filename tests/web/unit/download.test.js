import { checkHeader, HEADER_TYPE, readFileBytes, saveFile } from '../../../web/src/download.js';
import { checkpointFileName, headerFileName, stepsLabel } from '../../../web/src/settings.js';

// A stand-in for the browser's document, URL and Blob.
function fakeBrowser() {
  const clicked = [];
  const revoked = [];
  const env = {
    Blob,
    URL: { createObjectURL: (blob) => ((env.lastBlob = blob), 'blob:rotorlab/1'), revokeObjectURL: (u) => revoked.push(u) },
    setTimeout: (f) => f(),
    document: {
      body: { appendChild: (a) => (a.attached = true) },
      createElement: (tag) => ({
        tag,
        style: {},
        click() {
          clicked.push({ href: this.href, download: this.download, attached: this.attached });
        },
        remove() {
          this.attached = false;
        },
      }),
    },
  };
  return { env, clicked, revoked };
}

const HEADER = '#ifndef ROTORLAB_POLICY_H\n#define ROTORLAB_POLICY_H\nstatic inline void rotorlab_policy_eval(const float *o, float *a) {}\n#endif\n';

describe('header download', () => {
  test('names the file after the airframe, the seed and the steps', () => {
    expect(headerFileName('crazyflie', 1, 300000)).toBe('rotorlab_policy_crazyflie_seed1_300k.h');
    expect(headerFileName('crazyflie_brushless', 7, 1500000)).toBe('rotorlab_policy_crazyflie_brushless_seed7_1.5M.h');
    expect(headerFileName('crazyflie', 2, 12345)).toBe('rotorlab_policy_crazyflie_seed2_12345.h');
    expect(checkpointFileName(1, 6000)).toBe('rotorlab_seed1_6k.ckpt');
    expect(stepsLabel(0)).toBe('0');
  });

  test('downloads the header text under that name', async () => {
    const { env, clicked, revoked } = fakeBrowser();
    const blob = saveFile(headerFileName('crazyflie', 1, 300000), checkHeader(HEADER), HEADER_TYPE, env);
    expect(clicked).toEqual([{ href: 'blob:rotorlab/1', download: 'rotorlab_policy_crazyflie_seed1_300k.h', attached: true }]);
    expect(blob.type).toBe(HEADER_TYPE);
    expect(await blob.text()).toBe(HEADER);
    expect(revoked).toEqual(['blob:rotorlab/1']);
  });

  test('refuses to offer something that is not a policy header', () => {
    expect(() => checkHeader('<html>error</html>')).toThrow('not a policy header');
    expect(() => checkHeader(undefined)).toThrow('not a policy header');
  });

  test('reads chosen files to bytes with readable errors', async () => {
    const file = { name: 'run.ckpt', size: 3, arrayBuffer: async () => new Uint8Array([1, 2, 3]).buffer };
    expect(Array.from(await readFileBytes(file))).toEqual([1, 2, 3]);
    await expect(readFileBytes({ name: 'empty.ckpt', size: 0 })).rejects.toThrow('"empty.ckpt" is empty');
    await expect(readFileBytes(null)).rejects.toThrow('no file chosen');
    const broken = { name: 'x.ckpt', size: 1, arrayBuffer: async () => { throw new Error('denied'); } };
    await expect(readFileBytes(broken)).rejects.toThrow('"x.ckpt" could not be read: denied');
  });
});
