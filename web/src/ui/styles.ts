/**
 * Tuft's stylesheet as one constructable CSSStyleSheet, shared by the page
 * and by every <tuft-picker> shadow root (adopted, not copied per instance).
 */
import { TUFT_CSS } from './styles.generated.js';

let sheet: CSSStyleSheet | null = null;

/** Adds Tuft's styles to a document or a shadow root (once). */
export function adoptTuftStyles(root: Document | ShadowRoot): void {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(TUFT_CSS);
  }
  if (!root.adoptedStyleSheets.includes(sheet)) root.adoptedStyleSheets = [...root.adoptedStyleSheets, sheet];
}
