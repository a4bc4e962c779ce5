// Entry of the one-line embed: importing this module defines <skeg-viewer>.
//   <script type="module" src="skeg-viewer.js"></script>
//   <skeg-viewer character="penguin" auto-walk></skeg-viewer>
import { defineSkegViewer } from './element.js';

defineSkegViewer();

export { SkegViewerElement, defineSkegViewer, type SkegReadyDetail, type SkegStepDetail, type SkegDragDetail, type SkegDragEdgeDetail, type SkegErrorDetail, type SkegViewerEventMap, type ReflectedProperties } from './element.js';
