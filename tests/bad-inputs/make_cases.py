#!/usr/bin/env python3
"""Writes the bad-input suite: one scene per case (plus the broken meshes and images they
point at) and expected.tsv, which lists each scene with a substring its one-line error
must contain. test_bad_inputs.cpp loads every scene and checks the message.

Run from anywhere: python3 tests/bad-inputs/make_cases.py (needs the repo's scenes/).
"""
import base64
import json
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
CAM = '"camera": {"resolution": [8, 8]}'
cases = []


def case(name, text, expect):
    cases.append((name + ".json", expect))
    with open(os.path.join(HERE, name + ".json"), "w") as f:
        f.write(text)


def xml_case(name, text, expect):
    """A Mitsuba 3 XML scene (the importer, loader/mitsuba_xml.cpp)."""
    cases.append((name + ".xml", expect))
    with open(os.path.join(HERE, name + ".xml"), "w") as f:
        f.write(text)


def data(name, content):
    path = os.path.join(HERE, "data", name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode())


def surf(s):
    return "{" + CAM + ', "surfaces": [' + s + "]}"


def mat(m):
    return surf('{"type": "sphere", "material": ' + m + "}")


def tex(t):
    return mat('{"type": "lambertian", "albedo": ' + t + "}")


# --- JSON syntax
case("syntax_missing_comma", '{"camera": {}\n "surfaces": []}', "syntax_missing_comma.json:2:2: syntax error")
case("syntax_trailing_comma", '{"camera": {},}', "syntax error")
case("syntax_truncated", '{"camera": {"resolution": [8, ', "syntax error")
case("syntax_empty", "", "syntax error")
case("syntax_unclosed_string", '{"camera": {"transform": "abc}}', "syntax error")
case("syntax_unclosed_comment", '{"camera": {}} /* never closed', "syntax error")
case("syntax_single_quotes", "{'camera': {}}", "syntax error")
case("syntax_bare_word", '{"camera": {"vfov": ninety}}', "syntax error")
case("syntax_nan_literal", '{"camera": {"vfov": NaN}}', "syntax error")
case("syntax_huge_number", '{"camera": {"vfov": 1e400}}', "out of range")
# --- top level
case("top_array", "[1, 2, 3]", "expected a JSON object at the top level")
case("top_string", '"scene"', "expected a JSON object at the top level")
case("top_no_camera", '{"surfaces": []}', 'missing required "camera"')
case("top_tests_file", '{"type": "tests", "tests": []}', "darts test file")
case("top_camera_not_object", '{"camera": 5}', "camera: expected an object")
case("top_surfaces_not_array", '{' + CAM + ', "surfaces": {"type": "sphere"}}', "surfaces: expected an array")
case("top_materials_not_array", '{' + CAM + ', "materials": 3}', "materials: expected an array")
# --- camera values
case("camera_resolution_zero", '{"camera": {"resolution": [0, 8]}}', "between 1 and 16384")
case("camera_resolution_huge", '{"camera": {"resolution": [100000, 100000]}}', "between 1 and 16384")
case("camera_resolution_fraction", '{"camera": {"resolution": [8.5, 8]}}', "whole numbers")
case("camera_resolution_negative", '{"camera": {"resolution": [-8, 8]}}', "between 1 and 16384")
case("camera_resolution_three", '{"camera": {"resolution": [8, 8, 8]}}', "array of 2 numbers")
case("camera_vfov_negative", '{"camera": {"vfov": -10}}', "expected a positive number")
case("camera_vfov_180", '{"camera": {"vfov": 180}}', "below 180")
case("camera_vfov_string", '{"camera": {"vfov": "wide"}}', 'expected a positive number, got "wide"')
case("camera_fdist_zero", '{"camera": {"fdist": 0}}', "camera.fdist: expected a positive number")
case("camera_aperture_negative", '{"camera": {"aperture": -1}}', "non-negative")
case("camera_lookat_degenerate", '{"camera": {"transform": {"from": [1, 1, 1], "at": [1, 1, 1]}}}', "coincide")
case("camera_up_parallel", '{"camera": {"transform": {"from": [0, 5, 0], "at": [0, 0, 0], "up": [0, 1, 0]}}}',
     "parallel")
case("camera_filter_unknown", '{"camera": {"filter": "gausian"}}',
     'camera.filter: unknown pixel filter type "gausian" (did you mean "gaussian"?)')
case("camera_filter_negative_centre", '{"camera": {"filter": {"type": "mitchell", "B": 4}}}',
     'camera.filter.type: pixel filter "mitchell (B 4, C 0.333333, radius 2)" is not positive at its centre')
case("camera_filter_lobes_zero", '{"camera": {"filter": {"type": "lanczos", "lobes": 0}}}',
     "camera.filter.lobes: expected 1 to 32 lobes, got 0")
case("camera_filter_radius_huge", '{"camera": {"filter": {"type": "gaussian", "radius": 100}}}',
     "camera.filter.radius: expected a filter radius of at most 32 pixels, got 100")
case("camera_filter_radius_zero", '{"camera": {"filter": {"type": "box", "radius": 0}}}',
     "camera.filter.radius: expected a positive number")
case("camera_filter_key_misspelt", '{"camera": {"filter": {"type": "gaussian", "sigam": 0.5}}}',
     'camera.filter.sigam: unknown key "sigam" (did you mean "sigma"?)')
case("camera_filter_number", '{"camera": {"filter": 2}}',
     "camera.filter: expected a pixel filter (a type name or an object with a \"type\"), got 2")
case("camera_type_unknown", '{"camera": {"type": "orthografic"}}',
     'camera.type: unknown camera type "orthografic" (did you mean "orthographic"?)')
case("camera_spherical_vfov", '{"camera": {"type": "spherical", "vfov": 60}}',
     'camera.vfov: "vfov" has no meaning for a spherical camera (it sees every direction)')
case("camera_orthographic_fov", '{"camera": {"type": "orthographic", "fov": 60}}',
     'camera.fov: "fov" has no meaning for an orthographic camera')
case("camera_spherical_aperture", '{"camera": {"type": "spherical", "aperture": 0.1}}',
     'camera.aperture: "aperture" has no meaning for a spherical camera')
case("camera_spherical_mapping", '{"camera": {"type": "spherical", "mapping": "equalarea"}}',
     "camera.mapping: a spherical camera's mapping must be \"equirectangular\"")
case("camera_orthographic_height_zero", '{"camera": {"type": "orthographic", "height": 0}}',
     "camera.height: expected a positive number")
case("camera_perspective_height", '{"camera": {"height": 2}}',
     'camera.height: unknown key "height"')
# --- sampler and integrator
case("sampler_negative", '{' + CAM + ', "sampler": {"type": "independent", "samples": -1}}', "samples between 1")
case("sampler_fraction", '{' + CAM + ', "sampler": {"type": "independent", "samples": 2.5}}', "expected an integer")
# Unknown keys are errors (a misspelt key would silently render something else).
case("camera_key_misspelt", '{"camera": {"resolution": [8, 8], "fvo": 30}}',
     'camera.fvo: unknown key "fvo" (did you mean "fov"?)')
case("surface_key_unknown", '{' + CAM + ', "surfaces": [{"type": "sphere", "radius": 1, "colour": [1, 0, 0]}]}',
     'surfaces[0].colour: unknown key "colour"')
case("toplevel_key_misspelt", '{' + CAM + ', "integrater": {"type": "path_tracer_mis"}}',
     'integrater: unknown key "integrater" (did you mean "integrator"?)')
case("surface_disk_radius_negative", '{' + CAM + ', "surfaces": [{"type": "disk", "radius": -2}]}',
     'surfaces[0].radius: expected a positive number, got -2')
case("sampler_unknown", '{' + CAM + ', "sampler": {"type": "sobolx", "samples": 4}}', 'unknown sampler type "sobolx"')
case("integrator_unknown", '{' + CAM + ', "integrator": {"type": "path_tracer_nea"}}',
     'did you mean "path_tracer_nee"?')
case("integrator_no_type", '{' + CAM + ', "integrator": {"max_bounces": 3}}', 'missing "type"')
case("integrator_bounces_negative", '{' + CAM + ', "integrator": {"type": "path_tracer_mis", "max_bounces": -2}}',
     "max_bounces")
case("integrator_light_sampler", '{' + CAM + ', "integrator": {"type": "path_tracer_mis", "light_sampler": "best"}}',
     'light_sampler "power", "bvh", "uniform" or "all"')
# --- surfaces
case("surface_unknown_type", surf('{"type": "shpere"}'), 'did you mean "sphere"?')
case("surface_not_object", surf("42"), "expected a surface object")
case("surface_radius_string", surf('{"type": "sphere", "radius": "big"}'), 'radius: expected a positive number, got "big"')
case("surface_radius_zero", surf('{"type": "sphere", "radius": 0}'), "expected a positive number, got 0")
case("surface_quad_size_negative", surf('{"type": "quad", "size": [-1, 2]}'), "expected a positive size")
case("surface_triangle_missing", surf('{"type": "triangle"}'), 'missing required "positions"')
case("surface_triangle_two_points", surf('{"type": "triangle", "positions": [[0, 0, 0], [1, 0, 0]]}'),
     "expected an array of 3 points")
case("surface_triangle_degenerate", surf('{"type": "triangle", "positions": [[0, 0, 0], [1, 0, 0], [2, 0, 0]]}'),
     "degenerate")
case("surface_scale_zero", surf('{"type": "sphere", "transform": {"scale": [1, 0, 1]}}'), "scale must not be zero")
case("surface_rotate_bad", surf('{"type": "sphere", "transform": {"rotate": [30, 0, 0, 0]}}'), "zero length")
case("surface_matrix_singular", surf('{"type": "sphere", "transform": {"matrix": [1,0,0,0, 0,1,0,0, 0,0,0,0, 0,0,0,1]}}'),
     "singular")
case("surface_matrix_short", surf('{"type": "sphere", "transform": {"matrix": [1, 0, 0]}}'), "expected 16 numbers")
case("surface_transform_empty", surf('{"type": "sphere", "transform": {}}'), 'expected one of "translate"')
case("surface_mesh_missing_file", surf('{"type": "mesh", "filename": "nowhere/none.obj"}'), 'file "nowhere/none.obj" not found')
case("surface_mesh_directory", surf('{"type": "mesh", "filename": "data"}'), "not a file")
# --- materials and textures
case("material_unknown", mat('{"type": "lambertain"}'), 'did you mean "lambertian"?')
case("material_missing_name", '{' + CAM + ', "materials": [{"type": "lambertian"}]}', 'missing required "name"')
case("material_duplicate", '{' + CAM + ', "materials": [{"name": "a", "type": "metal"}, {"name": "a", "type": "metal"}]}',
     "already exists")
case("material_reference_missing", surf('{"type": "sphere", "material": "gold"}'), 'no material named "gold"')
case("material_self_reference", '{' + CAM + ', "materials": [{"name": "loop", "type": "blend", "a": "loop", "b": "loop"}]}',
     'no material named "loop"')
case("material_blend_missing_b", mat('{"type": "blend", "a": {"type": "lambertian"}}'), 'missing required "b"')
case("material_roughness_range", mat('{"type": "metal", "roughness": 3}'), "roughness in [0, 1]")
case("material_albedo_length", mat('{"type": "lambertian", "albedo": [1, 2]}'), "expected a number or an array of 3 numbers")
case("material_albedo_nested", mat('{"type": "lambertian", "albedo": [[1, 2], 2, 3]}'), "expected a number")
case("material_cone_angle", mat('{"type": "directional_light", "angle": 270}'), "(0, 180]")
case("material_conductor_unknown", mat('{"type": "rough_conductor", "material": "gould"}'), 'did you mean "gold"?')
case("material_ior_unknown_name", mat('{"type": "plastic", "int_ior": "polypropilene"}'), 'did you mean "polypropylene"?')
case("material_ior_both_spellings", mat('{"type": "dielectric", "ior": 1.5, "int_ior": 1.5}'), "either `ior` or Mitsuba's `int_ior` and `ext_ior`")
case("material_ior_negative", mat('{"type": "rough_plastic", "ext_ior": -1}'), "ext_ior")
case("material_ior_not_a_number", mat('{"type": "thin_dielectric", "ior": true}'), "ior: expected a positive number, got true")
case("texture_unknown", tex('{"type": "checkers"}'), 'did you mean "checker"?')
case("texture_image_missing", tex('{"type": "image", "filename": "missing.png"}'), 'file "missing.png" not found')
case("texture_fbm_octaves", tex('{"type": "fbm", "octaves": 100}'), "octaves between 1 and 16")
case("texture_mapping_type", tex('{"type": "checker", "mapping": {"type": "spherical"}}'), 'unknown mapping type "spherical"')
# --- media and lights
case("medium_unknown_reference", surf('{"type": "sphere", "interior": "fogg"}'), 'no medium named "fogg"')
case("medium_negative_albedo", '{' + CAM + ', "media": [{"name": "m", "type": "homogeneous", "albedo": 2}]}',
     "non-negative coefficients")
case("medium_bad_phase", '{' + CAM + ', "media": [{"name": "m", "type": "homogeneous", "phase_function": {"type": "hg", "g": 1.5}}]}',
     "g in (-1, 1)")
case("medium_unknown_type", '{' + CAM + ', "media": [{"name": "m", "type": "heterogenous"}]}', "unknown medium type")
case("constant_medium_no_boundary", surf('{"type": "constant_medium", "density": 1}'), 'missing required "boundary"')
# A density whose mean free path is below the spacing of float coordinates: walks could not
# move (and with an albedo of 1, never ended: this scene hung the renderer).
case("medium_denser_than_floats", '{' + CAM + ', "media": [{"name": "m", "type": "homogeneous", "total": 1e30}], '
     '"surfaces": [{"type": "sphere", "material": {"type": "transparent", "interior medium": "m"}}]}',
     "media[0]: a density (sigma_t) of 1e+30 has a mean free path of 1e-30, shorter than the spacing of float coordinates")
case("constant_medium_denser_than_floats", surf('{"type": "constant_medium", "density": 1e12, "boundary": {"type": "sphere"}}'),
     "surfaces[0]: a density (sigma_t) of 1e+12")
# --- heterogeneous media (density grids)
def grid(keys):
    return ('{' + CAM + ', "media": [{"name": "m", "type": "heterogeneous", ' + keys + '}], '
            '"surfaces": [{"type": "sphere", "interior": "m"}]}')


def vol(res, values, version=3, encoding=1, channels=1, box=(0, 0, 0, 1, 1, 1)):
    return (b"VOL" + bytes([version]) + struct.pack("<iiiii", encoding, *res, channels) + struct.pack("<6f", *box)
            + struct.pack("<%df" % len(values), *values))


data("truncated.vol", vol((4, 4, 4), [1.0] * 10))
data("claims_huge.vol", vol((4096, 4096, 4096), [1.0] * 4))  # 275 GB if believed
data("version2.vol", vol((1, 1, 1), [1.0], version=2))
data("rgb.vol", vol((1, 1, 1), [1.0] * 3, channels=3))
data("negative.vol", vol((2, 1, 1), [1.0, -2.0]))
data("flat_box.vol", vol((1, 1, 1), [1.0], box=(0, 0, 0, 1, 0, 1)))
case("grid_no_data", grid('"total": 2'), 'expected a density grid: "filename"')
case("grid_values_count", grid('"resolution": [2, 2, 2], "values": [1, 2, 3]'), "expected 8 numbers (nx * ny * nz, x fastest)")
case("grid_resolution_zero", grid('"resolution": [0, 2, 2], "values": []'), "expected three whole numbers from 1 to 4096")
case("grid_negative_value", grid('"resolution": [1, 1, 2], "values": [1, -1]'), "expected finite densities >= 0")
case("grid_file_and_values", grid('"filename": "data/truncated.vol", "values": [1]'), 'either a "filename" or "resolution"')
case("grid_missing_file", grid('"filename": "smoke.vol"'), 'file "smoke.vol" not found')
case("grid_truncated_file", grid('"filename": "data/truncated.vol"'), "truncated: expected 64 values")
case("grid_file_claims_huge", grid('"filename": "data/claims_huge.vol"'), "truncated: expected 68719476736 values")
case("grid_file_version", grid('"filename": "data/version2.vol"'), "version 2 (expected 3)")
case("grid_file_channels", grid('"filename": "data/rgb.vol"'), "3 channels (expected a single-channel density)")
case("grid_file_negative", grid('"filename": "data/negative.vol"'), "expected finite densities >= 0")
case("grid_file_flat_box", grid('"filename": "data/flat_box.vol"'), "second corner above the first")
data("garbage.vdb", bytes(range(256)) * 4)
data("one.vol", vol((1, 1, 1), [1.0]))
case("grid_not_a_vdb", grid('"filename": "data/garbage.vdb"'), 'cannot read volume "data/garbage.vdb"')
case("grid_key_for_a_vol", grid('"filename": "data/one.vol", "grid": "density"'), 'unknown key "grid"')
case("grid_not_a_vol", grid('"filename": "data/garbage.obj"'), "not a volume file")
case("grid_bounds_shape", grid('"resolution": [1, 1, 1], "values": [1], "bounds": [[0, 0, 0]]'), "expected [[x0, y0, z0], [x1, y1, z1]]")
case("grid_denser_than_floats", grid('"resolution": [1, 1, 1], "values": [1e12]'), "a density (sigma_t) of 1e+12")
case("background_unknown_type", '{' + CAM + ', "background": {"type": "skybox"}}', 'unknown background type "skybox" (expected one of: envmap); a colour background is a number or [r, g, b]')
case("background_negative", '{' + CAM + ', "background": [-1, 0, 0]}', "non-negative colour")
case("envmap_missing_file", '{' + CAM + ', "background": {"type": "envmap", "filename": "sky.exr"}}', 'file "sky.exr" not found')
case("sun_angle", surf('{"type": "sun light", "angle": 120}'), "half-angle in [0, 90]")
case("spot_blur", surf('{"type": "spot light", "cutoff blur": 2}'), "cutoff blur in [0, 1]")

# --- broken meshes
data("empty.obj", "# nothing here\n")
data("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
data("out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n")
data("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n")
data("garbage.obj", bytes(range(256)) * 4)
case("mesh_empty", surf('{"type": "mesh", "filename": "data/empty.obj"}'), "no faces")
case("mesh_nan_vertices", surf('{"type": "mesh", "filename": "data/nan.obj"}'), '"nan" is not a finite number')
case("mesh_index_out_of_range", surf('{"type": "mesh", "filename": "data/out_of_range.obj"}'), "cannot read OBJ")
case("mesh_degenerate", surf('{"type": "mesh", "filename": "data/degenerate.obj"}'), "only degenerate faces")
case("mesh_garbage", surf('{"type": "mesh", "filename": "data/garbage.obj"}'), "data/garbage.obj")

# --- broken images
png = open(os.path.join(REPO, "scenes/textures/Bricks075B_1K-PNG_Color.png"), "rb").read()
data("truncated.png", png[:3000])
data("not_an_image.png", "this is text, not a PNG\n")
hdr = open(os.path.join(REPO, "scenes/envmaps/chinese_garden_1k.hdr"), "rb").read()
data("truncated.hdr", hdr[:5000])
data("truncated.exr", b"\x76\x2f\x31\x01\x02\x00\x00\x00channels\x00chlist\x00")
data("empty.pfm", "PF\n0 0\n-1\n")
data("short.pfm", "PF\n4 4\n-1\n" + "x" * 10)


def png_chunk(kind, payload):
    return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload) & 0xFFFFFFFF)


huge = b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", 100000, 100000, 8, 2, 0, 0, 0)) + \
    png_chunk(b"IDAT", zlib.compress(b"\x00" * 64)) + png_chunk(b"IEND", b"")
data("huge_header.png", huge)
case("image_truncated_png", tex('{"type": "image", "filename": "data/truncated.png"}'), "cannot read image")
case("image_not_png", tex('{"type": "image", "filename": "data/not_an_image.png"}'), "cannot read image")
case("image_truncated_hdr", '{' + CAM + ', "background": {"type": "envmap", "filename": "data/truncated.hdr"}}', "cannot read image")
case("image_truncated_exr", tex('{"type": "image", "filename": "data/truncated.exr"}'), "cannot read EXR")
case("image_empty_pfm", tex('{"type": "image", "filename": "data/empty.pfm"}'), "not a valid PFM header")
case("image_short_pfm", tex('{"type": "image", "filename": "data/short.pfm"}'), "truncated")
case("image_huge_header", tex('{"type": "image", "filename": "data/huge_header.png"}'), "100000x100000")
case("image_is_directory", tex('{"type": "image", "filename": "data"}'), "cannot read image")
# Found by fuzz_obj: an index whose 3x overflowed int (undefined behaviour, then a wild read).
data("index_huge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1382236160\n")
case("mesh_index_huge", surf('{"type": "mesh", "filename": "data/index_huge.obj"}'), "face refers to a vertex that does not exist")
data("normal_index_huge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1382236160\n")
case("mesh_normal_index_huge", surf('{"type": "mesh", "filename": "data/normal_index_huge.obj"}'),
     "face refers to a normal that does not exist")
# Devices and pipes are never read (an endless /dev/zero would hang the loader).
case("image_device", tex('{"type": "image", "filename": "/dev/zero"}'), "is not a regular file")
ENV = '"background": {"type": "envmap", "filename": "../../scenes/envmaps/chinese_garden_1k.hdr", '
case("envmap_portal_not_rectangle", '{' + CAM + ', ' + ENV + '"portal": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0.2, 1, 0]]}}',
     "these corners do not make a rectangle")
case("envmap_portal_three_corners", '{' + CAM + ', ' + ENV + '"portal": [[0, 0, 0], [1, 0, 0], [1, 1, 0]]}}',
     "expected a portal: four corners of a rectangle")
case("envmap_portals_not_list", '{' + CAM + ', ' + ENV + '"portals": 3}}', "expected a list of portals")
case("envmap_device", '{' + CAM + ', "background": {"type": "envmap", "filename": "/dev/urandom"}}', "is not a regular file")
case("surface_mesh_device", surf('{"type": "mesh", "filename": "/dev/zero"}'), "is not a regular file")
data("mtllib_device.obj", "mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
case("mesh_mtllib_device", surf('{"type": "mesh", "filename": "data/mtllib_device.obj"}'),
     "material library /dev/zero: is not a regular file")
# Sizes that would not fit in memory are refused from the header, before allocating.
data("huge_header.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n" + "\x02\x02\x00\x10" * 4)
case("image_huge_hdr_header", tex('{"type": "image", "filename": "data/huge_header.hdr"}'), "a 100000x100000 image needs")
data("huge_header.pfm", b"PF\n60000 60000\n-1\n" + b"\0" * 64)
case("image_huge_pfm_header", tex('{"type": "image", "filename": "data/huge_header.pfm"}'), "PFM file is truncated")
data("unknown_format.tga", b"\0\0\2\0\0\0\0\0" + b"\0" * 40)
case("image_unknown_format", tex('{"type": "image", "filename": "data/unknown_format.tga"}'),
     "not a PNG, JPEG, BMP, HDR, EXR or PFM image")

# PLY meshes: headers that lie about their counts are refused before anything is allocated.
PLY_HEAD = "ply\nformat %s 1.0\nelement vertex %s\nproperty float x\nproperty float y\nproperty float z\n" \
           "element face %s\nproperty list uchar int vertex_indices\nend_header\n"
TRI = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
data("huge_count.ply", (PLY_HEAD % ("binary_little_endian", "5000000000", "1")).encode() + TRI + b"\3" + struct.pack("<3i", 0, 1, 2))
case("ply_huge_vertex_count", surf('{"type": "mesh", "filename": "data/huge_count.ply"}'),
     "header line 3: 5000000000 vertices, more than 2^32 - 1")
data("lying_count.ply", (PLY_HEAD % ("binary_little_endian", "3", "100000000")).encode() + TRI + b"\3" + struct.pack("<3i", 0, 1, 2))
case("ply_count_beyond_file", surf('{"type": "mesh", "filename": "data/lying_count.ply"}'),
     "header line 7: element face has 100000000 items, more than the file's")
data("negative_count.ply", PLY_HEAD % ("ascii", "-3", "1") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
case("ply_negative_count", surf('{"type": "mesh", "filename": "data/negative_count.ply"}'),
     'header line 3: expected "element NAME COUNT" with a count of 0 or more, got "element vertex -3"')
data("truncated.ply", (PLY_HEAD % ("binary_big_endian", "3", "1")).encode() + struct.pack(">9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + b"\3\0")
case("ply_truncated", surf('{"type": "mesh", "filename": "data/truncated.ply"}'),
     "element face, item 0 (byte 203): the list vertex_indices has 3 entries, more than the rest of the file holds")
data("list_too_long.ply", (PLY_HEAD % ("binary_little_endian", "3", "1")).encode() + TRI + b"\xc8" + struct.pack("<3i", 0, 1, 2))
case("ply_list_too_long", surf('{"type": "mesh", "filename": "data/list_too_long.ply"}'),
     "the list vertex_indices has 200 entries, more than the rest of the file holds")
data("index_out_of_range.ply", PLY_HEAD % ("ascii", "3", "1") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
case("ply_index_out_of_range", surf('{"type": "mesh", "filename": "data/index_out_of_range.ply"}'),
     "line 13, element face, item 0 (byte 179): vertex index 7 is out of range (the file has 3 vertices)")
data("bad_number.ply", PLY_HEAD % ("ascii", "3", "1") + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n")
case("ply_bad_number", surf('{"type": "mesh", "filename": "data/bad_number.ply"}'),
     'line 11, element vertex, item 1 (byte 162): expected a number, got "zero"')
data("unknown_format.ply", PLY_HEAD % ("binary_middle_endian", "3", "1") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
case("ply_unknown_format", surf('{"type": "mesh", "filename": "data/unknown_format.ply"}'),
     'header line 2: unknown format "binary_middle_endian"')
data("no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n")
case("ply_no_end_header", surf('{"type": "mesh", "filename": "data/no_end_header.ply"}'), "the header has no end_header line")
data("point_cloud.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n")
case("ply_point_cloud", surf('{"type": "mesh", "filename": "data/point_cloud.ply"}'), "the file has no face element")
data("float_list_count.ply", (PLY_HEAD % ("ascii", "3", "1")).replace("list uchar int", "list float int") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
case("ply_float_list_count", surf('{"type": "mesh", "filename": "data/float_list_count.ply"}'),
     'header line 8: a list\'s length type must be an integer type, got "float"')
data("nan_position.ply", PLY_HEAD % ("ascii", "3", "1") + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n")
case("ply_nan_position", surf('{"type": "mesh", "filename": "data/nan_position.ply"}'), "element vertex, item 1")

# Keys of darts' Blender exporter, and a file nested too deep for the loader's recursion.
case("texture_wrap_mode_unknown", '{' + CAM + ', "materials": [{"name": "m", "type": "diffuse", "color": {"type": "image", '
     '"filename": "../../scenes/textures/Bricks075B_1K-PNG_NormalGL.png", "wrap mode x": "mirrored"}}]}',
     'unknown wrap mode "mirrored" (expected repeat, mirror, clamp or black)')
case("medium_real_fraction", '{' + CAM + ', "media": [{"type": "homogeneous", "name": "fog", "total": 1, "real fraction": 0.5}]}',
     "medium_real_fraction.json:1:114: media[0].real fraction: only a real fraction of 1 is supported")
case("background_wrapper_no_color", '{' + CAM + ', "background": {"type": "background"}}',
     'missing required "color" (a colour or an envmap)')
case("material_anisotropy_range", '{' + CAM + ', "materials": [{"name": "m", "type": "rough conductor", "anisotropy": 2}]}',
     "expected anisotropy in [-1, 1]")
case("nesting_too_deep", surf('{"type": "sphere", "material": {"type": "lambertian", "albedo": ' +
                              '{"type": "mix", "a": ' * 300 + '0.5' + '}' * 300 + '}}'),
     "nesting_too_deep.json:1:5405: nested more than 256 levels deep")

# Mitsuba 3 XML: malformed, unknown elements and types, cycles, bad values.
XS = ('<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/>'
      '<integer name="height" value="8"/></film></sensor>%s</scene>')
xml_case("xml_malformed", '<scene version="3.0.0"><shape type="sphere"></scene>', "xml_malformed.xml:1:")
xml_case("xml_not_a_scene", '<shape type="sphere"/>', "expected a <scene> element at the top")
xml_case("xml_unknown_element", XS % '<shapes type="sphere"/>', 'unknown element <shapes> (did you mean "shape"?)')
xml_case("xml_unknown_bsdf", XS % '<shape type="sphere"><bsdf type="difuse"/></shape>',
         'unsupported BSDF type "difuse" (did you mean "diffuse"?)')
xml_case("xml_ref_cycle", XS % '<bsdf type="twosided" id="a"><ref id="b"/></bsdf><bsdf type="twosided" id="b">'
         '<ref id="a"/></bsdf><shape type="sphere"><ref id="a"/></shape>', "refers to itself through <ref>s")
xml_case("xml_include_cycle", XS % '<include filename="xml_include_cycle.xml"/>', "includes itself")
xml_case("xml_missing_parameter", XS % '<shape type="sphere"><float name="radius" value="$r"/></shape>',
         "no value for $r (give it with -D r=... or a <default>)")
xml_case("xml_bad_number", XS % '<shape type="sphere"><float name="radius" value="one"/></shape>',
         'expected a number, got "one"')
xml_case("xml_negative_radius", XS % '<shape type="sphere"><float name="radius" value="-1"/></shape>',
         "expected a positive radius")
xml_case("xml_huge_film", XS.replace('value="8"', 'value="99999999"', 1) % '', "resolution")
xml_case("xml_no_sensor", '<scene version="3.0.0"><shape type="sphere"/></scene>', "the scene has no <sensor>")
xml_case("xml_duplicate_id", XS % '<bsdf type="diffuse" id="a"/><bsdf type="diffuse" id="a"/>',
         'a second element with id "a"')
xml_case("xml_instance_without_group", XS % '<shape type="instance"/>', "an instance needs a <ref> to a shapegroup")
xml_case("xml_unknown_medium", XS % '<shape type="sphere"><bsdf type="null"/><medium type="homogenous" name="interior"/></shape>',
         'unsupported medium type "homogenous" (did you mean "homogeneous"?)')
xml_case("xml_spot_too_wide", XS % '<emitter type="spot"><float name="cutoff_angle" value="150"/></emitter>',
         "expected 0 < beam_width <= cutoff_angle <= 90 degrees")
xml_case("xml_missing_mesh", XS % '<shape type="obj"><string name="filename" value="nowhere.obj"/></shape>',
         "nowhere.obj")

# glTF 2.0: malformed files, references and counts that lie, URIs that leave the folder.
def gltf_case(name, doc, expect, ext=".gltf"):
    """A glTF file (loader/gltf.cpp): `doc` is a dict (written as JSON), or bytes (a .glb)."""
    cases.append((name + ext, expect))
    with open(os.path.join(HERE, name + ext), "wb") as f:
        f.write(doc if isinstance(doc, bytes) else json.dumps(doc, indent=1).encode())


def triangle_gltf(indices=(0, 1, 2)):
    """One triangle: positions (36 bytes) and 16-bit indices, in a data: URI."""
    blob = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<3H", *indices) + b"\0\0"
    return {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," +
                     base64.b64encode(blob).decode()}]}


def edit(fn, doc=None):
    doc = doc or triangle_gltf()
    fn(doc)
    return doc


def glb(doc, declared=None, json_length=None):
    """A .glb file of `doc` (its buffer moved into the BIN chunk), whose header may lie."""
    doc = json.loads(json.dumps(doc))
    blob = base64.b64decode(doc["buffers"][0].pop("uri").split(",", 1)[1])
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", json_length or len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    return b"glTF" + struct.pack("<II", 2, declared or 12 + len(body)) + body


gltf_case("gltf_malformed", b'{"asset": {"version": "2.0"}, "nodes": [', "gltf_malformed.gltf:1:")
gltf_case("gltf_accessor_past_end", edit(lambda d: d["accessors"][0].update(count=30)),
          "30 elements of 12 bytes from byte 0 run past the end of buffer view 0")
gltf_case("gltf_view_past_buffer", edit(lambda d: d["bufferViews"][1].update(byteOffset=4000)),
          "runs past the end of buffer 0")
gltf_case("gltf_index_out_of_range", triangle_gltf((0, 1, 7)), "index 7 (element 2) is not below the 3 vertices")
gltf_case("gltf_node_cycle", edit(lambda d: d.update(nodes=[{"children": [1]}, {"children": [0], "mesh": 0}])),
          "the node tree has a cycle")
gltf_case("gltf_sparse", edit(lambda d: d["accessors"][0].update(sparse={
    "count": 1, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}})),
    "sparse accessors are not supported")
gltf_case("gltf_required_extension", edit(lambda d: d.update(extensionsRequired=["KHR_draco_mesh_compression"],
                                                             extensionsUsed=["KHR_draco_mesh_compression"])),
          "requires extension KHR_draco_mesh_compression")
gltf_case("gltf_absolute_uri", edit(lambda d: d["buffers"][0].update(uri="/etc/hostname")),
          "buffers[0].uri: an absolute path is refused")
gltf_case("gltf_parent_uri", edit(lambda d: d["buffers"][0].update(uri="../../secret.bin")), "climbs out of the glTF file's folder")
gltf_case("gltf_scheme_uri", edit(lambda d: d["buffers"][0].update(uri="file:///etc/hostname")), '"file:" URIs are refused')
gltf_case("gltf_missing_buffer", edit(lambda d: d["buffers"][0].update(uri="nowhere.bin")),
          'buffers[0].uri: file "nowhere.bin" not found (looked for ')
gltf_case("gltf_buffer_lies", edit(lambda d: d["buffers"][0].update(byteLength=4000)),
          "buffers[0]: byteLength is 4000, but its data: URI holds 44 bytes")
gltf_case("gltf_image_outside_buffer", edit(lambda d: d.update(
    images=[{"bufferView": 2, "mimeType": "image/png"}],
    bufferViews=d["bufferViews"] + [{"buffer": 0, "byteOffset": 40, "byteLength": 100}])),
    "the image's bytes [40, 140) are not inside buffer 0 (44 bytes)")
gltf_case("gltf_no_position", edit(lambda d: d["meshes"][0]["primitives"][0].update(attributes={"NORMAL": 0})),
          "a primitive needs a POSITION attribute")
gltf_case("gltf_wrong_type", edit(lambda d: d["accessors"][0].update(type="VEC2")), "expected an accessor of type VEC3, got VEC2")
gltf_case("gltf_huge_count", edit(lambda d: d["accessors"][0].update(count=2 ** 40)), "more than 2^28 elements")
gltf_case("gltf_bad_mesh", edit(lambda d: d["nodes"][0].update(mesh=5)), "refers to mesh 5, which the file does not have")
gltf_case("gltf_alpha_mode", edit(lambda d: d.update(materials=[{"alphaMode": "CUTOUT"}]) or
                                  d["meshes"][0]["primitives"][0].update(material=0)), 'unknown alphaMode "CUTOUT"')
gltf_case("gltf_deep", b'{"asset": {"version": "2.0"}, "extras": ' + b"[" * 200 + b"]" * 200 + b"}", "nested more than 128 levels deep")
gltf_case("glb_header_lies", glb(triangle_gltf(), declared=100000), "the header says the file has 100000 bytes", ".glb")
gltf_case("glb_json_chunk_lies", glb(triangle_gltf(), json_length=1 << 30), "the JSON chunk's length runs past the end of the file", ".glb")
gltf_case("glb_bin_chunk_short", glb(edit(lambda d: d["buffers"][0].update(byteLength=400))), "cannot read the glTF file", ".glb")
case("gltf_surface_missing", surf('{"type": "gltf", "filename": "nowhere.glb"}'), "nowhere.glb")

with open(os.path.join(HERE, "expected.tsv"), "w") as f:
    f.write("# scene\texpected substring of its one-line error\n")
    for name, expect in cases:
        f.write("%s\t%s\n" % (name, expect))
print(len(cases), "cases")
