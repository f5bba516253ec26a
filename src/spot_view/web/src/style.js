// The page's style, injected by main.js (the bundle is the page's only script and style).
export const CSS = `
html, body { margin: 0; height: 100%; font: 12px sans-serif; color: #222; background: #fafafa; overflow: hidden; }
#app { position: absolute; top: 0; left: 0; right: 0; bottom: 64px; display: flex; }
#view { position: relative; flex: 3 1 0; min-width: 0; }
#view canvas { display: block; }
#info { position: absolute; left: 8px; top: 6px; background: rgba(255,255,255,0.8); padding: 4px 6px; border-radius: 3px; pointer-events: none; max-width: 90%; }
#plots { flex: 2 1 0; min-width: 0; display: flex; flex-direction: column; border-left: 1px solid #ccc; }
.plot { position: relative; flex: 1 1 0; min-height: 0; border-bottom: 1px solid #eee; }
.plot canvas { position: absolute; left: 0; top: 0; }
.plot .overlay { position: absolute; left: 0; top: 0; right: 0; bottom: 0; cursor: crosshair; }
.plot .cursor { position: absolute; left: 0; width: 1px; background: #e0301e; will-change: transform; pointer-events: none; }
#timeline { position: absolute; left: 0; right: 0; bottom: 0; height: 64px; display: flex; align-items: center; gap: 8px; padding: 0 8px; border-top: 1px solid #ccc; background: #fff; box-sizing: border-box; }
#timeline button { min-width: 72px; }
#clock { font-variant-numeric: tabular-nums; min-width: 120px; }
#track { position: relative; flex: 1 1 0; height: 40px; }
#scrub { position: absolute; left: 0; right: 0; bottom: 0; width: 100%; margin: 0; }
#marks { position: absolute; left: 8px; right: 8px; top: 2px; height: 16px; }
.step-mark { position: absolute; top: 4px; width: 2px; height: 10px; }
.outcome { position: absolute; top: 0; width: 4px; height: 16px; margin-left: -2px; }
.outcome.arrived { background: #1f9e4a; }
.outcome.fell, .outcome.failed { background: #e0301e; width: 6px; margin-left: -3px; }
.outcome-text { max-width: 30%; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; font-weight: bold; }
.outcome-text.arrived { color: #1f9e4a; }
.outcome-text.fell, .outcome-text.failed { color: #e0301e; }
`;
