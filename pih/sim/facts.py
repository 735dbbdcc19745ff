"""What a scene is, in numbers the rig, the success test and the report read (no model needed)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SceneFacts:
    """Geometry the rig, the success test and the report read, in metres, hole axis at x = y = 0."""

    radial_clearance_m: float
    polygon_error_m: float
    insertion_depth_m: float
    surface_z_m: float
    sensor_height_m: float  # wrist sensor origin above the peg tip, along the peg axis
    peg_length_m: float
    hole_radius_m: float  # nominal (the circle the polygon approximates)

    @property
    def success_radius_m(self) -> float:
        """Largest offset of an inserted peg: the clearance, plus what the polygonal hole adds at its corners."""
        return self.radial_clearance_m + self.polygon_error_m
