"""Raster pictures of a moving mechanism: PNG stills, looping GIFs and MP4 videos.

A matplotlib Agg figure is built once per picture, with one polygon patch per
body and one circle per pin; each frame only moves their vertices, then the
canvas is redrawn and copied. The look is the one of :mod:`chacra.render.svg`
(same :mod:`chacra.render.style`). GIF frames share one palette and are not
dithered, so flat fills stay flat and do not flicker; they are encoded with
Pillow (imageio's own GIF backend), PNG and MP4 with imageio.
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field

import imageio.v3 as iio
import numpy as np
from matplotlib import patheffects
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon
from PIL import Image

from chacra.model import Body, Mechanism, Motion
from chacra.render import style
from chacra.render.shapes import body_shapes, frame_bounds, pin_trails, place, pose_rows

__all__ = ["Scene", "ScenePin", "build_scene", "capture", "encode_gif", "ffmpeg_available", "frame_steps", "gif_bytes",
           "mp4_bytes", "png_bytes", "render_frames", "show_step"]

_DPI = 100
_POINTS_PER_PX = 72.0 / _DPI
_SHADOW = [
    patheffects.SimplePatchShadow(offset=(0.8, -1.2), shadow_rgbFace=style.INK, alpha=0.16),
    patheffects.Normal(),
]
"""A soft offset shadow under every part, like the SVG's drop shadow: plywood layers."""


@dataclass
class ScenePin:
    """One pin's two circles (rim and centre), the body that carries it and its point in that body's frame.

    Attributes
    ----------
    rim, centre : matplotlib.patches.Circle
    body_id : str
    point : (2,) float
        The pin in ``body_id``'s frame, mm.
    """

    rim: Circle
    centre: Circle
    body_id: str
    point: np.ndarray


@dataclass
class Scene:
    """A figure drawn once (:func:`build_scene`), with the artists that move from frame to frame.

    :func:`show_step` moves them; :func:`capture` draws the whole figure. A caller may instead draw
    what does not move once and only these artists on top of it (blitting): ``polygons`` (one per
    body), the two circles of every pin and ``angle_text`` (the motor-angle label, a figure artist).

    Attributes
    ----------
    figure : matplotlib.figure.Figure
        Its first axes hold the mechanism.
    canvas : FigureCanvasAgg
    rows : dict of str to (steps, 3) float
        Every body's pose per step (``rotation_deg, tx, ty``).
    shapes : dict of str to (n, 2) float
        Every body's outline in its frame.
    polygons : dict of str to matplotlib.patches.Polygon
    pins : list of ScenePin
    angle_text : matplotlib.text.Text
    motor_deg : (steps,) float
    """

    figure: Figure
    canvas: FigureCanvasAgg
    rows: dict[str, np.ndarray]
    shapes: dict[str, np.ndarray]
    polygons: dict[str, Polygon] = field(default_factory=dict)
    pins: list[ScenePin] = field(default_factory=list)
    angle_text: object = None
    motor_deg: np.ndarray = field(default_factory=lambda: np.zeros(1))


def _fit_bounds(bounds, aspect: float) -> tuple[float, float, float, float]:
    """Grow ``(xmin, ymin, xmax, ymax)`` about its centre to the width/height ratio ``aspect``."""
    xmin, ymin, xmax, ymax = bounds
    width, height = xmax - xmin, ymax - ymin
    if width / height < aspect:
        width = height * aspect
    else:
        height = width / aspect
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
    return (cx - width / 2, cy - height / 2, cx + width / 2, cy + height / 2)


def _axes(figure: Figure, bounds, size_px: tuple[int, int]):
    """Axes between the title band and the legend band, limits fitted at equal aspect; returns (axes, px per mm)."""
    width, height = size_px
    bottom, top = style.LEGEND_BAND_PX / height, style.TITLE_BAND_PX / height
    axes = figure.add_axes((0.0, bottom, 1.0, 1.0 - bottom - top))
    axes.set_axis_off()
    box_width, box_height = width, height * (1.0 - bottom - top)
    inset = style.PADDING_PX
    xmin, ymin, xmax, ymax = _fit_bounds(bounds, (box_width - 2 * inset) / max(box_height - 2 * inset, 1.0))
    pixels_per_mm = (box_width - 2 * inset) / (xmax - xmin)
    grow = inset / pixels_per_mm
    axes.set_xlim(xmin - grow, xmax + grow)
    axes.set_ylim(ymin - grow, ymax + grow)
    return axes, pixels_per_mm


def _add_bodies(scene: Scene, axes, mechanism: Mechanism, order: list[Body]) -> None:
    colors = style.body_colors(mechanism)
    for index, body in enumerate(order):
        color = colors[body.id]
        polygon = Polygon(
            scene.shapes[body.id], closed=True, facecolor=color.fill, edgecolor=color.edge, alpha=None,
            linewidth=style.EDGE_WIDTH_PX * _POINTS_PER_PX, joinstyle="round", zorder=10 + 2 * index,
        )
        polygon.set_facecolor((*polygon.get_facecolor()[:3], color.opacity))
        polygon.set_path_effects(_SHADOW)
        axes.add_patch(polygon)
        scene.polygons[body.id] = polygon


def _front_carrier(joint, depth: dict[str, int]) -> tuple[str, np.ndarray]:
    """The front-most of a joint's two bodies and the joint's point in its frame."""
    if depth.get(joint.body_b, -1) > depth.get(joint.body_a, -1):
        return joint.body_b, np.asarray(joint.point_b, dtype=float)
    return joint.body_a, np.asarray(joint.point_a, dtype=float)


def _add_pins(scene: Scene, axes, mechanism: Mechanism, order: list[Body], pixels_per_mm: float) -> None:
    depth = {body.id: index for index, body in enumerate(order)}
    radius = style.pin_radius_mm(pixels_per_mm)
    for joint in mechanism.joints:
        body_id, point = _front_carrier(joint, depth)
        if body_id not in depth:
            continue
        motor = joint.id == mechanism.motor
        outer = radius * (style.MOTOR_PIN_SCALE if motor else 1.0)
        zorder = 10 + 2 * depth[body_id] + 1
        rim = Circle(
            (0, 0), outer, facecolor=style.MOTOR_COLOR if motor else style.PIN_FILL, edgecolor=style.INK,
            linewidth=style.PIN_EDGE_WIDTH_PX * _POINTS_PER_PX, zorder=zorder,
        )
        centre = Circle((0, 0), outer * 0.32, facecolor=style.PIN_FILL if motor else style.INK,
                        edgecolor="none", zorder=zorder + 0.5)
        axes.add_patch(rim)
        axes.add_patch(centre)
        scene.pins.append(ScenePin(rim, centre, body_id, point))


def _add_trails(axes, mechanism: Mechanism, motion: Motion, order: list[Body]) -> None:
    """Faint dashed paths of every moving pin, above the character's parts and below the added ones."""
    colors = style.body_colors(mechanism)
    depth = {body.id: index for index, body in enumerate(order)}
    components = sum(1 for body in order if body.role == "component")
    for joint_id, path in pin_trails(mechanism, motion).items():
        body_id, _ = _front_carrier(mechanism.joint(joint_id), depth)
        closed = np.vstack([path, path[:1]])
        axes.plot(
            closed[:, 0], closed[:, 1], color=colors[body_id].edge, alpha=style.TRAIL_OPACITY,
            linewidth=style.TRAIL_WIDTH_PX * _POINTS_PER_PX, dashes=(3, 4), dash_capstyle="round",
            zorder=10 + 2 * components - 1,
        )


def _legend_handle(entry: style.LegendEntry):
    if entry.marker == "motor":
        return Line2D([], [], linestyle="none", marker="o", markersize=10, markerfacecolor=entry.fill,
                      markeredgecolor=entry.edge, markeredgewidth=1.0)
    return Patch(facecolor=entry.fill, edgecolor=entry.edge, linewidth=0.9)


def _add_text(figure: Figure, mechanism: Mechanism, motion: Motion, size_px: tuple[int, int]):
    """Title, legend and motor-angle label; returns the angle label."""
    width, height = size_px
    name = mechanism.character or motion.mechanism or "mechanism"
    figure.text(style.PADDING_PX / width, 1 - style.TITLE_BAND_PX / 2 / height, name, ha="left", va="center",
                fontsize=style.TITLE_FONT_PX * _POINTS_PER_PX, fontweight="bold", color=style.INK)
    entries = style.legend_entries(mechanism)
    if entries:
        _add_legend(figure, entries)
    return figure.text(1 - style.PADDING_PX / width, 1 - style.TITLE_BAND_PX / 2 / height, "", ha="right",
                       va="center", fontsize=style.LEGEND_FONT_PX * _POINTS_PER_PX, color=style.MUTED_INK)


def _add_legend(figure: Figure, entries: list[style.LegendEntry]) -> None:
    figure.legend([_legend_handle(entry) for entry in entries], [entry.label for entry in entries],
                  loc="lower center", ncol=min(len(entries), 6), frameon=False, handlelength=1.0,
                  handleheight=1.0, columnspacing=1.4, borderaxespad=0.4, labelcolor=style.INK,
                  fontsize=style.LEGEND_FONT_PX * _POINTS_PER_PX)


def build_scene(mechanism: Mechanism, motion: Motion, size_px: tuple[int, int]) -> Scene:
    """Build the figure once: bodies, pins, trails, title and legend, at no step yet (see :func:`show_step`).

    Parameters
    ----------
    mechanism, motion
    size_px : (int, int)
        ``(width, height)`` of the picture.
    """
    width, height = size_px
    figure = Figure(figsize=(width / _DPI, height / _DPI), dpi=_DPI, facecolor=style.BACKGROUND)
    scene = Scene(figure, FigureCanvasAgg(figure), pose_rows(mechanism, motion), body_shapes(mechanism))
    scene.motor_deg = np.asarray(motion.motor_deg, dtype=float) if motion.steps else np.zeros(1)
    axes, pixels_per_mm = _axes(figure, frame_bounds(mechanism, motion), size_px)
    order = style.drawing_order(mechanism)
    _add_bodies(scene, axes, mechanism, order)
    _add_pins(scene, axes, mechanism, order, pixels_per_mm)
    _add_trails(axes, mechanism, motion, order)
    scene.angle_text = _add_text(figure, mechanism, motion, size_px)
    return scene


def show_step(scene: Scene, step: int) -> None:
    """Move every polygon and pin of ``scene`` to its pose at ``step`` (a row of the motion), and say its angle."""
    for body_id, polygon in scene.polygons.items():
        polygon.set_xy(place(scene.shapes[body_id], scene.rows[body_id][step]))
    for pin in scene.pins:
        centre = tuple(place(pin.point, scene.rows[pin.body_id][step]))
        pin.rim.set_center(centre)
        pin.centre.set_center(centre)
    scene.angle_text.set_text(f"motor {scene.motor_deg[step] % 360.0:.0f}°")


def capture(scene: Scene) -> np.ndarray:
    """The whole figure drawn, as an RGB image, shape (height, width, 3), uint8."""
    scene.canvas.draw()
    return np.asarray(scene.canvas.buffer_rgba())[..., :3].copy()


def frame_steps(steps: int, max_frames: int) -> np.ndarray:
    """Steps to show: all of them, or ``max_frames`` spread evenly over one revolution.

    Returns
    -------
    ndarray of int, shape (frames,)
    """
    if max_frames < 1:
        raise ValueError(f"max_frames must be at least 1, got {max_frames}")
    steps = max(int(steps), 1)
    if steps <= max_frames:
        return np.arange(steps)
    return np.unique(np.floor(np.arange(max_frames) * steps / max_frames).astype(int))


def render_frames(mechanism: Mechanism, motion: Motion, steps, size_px: tuple[int, int] = (640, 480)) -> np.ndarray:
    """Frames of the mechanism at the given steps.

    Parameters
    ----------
    mechanism, motion
    steps : sequence of int
        Rows of the motion's ``poses`` arrays (shape (steps, 3)).
    size_px : (int, int)
        ``(width, height)`` of every frame.

    Returns
    -------
    ndarray of uint8, shape (frames, height, width, 3)
    """
    scene = build_scene(mechanism, motion, _checked_size(size_px))
    frames = []
    for step in steps:
        show_step(scene, int(step))
        frames.append(capture(scene))
    return np.stack(frames)


def _checked_size(size_px) -> tuple[int, int]:
    width, height = (int(value) for value in size_px)
    if width < 64 or height < 64:
        raise ValueError(f"size_px must be at least 64 x 64, got {width} x {height}")
    return width, height


def gif_bytes(mechanism: Mechanism, motion: Motion, *, fps: float = 24, max_frames: int = 120,
              size_px: tuple[int, int] = (640, 480)) -> bytes:
    """A GIF that loops forever over one motor revolution.

    Parameters
    ----------
    mechanism, motion
        ``motion.poses`` of shape (steps, 3) per body.
    fps : float
        Frames per second.
    max_frames : int
        The steps are subsampled evenly to at most this many frames.
    size_px : (int, int)
        ``(width, height)``.

    Returns
    -------
    bytes
    """
    frames = render_frames(mechanism, motion, frame_steps(motion.steps, max_frames), size_px)
    return encode_gif(frames, fps)


def _shared_palette(frames: np.ndarray) -> Image.Image:
    """One 256-colour palette for all frames (no flicker), from up to eight frames spread over the loop."""
    sample = frames[np.linspace(0, len(frames) - 1, min(len(frames), 8)).astype(int)]
    mosaic = Image.fromarray(sample.reshape(-1, frames.shape[2], 3))
    return mosaic.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)


def _gif_delay_ms(fps: float) -> int:
    """Frame delay in ms, a whole number of centiseconds as GIF stores it (at least 2)."""
    if fps <= 0:
        raise ValueError(f"fps must be positive, got {fps}")
    return max(round(100.0 / fps), 2) * 10


def encode_gif(frames: np.ndarray, fps: float) -> bytes:
    """GIF bytes of RGB frames, looping forever, one shared palette, without dithering.

    Parameters
    ----------
    frames : (n, height, width, 3) uint8
    fps : float
        Frames per second (stored as whole centiseconds per frame).
    """
    palette = _shared_palette(frames)
    images = [Image.fromarray(frame).quantize(palette=palette, dither=Image.Dither.NONE) for frame in frames]
    buffer = io.BytesIO()
    images[0].save(buffer, format="GIF", save_all=True, append_images=images[1:], loop=0,
                   duration=_gif_delay_ms(fps), disposal=1)
    return buffer.getvalue()


def ffmpeg_available() -> bool:
    """Whether imageio can find an ffmpeg executable (through imageio-ffmpeg)."""
    try:
        import imageio_ffmpeg

        imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        return False
    return True


def mp4_bytes(mechanism: Mechanism, motion: Motion, *, fps: float = 24, max_frames: int = 120,
              size_px: tuple[int, int] = (640, 480)) -> bytes | None:
    """An H.264 MP4 (yuv420p) of one motor revolution, or None when ffmpeg is not available.

    Parameters are those of :func:`gif_bytes`; odd sizes are rounded down to even.

    Returns
    -------
    bytes or None
    """
    if not ffmpeg_available():
        return None
    width, height = _checked_size(size_px)
    even = (width - width % 2, height - height % 2)
    frames = render_frames(mechanism, motion, frame_steps(motion.steps, max_frames), even)
    return iio.imwrite("<bytes>", frames, extension=".mp4", plugin="FFMPEG", fps=fps, codec="libx264",
                       pixelformat="yuv420p", macro_block_size=2, ffmpeg_log_level="error")


def png_bytes(mechanism: Mechanism, motion: Motion, step: int, *, size_px: tuple[int, int] = (640, 480)) -> bytes:
    """A PNG of the mechanism at one step of ``motion``.

    Parameters
    ----------
    mechanism, motion
    step : int
        Row of the motion's ``poses`` arrays (shape (steps, 3)); negative counts from the end.
    size_px : (int, int)

    Returns
    -------
    bytes
    """
    steps = max(motion.steps, 1)
    if not -steps <= step < steps:
        raise IndexError(f"step {step} is outside the motion's {steps} steps")
    frame = render_frames(mechanism, motion, [step % steps], size_px)[0]
    return iio.imwrite("<bytes>", frame, extension=".png")
