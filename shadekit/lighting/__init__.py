"""Local illumination: pure array functions (ambient, Lambert, Phong, Blinn, attenuation)."""

from shadekit.lighting.model import (
    SPECULAR_CUTOFF, Illumination, attenuation, blinn_specular, halfway, illuminate, lambert,
    light_vectors, phong_specular, view_vectors,
)

__all__ = [
    "SPECULAR_CUTOFF", "Illumination", "attenuation", "blinn_specular", "halfway", "illuminate",
    "lambert", "light_vectors", "phong_specular", "view_vectors",
]
