// Reading a rigged glTF (.glb, or .gltf with embedded buffers) with three.js GLTFLoader and
// turning its skins into a Skeg rig. The file is checked before the loader runs, so what three.js
// would report as an opaque exception (a Draco mesh without a decoder, a buffer in another file,
// a truncated chunk) becomes a message naming the file and the fault; nothing is shown until all
// of it has been read.

import { Group, type Texture } from 'three';
import { GLTFLoader, type GLTF, type GLTFLoaderPlugin } from 'three/addons/loaders/GLTFLoader.js';
import { ImportError } from '../io/import.js';
import { gltfIdentities, rigFromSkins, SkinRigError, type SkinRig } from './skin-rig.js';

/** Files above this size are refused before they are parsed (bytes): textures make glTF files larger than our JSON. */
export const MAX_GLTF_BYTES = 256 << 20;

/** A rigged glTF read and converted: the loader's result and its Skeg rig. */
export interface RiggedGltf {
  fileName: string;
  /** The file's bytes, as read (an export writes the file back with the pose added). */
  source: Uint8Array;
  gltf: GLTF;
  /** What to add to a scene: `gltf.scene` under a group scaled by `displayScale`. */
  object: Group;
  /** The rig, in the display's metres (the file's scene metres × `displayScale`). */
  rig: SkinRig;
  /** 1, or the scale that brings a character much smaller or larger than a person to `fitHeight`. */
  displayScale: number;
}

/** How to read a rigged glTF. */
export interface RiggedGltfOptions {
  /**
   * Shown at this height (metres, joints' vertical extent) when its own lies outside
   * [fitHeight / 4, fitHeight × 2]; 0 (the default) keeps the file's size. The file's own
   * transforms and what export writes are unchanged: only the group above its scene scales.
   */
  fitHeight?: number;
}

/** Extensions whose meshes three.js can only read with a decoder we do not ship. */
const NEEDS_DECODER: Record<string, string> = {
  KHR_draco_mesh_compression: 'Draco-compressed (KHR_draco_mesh_compression)',
  EXT_meshopt_compression: 'meshopt-compressed (EXT_meshopt_compression)',
  KHR_texture_basisu: 'made with KTX2/Basis textures (KHR_texture_basisu)',
};

const GLB_MAGIC = 0x46546c67; // 'glTF'
const CHUNK_JSON = 0x4e4f534a; // 'JSON'
const CHUNK_BIN = 0x004e4942; // 'BIN\0'

interface GltfJson {
  asset?: { version?: unknown };
  extensionsRequired?: unknown;
  buffers?: { uri?: unknown; byteLength?: unknown }[];
  bufferViews?: { buffer?: unknown; byteOffset?: unknown; byteLength?: unknown }[];
  /** Bytes in the .glb's binary chunk (-1: none, or a .gltf). */
  binLength?: number;
}

/**
 * Reads `data` (the bytes of `fileName`) as a rigged glTF.
 *
 * # Errors
 * `ImportError` ("file: fault") when the file is too large, is not glTF 2.0, needs a decoder
 * (Draco, meshopt, KTX2), refers to buffers in other files, cannot be parsed by GLTFLoader
 * (broken buffers, bad accessors), or has no skin to pose.
 */
export async function loadRiggedGltf(data: ArrayBuffer, fileName: string, options: RiggedGltfOptions = {}): Promise<RiggedGltf> {
  if (data.byteLength > MAX_GLTF_BYTES) {
    throw new ImportError(fileName, `the file is ${(data.byteLength / 2 ** 20).toFixed(1)} MiB; the limit is ${MAX_GLTF_BYTES / 2 ** 20} MiB`);
  }
  if (data.byteLength === 0) throw new ImportError(fileName, 'the file is empty');
  const json = readJson(data, fileName);
  checkJson(json, fileName);
  // A .gltf (its buffers and images embedded) becomes a .glb first, with one buffer: the app,
  // the element and the command line then read, show and export the same bytes.
  const glb = isGlbData(data) ? data : await packGltf(json, fileName);
  let gltf: GLTF;
  try {
    gltf = await gltfLoader().parseAsync(glb, '');
  } catch (e) {
    throw new ImportError(fileName, `three.js GLTFLoader could not read it: ${e instanceof Error ? e.message : String(e)}`);
  }
  try {
    const object = new Group();
    object.name = `${fileName} (display)`;
    object.add(gltf.scene);
    const rig = rigFromSkins(object, gltfIdentities(gltf.parser));
    const height = jointHeight(rig);
    const fit = options.fitHeight ?? 0;
    let displayScale = 1;
    if (fit > 0 && (height < fit / 4 || height > 2 * fit)) {
      // The group scales about the origin, so the rig's world positions scale with it (and its
      // grouping, relative to its size, stays the same).
      displayScale = fit / height;
      object.scale.setScalar(displayScale);
      object.updateMatrixWorld(true);
      const s = displayScale;
      rig.skeleton = { ...rig.skeleton, joints: rig.skeleton.joints.map((j) => ({ ...j, position: [j.position[0] * s, j.position[1] * s, j.position[2] * s] as const })) };
      rig.notes.push(`shown at ${displayScale.toPrecision(3)} × its size (${height.toPrecision(3)} m tall in the file)`);
    }
    return { fileName, source: new Uint8Array(glb), gltf, object, rig, displayScale };
  } catch (e) {
    if (e instanceof SkinRigError) throw new ImportError(fileName, e.message);
    throw e;
  }
}

/**
 * A three.js GLTFLoader for this runtime: where images cannot be decoded (Node), textures read
 * as none instead of each logging an error.
 */
export function gltfLoader(): GLTFLoader {
  const loader = new GLTFLoader();
  if (!canDecodeImages()) loader.register(() => NO_TEXTURES);
  return loader;
}

/**
 * Whether this runtime decodes images (a browser, a worker): Node has neither
 * `createImageBitmap` nor a DOM, and GLTFLoader would log an error for every texture.
 */
function canDecodeImages(): boolean {
  return typeof createImageBitmap === 'function' || typeof document !== 'undefined';
}

/**
 * A GLTFLoader plugin for runtimes without an image decoder: every texture reads as none, so
 * materials lose their maps (nothing is drawn there) and no error is logged. What is exported
 * is written from the file's own bytes, images included.
 */
const NO_TEXTURES: GLTFLoaderPlugin = {
  name: 'skeg_no_image_decoder',
  // GLTFLoader's assignTexture takes a null texture as none (its types say Texture).
  loadTexture: () => Promise.resolve(null as unknown as Texture),
};

function jointHeight(rig: SkinRig): number {
  const ys = rig.skeleton.joints.map((j) => j.position[1]);
  return Math.max(...ys) - Math.min(...ys);
}

/** The glTF JSON of a .glb (its first chunk) or a .gltf (the whole text). */
function readJson(data: ArrayBuffer, fileName: string): GltfJson {
  const view = new DataView(data);
  let text: string;
  let binLength = -1;
  if (data.byteLength >= 4 && view.getUint32(0, true) === GLB_MAGIC) {
    if (data.byteLength < 20) throw new ImportError(fileName, 'the .glb file is cut short: it ends inside its header');
    const version = view.getUint32(4, true);
    if (version !== 2) throw new ImportError(fileName, `it is a glTF ${version} binary; only glTF 2.0 is read`);
    const length = view.getUint32(8, true);
    if (length > data.byteLength) throw new ImportError(fileName, `the .glb file is cut short: its header says ${length} bytes, the file has ${data.byteLength}`);
    const jsonLength = view.getUint32(12, true);
    if (view.getUint32(16, true) !== CHUNK_JSON || 20 + jsonLength > data.byteLength) {
      throw new ImportError(fileName, 'the .glb file has no readable JSON chunk');
    }
    text = new TextDecoder().decode(new Uint8Array(data, 20, jsonLength));
    binLength = binChunkLength(view, 20 + align4(jsonLength), length, fileName);
  } else {
    text = gltfText(data, fileName);
  }
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (e) {
    // V8 quotes the text around the fault: binary garbage has no place in a message.
    const why = (e instanceof Error ? e.message : String(e)).replace(/,? (\.\.\.)?".*" is not valid JSON$/s, '').replace(/[\u0000-\u001f\u007f-\u009f]/g, '?');
    throw new ImportError(fileName, `it is not a glTF file (a .glb, or .gltf JSON): its JSON is broken (${why})`);
  }
  if (typeof json !== 'object' || json === null || Array.isArray(json)) throw new ImportError(fileName, 'it is not a glTF file (a .glb, or .gltf JSON): its top level is not an object');
  return { ...(json as GltfJson), binLength };
}

/** Whether `data` starts as a .glb (its magic, "glTF"). */
function isGlbData(data: ArrayBuffer): boolean {
  return data.byteLength >= 4 && new DataView(data).getUint32(0, true) === GLB_MAGIC;
}

/** The text of a file that is not a .glb: UTF-8 JSON starting with `{`, else a clear refusal. */
function gltfText(data: ArrayBuffer, fileName: string): string {
  let text: string;
  try {
    text = new TextDecoder('utf-8', { fatal: true }).decode(data).replace(/^\uFEFF/, '');
  } catch {
    throw new ImportError(fileName, 'it is neither a .glb nor a .gltf (JSON) file');
  }
  if (!text.trimStart().startsWith('{')) throw new ImportError(fileName, 'it is neither a .glb nor a .gltf (JSON) file');
  return text;
}

/**
 * A checked .gltf's JSON written as a .glb with one buffer (glTF-Transform, loaded when first
 * needed): its data: URIs are decoded, several buffers merged.
 */
async function packGltf(json: GltfJson, fileName: string): Promise<ArrayBuffer> {
  const { WebIO } = await import('@gltf-transform/core');
  const io = new WebIO();
  const { binLength: _, ...gltf } = json;
  try {
    const doc = await io.readJSON({ json: gltf as never, resources: {} });
    const [first, ...others] = doc.getRoot().listBuffers();
    if (first && others.length > 0) {
      for (const accessor of doc.getRoot().listAccessors()) accessor.setBuffer(first);
      for (const b of others) b.dispose();
    }
    const glb = await io.writeBinary(doc);
    return glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;
  } catch (e) {
    throw new ImportError(fileName, `it cannot be read as glTF: ${e instanceof Error ? e.message : String(e)}`);
  }
}

const align4 = (n: number) => (n + 3) & ~3;

/** The length of the .glb's binary chunk (-1 when it has none), after checking every chunk fits in the file. */
function binChunkLength(view: DataView, offset: number, fileLength: number, fileName: string): number {
  let bin = -1;
  while (offset < fileLength) {
    if (offset + 8 > fileLength) throw new ImportError(fileName, 'the .glb file is cut short: it ends inside a chunk header');
    const length = view.getUint32(offset, true);
    if (offset + 8 + length > fileLength) {
      throw new ImportError(fileName, `the .glb file is cut short: a chunk of ${length} bytes at byte ${offset} runs past its end (${fileLength} bytes)`);
    }
    if (view.getUint32(offset + 4, true) === CHUNK_BIN && bin < 0) bin = length;
    offset += 8 + align4(length);
  }
  return bin;
}

function checkJson(json: GltfJson, fileName: string): void {
  const version = json.asset?.version;
  if (typeof version !== 'string') throw new ImportError(fileName, 'it has no asset.version: not a glTF 2.0 file');
  if (!version.startsWith('2.')) throw new ImportError(fileName, `it is glTF ${version}; only glTF 2.0 is read`);
  const required = Array.isArray(json.extensionsRequired) ? json.extensionsRequired : [];
  for (const ext of required) {
    const what = NEEDS_DECODER[String(ext)];
    if (what) throw new ImportError(fileName, `it is ${what}, and no decoder for it is available here: export it again without that compression`);
  }
  const buffers = json.buffers ?? [];
  for (const [i, buffer] of buffers.entries()) {
    if (typeof buffer.uri === 'string' && !buffer.uri.startsWith('data:')) {
      throw new ImportError(fileName, `buffer ${i} is in another file ('${buffer.uri}'): load a .glb, or a .gltf with embedded buffers`);
    }
    if (buffer.uri === undefined && i === 0 && typeof buffer.byteLength === 'number' && buffer.byteLength > (json.binLength ?? -1)) {
      throw new ImportError(fileName, `buffer 0 says ${buffer.byteLength} bytes but the binary chunk holds ${Math.max(0, json.binLength ?? 0)}: the file is damaged`);
    }
  }
  for (const [i, view] of (json.bufferViews ?? []).entries()) {
    const buffer = buffers[Number(view.buffer)];
    const end = Number(view.byteOffset ?? 0) + Number(view.byteLength);
    if (!buffer || !(end <= Number(buffer.byteLength))) {
      throw new ImportError(fileName, `bufferView ${i} lies outside its buffer (bytes up to ${end} of buffer ${String(view.buffer)}): the file is damaged`);
    }
  }
}
