"""The designer's document: a character whose tree may not reach every part yet (chacra.app.designer.drafts)."""

import json

import pytest

from chacra.app.designer.drafts import draft_file_bytes, draft_from_file, parse_draft
from chacra.errors import FormatError
from chacra.formats import parse_character


def with_loose(document):
    document = json.loads(json.dumps(document))
    document["components"].append({"id": "tail", "outline": [[-50, 0], [0, 0], [0, 10], [-50, 10]]})
    document["components"].append({"id": "fin", "outline": [[-70, 0], [-40, 0], [-40, 10]]})
    document["connections"].append({"parent": "tail", "child": "fin"})
    document["poses"]["b"]["fin"] = {"rotation_deg": 10, "translation": [1, 2]}
    return document


def test_a_complete_document_is_a_character(two_parts):
    draft = parse_draft(two_parts())
    assert draft.complete and draft.unconnected == ()
    assert [c.id for c in draft.character.components] == ["body", "arm"]
    assert draft.whole is draft.character


def test_loose_parts_are_kept_beside_the_connected_character(two_parts):
    draft = parse_draft(with_loose(two_parts()))
    assert not draft.complete
    assert draft.unconnected == ("tail", "fin")
    assert [c.id for c in draft.character.components] == ["body", "arm"]
    assert [c.id for c in draft.whole.components] == ["body", "arm", "tail", "fin"]
    assert [(c.parent, c.child) for c in draft.whole.connections] == [("body", "arm"), ("tail", "fin")]
    assert "fin" in draft.document["poses"]["b"]
    assert all(not c["id"].startswith("\u2063") for c in draft.document["components"])


def test_errors_name_the_drafts_own_paths(two_parts):
    document = with_loose(two_parts())
    document["components"][3]["outline"] = [[0, 0], [10, 10], [10, 0], [0, 10]]
    with pytest.raises(FormatError) as caught:
        parse_draft(document, "draft.chacra.json")
    assert str(caught.value).startswith("draft.chacra.json: components[3].outline: polygon intersects itself")


def test_a_loose_root_child_and_self_connections_are_refused(two_parts):
    document = with_loose(two_parts())
    document["connections"].append({"parent": "fin", "child": "body"})
    with pytest.raises(FormatError, match="the root 'body' cannot be a child"):
        parse_draft(document)
    document = with_loose(two_parts())
    document["connections"].append({"parent": "tail", "child": "tail"})
    with pytest.raises(FormatError, match="to itself"):
        parse_draft(document)


def test_a_cycle_of_loose_parts_is_refused(two_parts):
    document = with_loose(two_parts())
    document["connections"].append({"parent": "fin", "child": "tail"})
    with pytest.raises(FormatError) as caught:
        parse_draft(document)
    assert "\u2063" not in str(caught.value)


def test_the_empty_draft(two_parts):
    draft = parse_draft({"format": "chacra-character", "version": 1, "name": "New", "components": []})
    assert draft.character is None and draft.whole is None
    assert draft.document["root"] is None and draft.document["components"] == []
    with pytest.raises(FormatError, match="nothing to save yet"):
        draft_file_bytes(draft)
    with pytest.raises(FormatError, match="version"):
        parse_draft({"format": "chacra-character", "version": 2, "components": []})
    with pytest.raises(FormatError, match="format"):
        parse_draft({"format": "something", "version": 1, "components": []})


def test_invalid_json_gets_the_readers_message():
    with pytest.raises(FormatError) as caught:
        parse_draft(b'{"format": ', "x.chacra.json")
    with pytest.raises(FormatError) as reader:
        parse_character(b'{"format": ', "x.chacra.json")
    assert str(caught.value) == str(reader.value)
    with pytest.raises(FormatError, match="expected a JSON object"):
        parse_draft(b"[1, 2]")


def test_nan_is_refused_like_the_reader_does(two_parts):
    document = two_parts()
    document["poses"]["b"]["arm"]["rotation_deg"] = float("nan")
    with pytest.raises(FormatError, match="NaN"):
        parse_draft(document)


def test_a_draft_file_is_a_valid_character_that_keeps_its_loose_parts(two_parts):
    draft = parse_draft(with_loose(two_parts()))
    data = draft_file_bytes(draft)
    character = parse_character(data)  # the command line reads it as the connected character
    assert [c.id for c in character.components] == ["body", "arm"]
    assert json.loads(data)["designer"]["unconnected"]["connections"] == [{"parent": "tail", "child": "fin"}]
    back = draft_from_file(data, "x.chacra.json")
    assert back.unconnected == ("tail", "fin")
    assert back.document == draft.document


def test_a_complete_draft_file_has_no_extension(two_parts):
    data = draft_file_bytes(parse_draft(two_parts()))
    assert "designer" not in json.loads(data)
    assert draft_from_file(data, "x").complete


def test_a_bad_extension_is_named(two_parts):
    document = json.loads(draft_file_bytes(parse_draft(two_parts())))
    document["designer"] = {"unconnected": {"components": "nope"}}
    with pytest.raises(FormatError, match=r"designer\.unconnected\.components: expected a list"):
        draft_from_file(json.dumps(document), "x")


def test_live_checks_skip_only_the_rewriting(two_parts):
    document = with_loose(two_parts())
    quick = parse_draft(document, normalise=False)
    full = parse_draft(document)
    assert quick.unconnected == full.unconnected and quick.document is document
    assert [c.id for c in quick.whole.components] == [c.id for c in full.whole.components]
    document["components"][3]["outline"] = [[0, 0], [1, 1]]
    with pytest.raises(FormatError, match=r"components\[3\]\.outline"):
        parse_draft(document, normalise=False)
