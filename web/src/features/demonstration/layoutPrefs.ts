// The demonstration page's layout, as the teacher last left it in this
// browser: the video's height and whether the panel drawer is open.
const VIDEO_KEY = 'taskstudio.videoHeight';
const DRAWER_KEY = 'taskstudio.drawerOpen';

export const MIN_VIDEO_PX = 140;
export const MAX_VIDEO_PX = 900;

/** The height a video starts at: the one last chosen here, else about 40 % of the window. */
export function initialVideoHeight(): number {
  const saved = Number(typeof localStorage === 'undefined' ? NaN : localStorage.getItem(VIDEO_KEY));
  if (Number.isFinite(saved) && saved >= MIN_VIDEO_PX) return clampVideo(saved);
  const h = typeof window === 'undefined' ? 720 : window.innerHeight;
  return clampVideo(Math.round(h * 0.4 - 40));
}

export function clampVideo(px: number): number {
  return Math.min(MAX_VIDEO_PX, Math.max(MIN_VIDEO_PX, Math.round(px)));
}

export function saveVideoHeight(px: number): void {
  try {
    localStorage.setItem(VIDEO_KEY, String(px));
  } catch {
    // private mode: the height lasts for this page only
  }
}

export function initialDrawerOpen(): boolean {
  try {
    return localStorage.getItem(DRAWER_KEY) !== 'false';
  } catch {
    return true;
  }
}

export function saveDrawerOpen(open: boolean): void {
  try {
    localStorage.setItem(DRAWER_KEY, String(open));
  } catch {
    // private mode: the choice lasts for this page only
  }
}
