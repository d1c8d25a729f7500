/** The standalone app: the whole page, options from the URL, `window.tuft` for automation. */
import { App, readOptions } from './App.js';
import { adoptTuftStyles } from './ui/styles.js';

adoptTuftStyles(document);
const app = new App(document.getElementById('app')!, readOptions(new URLSearchParams(location.search), location.hash), { keys: window, keepPool: true });
(window as unknown as { tuft: unknown }).tuft = app.api;
