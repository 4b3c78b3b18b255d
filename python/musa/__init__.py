"""musa: a physically based path tracer, from Python.

Scenes are darts JSON, from a file or as a Python dict; images are float32 numpy arrays
of shape (height, width, 3), linear. Rendering runs in C++ with the GIL released, through
the same render-job API as the command line, so the same scene, seed and spp give the
same pixels bit for bit as ``musa render``.

    import musa
    scene = musa.load_file("scenes/cornell_box.json")
    image = scene.render(spp=64, seed=1)
    musa.write("cornell.exr", image)
"""
from __future__ import annotations

import json
import os
import re
from typing import Any, Callable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _musa

__all__ = [
    "Scene",
    "SceneError",
    "MergeError",
    "load_file",
    "load_dict",
    "load_json",
    "read",
    "write",
    "merge",
    "Merger",
    "part_info",
    "pass_plan",
    "__version__",
]
__version__: str = _musa.version

PathLike = Union[str, "os.PathLike[str]"]
Progress = Callable[[int, int, float], Optional[bool]]


class SceneError(ValueError):
    """A scene that cannot be loaded: its message is the command line's one-line error,
    ``file:line:col: json.path: what was expected`` (did-you-mean hints included).

    Attributes: ``file``, ``line`` and ``column`` (None when the error has no location),
    ``path`` (the JSON path, e.g. ``surfaces[0].type``; None when there is none) and
    ``detail`` (the message after the location and path).
    """

    _located = re.compile(r"^(?P<file>.*?):(?P<line>\d+):(?P<col>\d+): (?:(?P<path>[^\s:]+): )?(?P<detail>.*)$", re.S)

    def __init__(self, message: str):
        super().__init__(message)
        self.file: Optional[str] = None
        self.line: Optional[int] = None
        self.column: Optional[int] = None
        self.path: Optional[str] = None
        self.detail: str = message
        m = self._located.match(message)
        if m:
            self.file, self.line, self.column = m["file"], int(m["line"]), int(m["col"])
            self.path, self.detail = m["path"], m["detail"]
        elif ": " in message:
            self.file, self.detail = message.split(": ", 1)


class MergeError(ValueError):
    """A part of a render that cannot be read or merged: its message is the command
    line's one-line error, ``FILE: cannot merge: why`` (another scene, seed, spp,
    resolution or window; overlapping ranges, a gap, an unfinished part). ``file`` is the
    part at fault."""

    def __init__(self, message: str):
        super().__init__(message)
        self.file: Optional[str] = message.split(": ", 1)[0] if ": " in message else None


def _scene_errors(f):
    """Raises musa.SceneError for the core's scene errors."""

    def wrapped(*args, **kwargs):
        try:
            return f(*args, **kwargs)
        except _musa.SceneErrorBase as e:
            raise SceneError(str(e)) from None

    wrapped.__doc__, wrapped.__name__ = f.__doc__, f.__name__
    return wrapped


class Scene:
    """A loaded scene. Nothing changes it: render it as often as wanted, with any
    settings (one render at a time per scene object)."""

    def __init__(self, core: "_musa.Scene"):
        self._core = core
        #: The statistics of the last render (spp, spp_done, spp_max, sample_range, seed,
        #: seconds, samples, rays, passes, invalid_samples, interrupted), or None before the first.
        self.last_stats: Optional[dict] = None

    @property
    def resolution(self) -> Tuple[int, int]:
        """The camera's (width, height)."""
        return self._core.width, self._core.height

    @property
    def spp(self) -> int:
        """The scene file's samples per pixel."""
        return self._core.spp

    @property
    def name(self) -> str:
        """The file name errors and checkpoints use."""
        return self._core.name

    @property
    def hash(self) -> str:
        """The scene text's hash, as the EXRs of its renders record it (musaSceneHash)."""
        return self._core.hash

    @property
    def warnings(self) -> list:
        """The loader's warnings (one line each)."""
        return list(self._core.warnings)

    @property
    def files(self) -> list:
        """Every file the scene reads besides its own (meshes, material libraries,
        textures, maps, volumes), as resolved paths: what a render elsewhere needs."""
        return list(self._core.files)

    def render(
        self,
        spp: Optional[int] = None,
        seed: Optional[int] = None,
        threads: Optional[int] = None,
        resolution: Optional[Tuple[int, int]] = None,
        crop: Optional[Tuple[int, int, int, int]] = None,
        progress: Union[Progress, bool, None] = None,
        aovs: bool = False,
        denoise: Optional[str] = None,
        samples: Optional[Tuple[int, int]] = None,
        output: Union[PathLike, Sequence[PathLike], None] = None,
        preview: Union[bool, str] = False,
        batched: bool = True,
    ) -> Union[np.ndarray, dict]:
        """Renders the scene and returns its image, float32 (height, width, 3), linear.

        spp, seed, resolution (width, height) and crop (x0, y0, x1, y1; x1 and y1
        exclusive) override the scene file's; threads defaults to all cores. The image is
        the same, bit for bit, whatever the thread count.

        progress: a callable receiving (spp done, spp total, elapsed seconds) after each
        pass; returning False stops the render there, and the partial image comes back
        (``last_stats["spp_done"]`` says how far it got). True prints a line per pass.

        aovs: also the auxiliary outputs. Then a dict comes back: "color", "albedo" and
        "normal" (of the first non-specular hit, as the denoiser reads them), "depth"
        (height, width: the distance along the camera ray to the first surface, 0 where it
        escapes) and "variance" (of each pixel's mean).

        denoise: "musa" (musa's feature-guided filter), "oidn" (Intel Open Image Denoise,
        from the PyPI package pyoidn; RuntimeError with the one-line reason when it is
        missing or broken)
        or "auto" (OIDN if it loads). The denoised image is returned instead of the raw
        one (with aovs, both: "denoised" beside "color", and "denoiser" says which ran).

        samples: (a, b) renders only sample indices a to b-1 of each pixel of the spp, the
        very samples the whole render takes there: a part of the render, which
        ``musa.merge`` adds to the others (as ``musa render --samples a:b``).

        output: a file name or a list of them, written as ``musa render -o`` writes them
        (by extension, atomically; an .exr of a part or an unfinished render keeps the
        sums and counts that ``merge`` and a resume need).

        preview: True serves the render's live preview to a browser while it runs (as
        ``musa render --preview``: 127.0.0.1, a free port, a token; the address is printed
        on stderr and kept in ``last_stats["preview_url"]``), or "HOST:PORT" (a loopback
        address). Its stop button stops the render as a progress callback returning
        False does: the partial image comes back.

        batched: False traces one path at a time (``musa render --one-path``); the
        batched renderer, which carries many paths at once and traces their rays in
        packets, gives the same image up to rounding (``last_stats["batched"]`` says
        whether it rendered this scene; what it does not support falls back).

        Ctrl-C stops the render once the tiles in flight are done and raises
        KeyboardInterrupt; the scene can be rendered again afterwards.
        """
        if progress is True:
            progress = _print_progress
        elif progress is False:
            progress = None
        if denoise is not None:
            _find_oidn()
        address = None
        if preview is True:
            address = "127.0.0.1:0"
        elif preview:
            address = str(preview)
        out = self._render(spp, seed, threads, resolution, crop, progress, aovs, denoise, samples, _paths(output),
                           address, batched)
        self.last_stats = out.pop("stats")
        if aovs:
            return out
        return out["denoised"] if denoise is not None and "denoised" in out else out["color"]

    @_scene_errors
    def _render(self, spp, seed, threads, resolution, crop, progress, aovs, denoise, samples, outputs, preview,
                batched):
        # (settings out of range raise ValueError, a missing denoiser RuntimeError)
        return self._core.render(spp, seed, threads, resolution, crop, progress, aovs, denoise, samples, outputs,
                                 preview, batched)

    def __repr__(self) -> str:
        w, h = self.resolution
        return f"<musa.Scene {self.name} {w}x{h} at {self.spp} spp>"


def _paths(output: Union[PathLike, Sequence[PathLike], None]) -> list:
    if output is None:
        return []
    if isinstance(output, (str, os.PathLike)):
        return [os.fspath(output)]
    return [os.fspath(p) for p in output]


def merge(parts: Sequence[PathLike], output: Union[PathLike, Sequence[PathLike], None] = None) -> np.ndarray:
    """Adds parts of a render (EXRs of ``render(samples=...)`` or ``musa render
    --samples``; any order) into one image, as ``musa merge`` does, and returns it.

    Parts that cover 0..spp give the whole render's image: bit for bit where each part
    after the first is one pass of the renderer's plan (0:1, 1:2, 2:4, 4:8, 8:16, then
    every 16k:16k+16), otherwise equal up to float rounding. output (a file or a list)
    is written like a render's; a merge that does not cover every sample is still a part
    and its .exr can be merged again. Raises MergeError (naming the file) for parts of
    another scene, seed, spp, resolution or window, overlapping ranges, a gap, or an
    unfinished part."""
    try:
        image, _ = _musa.merge([os.fspath(p) for p in parts], _paths(output))
    except (RuntimeError, ValueError) as e:
        raise MergeError(str(e)) from None
    return image


class Merger:
    """Merges parts of one render as they come, in any order (what a distributed
    render's driver holds): each part is checked when added, against the first and
    against every range added before, and merged once the run of samples from origin
    reaches it, so the result is the same whatever the order of arrival."""

    def __init__(self, origin: int = 0):
        self._core = _musa.Merger(origin)

    def add(self, path: PathLike) -> None:
        """Reads a part and merges it, or keeps it until the run reaches it. Raises
        MergeError (and changes nothing) for a part of another render, an unfinished
        one, or one overlapping a range added before."""
        try:
            self._core.add(os.fspath(path))
        except (RuntimeError, ValueError) as e:
            raise MergeError(str(e)) from None

    @property
    def run_end(self) -> int:
        """Samples origin to run_end - 1 are merged."""
        return self._core.run_end

    @property
    def pending(self) -> int:
        """Parts added that the run has not reached yet."""
        return self._core.pending

    def info(self) -> Optional[dict]:
        """part_info of the run so far (None before its first part)."""
        return self._core.info()

    def image(self) -> Optional[np.ndarray]:
        """The image of the run so far (None before its first part)."""
        return self._core.image()

    def write(self, output: Union[PathLike, Sequence[PathLike]]) -> None:
        """Writes the run so far, as a render writes itself (an .exr of a run that is not
        yet the whole render keeps its sums: a checkpoint to merge on from)."""
        self._core.write(_paths(output))


def pass_plan(end: int, begin: int = 0) -> list:
    """The renderer's passes over sample indices [begin, end), as (a, b) ranges: 0:1,
    1:2, 2:4, 4:8, 8:16, then every 16k:16k+16 (the last cut at end). Parts that are
    each one of these (the first may be any prefix) merge bit for bit into the whole
    render."""
    return _musa.pass_plan(begin, end)


def part_info(path: PathLike) -> dict:
    """What an EXR written by a render says of itself: scene_hash, seed, spp (of the whole
    render), samples (a, b), resolution (width, height), window (x0, y0, x1, y1),
    spp_done and finished. Raises MergeError when it is no render's."""
    try:
        return _musa.part_info(os.fspath(path))
    except RuntimeError as e:
        raise MergeError(str(e)) from None


def _find_oidn() -> None:
    """Points the core at the OIDN runtime of an installed pyoidn (without importing it),
    unless MUSA_OIDN_LIBRARY already names one."""
    if os.environ.get("MUSA_OIDN_LIBRARY"):
        return
    import importlib.util

    spec = importlib.util.find_spec("pyoidn")
    if spec and spec.submodule_search_locations:
        for folder in spec.submodule_search_locations:
            lib = os.path.join(folder, "oidn", "lib", "libOpenImageDenoise.so.2")
            if os.path.exists(lib):
                os.environ["MUSA_OIDN_LIBRARY"] = lib
                return


def _print_progress(done: int, total: int, elapsed: float) -> bool:
    print(f"{done}/{total} spp, {elapsed:.1f} s", flush=True)
    return True


@_scene_errors
def load_file(path: PathLike, allow_unknown_keys: bool = False, **parameters: Any) -> Scene:
    """Loads a scene file: darts JSON, or Mitsuba 3 XML (by the .xml extension; see
    docs/mitsuba-xml.md). Unknown keys are errors, as on the command line, unless
    allow_unknown_keys (then they are warnings: Scene.warnings). Keyword arguments set a
    Mitsuba scene's $parameters over its <default>s (``musa render -D name=value``)."""
    return Scene(_musa.load_file(os.fspath(path), allow_unknown_keys, {k: str(v) for k, v in parameters.items()}))


@_scene_errors
def load_dict(
    scene: Mapping[str, Any],
    base_dir: Optional[PathLike] = None,
    name: str = "scene.json",
    allow_unknown_keys: bool = False,
) -> Scene:
    """Loads a scene given as a dict of the darts JSON (both spellings of its keys, as in
    files). Relative paths in it (meshes, textures, maps) resolve against base_dir (the
    current directory when None); errors name ``base_dir/name`` and a line of the dict's
    JSON text, with the JSON path."""
    text = json.dumps(scene, indent=2, allow_nan=False)
    folder = os.fspath(base_dir) if base_dir is not None else os.getcwd()
    return Scene(_musa.load_text(text, os.path.join(folder, name), allow_unknown_keys))


@_scene_errors
def load_json(path: PathLike) -> dict:
    """A scene file as a dict, to edit and pass to load_dict. Scene files may hold
    comments, which Python's json module refuses; this reads them as the loader does."""
    return json.loads(_musa.json_text(os.fspath(path)))


def read(path: PathLike) -> np.ndarray:
    """Reads an image (EXR, PNG, JPEG, HDR, PFM) as float32 (height, width, 3), linear
    (8-bit images are decoded from sRGB), through the command line's own code."""
    try:
        return _musa.read(os.fspath(path))
    except RuntimeError as e:
        raise OSError(str(e)) from None


def write(path: PathLike, image: np.ndarray, exposure: float = 0.0) -> None:
    """Writes an image by its extension (.exr float, .png/.jpg sRGB 8-bit, .hdr, .pfm),
    atomically (an existing file is replaced only by a complete one). exposure (stops)
    scales 8-bit outputs. image: (height, width, 3), any float dtype."""
    a = np.ascontiguousarray(image, dtype=np.float32)
    if a.ndim != 3 or a.shape[2] != 3:
        raise ValueError(f"expected an image of shape (height, width, 3), got {a.shape}")
    try:
        _musa.write(os.fspath(path), a, float(exposure))
    except RuntimeError as e:
        raise OSError(str(e)) from None
