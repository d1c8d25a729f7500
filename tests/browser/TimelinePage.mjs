// Page object for the timeline along the viewport's bottom edge.
export class TimelinePage {
  constructor(page) {
    this.page = page;
    this.group = page.getByRole('group', { name: 'Timeline' });
    this.motion = this.group.getByLabel('Motion', { exact: true });
    this.play = this.group.getByRole('button', { name: 'Play', exact: true });
    this.pause = this.group.getByRole('button', { name: 'Pause', exact: true });
    this.rest = this.group.getByRole('button', { name: 'Rest', exact: true });
    this.frame = this.group.getByLabel('Frame', { exact: true });
    this.start = this.group.getByLabel('Start', { exact: true });
    this.end = this.group.getByLabel('End', { exact: true });
    /** "rest", or "frame / last frame". */
    this.label = this.group.locator('.tuft-frame-label');
  }

  state() {
    return this.page.evaluate(() => window.tuft.timeline.state());
  }

  /** Scrubs the slider to a frame (as a keyboard user would: focus, then set). */
  async scrub(frame) {
    await this.frame.fill(String(frame));
  }
}
