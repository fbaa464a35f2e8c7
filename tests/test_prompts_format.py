"""Prompt file format: round trip, published form, validation messages, shipped files."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from anyskill_cli.errors import InputFileError
from anyskill_cli.prompts.format import (
    Prompt,
    check_file,
    load_prompt_file,
    read_prompts,
    sample_texts,
    shipped_files,
    training_texts,
    write_prompt_file,
)

TRAINING_SETS = ("gestures", "poses", "locomotion", "dance", "sports", "martial_arts", "everyday", "objects")


def _write(tmp_path: Path, text: str, name: str = "p.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_round_trip_keeps_every_field(tmp_path: Path) -> None:
    prompts = [
        Prompt(text="raise both arms high above the head", weight=2.0, id="a", original="raise two arms",
               enhanced="raise both arms high above the head", category="gesture", source="user", method="rules",
               model="rules-v1"),
        Prompt(text="kick: the right leg", weight=0.5, error="HTTP 500"),
    ]
    path = tmp_path / "out.yaml"
    write_prompt_file(path, prompts, name="demo", description="two prompts")
    parsed = load_prompt_file(path)
    assert parsed.prompts == prompts
    assert (parsed.name, parsed.description) == ("demo", "two prompts")
    assert not list(tmp_path.glob(".*.tmp"))


def test_reads_published_forms(tmp_path: Path) -> None:
    under_key = _write(tmp_path, 'texts:\n - weight: 1.0\n   text: "stand up with both arms raised"\n', "a.yaml")
    bare = _write(tmp_path, "- weight: 2\n  text: walk\n- weight: 1\n  text: run\n", "b.yaml")
    assert training_texts(under_key) == [("stand up with both arms raised", 1.0)]
    assert training_texts(bare) == [("walk", 2.0), ("run", 1.0)]


def test_training_texts_skips_zero_weight_and_sampling_follows_weights() -> None:
    prompts = [Prompt("a", 3.0), Prompt("b", 1.0), Prompt("c", 0.0)]
    assert training_texts(prompts) == [("a", 3.0), ("b", 1.0)]
    draws = sample_texts(prompts, 4000, seed=0)
    assert "c" not in draws
    assert 0.7 < draws.count("a") / len(draws) < 0.8
    assert sample_texts(prompts, 5, seed=1) == sample_texts(prompts, 5, seed=random.Random(1))


@pytest.mark.parametrize(
    "text, expected",
    [
        ("- weight: 1\n  text: [unclosed\n", "not valid YAML"),
        ("- weight: 1\n", "entry 0: missing field 'text'"),
        ("- text: walk\n", "entry 0: missing field 'weight'"),
        ("- id: w\n  weight: -1\n  text: walk\n", "entry 0 (id w): negative weight -1"),
        ("- weight: heavy\n  text: walk\n", "'weight' must be a number"),
        ("- weight: 1\n  text: walk\n  colour: red\n", "unknown field 'colour'"),
        ("- weight: 1\n  text: walk\n- weight: 1\n  text: Walk.\n", "entry 1: duplicate text (same as entry 0)"),
        ("- {id: a, weight: 1, text: walk}\n- {id: a, weight: 1, text: run}\n", "entry 1 (id a): duplicate id"),
        ("- weight: 1\n  text: " + "raise the arm " * 30 + "\n", "CLIP tokens, over the 77-token context"),
        ("format: something-else\ntexts: []\n", "format is 'something-else'"),
        ("version: 9\ntexts:\n- {weight: 1, text: walk}\n", "newer than this anyskill reads"),
        ("- weight: 0\n  text: walk\n", "every weight is 0"),
        ("just a string\n", "expected a list"),
    ],
)
def test_validation_reports_one_clear_line(tmp_path: Path, text: str, expected: str) -> None:
    path = _write(tmp_path, text)
    _, problems = check_file(path)
    messages = [str(p) for p in problems]
    assert any(expected in m for m in messages), messages
    assert all(m.startswith(str(path)) and "\n" not in m for m in messages)


def test_yaml_error_and_entry_carry_line_numbers(tmp_path: Path) -> None:
    path = _write(tmp_path, "- weight: 1\n  text: walk\n- weight: -2\n  text: run\n")
    _, problems = check_file(path)
    assert str(problems[0]) == f"{path}:3: entry 1: negative weight -2; weights are relative sampling rates >= 0"


def test_reader_raises_input_file_error(tmp_path: Path) -> None:
    with pytest.raises(InputFileError, match="missing field 'text'"):
        read_prompts(_write(tmp_path, "- weight: 1\n"))
    with pytest.raises(InputFileError, match="file not found"):
        read_prompts(tmp_path / "nope.yaml")


def test_every_shipped_file_validates() -> None:
    files = shipped_files()
    names = {f.stem for f in files}
    assert {"eval", "quickstart", *TRAINING_SETS} <= names
    for path in files:
        _, problems = check_file(path)
        assert not problems, [str(p) for p in problems]


def test_training_sets_are_large_enhanced_and_disjoint_from_eval() -> None:
    training = [p for name in TRAINING_SETS for p in read_prompts(Path(shipped_files()[0].parent) / f"{name}.yaml")]
    assert len(training) >= 300
    assert all(p.original and p.enhanced and p.text == p.enhanced for p in training)
    categories = {p.category for p in training}
    assert {"gesture", "pose", "locomotion", "dance", "sports", "martial_arts", "everyday"} <= categories
    originals = {p.original.lower() for p in training}
    eval_texts = [p.text for p in read_prompts(shipped_files()[0].parent / "eval.yaml")]
    assert 20 <= len(eval_texts) <= 30
    assert not originals & {t.lower() for t in eval_texts}
    for paper in ("dance and turn around", "sit down, bent torso, legs folded at knees",
                  "coiling the arm, throw a ball", "legs off the ground, wave hands", "raise two arms"):
        assert paper in eval_texts


def test_template_has_placeholder() -> None:
    template = (shipped_files()[0].parent / "enhance_template.txt").read_text()
    assert "{instruction}" in template
