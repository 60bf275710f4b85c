"""The raster module's public scene API (what the designer's GIF blits with): build once, move, draw, encode."""

from __future__ import annotations

import imageio.v3 as iio
import numpy as np

from chacra.render import raster
from chacra.render.raster import build_scene, capture, encode_gif, render_frames, show_step


def test_the_scene_api_is_public():
    for name in ("Scene", "ScenePin", "build_scene", "show_step", "capture", "encode_gif"):
        assert name in raster.__all__ and getattr(raster, name).__doc__
    assert not any(hasattr(raster, old) for old in ("_scene", "_show_step", "_encode_gif", "_capture"))


def test_a_scene_moved_and_captured_is_the_frame_render_frames_draws(four_bar):
    mechanism, motion = four_bar
    scene = build_scene(mechanism, motion, (200, 160))
    assert isinstance(scene, raster.Scene) and set(scene.polygons) == {body.id for body in mechanism.bodies}
    assert all(isinstance(pin, raster.ScenePin) for pin in scene.pins)
    show_step(scene, 5)
    assert scene.angle_text.get_text() == f"motor {motion.motor_deg[5] % 360:.0f}°"
    frame = capture(scene)
    assert frame.shape == (160, 200, 3) and frame.dtype == np.uint8
    np.testing.assert_array_equal(frame, render_frames(mechanism, motion, [5], (200, 160))[0])


def test_encode_gif_loops_the_frames_it_is_given(four_bar):
    mechanism, motion = four_bar
    frames = render_frames(mechanism, motion, [0, 10, 20], (240, 180))
    decoded = iio.imread(encode_gif(frames, 10), index=None)
    assert decoded.shape[:3] == (3, 180, 240)
