export * from './tuft.js';
export * from './session.js';
