// Files the page hands to the user (policy header, checkpoint) and files it reads back.
// The DOM and URL objects are passed in so Jest can check what would be downloaded.

export const HEADER_TYPE = 'text/x-c;charset=utf-8';
export const CHECKPOINT_TYPE = 'application/octet-stream';
export const CSV_TYPE = 'text/csv;charset=utf-8';

// Starts a download of `data` (string or bytes) named `name`; returns the Blob.
export function saveFile(name, data, type, env = globalThis) {
  const blob = new env.Blob([data], { type });
  const url = env.URL.createObjectURL(blob);
  const a = env.document.createElement('a');
  a.href = url;
  a.download = name;
  a.rel = 'noopener';
  a.style.display = 'none';
  env.document.body.appendChild(a);
  a.click();
  a.remove();
  // Revoke later: some browsers read the URL after click() returns.
  env.setTimeout(() => env.URL.revokeObjectURL(url), 10000);
  return blob;
}

// A header is text the firmware compiles: check it looks like one before offering it.
export function checkHeader(text) {
  if (typeof text !== 'string' || !text.includes('#ifndef ROTORLAB_POLICY_H') || !text.includes('rotorlab_policy_eval')) {
    throw new Error('the trainer returned something that is not a policy header');
  }
  return text;
}

// File -> Uint8Array, with a readable error.
export async function readFileBytes(file) {
  if (!file) throw new Error('no file chosen');
  if (file.size === 0) throw new Error(`"${file.name}" is empty`);
  try {
    return new Uint8Array(await file.arrayBuffer());
  } catch (e) {
    throw new Error(`"${file.name}" could not be read: ${e.message || e}`);
  }
}
