#!/usr/bin/env python3
"""Seed inputs for the glTF fuzz target (tests/fuzz/fuzz_gltf.cpp, docs/fuzzing.md).

    fuzz_corpus.py seeds DIR            hand-built .gltf/.glb seeds (committed in
                                        tests/fuzz/corpus/gltf)
    fuzz_corpus.py shared ASSETS DIR    self-contained copies of the shared sample assets
                                        (run time only: they are not copied into the repo)

The target reads from memory, so every seed carries its buffers inside: a data: URI in a
.gltf, the BIN chunk in a .glb. Standard library only.
"""
import base64
import json
import os
import struct
import sys

# A 1x1 PNG, so that image slots keep their shape without a file.
PNG_1X1 = ("iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==")


def data_uri(data):
    return "data:application/octet-stream;base64," + base64.b64encode(data).decode()


def glb(doc, binary):
    """A GLB container: JSON chunk, then the BIN chunk when `binary` is not empty."""
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<I", len(text)) + b"JSON" + text
    if binary:
        chunks += struct.pack("<I", len(binary)) + b"BIN\0" + binary
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks


def as_glb(doc):
    """`doc` with its first buffer moved into the BIN chunk (when it is a data URI)."""
    doc = json.loads(json.dumps(doc))
    buffers = doc.get("buffers", [])
    binary = b""
    if buffers and buffers[0].get("uri", "").startswith("data:"):
        binary = base64.b64decode(buffers[0]["uri"].split(",", 1)[1])
        del buffers[0]["uri"]
    return glb(doc, binary)


def triangle():
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    indices = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    data = positions + indices
    return {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": len(data), "uri": data_uri(data)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
    }


def full():
    """Everything the importer looks at: interleaved attributes, three index types,
    materials with every extension it reads, cameras, lights, a node hierarchy."""
    quad = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
    interleaved = b"".join(struct.pack("<6f", *p, 0, 0, 1) for p in quad)  # POSITION, NORMAL
    uvs = bytes([0, 0, 255, 0, 255, 255, 0, 255])                          # normalised ubyte
    colors = b"".join(struct.pack("<4f", 1, 0, 0, 1) for _ in quad)
    idx8 = bytes([0, 1, 2, 0, 2, 3]) + b"\0\0"
    idx16 = struct.pack("<6H", 0, 1, 2, 0, 2, 3)
    idx32 = struct.pack("<6I", 0, 1, 2, 0, 2, 3)
    parts = [interleaved, uvs, colors, idx8, idx16, idx32]
    data, views, offset = b"", [], 0
    for i, part in enumerate(parts):
        view = {"buffer": 0, "byteOffset": offset, "byteLength": len(part)}
        if i == 0:
            view["byteStride"] = 24
        views.append(view)
        data += part
        offset += len(part)
    accessors = [
        {"bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 4, "type": "VEC3",
         "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 1, "componentType": 5121, "normalized": True, "count": 4, "type": "VEC2"},
        {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC4"},
        {"bufferView": 3, "componentType": 5121, "count": 6, "type": "SCALAR"},
        {"bufferView": 4, "componentType": 5123, "count": 6, "type": "SCALAR"},
        {"bufferView": 5, "componentType": 5125, "count": 6, "type": "SCALAR"},
    ]
    attributes = {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "COLOR_0": 3}
    return {
        "asset": {"version": "2.0", "generator": "snell tools/fuzz_corpus.py"},
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_transmission",
                           "KHR_materials_ior", "KHR_materials_volume"],
        "extensionsRequired": ["KHR_lights_punctual"],
        "scene": 0,
        "scenes": [{"nodes": [0, 4, 5, 6]}, {"nodes": [1]}],
        "nodes": [
            {"name": "root", "children": [1, 2],
             "matrix": [1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1]},
            {"mesh": 0, "translation": [1, 2, 3], "rotation": [0, 0.3826834, 0, 0.9238795],
             "scale": [2, 1, -1]},
            {"mesh": 1, "children": [3]},
            {"camera": 0, "translation": [0, 0, 5]},
            {"camera": 1},
            {"extensions": {"KHR_lights_punctual": {"light": 0}}, "translation": [0, 3, 0]},
            {"extensions": {"KHR_lights_punctual": {"light": 1}},
             "rotation": [-0.7071068, 0, 0, 0.7071068]},
        ],
        "meshes": [
            {"name": "quads", "primitives": [
                {"attributes": attributes, "indices": 4, "material": 0},
                {"attributes": attributes, "indices": 5, "material": 1},
                {"attributes": attributes, "indices": 6, "material": 2, "mode": 4}]},
            {"primitives": [{"attributes": {"POSITION": 0}, "mode": 1},
                            {"attributes": {"POSITION": 0, "NORMAL": 1}}]},
        ],
        "materials": [
            {"name": "red", "pbrMetallicRoughness": {
                "baseColorFactor": [0.8, 0.1, 0.1, 1], "metallicFactor": 0, "roughnessFactor": 0.4,
                "baseColorTexture": {"index": 0}}, "emissiveFactor": [0.1, 0, 0],
             "normalTexture": {"index": 0}, "alphaMode": "BLEND"},
            {"name": "glass", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 1, 0.9, 1],
                                                       "roughnessFactor": 0},
             "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                            "KHR_materials_ior": {"ior": 1.45},
                            "KHR_materials_volume": {"thicknessFactor": 0.1}}},
            {"name": "half", "extensions": {"KHR_materials_transmission": {
                "transmissionFactor": 0.5, "transmissionTexture": {"index": 0}}}},
        ],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987}],
        "images": [{"uri": "data:image/png;base64," + PNG_1X1}],
        "cameras": [
            {"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": 1.5,
                                                    "znear": 0.1, "zfar": 100}},
            {"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1,
                                                      "zfar": 10}},
        ],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "point", "color": [1, 0.9, 0.8], "intensity": 20, "range": 10},
            {"type": "spot", "intensity": 50,
             "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
            {"type": "directional", "intensity": 3}]}},
        "buffers": [{"byteLength": len(data), "uri": data_uri(data)}],
        "bufferViews": views,
        "accessors": accessors,
    }


def write_seeds(folder):
    os.makedirs(folder, exist_ok=True)
    docs = {"triangle": triangle(), "full": full()}
    for name, doc in docs.items():
        with open(os.path.join(folder, name + ".gltf"), "w") as f:
            json.dump(doc, f, indent=1)
        with open(os.path.join(folder, name + ".glb"), "wb") as f:
            f.write(as_glb(doc))


def embed(path):
    """The glTF at `path` with external buffers as data URIs and images as a 1x1 PNG."""
    with open(path) as f:
        doc = json.load(f)
    folder = os.path.dirname(path)
    for buffer in doc.get("buffers", []):
        uri = buffer.get("uri", "")
        if uri and not uri.startswith("data:"):
            with open(os.path.join(folder, uri), "rb") as f:
                buffer["uri"] = data_uri(f.read())
    for image in doc.get("images", []):
        if "uri" in image and not image["uri"].startswith("data:"):
            image["uri"] = "data:image/png;base64," + PNG_1X1
    return doc


def write_shared(assets, folder):
    os.makedirs(folder, exist_ok=True)
    count = 0
    for top, _, files in os.walk(assets):
        for name in sorted(files):
            if not name.endswith(".gltf"):
                continue
            doc = embed(os.path.join(top, name))
            stem = os.path.splitext(name)[0]
            with open(os.path.join(folder, "shared_" + stem + ".gltf"), "w") as f:
                json.dump(doc, f, separators=(",", ":"))
            with open(os.path.join(folder, "shared_" + stem + ".glb"), "wb") as f:
                f.write(as_glb(doc))
            count += 1
    print("fuzz_corpus.py: %d shared assets as .gltf and .glb in %s" % (count, folder))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "seeds":
        write_seeds(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "shared":
        write_shared(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
