// The Node entry: the same API as bppt.js, already initialised on import.
export * from './bppt.js';
export { default } from './bppt.js';
