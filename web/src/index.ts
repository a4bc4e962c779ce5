// Public entry of the Skeg library. It only re-exports; nothing inside web/src imports it.

export { init, initFromBytes, isReady, version, wasmMemory, type WasmSource } from './wasm.js';
export { Swing } from './swing.js';
export { DynamicMesh, DynamicLines } from './render/dynamic-buffers.js';
export { Body, type BodyOptions, type BodyDocument, type SourceOptions, type GroupOptions, type PolygonizeOptions, type PolygonizeResult, type RigLike, type KernelName, type ColorLike } from './body.js';
export { Rig, type Vec3Like, type JointDocument, type SkeletonDocument, type GoalKind, type GoalOptions, type SolveStatus, type SolveOptions, type SolveResult, type StepResult, type SolverSettings } from './rig.js';
export { Gait, type GaitDocument, type GaitPhase, type GaitState } from './gait.js';
export { Character, parseCharacter, MAX_CHARACTER_BYTES, type CharacterDocument } from './character.js';
export { SkeletonView, JOINT_COLORS, type JointState } from './render/skeleton-view.js';
export { JointDrag, type JointDragHandlers } from './controls/joint-drag.js';
export { Viewer, DEFAULT_SETTINGS, CHARACTER_NAMES, characterUrl, fetchCharacter, type ViewerMode, type ViewerSettings, type FrameTimes, type ViewerCallbacks } from './viewer/viewer.js';
export { Stage, type StageOptions } from './viewer/stage.js';
export { KEY_BINDINGS, POINTER_HELP, type KeyAction, type KeyBinding } from './controls/keys.js';
export { createHelp } from './ui/help.js';
export { createPanel, type PanelOptions } from './ui/panel.js';
export { parseUrlState, formatUrlState, type UrlState } from './ui/url-state.js';
export { SkegViewerElement, defineSkegViewer, type SkegStepDetail, type SkegDragDetail, type SkegErrorDetail } from './element.js';
export { BUILT_IN_CHARACTERS, isBuiltIn, type BuiltInCharacter } from './characters.js';
export { CanvasRecorder, recordingMimeType, formatElapsed, RECORDING_TYPES, type RecorderOptions } from './io/recorder.js';
export { exportBodyGlb, bodyMesh, posedSkeleton, posedCharacter, toJsonText, type MeshSource, type PoseSource, type PoseRecord, type PosedSkeletonDocument } from './io/export.js';
export { planImport, applyImport, importFile, readImportFile, checkSkeletonShape, sameSkeleton, ImportError, MAX_IMPORT_BYTES, MAX_IMPORT_JOINTS, type ImportPlan, type ImportTarget } from './io/import.js';
export { download, exportFileName, fileStamp, slug } from './io/download.js';
export { PoseTimeline, type TimelineRig, type PlaybackOptions } from './anim/keyframes.js';
