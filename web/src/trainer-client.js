// The page's handle on the trainer worker: commands out, events in, requests as
// promises. Knows nothing about the DOM.
import { command, errorText, isRequest, transferables, validateEvent } from './protocol.js';

export class TrainerClient {
  // worker: anything with postMessage/onmessage/onerror (a Worker, or a fake in tests).
  constructor(worker) {
    this.worker = worker;
    this.nextId = 1;
    this.pending = new Map();
    this.listeners = new Map();
    worker.onmessage = (e) => this.receive(e.data);
    worker.onerror = (e) => {
      if (e && typeof e.preventDefault === 'function') e.preventDefault();
      const where = e && e.filename ? ` (${e.filename}:${e.lineno})` : '';
      this.emit('error', { type: 'error', message: `The trainer worker failed: ${errorText(e && e.message ? e.message : e)}${where}` });
    };
    worker.onmessageerror = () => this.emit('error', { type: 'error', message: 'A message from the trainer could not be read' });
  }

  on(type, listener) {
    if (!this.listeners.has(type)) this.listeners.set(type, new Set());
    this.listeners.get(type).add(listener);
    return () => this.listeners.get(type).delete(listener);
  }

  emit(type, message) {
    for (const listener of this.listeners.get(type) || []) listener(message);
  }

  receive(message) {
    try {
      validateEvent(message);
    } catch (e) {
      this.emit('error', { type: 'error', message: `The trainer sent a bad message: ${errorText(e)}` });
      return;
    }
    if (message.type === 'reply') {
      const p = this.pending.get(message.id);
      if (!p) return;
      this.pending.delete(message.id);
      if (message.ok) p.resolve(message.result);
      else p.reject(new Error(message.error));
      return;
    }
    this.emit(message.type, message);
  }

  // Fire-and-forget commands (start, pause, resume, reset).
  send(type, fields = {}) {
    const m = command(type, fields);
    this.worker.postMessage(m, transferables(m));
  }

  // Commands with a reply: resolves with the result, rejects with the worker's words.
  request(type, fields = {}, { transfer = false } = {}) {
    if (!isRequest(type)) return Promise.reject(new Error(`"${type}" is not a request`));
    const id = this.nextId++;
    let m;
    try {
      m = command(type, { ...fields, id });
    } catch (e) {
      return Promise.reject(e);
    }
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage(m, transfer ? transferables(m) : []);
    });
  }

  // Fails every request still waiting (the worker died).
  failPending(reason) {
    for (const p of this.pending.values()) p.reject(new Error(reason));
    this.pending.clear();
  }

  terminate() {
    this.failPending('the trainer was stopped');
    if (this.worker.terminate) this.worker.terminate();
  }
}
