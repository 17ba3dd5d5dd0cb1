"""Shared helpers of the camera geometry course.

Conventions (:mod:`camgeo.conventions`), data loading by checksum (:mod:`camgeo.data`),
plotting (:mod:`camgeo.plotting`) and seeded synthetic scenes (:mod:`camgeo.scenes`).
Nothing here answers an exercise: the chapters ask students to write those functions.
"""

__all__ = ["conventions", "data", "plotting", "scenes"]
