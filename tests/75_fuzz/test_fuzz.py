"""Fuzzing (issue 14): mutated and random documents never escape as a traceback.

The readers raise only :class:`FormatError`; the command line exits 0, 1 or 2 with
one line on stderr; the server answers JSON, never a 500. Bounded: a few dozen
examples per test, the whole folder well under a minute.
"""

import copy
import json
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from chacra.cli.main import main
from chacra.errors import FormatError
from chacra.examples import example
from chacra.formats import character_to_json, parse_any_document, parse_character

warnings.filterwarnings("ignore", message="Using `httpx` with `starlette.testclient` is deprecated")
from starlette.testclient import TestClient  # noqa: E402

from chacra.server import Initial, create_app  # noqa: E402

BIRD = json.loads(character_to_json(example("nodding-bird")))
FUZZ = settings(max_examples=60, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

#: Odd values a careless or hostile user puts anywhere.
ODD = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-(2**70), max_value=2**70),
    st.sampled_from([0, -1, 1e308, -1e308, 1e6, 1e6 + 1, 2**64, 5e-324, 1e-300, 3.5, 360.0]),
    st.text(max_size=8), st.sampled_from(["\ud800", "a\udfffb", "", " ", "body", "neck", "head", "\x00", "é🐉"]),
    st.lists(st.floats(allow_nan=False, allow_infinity=False, width=32), max_size=4),
    st.just([[0, 0], [1, 0]]), st.just([[0, 0], [1e300, 0], [0, 1]]), st.just({}), st.just([]),
)


def _paths(value, path=()):
    """Every path into a JSON value (keys and indices), the value itself first."""
    yield path
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _paths(item, path + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _paths(item, path + (index,))


def _at(document, path):
    for key in path:
        document = document[key]
    return document


def _replace(document, path, value):
    if not path:
        return value
    target = document
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return document


@st.composite
def mutated(draw, base=BIRD):
    """The base document with one to three values replaced, removed or duplicated."""
    document = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        paths = list(_paths(document))
        path = draw(st.sampled_from(paths))
        action = draw(st.sampled_from(["replace", "replace", "delete", "grow", "nudge", "nudge"]))
        numbers = [p for p in paths if isinstance(_at(document, p), float)]
        if action == "nudge" and numbers:  # a valid document still, most often: the engine runs on it
            where = draw(st.sampled_from(numbers))
            _replace(document, where, _at(document, where) + draw(st.sampled_from([-40.0, -3.0, 0.5, 7.0, 90.0])))
        elif action == "delete" and path:
            parent = document
            for key in path[:-1]:
                parent = parent[key]
            del parent[path[-1]]
        elif action == "grow" and path:
            parent = document
            for key in path[:-1]:
                parent = parent[key]
            item = parent[path[-1]]
            if isinstance(item, list) and item:
                parent[path[-1]] = item + item[: draw(st.integers(1, 3))]
        else:
            document = _replace(document, path, draw(ODD))
    return document


def _text(document) -> str:
    return json.dumps(document)  # lone surrogates are written as \ud800, as a file may hold them


# ------------------------------------------------------------ the readers


@FUZZ
@given(mutated())
def test_the_reader_raises_only_format_errors_on_mutated_documents(document):
    try:
        parse_character(_text(document), "fuzz.chacra.json")
    except FormatError as error:
        message = str(error)
        assert "\n" not in message and message.startswith("fuzz.chacra.json")
        message.encode("utf-8")  # printable and sendable


@settings(max_examples=150, deadline=None, derandomize=True)
@given(st.one_of(st.text(max_size=200), st.binary(max_size=200)))
def test_the_reader_raises_only_format_errors_on_random_text(data):
    try:
        parse_any_document(data, "random")
    except FormatError as error:
        str(error).encode("utf-8")


# ------------------------------------------------------------ the command line


@FUZZ
@given(document=mutated())
def test_the_command_line_exits_0_1_or_2_with_one_line(document, tmp_path_factory, capsys):
    folder = tmp_path_factory.mktemp("fuzz")
    path = folder / "fuzz.chacra.json"
    path.write_text(_text(document))
    for arguments in (["validate", str(path)],
                      ["design", str(path), "-o", str(folder / "out.mechanism.json")]):
        capsys.readouterr()
        try:
            code = main(arguments)
        except SystemExit as stop:  # argparse
            code = stop.code
        captured = capsys.readouterr()
        assert code in (0, 1, 2), captured.err
        assert "Traceback" not in captured.err and "internal error" not in captured.err
        if code != 0:
            assert len(captured.err.splitlines()) == 1 and captured.err.startswith("error: ")


@settings(max_examples=30, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.one_of(st.sampled_from(["--steps", "--seed", "-o", "--alpha", "--min-transmission", "--character",
                                           "--out-of-phase", "--no-fabricate", "design", "verify", "simulate", ""]),
                          st.sampled_from(["-1", "0", "1e9", "1000000000000", "nan", "inf", "abc", "\ud800", " "]),
                          st.text(max_size=5)), max_size=6))
def test_odd_options_never_give_a_traceback(tmp_path_factory, capsys, options):
    folder = tmp_path_factory.mktemp("options")
    character = folder / "bird.chacra.json"
    character.write_text(_text(BIRD))
    for command in (["design", str(character)], ["verify", str(character)]):
        capsys.readouterr()
        try:
            code = main(command + options)
        except SystemExit as stop:
            code = stop.code
        captured = capsys.readouterr()
        assert code in (0, 1, 2), captured.err
        assert "Traceback" not in captured.err and "internal error" not in captured.err


# ------------------------------------------------------------ the server


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    folder = tmp_path_factory.mktemp("projects")
    with TestClient(create_app(folder, initial=Initial(example="nodding-bird")),
                    base_url="http://127.0.0.1:8765") as test_client:
        yield test_client


ROUTES = [("post", "/api/check"), ("post", "/api/download"), ("post", "/api/projects"),
          ("put", "/api/projects/fuzz"), ("post", "/api/brush")]


def _assert_json_answer(response):
    assert response.status_code < 500, (response.status_code, response.text)
    if response.status_code >= 400:
        body = response.json()
        assert isinstance(body["error"], str) and "\n" not in body["error"]


@FUZZ
@given(document=mutated(), route=st.sampled_from(ROUTES))
def test_the_api_answers_json_never_500(client, document, route):
    method, url = route
    body = _text({"document": document, "base": None, "source": "fuzz.chacra.json"}).encode("ascii")
    response = client.request(method, url, content=body, headers={"content-type": "application/json"})
    _assert_json_answer(response)


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(body=st.one_of(st.binary(max_size=100), st.text(max_size=60).map(str.encode),
                      st.builds(lambda v: _text({"document": v}).encode("ascii"), ODD)),
       route=st.sampled_from(ROUTES + [("post", "/api/open"), ("post", "/api/import/svg"), ("post", "/api/build"),
                                       ("post", "/api/simulate")]))
def test_the_api_answers_json_to_random_bodies(client, body, route):
    method, url = route
    kind = "image/svg+xml" if "svg" in url else "application/json"
    response = client.request(method, url, content=body, headers={"content-type": kind})
    _assert_json_answer(response)


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(document=mutated())
def test_live_feedback_answers_every_document(client, document):
    with client.websocket_connect("/api/live", headers={"host": "127.0.0.1:8765"}) as socket:
        socket.send_text(_text({"seq": 1, "document": document}))
        reply = socket.receive_json()
        assert reply["seq"] in (1, None)
        assert "connections" in reply or ("error" in reply and reply.get("kind") != "internal"), reply
