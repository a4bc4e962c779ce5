// A .glb made into the .gltf text a tool would write with everything embedded: the JSON with
// its buffers and images as data: URIs (glTF-Transform).
import { WebIO } from '@gltf-transform/core';

/** `glb` as .gltf text, its buffers and images embedded as data: URIs. */
export async function asGltfText(glb: ArrayBuffer): Promise<string> {
  const io = new WebIO();
  const { json, resources } = await io.writeJSON(await io.readBinary(new Uint8Array(glb)));
  for (const r of [...(json.buffers ?? []), ...(json.images ?? [])]) {
    if (r.uri && resources[r.uri]) r.uri = `data:application/octet-stream;base64,${Buffer.from(resources[r.uri]!).toString('base64')}`;
  }
  return JSON.stringify(json);
}

/** `gltfText` (one embedded buffer) rewritten with its last buffer view moved to a second embedded buffer, as some exporters write. */
export function withTwoBuffers(gltfText: string): string {
  const json = JSON.parse(gltfText) as { buffers: { uri: string; byteLength: number }[]; bufferViews: { buffer: number; byteOffset?: number; byteLength: number }[] };
  const bytes = Buffer.from(json.buffers[0]!.uri.replace(/^data:[^,]*,/, ''), 'base64');
  const view = json.bufferViews.at(-1)!;
  const moved = bytes.subarray(view.byteOffset ?? 0, (view.byteOffset ?? 0) + view.byteLength);
  json.buffers.push({ uri: `data:application/octet-stream;base64,${moved.toString('base64')}`, byteLength: moved.length });
  view.buffer = 1;
  view.byteOffset = 0;
  return JSON.stringify(json);
}
