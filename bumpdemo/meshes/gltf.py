"""glTF 2.0 on json and NumPy: .gltf (data URIs or files beside it) and .glb; accessors
with strides, normalised integers and sparse values; TRIANGLES; the node hierarchy;
baseColorTexture, normalTexture (scale, texCoord) and KHR_texture_transform.

Every offset, length and count is checked against what the file holds before an array
is made of it; glTF's v runs down the image, so UVs are flipped into the project's v-up.
"""

from __future__ import annotations

import base64
import binascii
import json
import math
import re
import struct
from typing import Any

import numpy as np

from .limits import MAX_MESH_MEMORY, MAX_NODE_DEPTH, check_bytes, check_memory
from .mesh import EmbeddedImage, MaterialMaps, MeshError, Parts, face_normals, unit_rows
from .source import ModelFiles, sniff

#: componentType → (NumPy little-endian dtype, the divisor of a normalised value).
COMPONENTS = {5120: ("<i1", 127.0), 5121: ("<u1", 255.0), 5122: ("<i2", 32767.0),
              5123: ("<u2", 65535.0), 5125: ("<u4", None), 5126: ("<f4", None)}
WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
MODES = {0: "POINTS", 1: "LINES", 2: "LINE_LOOP", 3: "LINE_STRIP", 4: "TRIANGLES",
         5: "TRIANGLE_STRIP", 6: "TRIANGLE_FAN"}
_GLB_JSON, _GLB_BIN = 0x4E4F534A, 0x004E4942
_DATA_URI = re.compile(r"^data:([^;,]*)(;base64)?,", re.S)
#: The largest JSON part read (its objects cost Python far more than its bytes).
MAX_JSON_BYTES = 64 << 20


class _Doc:
    """A parsed glTF document with checked access to its parts."""

    def __init__(self, files: ModelFiles, doc: dict[str, Any], glb_bin: bytes | None,
                 memory: int) -> None:
        self.files, self.doc, self.glb_bin, self.memory = files, doc, glb_bin, memory
        self.name = files.name
        self._buffers: dict[int, bytes] = {}
        self.notes: list[str] = []

    def fail(self, text: str) -> MeshError:
        return MeshError(f"{self.name}: {text}")

    def item(self, kind: str, index: object) -> dict[str, Any]:
        items = self.doc.get(kind, [])
        if not isinstance(items, list):
            raise self.fail(f"'{kind}' is not a list; fix the file")
        if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < len(items):
            raise self.fail(f"{kind} index {str(index)[:20]} is out of range (it has "
                            f"{len(items)}); fix the file")
        found = items[index]
        if not isinstance(found, dict):
            raise self.fail(f"{kind}[{index}] is not an object; fix the file")
        return found

    def integer(self, obj: dict[str, Any], key: str, what: str, default: int | None = None,
                low: int = 0) -> int:
        value = obj.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise self.fail(f"{what}.{key} must be a whole number >= {low}, not "
                            f"{str(value)[:20]}; fix the file")
        return value

    def buffer(self, index: int) -> bytes:
        if index in self._buffers:
            return self._buffers[index]
        b = self.item("buffers", index)
        length = self.integer(b, "byteLength", f"buffers[{index}]", low=1)
        check_bytes(self.name, f"buffer {index}", length, self.memory)
        uri = b.get("uri")
        if uri is None:
            if self.glb_bin is None or index != 0:
                raise self.fail(f"buffer {index} has no uri and there is no GLB binary chunk")
            data = self.glb_bin
        elif not isinstance(uri, str):
            raise self.fail(f"buffer {index}'s uri is not text; fix the file")
        elif uri.startswith("data:"):
            data = self.data_uri(uri, f"buffer {index}")
        else:
            data = self.files.read(uri, f"buffer {index}")
        if len(data) < length:
            raise self.fail(f"buffer {index} holds {len(data)} bytes, fewer than its "
                            f"byteLength {length}; the file is cut short or wrong")
        self._buffers[index] = data[:length]
        return self._buffers[index]

    def data_uri(self, uri: str, what: str) -> bytes:
        match = _DATA_URI.match(uri[:200])
        if match is None or not match.group(2):
            raise self.fail(f"{what}: a data URI must be base64 (data:...;base64,...)")
        body = uri[match.end():]
        if 3 * (len(body) // 4) > self.files.limit:
            raise self.fail(f"{what}: its data URI is above the {self.files.limit}-byte limit")
        try:
            return base64.b64decode(body, validate=True)
        except (binascii.Error, ValueError):
            raise self.fail(f"{what}: its data URI is not valid base64; export the "
                            "model again") from None

    def view(self, index: int) -> tuple[bytes, int, int, int | None]:
        """(buffer, start, length, byteStride) of a buffer view, checked."""
        v = self.item("bufferViews", index)
        what = f"bufferViews[{index}]"
        data = self.buffer(self.integer(v, "buffer", what))
        start = self.integer(v, "byteOffset", what, 0)
        length = self.integer(v, "byteLength", what, low=1)
        if start + length > len(data):
            raise self.fail(f"buffer view {index} (bytes {start} to {start + length}) runs "
                            f"past the end of its buffer ({len(data)} bytes); fix the file")
        stride = v.get("byteStride")
        if stride is not None:
            stride = self.integer(v, "byteStride", what, low=4)
            if stride > 252 or stride % 4:
                raise self.fail(f"buffer view {index}: byteStride {stride} must be a "
                                "multiple of 4 from 4 to 252")
        return data, start, length, stride

    def _strided(self, view_index: int, offset: int, count: int, dtype: str, width: int,
                 what: str) -> np.ndarray:
        data, start, length, stride = self.view(view_index)
        size = np.dtype(dtype).itemsize
        element = size * width
        step = element if stride is None else stride
        if stride is not None and stride < element:
            raise self.fail(f"{what}: byteStride {stride} is less than an element "
                            f"({element} bytes)")
        if offset % size:
            raise self.fail(f"{what}: byteOffset {offset} is not a multiple of its "
                            f"component size {size}")
        need = offset + step * (count - 1) + element
        if need > length:
            raise self.fail(f"{what}: {count} elements need {need} bytes of its buffer "
                            f"view, which has {length}; fix the file")
        check_bytes(self.name, what, count * width * 8, self.memory)
        a = np.ndarray((count, width), dtype, buffer=data, offset=start + offset,
                       strides=(step, size))
        with np.errstate(invalid="ignore"):  # a signalling NaN: refused by the value checks
            return a.astype(np.float64) if dtype != "<u4" else a.astype(np.int64)

    def accessor(self, index: int, types: tuple[str, ...], what: str,
                 integers_only: bool = False) -> np.ndarray:
        """Accessor ``index`` as (count, width) float64 (int64 for uint32), normalised
        and with its sparse values applied."""
        a = self.item("accessors", index)
        label = f"{what} (accessor {index})"
        kind = a.get("type")
        if kind not in types:
            raise self.fail(f"{label} must be {' or '.join(types)}, not {str(kind)[:20]}")
        component = a.get("componentType")
        if not isinstance(component, int) or isinstance(component, bool) \
                or component not in COMPONENTS:
            raise self.fail(f"{label}: componentType {str(component)[:20]} is not one of "
                            "glTF's")
        if integers_only and component not in (5121, 5123, 5125):
            raise self.fail(f"{label}: indices must be unsigned bytes, shorts or ints")
        dtype, divisor = COMPONENTS[component]
        width = WIDTHS[kind]
        count = self.integer(a, "count", label, low=1)
        check_bytes(self.name, label, count * width * 8, self.memory)
        if "bufferView" in a:
            values = self._strided(self.integer(a, "bufferView", label),
                                   self.integer(a, "byteOffset", label, 0), count, dtype,
                                   width, label)
        else:
            values = np.zeros((count, width), np.int64 if dtype == "<u4" else np.float64)
        sparse = a.get("sparse")
        if sparse is not None:
            values = self._sparse(sparse, values, dtype, width, label)
        if a.get("normalized") and divisor is not None and not integers_only:
            values = np.maximum(values / divisor, -1.0)
        elif dtype != "<f4" and not integers_only:
            values = values.astype(np.float64)
        return values

    def _sparse(self, sparse: object, values: np.ndarray, dtype: str, width: int,
                label: str) -> np.ndarray:
        if not isinstance(sparse, dict) or not isinstance(sparse.get("indices"), dict) \
                or not isinstance(sparse.get("values"), dict):
            raise self.fail(f"{label}: sparse needs indices and values objects")
        count = self.integer(sparse, "count", f"{label}.sparse", low=1)
        if count > len(values):
            raise self.fail(f"{label}: sparse count {count} is above the accessor's count "
                            f"{len(values)}")
        ind, val = sparse["indices"], sparse["values"]
        component = ind.get("componentType")
        if component not in (5121, 5123, 5125) or isinstance(component, bool):
            raise self.fail(f"{label}: sparse indices must be unsigned bytes, shorts or ints")
        where = self._strided(self.integer(ind, "bufferView", f"{label}.sparse.indices"),
                              self.integer(ind, "byteOffset", f"{label}.sparse.indices", 0),
                              count, COMPONENTS[component][0], 1, f"{label} sparse indices")
        where = where[:, 0].astype(np.int64)
        if where.min() < 0 or where.max() >= len(values):
            raise self.fail(f"{label}: a sparse index is outside its {len(values)} elements")
        new = self._strided(self.integer(val, "bufferView", f"{label}.sparse.values"),
                            self.integer(val, "byteOffset", f"{label}.sparse.values", 0),
                            count, dtype, width, f"{label} sparse values")
        out = values.copy()
        out[where] = new
        return out

    def image(self, texture_index: object, what: str) -> EmbeddedImage | None:
        texture = self.item("textures", texture_index)
        source = texture.get("source")
        if source is None:
            self.notes.append(f"{self.name}: {what} has no PNG/JPEG source (an extension's "
                              "image format); it is ignored")
            return None
        image = self.item("images", source)
        label = f"{self.name}: image {source}"
        if "uri" in image:
            uri = image["uri"]
            if not isinstance(uri, str):
                raise self.fail(f"image {source}'s uri is not text")
            if uri.startswith("data:"):
                return EmbeddedImage(label, self.data_uri(uri, f"image {source}"),
                                     uri[5:uri.find(";")] if ";" in uri[:80] else "")
            self.files.resolve(uri, f"image {source}")
            return EmbeddedImage(f"{label} ({uri[:60]})", self.files.read(uri, f"image {source}"),
                                 str(image.get("mimeType", "")))
        if "bufferView" in image:
            data, start, length, _ = self.view(self.integer(image, "bufferView",
                                                            f"images[{source}]"))
            return EmbeddedImage(label, data[start:start + length],
                                 str(image.get("mimeType", "")))
        raise self.fail(f"image {source} has neither a uri nor a bufferView")


def _parse_json(name: str, text: bytes) -> dict[str, Any]:
    if len(text) > MAX_JSON_BYTES:
        raise MeshError(f"{name}: its JSON is {len(text)} bytes, above the {MAX_JSON_BYTES}-"
                        "byte limit; keep the data in buffers (.bin or .glb)")
    try:
        doc = json.loads(text.decode("utf-8"))
    except UnicodeDecodeError:
        raise MeshError(f"{name}: is not UTF-8 JSON, so not a glTF file") from None
    except RecursionError:
        raise MeshError(f"{name}: its JSON nests too deeply; it is not a glTF file") from None
    except ValueError as exc:
        raise MeshError(f"{name}: is not valid JSON ({str(exc)[:60]}); not a glTF file") \
            from None
    if not isinstance(doc, dict) or not isinstance(doc.get("asset"), dict):
        raise MeshError(f"{name}: has no glTF 'asset' object, so it is not a glTF file")
    version = str(doc["asset"].get("version", ""))
    if not version.startswith("2."):
        raise MeshError(f"{name}: is glTF {version[:10] or '(no version)'}; only glTF 2.0 "
                        "is read (convert it, e.g. with Blender)")
    required = doc.get("extensionsRequired", [])
    if isinstance(required, list) and [x for x in required if x != "KHR_texture_transform"]:
        raise MeshError(f"{name}: requires the extensions {', '.join(map(str, required))[:80]},"
                        " which are not read; export it without them")
    return doc


def _glb(name: str, data: bytes) -> tuple[bytes, bytes | None]:
    """The JSON and binary chunks of a .glb."""
    if len(data) < 20:
        raise MeshError(f"{name}: is too short for a binary glTF (.glb)")
    magic, version, length = struct.unpack_from("<4sII", data)
    if version != 2:
        raise MeshError(f"{name}: is binary glTF version {version}; only 2 is read")
    if length > len(data):
        raise MeshError(f"{name}: its header says {length} bytes, the file has {len(data)}; "
                        "it is cut short")
    pos, chunks = 12, []
    while pos + 8 <= length:
        size, kind = struct.unpack_from("<II", data, pos)
        if pos + 8 + size > length:
            raise MeshError(f"{name}: a chunk runs past the end of the file; it is cut short")
        chunks.append((kind, data[pos + 8:pos + 8 + size]))
        pos += 8 + size + (-size % 4 if pos + 8 + size < length else 0)
    if not chunks or chunks[0][0] != _GLB_JSON:
        raise MeshError(f"{name}: a binary glTF must begin with its JSON chunk")
    binary = chunks[1][1] if len(chunks) > 1 and chunks[1][0] == _GLB_BIN else None
    return chunks[0][1], binary


def _node_matrix(d: _Doc, node: dict[str, Any], index: int) -> np.ndarray:
    def numbers(key: str, n: int, default: list[float]) -> np.ndarray:
        value = node.get(key, default)
        if not isinstance(value, list) or len(value) != n or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                for x in value):
            raise d.fail(f"node {index}: {key} must be {n} finite numbers")
        return np.array(value, np.float64)

    if "matrix" in node:
        return numbers("matrix", 16, []).reshape(4, 4).T  # column-major in the file
    with np.errstate(all="ignore"):
        return _trs(numbers("translation", 3, [0, 0, 0]), numbers("rotation", 4, [0, 0, 0, 1]),
                    numbers("scale", 3, [1, 1, 1]))


def _trs(t: np.ndarray, q: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The matrix of translation ``t``, unit quaternion ``q`` (x, y, z, w) and scale ``s``."""
    norm = float(np.linalg.norm(q))
    x, y, z, w = q / norm if np.isfinite(norm) and norm > 0 else (0.0, 0.0, 0.0, 1.0)
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = r * s
    m[:3, 3] = t
    return m


def _instances(d: _Doc) -> list[tuple[int, np.ndarray]]:
    """(mesh index, world matrix) of every mesh the default scene shows."""
    scenes = d.doc.get("scenes")
    if scenes:
        scene = d.item("scenes", d.doc.get("scene", 0))
        roots = scene.get("nodes", [])
    else:
        nodes = d.doc.get("nodes", [])
        children = {c for n in nodes if isinstance(n, dict) for c in n.get("children", [])
                    if isinstance(c, int)}
        roots = [k for k in range(len(nodes)) if k not in children]
        if not nodes:  # no nodes at all: every mesh, untransformed
            return [(k, np.eye(4)) for k in range(len(d.doc.get("meshes", [])))]
    if not isinstance(roots, list):
        raise d.fail("a scene's nodes must be a list")
    found: list[tuple[int, np.ndarray]] = []
    stack = [(r, np.eye(4), ()) for r in reversed(roots)]
    visits = 0
    while stack:
        index, parent, path = stack.pop()
        visits += 1
        if index in path or len(path) >= MAX_NODE_DEPTH or visits > 1 << 20:
            raise d.fail(f"the node hierarchy loops or nests deeper than {MAX_NODE_DEPTH} "
                         "(at node " + str(index)[:20] + "); fix the file")
        node = d.item("nodes", index)
        world = parent @ _node_matrix(d, node, index)
        if "mesh" in node:
            found.append((d.integer(node, "mesh", f"nodes[{index}]"), world))
        children = node.get("children", [])
        if not isinstance(children, list):
            raise d.fail(f"node {index}: children must be a list")
        stack.extend((c, world, path + (index,)) for c in reversed(children))
    return found


def _texture_info(d: _Doc, info: object, what: str) -> dict[str, Any] | None:
    if info is None:
        return None
    if not isinstance(info, dict) or "index" not in info:
        raise d.fail(f"{what} needs a texture index")
    return info


def _uv_transform(d: _Doc, info: dict[str, Any] | None) -> tuple[np.ndarray | None, int | None]:
    """KHR_texture_transform's 3×3 matrix (glTF UV space) and texCoord override."""
    if info is None:
        return None, None
    ext = info.get("extensions", {})
    t = ext.get("KHR_texture_transform") if isinstance(ext, dict) else None
    if not isinstance(t, dict):
        return None, None
    try:
        ox, oy = (float(x) for x in t.get("offset", [0, 0]))
        sx, sy = (float(x) for x in t.get("scale", [1, 1]))
        r = float(t.get("rotation", 0))
    except (TypeError, ValueError):
        raise d.fail("KHR_texture_transform needs numbers (offset, rotation, scale)") from None
    if not all(math.isfinite(v) for v in (ox, oy, sx, sy, r)):
        raise d.fail("KHR_texture_transform's numbers must be finite")
    c, s = math.cos(r), math.sin(r)
    m = np.array([[1, 0, ox], [0, 1, oy], [0, 0, 1]]) @ np.array(
        [[c, s, 0], [-s, c, 0], [0, 0, 1]]) @ np.diag([sx, sy, 1.0])
    texcoord = t.get("texCoord")
    return m, texcoord if isinstance(texcoord, int) and not isinstance(texcoord, bool) else None


def _material(d: _Doc, index: int | None) -> tuple[MaterialMaps, int, np.ndarray | None]:
    """The maps, the UV set they use and the UV transform of material ``index``."""
    if index is None:
        return MaterialMaps(), 0, None
    m = d.item("materials", index)
    pbr = m.get("pbrMetallicRoughness", {})
    base = _texture_info(d, pbr.get("baseColorTexture") if isinstance(pbr, dict) else None,
                         "baseColorTexture")
    normal = _texture_info(d, m.get("normalTexture"), "normalTexture")
    # The UV set and transform follow the normal map (its tangents), else the colour.
    lead = normal or base
    transform, override = _uv_transform(d, lead)
    texcoord = override if override is not None else (lead or {}).get("texCoord", 0)
    if not isinstance(texcoord, int) or isinstance(texcoord, bool) or texcoord < 0:
        raise d.fail(f"material {index}: texCoord must be a whole number >= 0")
    if base is not None and normal is not None:
        other, other_set = _uv_transform(d, base)
        same = (other is None) == (transform is None) and (
            other is None or np.allclose(other, transform))
        if not same or (other_set if other_set is not None else base.get("texCoord", 0)) \
                != texcoord:
            d.notes.append(f"{d.name}: material {index}'s colour texture uses other texture "
                           "coordinates than its normal map; the normal map's are used")
    scale = normal.get("scale", 1.0) if normal else 1.0
    if isinstance(scale, bool) or not isinstance(scale, (int, float)) or not math.isfinite(scale):
        raise d.fail(f"material {index}: normalTexture.scale must be a finite number")
    maps = MaterialMaps(
        base_color=d.image(base["index"], "baseColorTexture") if base else None,
        normal=d.image(normal["index"], "normalTexture") if normal else None,
        normal_scale=float(scale), texcoord=texcoord)
    return maps, texcoord, transform


def _primitive(d: _Doc, prim: dict[str, Any], label: str, world: np.ndarray
               ) -> tuple[dict[str, np.ndarray | None], int | None]:
    mode = prim.get("mode", 4)
    if mode != 4 or isinstance(mode, bool):
        shown = MODES.get(mode, mode) if isinstance(mode, int) else mode
        raise d.fail(f"{label} has mode {str(shown)[:20]}; only TRIANGLES are "
                     "drawn (export the model as triangles)")
    attributes = prim.get("attributes")
    if not isinstance(attributes, dict) or "POSITION" not in attributes:
        raise d.fail(f"{label} has no POSITION attribute")
    material = prim.get("material")
    maps, texcoord, transform = _material(d, material)
    p = d.accessor(attributes["POSITION"], ("VEC3",), f"{label} POSITION")
    count = len(p)
    if not np.isfinite(p).all():
        raise d.fail(f"{label}: its positions hold NaN or infinite values; fix the model")

    def attribute(key: str, types: tuple[str, ...]) -> np.ndarray | None:
        if key not in attributes:
            return None
        a = d.accessor(attributes[key], types, f"{label} {key}")
        if len(a) != count:
            raise d.fail(f"{label}: {key} has {len(a)} elements, POSITION {count}")
        if not np.isfinite(a).all():
            raise d.fail(f"{label}: its {key} holds NaN or infinite values; fix the model")
        return a

    n = attribute("NORMAL", ("VEC3",))
    t = attribute("TANGENT", ("VEC4",))
    uv = attribute(f"TEXCOORD_{texcoord}", ("VEC2",))
    if uv is None and texcoord != 0 and "TEXCOORD_0" in attributes:
        d.notes.append(f"{d.name}: {label} has no TEXCOORD_{texcoord}, which its material "
                       "names; TEXCOORD_0 is used")
        uv = attribute("TEXCOORD_0", ("VEC2",))
    if "indices" in prim:
        idx = d.accessor(prim["indices"], ("SCALAR",), f"{label} indices", integers_only=True)
        idx = idx.reshape(-1).astype(np.int64)
        if idx.size and (idx.min() < 0 or idx.max() >= count):
            raise d.fail(f"{label}: an index ({int(idx.max())}) is outside its {count} "
                         "vertices; fix the file")
    else:
        idx = np.arange(count, dtype=np.int64)
    if len(idx) % 3:
        raise d.fail(f"{label}: {len(idx)} indices are not whole triangles")
    tri = idx.reshape(-1, 3)
    check_memory(d.name, count, len(tri), d.memory)
    if uv is not None and transform is not None:
        uv = (np.c_[uv, np.ones(len(uv))] @ transform.T)[:, :2]
    if uv is not None:
        uv = np.c_[uv[:, 0], 1.0 - uv[:, 1]]  # glTF's v runs down the image
    if n is None:  # glTF asks for flat normals: one vertex per corner
        corner = tri.reshape(-1)
        p, uv, t = p[corner], None if uv is None else uv[corner], None
        tri = np.arange(len(corner), dtype=np.int64).reshape(-1, 3)
        n = np.repeat(unit_rows(face_normals(p, tri)), 3, axis=0)
        d.notes.append(f"{d.name}: {label} has no normals; computed flat ones (as glTF asks)")
    linear = world[:3, :3]
    with np.errstate(all="ignore"):
        det = np.linalg.det(linear) if np.isfinite(world).all() else np.nan
        if not np.isfinite(det) or det == 0 or not np.isfinite(1 / det):
            raise d.fail(f"{label}: its node's transform is singular or not finite; fix "
                         "the node's matrix, rotation or scale")
        p = p @ linear.T + world[:3, 3]
        n = unit_rows(n @ np.linalg.inv(linear))  # the inverse transpose, row-wise
        if t is not None:
            t = np.c_[unit_rows(t[:, :3] @ linear.T), np.where(t[:, 3] < 0, -1.0, 1.0)
                      * (-1.0 if det < 0 else 1.0)]
    if not all(np.isfinite(a).all() for a in (p, n) + (() if t is None else (t,))):
        raise d.fail(f"{label}: its node's transform takes the positions beyond floating "
                     "point; fix the transform")
    mirrored = det < 0
    if mirrored:  # a mirroring transform turns the winding round
        tri = tri[:, [0, 2, 1]]
    return dict(positions=p, normals=n, uvs=uv, tangents=t, indices=tri,
                maps=maps), material  # type: ignore[dict-item]


def read_gltf(files: ModelFiles, binary: bool, memory: int = MAX_MESH_MEMORY) -> Parts:
    """The parts of the glTF 2.0 file ``files.path`` (see the module docstring)."""
    name = files.name
    data = files.read_model()
    kind = sniff(data)
    if binary and kind != "a binary glTF (.glb)":
        raise MeshError(f"{name}: is {kind or 'not a binary glTF'}, not a .glb; give it "
                        "its own extension")
    if not binary and kind != "a JSON glTF (.gltf)":
        raise MeshError(f"{name}: is {kind or 'not JSON'}, not a .gltf; give it its own "
                        "extension")
    text, glb_bin = _glb(name, data) if binary else (data, None)
    d = _Doc(files, _parse_json(name, text), glb_bin, memory)
    pieces: list[dict[str, Any]] = []
    materials: list[int | None] = []
    for mesh_index, world in _instances(d):
        mesh = d.item("meshes", mesh_index)
        prims = mesh.get("primitives")
        if not isinstance(prims, list) or not prims:
            raise d.fail(f"mesh {mesh_index} has no primitives")
        for k, prim in enumerate(prims):
            if not isinstance(prim, dict):
                raise d.fail(f"mesh {mesh_index} primitive {k} is not an object")
            piece, material = _primitive(d, prim, f"mesh {mesh_index} primitive {k}", world)
            pieces.append(piece)
            materials.append(material)
    if not pieces:
        raise d.fail("its scene shows no mesh, so there is nothing to draw")
    return _merge(d, pieces, materials)


def _merge(d: _Doc, pieces: list[dict[str, Any]], materials: list[int | None]) -> Parts:
    """One mesh of every primitive instance; the first textured material's maps."""
    total_v = sum(len(p["positions"]) for p in pieces)
    check_memory(d.name, total_v, sum(len(p["indices"]) for p in pieces), d.memory)
    offsets = np.cumsum([0] + [len(p["positions"]) for p in pieces])
    indices = np.concatenate([p["indices"] + o for p, o in zip(pieces, offsets[:-1], strict=True)])
    has_uv = [p["uvs"] is not None for p in pieces]
    uvs = None
    if any(has_uv):
        uvs = np.concatenate([p["uvs"] if p["uvs"] is not None else
                              np.zeros((len(p["positions"]), 2)) for p in pieces])
        if not all(has_uv):
            d.notes.append(f"{d.name}: some primitives have no texture coordinates; "
                           "they get (0, 0)")
    else:
        d.notes.append(f"{d.name}: has no texture coordinates (the maps and tangents that "
                       "need them are left out)")
    tangents = None
    if all(p["tangents"] is not None for p in pieces):
        tangents = np.concatenate([p["tangents"] for p in pieces])
    elif any(p["tangents"] is not None for p in pieces):
        d.notes.append(f"{d.name}: only some primitives have TANGENT; MikkTSpace makes "
                       "them all")
    textured = [(p["maps"], m) for p, m in zip(pieces, materials, strict=True) if p["maps"].names()]
    maps = textured[0][0] if textured else MaterialMaps()
    if len({m for _, m in textured}) > 1:
        d.notes.append(f"{d.name}: {len({m for _, m in textured})} materials have maps; "
                       f"those of material {textured[0][1]} are shown on the whole mesh")
    return Parts(np.concatenate([p["positions"] for p in pieces]),
                 np.concatenate([p["normals"] for p in pieces]), uvs, tangents, indices,
                 maps, d.notes)
