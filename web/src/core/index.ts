export * from './tuft.js';
