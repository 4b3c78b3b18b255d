"""glTF 2.0 files built for the tests with pygltflib, each with the darts scene that means the
same, written independently (OBJ meshes, darts transforms, principled materials), so that
rendering both tests the importer's reading of glTF's conventions: node matrices and TRS,
the camera's frame, texture coordinates running down the image, sRGB base colours and
linear metallic-roughness channels, KHR_lights_punctual units and cones, instancing."""
import json
import math
import os
import struct
import zlib

import numpy as np
import pygltflib as g


def png_bytes(rgba):
    """An 8-bit RGBA PNG of an (h, w, 4) uint8 array."""
    h, w, _ = rgba.shape
    raw = b"".join(b"\x00" + rgba[y].tobytes() for y in range(h))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def uv_sphere(n=16):
    """A unit sphere: positions (= normals), uvs (glTF's: v down from the north pole), indices."""
    pos, uv = [], []
    for i in range(n + 1):
        th = math.pi * i / n
        for j in range(2 * n + 1):
            ph = 2 * math.pi * j / (2 * n)
            pos.append((math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph)))
            uv.append((j / (2 * n), i / n))
    idx = []
    for i in range(n):
        for j in range(2 * n):
            a, b = i * (2 * n + 1) + j, (i + 1) * (2 * n + 1) + j
            idx += [a, b, b + 1, a, b + 1, a + 1]
    return np.array(pos, np.float32), np.array(uv, np.float32), np.array(idx, np.uint32)


def quad(size):
    """A square of side `size` in y = 0 facing +y, with uvs over [0, 2]^2 (the texture repeats)."""
    s = size / 2
    pos = np.array([(-s, 0, s), (s, 0, s), (s, 0, -s), (-s, 0, -s)], np.float32)
    uv = np.array([(0, 2), (2, 2), (2, 0), (0, 0)], np.float32)
    return pos, uv, np.array([0, 1, 2, 0, 2, 3], np.uint32)


class Builder:
    """Accumulates one buffer and the accessors, meshes, nodes, materials of a glTF file."""

    def __init__(self):
        self.gltf = g.GLTF2(asset=g.Asset(version="2.0"), scenes=[g.Scene(nodes=[])], scene=0)
        self.blob = bytearray()

    def _view(self, data, target=None):
        while len(self.blob) % 4:
            self.blob += b"\x00"
        self.gltf.bufferViews.append(g.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=len(data), target=target))
        self.blob += data
        return len(self.gltf.bufferViews) - 1

    def accessor(self, array, kind, component=g.FLOAT, target=g.ARRAY_BUFFER, bounds=False):
        view = self._view(array.tobytes(), target)
        acc = g.Accessor(bufferView=view, componentType=component, count=len(array), type=kind)
        if bounds:
            acc.min = [float(x) for x in array.min(axis=0)]
            acc.max = [float(x) for x in array.max(axis=0)]
        self.gltf.accessors.append(acc)
        return len(self.gltf.accessors) - 1

    def mesh(self, pos, uv, idx, material, normals=None):
        attrs = g.Attributes(POSITION=self.accessor(pos, g.VEC3, bounds=True), TEXCOORD_0=self.accessor(uv, g.VEC2))
        if normals is not None:
            attrs.NORMAL = self.accessor(normals, g.VEC3)
        ind = self.accessor(idx, g.SCALAR, g.UNSIGNED_INT, g.ELEMENT_ARRAY_BUFFER)
        self.gltf.meshes.append(g.Mesh(primitives=[g.Primitive(attributes=attrs, indices=ind, material=material)]))
        return len(self.gltf.meshes) - 1

    def image_texture(self, rgba, sampler=None):
        view = self._view(png_bytes(rgba))
        self.gltf.images.append(g.Image(bufferView=view, mimeType="image/png"))
        self.gltf.textures.append(g.Texture(source=len(self.gltf.images) - 1, sampler=sampler))
        return len(self.gltf.textures) - 1

    def node(self, root=True, **kw):
        self.gltf.nodes.append(g.Node(**kw))
        i = len(self.gltf.nodes) - 1
        if root:
            self.gltf.scenes[0].nodes.append(i)
        return i

    def save(self, path):
        self.gltf.buffers = [g.Buffer(byteLength=len(self.blob))]
        self.gltf.set_binary_blob(bytes(self.blob))
        if path.endswith(".glb"):
            self.gltf.save_binary(path)
        else:  # a .gltf with its buffer in a file beside it
            binary = os.path.splitext(path)[0] + ".bin"
            with open(binary, "wb") as f:
                f.write(self.blob)
            self.gltf.buffers[0].uri = os.path.basename(binary)
            self.gltf._glb_data = None
            self.gltf.save_json(path)


def quat(axis, degrees):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    h = math.radians(degrees) / 2
    return [*(a * math.sin(h)), math.cos(h)]


def trs_matrix(t=(0, 0, 0), r=(0, 0, 0, 1), s=(1, 1, 1)):
    x, y, z, w = r
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    M = np.eye(4)
    M[:3, :3] = R @ np.diag(s)
    M[:3, 3] = t
    return M


def write_obj(path, pos, uv, idx, normals=None):
    """The mesh as OBJ, with uvs turned to OBJ's (v up the image): v' = 1 - v."""
    with open(path, "w") as f:
        for p in pos:
            f.write("v %.9g %.9g %.9g\n" % tuple(p))
        for t in uv:
            f.write("vt %.9g %.9g\n" % (t[0], 1 - t[1]))
        for n in normals if normals is not None else []:
            f.write("vn %.9g %.9g %.9g\n" % tuple(n))
        for a, b, c in idx.reshape(-1, 3) + 1:
            if normals is None:
                f.write("f %d/%d %d/%d %d/%d\n" % (a, a, b, b, c, c))
            else:
                f.write("f %d/%d/%d %d/%d/%d %d/%d/%d\n" % (a, a, a, b, b, b, c, c, c))


def checker_rgba(n=8, size=64):
    """A checker of a warm and a cool colour, with one marked corner (so a flipped v shows)."""
    y, x = np.mgrid[0:size, 0:size]
    c = ((x * n // size + y * n // size) % 2).astype(bool)
    img = np.zeros((size, size, 4), np.uint8)
    img[c] = (230, 180, 60, 255)
    img[~c] = (40, 90, 200, 255)
    img[: size // 4, : size // 4] = (250, 250, 250, 255)  # top-left quarter: glTF's uv (0, 0)
    return img


def metal_rough_rgba(size=32):
    """G (roughness) rises left to right, B (metallic) is 1 in the top half."""
    img = np.zeros((size, size, 4), np.uint8)
    img[..., 1] = np.linspace(40, 250, size).astype(np.uint8)[None, :]
    img[: size // 2, :, 2] = 255
    img[..., 3] = 255
    return img


def showcase(tmp, ext=".glb"):
    """A textured floor, two copies of a sphere (one mesh, two nodes, under a parent with TRS),
    a metallic-roughness-textured sphere, a point and a spot light, a camera under a rotated
    node. Returns (glTF path, darts scene dict)."""
    b = Builder()
    gl = b.gltf
    gl.extensionsUsed = ["KHR_lights_punctual"]
    checker = b.image_texture(checker_rgba())
    mr = b.image_texture(metal_rough_rgba())
    gl.materials = [
        g.Material(name="floor", pbrMetallicRoughness=g.PbrMetallicRoughness(
            baseColorTexture=g.TextureInfo(index=checker), baseColorFactor=[0.9, 0.9, 0.9, 1],
            metallicFactor=0.0, roughnessFactor=0.7)),
        g.Material(name="red", pbrMetallicRoughness=g.PbrMetallicRoughness(
            baseColorFactor=[0.8, 0.25, 0.2, 1], metallicFactor=0.0, roughnessFactor=0.35)),
        g.Material(name="textured", pbrMetallicRoughness=g.PbrMetallicRoughness(
            baseColorFactor=[0.9, 0.8, 0.6, 1], metallicFactor=1.0, roughnessFactor=0.9,
            metallicRoughnessTexture=g.TextureInfo(index=mr))),
    ]
    fp, fu, fi = quad(6)
    sp, su, si = uv_sphere()
    floor = b.mesh(fp, fu, fi, 0)
    ball = b.mesh(sp, su, si, 1, normals=sp)
    ball2 = b.mesh(sp, su, si, 2, normals=sp)
    b.node(mesh=floor)
    # A parent turned 30 degrees about y and moved; two children share the red ball's mesh.
    pr = quat([0, 1, 0], 30)
    c1 = b.node(root=False, mesh=ball, translation=[-0.8, 0.5, 0], scale=[0.5, 0.5, 0.5])
    c2 = b.node(root=False, mesh=ball, matrix=list(trs_matrix((0.7, 0.35, 0.3), quat([1, 0, 0], 40), (0.35, 0.35, 0.35)).T.flatten()))
    b.node(children=[c1, c2], translation=[0.2, 0, -0.3], rotation=pr)
    b.node(mesh=ball2, translation=[0.1, 0.4, 0.9], scale=[0.4, 0.4, 0.4], rotation=quat([0, 0, 1], 90))
    # Lights: a point (candela) and a spot aimed down (a node's -z), turned by its rotation.
    lights = [{"type": "point", "color": [1.0, 0.9, 0.8], "intensity": 6.0},
              {"type": "spot", "color": [0.6, 0.8, 1.0], "intensity": 14.0,
               "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.6}}]
    gl.extensions = {"KHR_lights_punctual": {"lights": lights}}
    b.node(translation=[1.5, 3.0, 1.5], extensions={"KHR_lights_punctual": {"light": 0}})
    spot_q = quat([1, 0, 0], -90)  # -z turned to -y: straight down
    b.node(translation=[-0.6, 2.5, 0.0], rotation=spot_q, extensions={"KHR_lights_punctual": {"light": 1}})
    # The camera: a node looking down its -z, placed by a parent's translation and its own rotation.
    gl.cameras = [g.Camera(type="perspective", perspective=g.Perspective(yfov=math.radians(40), aspectRatio=4 / 3, znear=0.01))]
    cam_r = quat([1, 0, 0], -25)
    cam = b.node(root=False, camera=0, rotation=cam_r)
    b.node(children=[cam], translation=[0.2, 2.2, 4.2])
    path = os.path.join(tmp, "showcase" + ext)
    b.save(path)

    # The same scene in darts JSON, from the same numbers.
    write_obj(os.path.join(tmp, "floor.obj"), fp, fu, fi)
    write_obj(os.path.join(tmp, "ball.obj"), sp, su, si, normals=sp)
    checker_png = os.path.join(tmp, "checker.png")
    with open(checker_png, "wb") as f:
        f.write(png_bytes(checker_rgba()))
    mrimg = metal_rough_rgba()
    for name, channel in (("g", 1), ("b", 2)):
        grey = np.repeat(mrimg[..., channel:channel + 1], 3, axis=2)
        grey = np.concatenate([grey, np.full_like(grey[..., :1], 255)], axis=2)
        with open(os.path.join(tmp, "mr_%s.png" % name), "wb") as f:
            f.write(png_bytes(grey))

    def mat_json(M):
        return {"matrix": [float(x) for x in M.flatten()]}
    parent = trs_matrix((0.2, 0, -0.3), pr)
    M1 = parent @ trs_matrix((-0.8, 0.5, 0), s=(0.5, 0.5, 0.5))
    M2 = parent @ trs_matrix((0.7, 0.35, 0.3), quat([1, 0, 0], 40), (0.35, 0.35, 0.35))
    M3 = trs_matrix((0.1, 0.4, 0.9), quat([0, 0, 1], 90), (0.4, 0.4, 0.4))
    red = {"type": "principled", "base_color": [0.8, 0.25, 0.2], "metallic": 0, "roughness": 0.35}
    textured = {"type": "principled", "base_color": [0.9, 0.8, 0.6],
                "metallic": {"type": "image", "filename": "mr_b.png", "raw": True},
                "roughness": {"type": "image", "filename": "mr_g.png", "raw": True, "scale": 0.9}}
    floor_mat = {"type": "principled", "metallic": 0, "roughness": 0.7,
                 "base_color": {"type": "image", "filename": "checker.png", "scale": 0.9}}
    camM = trs_matrix((0.2, 2.2, 4.2)) @ trs_matrix(r=cam_r)
    frm = camM[:3, 3]
    at = frm + camM[:3, :3] @ np.array([0, 0, -1.0])
    up = camM[:3, :3] @ np.array([0, 1.0, 0])
    spotM = trs_matrix(r=spot_q)
    darts = {
        "camera": {"type": "perspective", "vfov": 40, "resolution": [960, 720],
                   "transform": {"from": list(frm), "at": list(at), "up": list(up)}},
        "integrator": {"type": "path_tracer_mis"},
        "sampler": {"type": "sobol", "samples": 64},
        "surfaces": [
            {"type": "mesh", "filename": "floor.obj", "material": floor_mat},
            {"type": "mesh", "filename": "ball.obj", "material": red, "transform": mat_json(M1)},
            {"type": "mesh", "filename": "ball.obj", "material": red, "transform": mat_json(M2)},
            {"type": "mesh", "filename": "ball.obj", "material": textured, "transform": mat_json(M3)},
            {"type": "point_light", "position": [1.5, 3.0, 1.5], "intensity": [6.0, 5.4, 4.8]},
            {"type": "spot_light", "position": [-0.6, 2.5, 0.0], "direction": list(spotM[:3, :3] @ np.array([0, 0, -1.0])),
             "intensity": [0.6 * 14, 0.8 * 14, 14.0], "cutoff_angle": math.degrees(0.6), "cutoff_blur": 0.5},
        ],
    }
    with open(os.path.join(tmp, "showcase.json"), "w") as f:
        json.dump(darts, f, indent=1)
    return path, darts


if __name__ == "__main__":  # writes the showcase into a folder, for looking at it
    import sys
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(out, exist_ok=True)
    print(showcase(out)[0])
