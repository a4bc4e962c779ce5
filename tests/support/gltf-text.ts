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
