import './style.css';
import { App, readOptions } from './App';

const app = new App(document.getElementById('app')!, readOptions(new URLSearchParams(location.search)));
(window as unknown as { tuft: unknown }).tuft = app.api;
