"""Fixtures of the designer's server tests: the application on a fresh projects folder, and a client."""

import json
import warnings

import pytest

# Starlette 1.x would rather use httpx2; the TestClient still drives the app through httpx here
warnings.filterwarnings("ignore", message="Using `httpx` with `starlette.testclient` is deprecated")
from starlette.testclient import TestClient  # noqa: E402

from chacra.examples import example
from chacra.formats import character_to_json
from chacra.server import Initial, create_app

BASE_URL = "http://127.0.0.1:8765"


@pytest.fixture
def projects(tmp_path):
    folder = tmp_path / "projects"
    folder.mkdir()
    return folder


@pytest.fixture
def client(projects):
    with TestClient(create_app(projects, initial=Initial(example="dragon-neck")), base_url=BASE_URL) as test_client:
        yield test_client


def example_document(name="nodding-bird"):
    return json.loads(character_to_json(example(name)))


@pytest.fixture
def bird():
    return example_document("nodding-bird")


def _two_parts(posed=True):
    """A body and an arm overlapping it; posed: the arm turned 30 degrees about the overlap."""
    document = {
        "format": "chacra-character", "version": 1, "name": "Arm", "units": "mm", "root": "body",
        "components": [{"id": "body", "outline": [[0, 0], [100, 0], [100, 60], [0, 60]]},
                       {"id": "arm", "outline": [[80, 20], [200, 20], [200, 40], [80, 40]]}],
        "connections": [{"parent": "body", "child": "arm"}],
        "poses": {"a": {}, "b": {}},
    }
    if posed:
        # a turn of 30 degrees about (90, 30), the middle of the overlap
        import math
        c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
        tx, ty = 90 - (c * 90 - s * 30), 30 - (s * 90 + c * 30)
        document["poses"]["b"]["arm"] = {"rotation_deg": 30.0, "translation": [tx, ty]}
    return document


def _assert_one_line_error(response, status, *fragments):
    assert response.status_code == status, response.text
    body = response.json()
    assert "Traceback" not in response.text
    assert "\n" not in body["error"]
    for fragment in fragments:
        assert fragment in body["error"], body["error"]
    return body


@pytest.fixture
def two_parts():
    """``two_parts(posed=True)``: a body and an arm overlapping it, the arm turned about the overlap in pose b."""
    return _two_parts


@pytest.fixture
def one_line_error():
    """``one_line_error(response, status, *fragments)``: the JSON error is one line containing the fragments."""
    return _assert_one_line_error


@pytest.fixture(scope="session", autouse=True)
def _stop_live_workers():
    """The live checks' worker processes end with the tests."""
    yield
    from chacra.server.websocket import stop_workers

    stop_workers()
