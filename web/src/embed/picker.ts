/**
 * `tuft/picker`: the embeddable review screen. Call {@link defineTuftPicker}
 * once, then use `<tuft-picker>` in HTML; {@link TuftFrame} drives one that
 * lives in an iframe on another origin.
 * @module tuft/picker
 */
export { TuftPicker, defineTuftPicker, parseVisible } from './TuftPicker.js';
export { TuftFrame } from './TuftFrame.js';
export { BRIDGE_METHODS, BRIDGE_EVENTS, parseOrigins, type BridgeMethod, type BridgeRequest, type BridgeReply, type BridgeEvent } from './bridge.js';
export type { AppOptions, AppState, TuftApi, TuftEventMap, DrawableKind, PanelName, BrushSettings, StrokeRecord, FrameInfo, CompareOptions, CompareSideInput, CompareSummary, Look, Background, LightPreset } from '../App.js';
export type { ShownFrame, TimelineShot, TimelineState, TimelineSource } from '../ui/Timeline.js';
export type { FileBytes, HistoryInfo } from '../worker/protocol.js';
export type { StatsValues } from '../ui/StatsReadout.js';
export type { Tool } from '../sculpt/PointerTool.js';
export type { CurveRef, SelectMode, Toggle } from '../picker/PickerModel.js';
export type { CurveKind } from '../core/tuft.js';
export type { CompareFigures } from '../core/compare.js';
export type { CompareLayout } from '../viewport/CompareView.js';
