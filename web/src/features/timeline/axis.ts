// The timeline's time axis, as a method's tiers draw on it.
export interface TimelineAxis {
  /** The x position in px of a time in ms. */
  xOf: (ms: number) => number;
  /** The axis' whole width in px. */
  widthPx: number;
}
