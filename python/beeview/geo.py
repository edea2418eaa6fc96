"""Georeferencing from Python: a scene's GeoReference (scene metres <-> WGS84,
radar-relative positions, headings) and UTM/UPS conversions (GeographicLib).

    g = beeview.geo.GeoReference.load("scene.georef.json")
    p = g.scene_from_lla(52.457, 13.296, 50.0)
    zone, e, n = beeview.geo.utm_from_lla(52.457, 13.296)
"""

from ._core.geo import GeoReference, lla_from_utm, utm_from_lla

__all__ = ["GeoReference", "utm_from_lla", "lla_from_utm"]
