"""beeview: see through an insect's compound eyes.

The Python API of the beeview C++ toolkit (thesis section 6 and appendix 8.4,
with the thesis' bugs fixed; docs/python.md walks through it)::

    import beeview
    r = beeview.Renderer()                 # the demo terrain, the honeybee eye
    r.position = [0, 5, 0]
    r.direction = [1.5, 0, -1]
    img = r.render()                       # (H, W, 3) uint8 bee view
    r.mode = "pinhole"; r.pinhole_fov = 80
    img2 = r.render(dtype="float32")       # (400, 500, 3) float32 in [0, 1]
    agent = r.render_agent()               # per-ommatidium colours (N, 3)

Submodules: beeview.eye (zone routine, species, borders), beeview.geo
(georeferences, UTM). Bad input raises beeview.InputError (a ValueError) with
the C++ message naming the file, line and field.
"""

import difflib as _difflib
import os as _os

from . import _core
from ._core import InputError, demo_scene, read_image, write_image, __version__
from . import eye, geo, season

__all__ = ["Renderer", "InputError", "demo_scene", "read_image", "write_image", "eye", "geo", "season", "__version__"]

# Settings accepted as keyword arguments (and properties), applied in this
# order (a preset before the count it resets, the up hint before the direction).
SETTINGS = (
    "mode", "quality", "sampler", "num_samples", "acceptance_angle", "ommatidium_size",
    "pinhole_width", "pinhole_height", "pinhole_fov",
    "panoramic_width", "panoramic_hfov", "panoramic_vfov",
    "background", "texture_filter", "position", "up", "direction",
)


_SETTING_TYPES = {
    "mode": "a str", "quality": "a str", "sampler": "a str", "texture_filter": "a str",
    "num_samples": "an int in [1, 100000]", "ommatidium_size": "an int in [1, 64]",
    "pinhole_width": "an int (pixels)", "pinhole_height": "an int (pixels)", "panoramic_width": "an int (pixels)",
    "acceptance_angle": "a number of degrees", "pinhole_fov": "a number of degrees",
    "panoramic_hfov": "a number of degrees", "panoramic_vfov": "a number of degrees",
    "heading": "a number of degrees",
}


def _path(value, name):
    if value is None:
        return None
    try:
        return _os.fspath(value)
    except TypeError:
        raise TypeError(f"{name}: expects a path (str or os.PathLike), not {type(value).__name__}") from None


def _sidecar(value, name):
    """None: the scene's own file; False: none; a path: that file."""
    if value is None:
        return "", False
    if value is False:
        return "", True
    if value is True:
        raise TypeError(f"{name}: expects None, False or a path")
    return _path(value, name), False


class Renderer(_core.Renderer):
    """What a bee (or a pinhole / panoramic camera) sees in a scene.

    Renderer(scene=None, eye=None, species=None, georef=None, **settings)

    scene: Wavefront OBJ or PLY file (.ply, any case); None renders the demo terrain (generated once
        and cached, see beeview.demo_scene). Sidecars next to it are read as
        by `beeview render`: <scene>.georef.json, .skydome.json, .effects.json.
    eye: an ommatidia CSV of the right eye, a .eye file (both eyes), or an
        (N, 2) array of right-eye (azimuth_deg, elevation_deg); None generates
        the species' eye with the zone routine.
    species: species JSON (None: the built-in honeybee).
    georef: georeference JSON replacing the scene's sidecar.
    dem, ortho (keywords): a field site from rasters instead of a scene: a
        DEM and an optional orthophoto GDAL reads, in any CRS; the scene is
        ENU at the DEM's centre (docs/field-sites.md).

    Load options (keywords): axes ('y-up', 'z-up', 'left-handed'), border
    ('linear', 'fritsch-carlson', 'fitted'), profile ('clean', 'thesis'),
    effects / skydome (None: the scene's file, False: none, or a path),
    acceptance_rule ('constant', 'local'), eye_scale_m_per_mm (.eye files),
    gltf_camera (a camera of a glTF scene by name: its mode, pose and eye; docs/gltf.md),
    demo_triangles (scene=None).

    Settings (keywords and properties, as the thesis' setters in snake_case;
    every one also has a set_<name>(value) method): mode, quality,
    num_samples, sampler, acceptance_angle, ommatidium_size, pinhole_width,
    pinhole_height, pinhole_fov, panoramic_width, panoramic_hfov,
    panoramic_vfov, background, texture_filter, position, direction, up.

    The default view is `beeview render`'s: the scene's centre, 5 m above the
    ground, looking along -z, balanced quality (462 requested rays per
    ommatidium), background (0.62, 0.76, 0.94). The same view gives the same
    pixels as the command line. render() releases the GIL; calls on one
    renderer are serialised, so use one renderer per thread to render in
    parallel.
    """

    BEE = BeeEye = "bee"
    PANORAMIC = Panoramic = "panoramic"
    PINHOLE = Pinhole = "pinhole"

    def __init__(self, scene=None, eye=None, species=None, georef=None, *, axes="y-up", border="linear",
                 profile="clean", effects=None, skydome=None, acceptance_rule=None, eye_scale_m_per_mm=1e-3,
                 demo_triangles=_core.DEFAULT_DEMO_TRIANGLES, gltf_camera=None, dem=None, ortho=None, **settings):
        unknown = sorted(set(settings) - set(SETTINGS))
        if unknown:
            raise TypeError(f"Renderer() got unknown settings {unknown}; valid settings: {', '.join(SETTINGS)}")
        eye_path, eye_directions = None, None
        if eye is not None:
            if isinstance(eye, (str, bytes, _os.PathLike)):
                eye_path = _path(eye, "eye")
            else:
                eye_directions = eye
        if not isinstance(demo_triangles, int) or isinstance(demo_triangles, bool):
            raise TypeError(f"demo_triangles: expects an int, not {type(demo_triangles).__name__}")
        if not (_core.MIN_DEMO_TRIANGLES <= demo_triangles <= _core.MAX_DEMO_TRIANGLES):
            raise ValueError(f"demo_triangles: must be in [{_core.MIN_DEMO_TRIANGLES}, {_core.MAX_DEMO_TRIANGLES}]")
        texture_filter = settings.pop("texture_filter", None)
        if texture_filter is not None and not isinstance(texture_filter, str):
            raise TypeError(f"texture_filter: expects a str, not {type(texture_filter).__name__}")
        effects_file, no_effects = _sidecar(effects, "effects")
        skydome_file, no_skydome = _sidecar(skydome, "skydome")
        super().__init__(scene=_path(scene, "scene"), eye_path=eye_path, eye_directions=eye_directions,
                         species=_path(species, "species"), georef=_path(georef, "georef"), axes=axes,
                         border=border, profile=profile, effects=effects_file, no_effects=no_effects,
                         skydome=skydome_file, no_skydome=no_skydome,
                         texture_filter=texture_filter or "",
                         acceptance_rule=acceptance_rule or "", demo_triangles=demo_triangles,
                         eye_scale_m_per_mm=eye_scale_m_per_mm, dem=_path(dem, "dem") or "",
                         ortho=_path(ortho, "ortho") or "", gltf_camera=gltf_camera or "")
        for name in SETTINGS:
            if name in settings:
                setattr(self, name, settings[name])

    def __setattr__(self, name, value):
        # A misspelt setting (r.heding = 90) would otherwise become a new
        # attribute that changes nothing: refuse names the class does not have.
        # Subclasses (agents) keep their own attributes.
        if type(self) is Renderer and not name.startswith("_") and not hasattr(Renderer, name):
            public = [n for n in dir(type(self)) if not n.startswith("_")]
            close = _difflib.get_close_matches(name, public, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise AttributeError(f"Renderer has no attribute {name!r}{hint}")
        try:
            super().__setattr__(name, value)
        except TypeError:
            if name in _SETTING_TYPES:  # pybind11's message names only the C++ signature
                raise TypeError(f"{name}: expects {_SETTING_TYPES[name]}, not {type(value).__name__} "
                                f"({value!r:.40})") from None
            raise

    def __repr__(self):
        s = self.settings()
        return (f"beeview.Renderer(scene={s['scene']!r}, mode={s['mode']!r}, ommatidia={s['ommatidia']}, "
                f"position={list(s['position'])}, direction={list(s['direction'])})")


def _add_setters():
    # The thesis API's set_pinhole_fov(80) style, next to the properties.
    for name in SETTINGS:
        def setter(self, value, _name=name):
            setattr(self, _name, value)
        setter.__name__ = f"set_{name}"
        setter.__doc__ = f"Same as renderer.{name} = value."
        setattr(Renderer, setter.__name__, setter)


_add_setters()
