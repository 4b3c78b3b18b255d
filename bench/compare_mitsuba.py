#!/usr/bin/env python3
"""Side-by-side benchmark of musa and Mitsuba 3 on the same scenes.

Each scene is described once (below) and turned into a musa JSON file and a Mitsuba dict,
so the two cannot drift. Conventions that must match:
  - camera: look-at from/at/up; vertical field of view (Mitsuba fov_axis "y");
  - pixel filter: box (musa's default; Mitsuba's is a gaussian), one sample = one camera ray;
  - depth: Mitsuba's max_depth counts path vertices, musa's max_bounces counts bounces:
    max_depth = max_bounces + 1; Russian roulette from depth 5 in both; musa's max_bounces
    does not count scattering in media, so the medium scene uses a depth neither reaches;
  - materials: rough metal is GGX with Fresnel 1 (musa Schlick with albedo 1, Mitsuba
    roughconductor "none"), glass is a smooth dielectric of IOR 1.5, and the checker
    floor is made of quads, so no texture-coordinate conventions need to match;
  - environment maps: the same lat-long convention (musa follows Mitsuba's envmap);
  - density grids: both read the .vol file's values at cell centres, trilinearly; Mitsuba's
    gridvolume places its unit cube by to_world, musa's heterogeneous medium by "bounds".
For each scene and renderer (musa; Mitsuba scalar_rgb and, when it runs, llvm_ad_rgb) it
renders at equal spp in `--runs` rounds, each round one render by each renderer in turn (so
that a drifting machine slows all of them alike), and reports the median samples/s and its range, peak
memory, and the RMSE against a high-spp musa reference (rendered once, cached in
bench/.cache). Mean pixel values show that both renderers agree. For musa it also runs
`musa raybench` on the scene's geometry and weighs Embree's raw closest-hit and any-hit
rates by musa's own mix of rays: musa's rays/s as a share of that, and the samples/s that
tracing alone would cap a render at, one ray at a time and in packets of 8. The probe runs
right after each musa render, and the share is the median over these pairs, so that a
machine whose speed drifts (a shared virtual machine) does not compare a slow render with
a fast probe. Both renderers are timed over the render alone: Mitsuba around mi.render()
(after load_dict), musa by its own summary line (after loading, before writing the image).
For musa the rates by wall time, with start-up, loading and output, are printed beside
them. Each scene ends with musa's samples/s over the faster Mitsuba variant's (the target is
1.5x: the median of the rounds' ratios, and their range), then how much sooner musa reaches
the same RMSE (the samples/s ratio times the squared RMSE ratio, as an unbiased render's
squared error falls as 1/spp; flagged where a musa render at a quarter of the spp shows that
it does not), and the report opens with the CPU, its vector units and the versions measured (also
in the JSON, under "machine"), which those ratios depend on. Last, it compares musa's
samplers (`--samplers`) by RMSE at 16 spp and at --spp on every scene, and then each
renderer's best samplers (musa's sobol and zsobol, Mitsuba's multijitter, orthogonal and
ldsampler) beside independent against independent, by their speed to equal RMSE against a
Mitsuba reference as well as against musa's (--no-best-samplers skips it).

Usage: bench/compare_mitsuba.py [--musa build/release/musa] [--runs 3] [--spp 64]
It needs Python with mitsuba and numpy: `make bench` creates bench/.venv with them.
"""
import argparse
import json
import re
import os
import resource
import statistics
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
CACHE = os.path.join(HERE, ".cache")
CBOX = os.path.join(REPO, "scenes/meshes/cbox")
HDRI = os.path.join(REPO, "scenes/envmaps/chinese_garden_1k.hdr")
CLOUD = os.path.join(REPO, "scenes/media/cloud.vol")

SCENES = {
    "cornell_box": {
        "camera": {"from": [278, 273, -800], "at": [278, 273, -799], "up": [0, 1, 0], "vfov": 39.3077},
        "max_bounces": 7,
        "env": None,
        "shapes": [
            {"obj": "cbox_luminaire.obj", "translate": [0, -0.5, 0], "emit": [18.387, 10.9873, 2.75357]},
            {"obj": "cbox_floor.obj", "diffuse": [0.885809, 0.698859, 0.666422]},
            {"obj": "cbox_ceiling.obj", "diffuse": [0.885809, 0.698859, 0.666422]},
            {"obj": "cbox_back.obj", "diffuse": [0.885809, 0.698859, 0.666422]},
            {"obj": "cbox_greenwall.obj", "diffuse": [0.105421, 0.37798, 0.076425]},
            {"obj": "cbox_redwall.obj", "diffuse": [0.570068, 0.0430135, 0.0443706]},
            {"obj": "cbox_smallbox.obj", "diffuse": [0.45, 0.30, 0.90]},
            {"obj": "cbox_largebox.obj", "diffuse": [0.45, 0.30, 0.90]},
        ],
    },
    "envmap_sphere": {
        "camera": {"from": [0, 1.2, 4.5], "at": [0, 0.5, 0], "up": [0, 1, 0], "vfov": 35},
        "max_bounces": 6,
        "env": {"filename": HDRI, "rotate_y": 150},
        "shapes": [
            {"sphere": 0.6, "translate": [0, 0.6, 0], "diffuse": [0.8, 0.8, 0.8]},
            {"rect": 10, "diffuse": [0.5, 0.5, 0.5]},
        ],
    },
    "rough_metal_sphere": {
        "camera": {"from": [0, 1.2, 4.5], "at": [0, 0.5, 0], "up": [0, 1, 0], "vfov": 35},
        "max_bounces": 6,
        "env": {"filename": HDRI, "rotate_y": 150},
        "shapes": [
            {"sphere": 0.6, "translate": [0, 0.6, 0], "metal_alpha": 0.1},  # GGX, Fresnel 1
            {"rect": 10, "diffuse": [0.5, 0.5, 0.5]},
        ],
    },
    "glass_sphere": {
        "camera": {"from": [0, 1.4, 4.5], "at": [0, 0.5, 0], "up": [0, 1, 0], "vfov": 35},
        "max_bounces": 8,
        "env": {"filename": HDRI, "rotate_y": 150},
        "shapes": [{"sphere": 0.6, "translate": [0, 0.6, 0], "glass_ior": 1.5}] + [
            # a checker floor of 0.5 x 0.5 tiles (quads in both renderers, so no texture conventions to match)
            {"rect": 0.25, "translate": [-4 + 0.5 * i + 0.25, 0, -4 + 0.5 * j + 0.25],
             "diffuse": [0.8, 0.8, 0.8] if (i + j) % 2 else [0.15, 0.15, 0.15]}
            for i in range(16) for j in range(16)],
    },
    "medium_cube": {
        "camera": {"from": [0, 2.2, 4.5], "at": [0, 0.6, 0], "up": [0, 1, 0], "vfov": 38},
        "max_bounces": 100,
        "env": None,
        "shapes": [
            {"rect": 6, "diffuse": [0.5, 0.5, 0.5]},
            {"rect": 0.6, "facing": "down", "translate": [0, 3, 0], "emit": [40, 40, 40]},
            {"cube_medium": 0.5, "translate": [0, 0.52, 0], "sigma_t": 2, "albedo": 0.8},  # not touching the floor
        ],
    },
}
# The same cube filled by scenes/media/cloud.vol (heterogeneous; denser, as the cloud fills part of it).
SCENES["grid_medium_cube"] = dict(SCENES["medium_cube"], shapes=SCENES["medium_cube"]["shapes"][:2] + [
    dict(SCENES["medium_cube"]["shapes"][2], sigma_t=12, grid=CLOUD)])


def musa_scene(d, res, spp, sampler="independent"):
    surfaces = []
    for s in d["shapes"]:
        t = [{"translate": s.get("translate", [0, 0, 0])}]
        if "cube_medium" in s:
            h = s["cube_medium"]
            faces = [[{"translate": [0, 0, h]}], [{"rotate": [180, 0, 1, 0]}, {"translate": [0, 0, -h]}],
                     [{"rotate": [90, 0, 1, 0]}, {"translate": [h, 0, 0]}], [{"rotate": [-90, 0, 1, 0]}, {"translate": [-h, 0, 0]}],
                     [{"rotate": [-90, 1, 0, 0]}, {"translate": [0, h, 0]}], [{"rotate": [90, 1, 0, 0]}, {"translate": [0, -h, 0]}]]
            medium = {"type": "homogeneous", "total": s["sigma_t"], "albedo": s["albedo"]}
            if "grid" in s:  # the grid's unit cube fills the cube
                c = s.get("translate", [0, 0, 0])
                medium.update({"type": "heterogeneous", "filename": s["grid"],
                               "bounds": [[x - h for x in c], [x + h for x in c]]})
            surfaces.append({"type": "group", "transform": t, "interior": medium,
                             "children": [{"type": "quad", "size": 2 * h, "transform": f} for f in faces]})
            continue
        if "emit" in s:
            mat = {"type": "diffuse_light", "emit": s["emit"]}
        elif "metal_alpha" in s:
            mat = {"type": "rough_conductor", "alpha": s["metal_alpha"], "albedo": 1}
        elif "glass_ior" in s:
            mat = {"type": "dielectric", "ior": s["glass_ior"]}
        else:
            mat = {"type": "lambertian", "albedo": s["diffuse"]}
        if "obj" in s:
            surfaces.append({"type": "mesh", "filename": os.path.join(CBOX, s["obj"]), "material": mat, "transform": t})
        elif "sphere" in s:
            surfaces.append({"type": "sphere", "radius": s["sphere"], "material": mat, "transform": t})
        else:  # rect: Mitsuba's rectangle spans [-1,1]^2 scaled, facing +z, rotated to face +y (or down)
            rx = 90 if s.get("facing") == "down" else -90
            surfaces.append({"type": "quad", "size": 2 * s["rect"], "material": mat,
                             "transform": [{"rotate": [rx, 1, 0, 0]}] + t})
    c = d["camera"]
    scene = {
        "camera": {"transform": {"from": c["from"], "at": c["at"], "up": c["up"]}, "vfov": c["vfov"], "resolution": res},
        "sampler": {"type": sampler, "samples": spp},
        "integrator": {"type": "path_tracer_mis", "max_bounces": d["max_bounces"], "rr_depth": 5},
        "surfaces": surfaces,
    }
    if d["env"]:
        scene["background"] = {"type": "envmap", "filename": d["env"]["filename"],
                               "transform": {"rotate": [d["env"]["rotate_y"], 0, 1, 0]}}
    return scene


def mitsuba_scene(mi, d, res, spp, sampler="independent"):
    T = mi.ScalarTransform4f
    c = d["camera"]
    scene = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": d["max_bounces"] + 1, "rr_depth": 5},
        "sensor": {"type": "perspective", "fov": c["vfov"], "fov_axis": "y",
                   "to_world": T().look_at(origin=c["from"], target=c["at"], up=c["up"]),
                   "sampler": {"type": sampler, "sample_count": spp},
                   "film": {"type": "hdrfilm", "width": res[0], "height": res[1], "rfilter": {"type": "box"},
                            "pixel_format": "rgb"}},
    }
    for i, s in enumerate(d["shapes"]):
        t = T().translate(s.get("translate", [0, 0, 0]))
        if "cube_medium" in s:
            h = s["cube_medium"]
            medium = {"type": "homogeneous", "sigma_t": float(s["sigma_t"]), "albedo": float(s["albedo"])}
            if "grid" in s:  # gridvolume's to_world places its unit cube: onto the cube's [-h, h]^3
                medium = {"type": "heterogeneous", "albedo": float(s["albedo"]), "scale": float(s["sigma_t"]),
                          "sigma_t": {"type": "gridvolume", "filename": s["grid"],
                                      "to_world": t @ T().translate([-h, -h, -h]) @ T().scale(2 * h)}}
            scene["shape%d" % i] = {"type": "cube", "to_world": t @ T().scale(h), "bsdf": {"type": "null"},
                                    "interior": medium}
            scene["integrator"]["type"] = "volpath"
            continue
        if "obj" in s:
            sh = {"type": "obj", "filename": os.path.join(CBOX, s["obj"]), "to_world": t}
        elif "sphere" in s:
            sh = {"type": "sphere", "radius": s["sphere"], "to_world": t}
        else:
            rx = 90 if s.get("facing") == "down" else -90
            sh = {"type": "rectangle", "to_world": t @ T().rotate([1, 0, 0], rx) @ T().scale(s["rect"])}
        if "emit" in s:
            sh["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": s["emit"]}}
            sh["bsdf"] = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0, 0, 0]}}
        elif "metal_alpha" in s:
            sh["bsdf"] = {"type": "roughconductor", "distribution": "ggx", "alpha": s["metal_alpha"], "material": "none"}
        elif "glass_ior" in s:
            sh["bsdf"] = {"type": "dielectric", "int_ior": s["glass_ior"], "ext_ior": 1.0}
        else:
            sh["bsdf"] = {"type": "diffuse", "reflectance": {"type": "rgb", "value": s["diffuse"]}}
        scene["shape%d" % i] = sh
    if d["env"]:
        scene["env"] = {"type": "envmap", "filename": d["env"]["filename"],
                        "to_world": T().rotate([0, 1, 0], d["env"]["rotate_y"])}
    return scene


def read_pfm(path):
    with open(path, "rb") as f:
        f.readline()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        a = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4").reshape(h, w, 3)
    return a[::-1].astype(np.float64)


def run_musa(musa, scene_json, spp, out, seed=53, flags=()):
    path = out + ".json"
    with open(path, "w") as f:
        json.dump(scene_json, f)
    t0 = time.perf_counter()
    r = subprocess.run(["/usr/bin/time", "-f", "%M", musa, "render", path, "--spp", str(spp), "--seed", str(seed),
                        "-o", out + ".pfm", *flags],
                       capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(r.stderr)
    line = [l for l in r.stderr.splitlines() if l.startswith("rendered")][0]
    m = re.search(r"([0-9.]+ ?[kMG]?)samples/s, ([0-9.]+ ?[kMG]?)rays/s \(([0-9]+)% any-hit\)", line)
    # The render's own rate (musa's summary line: the render, without start-up, loading and
    # writing the image), as Mitsuba's is timed around mi.render() alone.
    rays = {"rays_per_sample": parse_count(m.group(2)) / parse_count(m.group(1)), "shadow": float(m.group(3)) / 100,
            "samples_per_s": parse_count(m.group(1))}
    peak_kib = int(r.stderr.strip().splitlines()[-1])
    return read_pfm(out + ".pfm"), dt, rays, peak_kib


def parse_count(text):
    """musa's counts: "10.09 M" -> 1.009e7."""
    m = re.fullmatch(r"([0-9.]+) ?([kMG]?)", text.strip())
    return float(m.group(1)) * {"": 1, "k": 1e3, "M": 1e6, "G": 1e9}[m.group(2)]


PROBE_MODES = {"closest hit, one ray at a time": "closest_1", "any hit (shadow rays), one at a time": "any_1",
               "closest hit, packets of 8": "closest_8", "any hit, packets of 8": "any_8"}


def run_probe(musa, scene_path):
    """`musa raybench` on a scene's geometry: Embree's rays/s for random rays, by query and width."""
    r = subprocess.run([musa, "raybench", scene_path], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(r.stderr)
    probe = {}
    for line in r.stdout.splitlines():
        m = re.match(r"\s+(.+?)\s+([0-9.]+ ?[kMG]?) ?rays/s", line)
        if m and m.group(1) in PROBE_MODES:
            probe[PROBE_MODES[m.group(1)]] = parse_count(m.group(2))
    return probe


def tracing_bound(probe, rays):
    """Rays/s the probe reaches on musa's mix of closest-hit and shadow rays, one at a time
    and in packets of 8, and the samples/s each would give if tracing were all a render did."""
    f = rays["shadow"]
    single = 1 / ((1 - f) / probe["closest_1"] + f / probe["any_1"])
    packet = 1 / ((1 - f) / probe["closest_8"] + f / probe["any_8"])
    return single, packet, single / rays["rays_per_sample"], packet / rays["rays_per_sample"]


def run_mitsuba(variant, name, res, spp, sampler="independent", seed=0, tag=""):
    """Renders in a child process (one variant per process), returns image, seconds, peak KiB."""
    code = (
        "import sys, json, time, resource, numpy as np\n"
        "sys.path.insert(0, %r)\n"
        "import compare_mitsuba as cm, mitsuba as mi\n"
        "mi.set_variant(%r)\n"
        "d = cm.SCENES[%r]\n"
        "scene = mi.load_dict(cm.mitsuba_scene(mi, d, %r, %d, %r))\n"
        "t0 = time.perf_counter(); img = np.array(mi.render(scene, seed=%d)); dt = time.perf_counter() - t0\n"
        "np.save(sys.argv[1], img)\n"
        "print(dt, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\n"
    ) % (HERE, variant, name, res, spp, sampler, seed)
    out = os.path.join(CACHE, "mi_%s%s.npy" % (variant, tag))
    env = dict(os.environ)
    llvm = "/usr/lib/x86_64-linux-gnu/libLLVM-19.so"
    if "DRJIT_LIBLLVM_PATH" not in env and os.path.exists(llvm):
        env["DRJIT_LIBLLVM_PATH"] = llvm
    r = subprocess.run([sys.executable, "-c", code, out], capture_output=True, text=True, env=env)
    if r.returncode != 0:
        raise RuntimeError(r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "failed")
    # (the last two numbers: Mitsuba may print warnings, with colour codes, before them)
    dt, peak = re.findall(r"([0-9.]+)\s+([0-9]+)\s*$", r.stdout)[-1]
    return np.load(out).astype(np.float64), float(dt), int(peak)


def machine_info(musa):
    """What the ratios depend on besides the two renderers' code: the CPU and its vector
    units (Mitsuba's llvm variant compiles its kernels for the widest one the CPU has,
    Embree picks its kernels by them too, and musa's own code uses SSE2 alone), the core
    count, and the versions measured."""
    info = {"cpu": "unknown", "cores": os.cpu_count(), "vector_isa": []}
    try:
        with open("/proc/cpuinfo") as f:
            text = f.read()
        fields = dict(re.findall(r"^(model name|cpu family|model)\s*:\s*(.*)$", text, re.M))
        info["cpu"] = "%s (family %s, model %s)" % (fields.get("model name", "?"), fields.get("cpu family", "?"),
                                                    fields.get("model", "?"))
        flags = set(re.search(r"^flags\s*:(.*)$", text, re.M).group(1).split())
        info["vector_isa"] = [x for x in ("sse4_2", "avx", "avx2", "fma", "avx512f") if x in flags]
    except (OSError, AttributeError):
        pass
    try:
        from importlib.metadata import version
        info["mitsuba"], info["drjit"] = version("mitsuba"), version("drjit")
    except Exception:  # not installed: the Mitsuba rows say so
        info["mitsuba"] = info["drjit"] = None
    try:
        info["musa"] = subprocess.run([musa, "--version"], capture_output=True, text=True).stdout.strip() or None
    except OSError:  # no binary: its first render says so
        info["musa"] = None
    return info


def compare_samplers(args, samplers, res, results):
    """musa's RMSE at equal spp for each sampler, one render each (seed 53), against the cached
    reference. The reference (independent samples) has noise of its own, in quadrature with
    every figure: its variance is independent's at --spp times spp / ref-spp, estimated from
    that render; figures with it removed are in parentheses."""
    spps = sorted({16, args.spp})
    print("\nmusa's samplers: RMSE against the reference (in parentheses: without the reference's own noise)")
    print("%-14s %-12s " % ("scene", "sampler") + " ".join("%18s" % ("%d spp" % n) for n in spps))
    for name in args.scenes.split(","):
        d = SCENES[name]
        ref = read_pfm(os.path.join(CACHE, "%s_ref_%d_%d.pfm" % (name, args.res, args.ref_spp)))
        rmse = {}
        for sampler in samplers:
            for spp in spps:
                img, _, _, _ = run_musa(args.musa, musa_scene(d, res, spp, sampler), spp,
                                        os.path.join(CACHE, "%s_%s" % (name, sampler)))
                rmse[sampler, spp] = float(np.sqrt(np.mean((img - ref) ** 2)))
        floor = 0.0
        if ("independent", args.spp) in rmse:
            r = args.spp / args.ref_spp
            floor = rmse["independent", args.spp] * np.sqrt(r / (1 + r))
        clean = {k: float(np.sqrt(max(0.0, v * v - floor * floor))) for k, v in rmse.items()}
        for sampler in samplers:
            print("%-14s %-12s " % (name, sampler) +
                  " ".join("%18s" % ("%.4f (%.4f)" % (rmse[sampler, n], clean[sampler, n])) for n in spps))
        print("%-14s %-12s %18s" % (name, "(reference)", "noise %.4f" % floor))
        results.setdefault(name, {})["musa samplers"] = {
            "spp": spps, "reference_noise": float(floor),
            "rmse": {x: [rmse[x, n] for n in spps] for x in samplers},
            "rmse_without_reference_noise": {x: [clean[x, n] for n in spps] for x in samplers}}


def compare_best_samplers(args, res, results, variant):
    """Each renderer with its best samplers at --spp, beside independent against independent:
    musa's sobol and zsobol, Mitsuba's multijitter, orthogonal and ldsampler (in `variant`,
    the faster Mitsuba variant of the main table). Interleaved rounds (--runs); per render its
    seconds and its RMSE against two references, musa's (the main table's) and Mitsuba's own
    (rendered once at --ref-spp with independent samples, cached in bench/.cache). The speed
    to equal error is 1 / (seconds x RMSE^2): it does not depend on the spp, so Mitsuba's
    samplers that round the sample count up (orthogonal to a prime squared, multijitter to a
    product of two near factors) compare fairly. Musa's figure over Mitsuba's is reported for
    the best of each and for independent against independent."""
    musa_samplers, mi_samplers = ["independent", "sobol", "zsobol"], ["independent", "multijitter", "orthogonal",
                                                                      "ldsampler"]
    print("\nBest samplers at %d spp: median seconds and RMSE against musa's and against Mitsuba's (%s) reference"
          % (args.spp, variant))
    print("%-14s %-26s %9s %10s %10s %14s" % ("scene", "renderer, sampler", "seconds", "RMSE musa", "RMSE mi",
                                              "1/(t RMSE^2)"))
    for name in args.scenes.split(","):
        d = SCENES[name]
        ref_musa = read_pfm(os.path.join(CACHE, "%s_ref_%d_%d.pfm" % (name, args.res, args.ref_spp)))
        ref_mi_path = os.path.join(CACHE, "mi_ref_%s_%d_%d.npy" % (name, args.res, args.ref_spp))
        if not os.path.exists(ref_mi_path):
            img, _, _ = run_mitsuba(variant, name, res, args.ref_spp, seed=977, tag="_ref")
            np.save(ref_mi_path, img)
        ref_mi = np.load(ref_mi_path)
        rows = [("musa " + s, s, None) for s in musa_samplers] + [("mitsuba " + s, s, variant) for s in mi_samplers]
        got = {label: {"t": [], "musa": [], "mi": []} for label, _, _ in rows}
        for k in range(args.runs):
            for label, sampler, v in rows:
                if v is None:
                    img, _, rays, _ = run_musa(args.musa, musa_scene(d, res, args.spp, sampler), args.spp,
                                               os.path.join(CACHE, name + "_best"), seed=100 + k)
                    t = res[0] * res[1] * args.spp / rays["samples_per_s"]
                else:
                    img, t, _ = run_mitsuba(v, name, res, args.spp, sampler, seed=100 + k)
                got[label]["t"].append(t)
                got[label]["musa"].append(float(np.sqrt(np.mean((img - ref_musa) ** 2))))
                got[label]["mi"].append(float(np.sqrt(np.mean((img - ref_mi) ** 2))))
        eff = {}
        for label, _, _ in rows:
            g = got[label]
            t, em, ei = (statistics.median(g[x]) for x in ("t", "musa", "mi"))
            eff[label] = 1 / (t * ei * ei)
            print("%-14s %-26s %9.3f %10.4f %10.4f %14.1f" % (name, label, t, em, ei, eff[label]))
        best_musa = max((eff[l], l) for l, _, v in rows if v is None)
        best_mi = max((eff[l], l) for l, _, v in rows if v is not None)
        indep = eff["musa independent"] / eff["mitsuba independent"]
        print("%-14s %-26s musa's best (%s) reaches equal RMSE against Mitsuba's reference %.2fx sooner than "
              "Mitsuba's best (%s); independent against independent %.2fx" % (
                  name, "  best samplers", best_musa[1].split()[-1], best_musa[0] / best_mi[0],
                  best_mi[1].split()[-1], indep))
        results.setdefault(name, {})["best_samplers"] = {
            "variant": variant, "spp": args.spp,
            "per_renderer": {l: {k: statistics.median(v) for k, v in got[l].items()} for l in got},
            "equal_rmse_speedup_best": best_musa[0] / best_mi[0], "best": [best_musa[1], best_mi[1]],
            "equal_rmse_speedup_independent": indep}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--musa", default=os.path.join(REPO, "build/release/musa"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--res", type=int, default=256)
    ap.add_argument("--ref-spp", type=int, default=2048)
    ap.add_argument("--json", default=os.path.join(HERE, "results.json"))
    ap.add_argument("--scenes", default=",".join(SCENES), help="comma-separated subset of " + ",".join(SCENES))
    ap.add_argument("--samplers", default="independent,cmj,sobol,zsobol",
                    help="musa samplers whose RMSE at 16 spp and --spp is compared on every scene ('' skips)")
    ap.add_argument("--no-best-samplers", dest="best_samplers", action="store_false",
                    help="skip the comparison of each renderer's best samplers against a Mitsuba reference")
    ap.add_argument("--best-samplers-only", action="store_true",
                    help="that comparison alone (the musa references rendered if not cached)")
    args = ap.parse_args()
    os.makedirs(CACHE, exist_ok=True)
    res = [args.res, args.res]
    machine = machine_info(args.musa)
    results = {"machine": machine}
    print("machine: %s, %s cores, vector units %s; %s, Mitsuba %s (Dr.Jit %s)" % (
        machine["cpu"], machine["cores"], " ".join(machine["vector_isa"]) or "?", machine["musa"],
        machine["mitsuba"], machine["drjit"]))
    if "avx512f" in machine["vector_isa"]:
        print("(AVX-512 present: Mitsuba's llvm_ad_rgb runs 16 lanes wide, twice AVX2's 8)")
    print("%-14s %-18s %14s %12s %10s %10s %10s" % ("scene", "renderer", "samples/s", "range", "rays/s", "peak MiB",
                                                     "RMSE"))
    for name in [] if args.best_samplers_only else args.scenes.split(","):
        d = SCENES[name]
        ref_path = os.path.join(CACHE, "%s_ref_%d_%d" % (name, args.res, args.ref_spp))
        if not os.path.exists(ref_path + ".pfm"):
            # Another seed than the measured renders, so their noise is independent of it.
            run_musa(args.musa, musa_scene(d, res, args.ref_spp), args.ref_spp, ref_path, seed=977)
        ref = read_pfm(ref_path + ".pfm")
        results[name] = {}
        # musa twice: batched (its default) and one path at a time, the loop before it.
        rows = [("musa", None), ("musa --one-path", None)] + [("mitsuba " + v, v) for v in ("scalar_rgb", "llvm_ad_rgb")]
        # Rounds of one run of each renderer in turn, rather than all of one renderer's runs
        # and then the next's, so that a machine whose speed drifts slows all of them alike,
        # and each round's ratio compares renders made minutes apart at most.
        runs = {label: {"rates": [], "walls": [], "rmses": [], "peak": 0, "rays": None, "means": [], "probes": [],
                        "error": None} for label, _ in rows}
        for k in range(args.runs):
            for label, variant in rows:
                r = runs[label]
                if r["error"]:
                    continue
                try:
                    if variant is None:
                        flags = ["--one-path"] if label.endswith("--one-path") else []
                        img, dt, r["rays"], pk = run_musa(args.musa, musa_scene(d, res, args.spp), args.spp,
                                                          os.path.join(CACHE, name + "_musa"), flags=flags)
                        # The probe right after each render, so that each render's share of
                        # it compares the same state of a machine whose speed drifts.
                        r["probes"].append(run_probe(args.musa, os.path.join(CACHE, name + "_musa.json")))
                        r["walls"].append(res[0] * res[1] * args.spp / dt)
                        r["rates"].append(r["rays"]["samples_per_s"])
                    else:
                        img, dt, pk = run_mitsuba(variant, name, res, args.spp)
                        r["rates"].append(res[0] * res[1] * args.spp / dt)
                    r["rmses"].append(float(np.sqrt(np.mean((img - ref) ** 2))))
                    r["means"].append(float(img.mean()))
                    r["peak"] = max(r["peak"], pk)
                except Exception as e:  # e.g. llvm_ad_rgb without a usable libLLVM
                    r["error"] = str(e)
        for label, _ in rows:
            r = runs[label]
            if r["error"]:
                # (the last line of the error says why; the first names a generated kernel)
                why = [l for l in r["error"].strip().splitlines() if l.strip()]
                print("%-14s %-18s unavailable: %s" % (name, label, (why[-1] if why else "")[:160]))
                continue
            rates, walls, rmses, peak, rays, means, probes = (r[x] for x in ("rates", "walls", "rmses", "peak", "rays",
                                                                                "means", "probes"))
            med = statistics.median(rates)
            rays_s = "%.2fM" % (med * rays["rays_per_sample"] / 1e6) if rays else "-"
            print("%-14s %-18s %14.0f %5.0f-%-6.0f %10s %10.1f %10.4f   (mean %.4f, reference %.4f)" % (
                name, label, med, min(rates), max(rates), rays_s, peak / 1024, statistics.median(rmses),
                statistics.median(means), ref.mean()))
            results[name][label] = {"samples_per_s_median": med, "samples_per_s_range": [min(rates), max(rates)],
                                    "peak_mib": peak / 1024, "rmse_median": statistics.median(rmses),
                                    "mean": statistics.median(means), "reference_mean": float(ref.mean())}
            if walls:
                print("%-14s %-18s %14.0f %5.0f-%-6.0f   (samples/s by wall time: start-up, loading and output too)"
                      % (name, "  musa, wall time", statistics.median(walls), min(walls), max(walls)))
                results[name][label]["samples_per_s_wall_median"] = statistics.median(walls)
                results[name][label]["samples_per_s_wall_range"] = [min(walls), max(walls)]
            if rays:
                # The same rays/s figures as the render, against what Embree allows on this
                # geometry: per run (render and its probe), then the median.
                bounds = [tracing_bound(p, rays) for p in probes]
                shares = [rate * rays["rays_per_sample"] / b[0] for rate, b in zip(rates, bounds)]
                wall_shares = [rate * rays["rays_per_sample"] / b[0] for rate, b in zip(walls, bounds)]
                single, packet, cap1, cap8 = (statistics.median(b[i] for b in bounds) for i in range(4))
                musa_rays = med * rays["rays_per_sample"]
                print("%-14s %-18s %.2f rays/sample (%.0f%% any-hit); the probe traces that mix at %.2fM rays/s "
                      "(%.2fM in packets of 8): musa at %.0f%% (%.0f-%.0f%% over the runs); tracing alone caps "
                      "samples/s at %.0f (%.0f)" % (
                          name, "  Embree probe", rays["rays_per_sample"], 100 * rays["shadow"], single / 1e6,
                          packet / 1e6, 100 * statistics.median(shares), 100 * min(shares), 100 * max(shares),
                          cap1, cap8))
                print("%-14s %-18s by wall time: musa at %.0f%% (%.0f-%.0f%%)" % (
                    name, "", 100 * statistics.median(wall_shares), 100 * min(wall_shares), 100 * max(wall_shares)))
                results[name][label].update({"rays_per_s": musa_rays, "rays_per_sample": rays["rays_per_sample"],
                                             "any_hit_fraction": rays["shadow"], "probe_rays_per_s": probes,
                                             "probe_rays_per_s_for_mix": {"single": single, "packets_of_8": packet},
                                             "share_of_probe_median": statistics.median(shares),
                                             "share_of_probe_per_run": shares,
                                             "share_of_probe_by_wall_time_median": statistics.median(wall_shares),
                                             "tracing_bound_samples_per_s": {"single": cap1, "packets_of_8": cap8}})
        # The issue's measure: musa against the faster Mitsuba variant (by median) measured
        # in this run, as the median of the rounds' ratios.
        peers = [(results[name][k]["samples_per_s_median"], k) for k in results[name] if k.startswith("mitsuba")]
        if "musa" in results[name] and peers:
            peer = max(peers)[1]
            ratios = [a / b for a, b in zip(runs["musa"]["rates"], runs[peer]["rates"])]
            # A variant that failed (llvm_ad_rgb without a usable libLLVM) leaves a ratio
            # against the other only, which is not the issue's measure: say so.
            missing = [label for label, _ in rows if label.startswith("mitsuba") and runs[label]["error"]]
            note = ("the faster variant here; target 1.5x" if not missing else
                    "NOT the target's measure: %s failed" % ", ".join(m.split()[-1] for m in missing))
            print("%-14s %-18s %.2fx the samples/s of %s (%.2f-%.2fx over the rounds; %s)" % (
                name, "  musa vs Mitsuba", statistics.median(ratios), peer, min(ratios), max(ratios), note))
            results[name]["musa_vs_fastest_mitsuba"] = {"ratio_median": statistics.median(ratios),
                                                        "ratio_per_round": ratios, "peer": peer,
                                                        "variants_failed": missing}
            # How fast each reaches a clean image: an unbiased render's squared error falls
            # as 1/spp, so the time to a given RMSE goes as RMSE^2 / (samples/s) at equal
            # spp, and musa's speed-up to equal error is the samples/s ratio times the
            # squared RMSE ratio (per round, then the median). That holds only where the
            # error does fall so: a musa render at a quarter of the spp checks it (its RMSE
            # should be twice as large). Heavy-tailed noise, as the glass sphere's caustics,
            # falls more slowly at these spp, and there the figure means nothing.
            speedups = [a / b * (eb / ea) ** 2 for a, b, ea, eb in
                        zip(runs["musa"]["rates"], runs[peer]["rates"], runs["musa"]["rmses"], runs[peer]["rmses"])]
            quarter = max(1, args.spp // 4)
            img_q = run_musa(args.musa, musa_scene(d, res, quarter), quarter, os.path.join(CACHE, name + "_musa_q"))[0]
            falls = float(np.sqrt(np.mean((img_q - ref) ** 2))) / statistics.median(runs["musa"]["rmses"])
            expected = (args.spp / quarter) ** 0.5
            holds = abs(falls / expected - 1) < 0.25
            print("%-14s %-18s %.2fx faster than %s to equal RMSE (%.2f-%.2fx over the rounds: samples/s ratio "
                  "times squared RMSE ratio)%s" % (
                      name, "", statistics.median(speedups), peer, min(speedups), max(speedups),
                      "" if holds else "; NOT meaningful here: musa's RMSE falls %.2fx from %d to %d spp, not %.2fx "
                      "(heavy-tailed noise)" % (falls, quarter, args.spp, expected)))
            results[name]["musa_vs_fastest_mitsuba"].update({"time_to_equal_rmse_speedup_median":
                                                             statistics.median(speedups),
                                                             "time_to_equal_rmse_speedup_per_round": speedups,
                                                             "rmse_falls_from_quarter_spp": falls,
                                                             "rmse_falls_as_expected": holds})
    for name in args.scenes.split(",") if args.best_samplers_only else []:
        ref_path = os.path.join(CACHE, "%s_ref_%d_%d" % (name, args.res, args.ref_spp))
        if not os.path.exists(ref_path + ".pfm"):
            run_musa(args.musa, musa_scene(SCENES[name], res, args.ref_spp), args.ref_spp, ref_path, seed=977)
    samplers = [x for x in args.samplers.split(",") if x and not args.best_samplers_only]
    if samplers:
        compare_samplers(args, samplers, res, results)
    if args.best_samplers:
        # Against the faster Mitsuba variant where it ran (llvm_ad_rgb needs a usable libLLVM).
        variant = "llvm_ad_rgb"
        try:
            run_mitsuba(variant, args.scenes.split(",")[0], [16, 16], 1)
        except Exception:
            variant = "scalar_rgb"
        compare_best_samplers(args, res, results, variant)
    with open(args.json, "w") as f:
        json.dump(results, f, indent=2)
    print("wrote", args.json)


if __name__ == "__main__":
    main()
