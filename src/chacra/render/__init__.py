"""Pictures and animations of a moving mechanism, returned as bytes.

``animated_svg`` and ``still_svg`` give self-contained SVG documents (the
animation plays in a browser with no script); ``gif_bytes``, ``mp4_bytes`` and
``png_bytes`` give raster images drawn with matplotlib in the same style.
"""

from chacra.render.raster import gif_bytes, mp4_bytes, png_bytes
from chacra.render.shapes import body_shape, frame_bounds, world_shapes
from chacra.render.svg import animated_svg, still_svg

__all__ = [
    "animated_svg",
    "still_svg",
    "gif_bytes",
    "mp4_bytes",
    "png_bytes",
    "body_shape",
    "world_shapes",
    "frame_bounds",
]
