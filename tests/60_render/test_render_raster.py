"""GIF, MP4 and PNG output."""

from __future__ import annotations

import io

import imageio.v3 as iio
import numpy as np
import pytest
from PIL import Image

from chacra.model import Motion
from chacra.render import gif_bytes, mp4_bytes, png_bytes
from chacra.render import style
from chacra.render.raster import frame_steps, render_frames


def test_frame_steps_subsample_evenly():
    assert list(frame_steps(10, 120)) == list(range(10))
    steps = frame_steps(360, 120)
    assert len(steps) == 120 and steps[0] == 0 and np.all(np.diff(steps) == 3)
    with pytest.raises(ValueError):
        frame_steps(10, 0)


def test_gif_decodes_to_every_step_and_loops(four_bar):
    mechanism, motion = four_bar
    data = gif_bytes(mechanism, motion, size_px=(320, 240))
    frames = iio.imread(data, index=None)
    assert frames.shape[:3] == (motion.steps, 240, 320)
    assert Image.open(io.BytesIO(data)).info.get("loop") == 0
    assert not np.array_equal(frames[0], frames[motion.steps // 2])


def test_gif_keeps_at_most_max_frames(four_bar):
    data = gif_bytes(*four_bar, max_frames=12, fps=12, size_px=(200, 160))
    frames = iio.imread(data, index=None)
    assert frames.shape[:3] == (12, 160, 200)
    assert Image.open(io.BytesIO(data)).info.get("duration") == 80


def test_mp4_is_an_h264_file_or_none(four_bar):
    data = mp4_bytes(*four_bar, max_frames=24, size_px=(321, 241))
    if data is None:
        pytest.skip("ffmpeg is not available")
    assert len(data) > 1000
    assert data[4:8] == b"ftyp"
    frames = iio.imread(data, index=None, plugin="FFMPEG", extension=".mp4")
    assert frames.shape[1:3] == (240, 320)


def test_png_decodes_to_the_requested_size(four_bar):
    image = iio.imread(png_bytes(*four_bar, 3, size_px=(400, 300)))
    assert image.shape == (300, 400, 3)
    with pytest.raises(IndexError):
        png_bytes(*four_bar, 99)


def test_frames_show_the_background_and_the_parts(four_bar):
    frame = render_frames(*four_bar, [0], (320, 240))[0]
    background = np.array([int(style.BACKGROUND[i : i + 2], 16) for i in (1, 3, 5)])
    assert np.array_equal(frame[2, 2], background)
    crank = np.array([int(style.role_color("crank")[i : i + 2], 16) for i in (1, 3, 5)])
    assert np.any(np.abs(frame.reshape(-1, 3).astype(int) - crank).max(axis=1) < 40)


def test_a_ten_body_gif_of_360_steps_keeps_120_frames(ten_bodies):
    """(How long this takes: ``python benchmarks/stages.py``.)"""
    mechanism, motion = ten_bodies
    steps = 360
    rows = {body_id: np.repeat(pose, 10, axis=0) for body_id, pose in motion.poses.items()}
    long_motion = Motion(motion.mechanism, np.arange(steps, dtype=float), rows)
    data = gif_bytes(mechanism, long_motion)
    assert iio.imread(data, index=None).shape == (120, 480, 640, 3)


def _colour(hex_colour: str) -> np.ndarray:
    return np.array([int(hex_colour[i : i + 2], 16) for i in (1, 3, 5)])


def _drawn_fraction(image: np.ndarray) -> float:
    """The share of pixels that are not the background colour (give or take the GIF palette's and video's rounding)."""
    return float(np.mean(np.abs(image[..., :3].astype(int) - _colour(style.BACKGROUND)).max(axis=-1) > 12))


def test_raster_artifacts(four_bar, ten_bodies, artifacts):
    """The files kept for a person to look at: an animation of every step, a frame, ten bodies, a video."""
    mechanism, motion = four_bar
    data = gif_bytes(mechanism, motion)
    frames = iio.imread(data, index=None)
    assert frames.shape[:3] == (motion.steps, 480, 640)
    assert all(0.05 < _drawn_fraction(frame) < 0.9 for frame in frames)  # parts drawn, background around them
    frame = frames[5]
    assert len(np.unique(frame.reshape(-1, frame.shape[-1]), axis=0)) >= 8  # parts, pins, text: several colours
    assert not np.array_equal(frames[0], frames[5])  # the parts move
    (artifacts / "render_frame.png").write_bytes(iio.imwrite("<bytes>", frame, extension=".png"))
    (artifacts / "render_animation.gif").write_bytes(data)
    still = png_bytes(*ten_bodies, 20)
    image = iio.imread(still)
    assert image.shape[:2] == (480, 640) and 0.05 < _drawn_fraction(image) < 0.9
    (artifacts / "render_ten_bodies.png").write_bytes(still)
    video = mp4_bytes(*four_bar)
    assert video is not None and video[4:8] == b"ftyp"  # imageio-ffmpeg, a dependency, brings ffmpeg
    video_frames = iio.imread(video, index=None, plugin="FFMPEG", extension=".mp4")
    assert video_frames.shape[:3] == (motion.steps, 480, 640)
    assert _drawn_fraction(video_frames[0]) > 0.05
    (artifacts / "render_animation.mp4").write_bytes(video)
