"""The eye model from Python: the zone routine (Stürzl et al. 2010), species
files and the eye border (Seidl & Kaiser 1981).

    import beeview
    dirs = beeview.eye.generate()                     # (5440, 2) azimuth_deg, elevation_deg
    bee = beeview.eye.load_species()                  # the honeybee's constants
    a = beeview.eye.border([0, 30, 60], method="fritsch-carlson")
"""

from ._core.eye import border, generate, load_ommatidia, load_species

__all__ = ["generate", "load_species", "border", "load_ommatidia"]
