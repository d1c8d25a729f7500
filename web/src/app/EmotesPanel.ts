/**
 * The Emotes folder of the settings panel: save the sculpt on show as a named emote, a weight
 * slider per emote (blended in the core, one undo step per drag) with Key (on the shot's frame
 * shown), Rename, Duplicate and Delete beside it.
 */
import type GUI from 'lil-gui';
import type { EmoteOp } from '../worker/protocol.js';

export class EmotesPanel {
  readonly #folder: GUI;
  readonly #list: GUI;
  #shown = '';
  readonly #form = { name: '', save: () => this.#save() };

  /** `key(name, weight)`: keys that emote's weight on the shot's frame shown (the Key button beside its slider). */
  constructor(
    folder: GUI,
    private readonly edit: (op: EmoteOp) => void,
    private readonly key: (name: string, weight: number) => void,
  ) {
    this.#folder = folder;
    this.#folder.add(this.#form, 'name').name('Emote name');
    this.#folder.add(this.#form, 'save').name('Save as emote');
    this.#list = this.#folder.addFolder('Weights');
    this.#label(this.#folder);
  }

  #save(): void {
    const name = this.#form.name.trim() || `emote ${this.#count + 1}`;
    this.edit({ op: 'saveEmote', name });
    this.#form.name = '';
    this.#folder.controllersRecursive().forEach((c) => c.updateDisplay());
  }

  #count = 0;

  /** Shows these emotes and weights (rebuilding the sliders when the list changes). */
  refresh(emotes: readonly { name: string; weight: number }[]): void {
    this.#count = emotes.length;
    const key = JSON.stringify(emotes.map((e) => e.name));
    if (key !== this.#shown) {
      this.#shown = key;
      for (const c of [...this.#list.controllers]) c.destroy();
      for (const e of emotes) {
        const o = {
          weight: e.weight,
          remove: () => this.edit({ op: 'removeEmote', name: e.name }),
          key: () => this.key(e.name, o.weight),
          duplicate: () => this.edit({ op: 'duplicateEmote', name: e.name }),
          // Renames to the text in "Emote name".
          rename: () => {
            const to = this.#form.name.trim();
            if (to) this.edit({ op: 'renameEmote', name: e.name, to });
          },
        };
        this.#list
          .add(o, 'weight', 0, 1, 0.01)
          .name(e.name)
          .onChange((w: number) => this.edit({ op: 'setEmoteWeights', weights: { [e.name]: w }, commit: false }))
          .onFinishChange((w: number) => this.edit({ op: 'setEmoteWeights', weights: { [e.name]: w }, commit: true }));
        this.#list.add(o, 'key').name(`Key ${e.name}`);
        this.#list.add(o, 'rename').name(`Rename ${e.name} (to the name above)`);
        this.#list.add(o, 'duplicate').name(`Duplicate ${e.name}`);
        this.#list.add(o, 'remove').name(`Delete ${e.name}`);
      }
      this.#label(this.#list);
    }
    const byName = new Map(emotes.map((e) => [e.name, e.weight]));
    for (const c of this.#list.controllers) {
      const w = byName.get(c._name);
      if (w !== undefined && c.getValue() !== w) {
        (c.object as { weight: number }).weight = w;
        c.updateDisplay();
      }
    }
  }

  /** Every input gets the accessible name it shows. */
  #label(g: GUI): void {
    for (const c of g.controllersRecursive()) {
      for (const input of c.domElement.querySelectorAll('input, select')) input.setAttribute('aria-label', c._name);
    }
  }
}
