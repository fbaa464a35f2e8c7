"""The rule-based enhancer: deterministic, body-part explicit, short, and gentle on specific text."""

from __future__ import annotations

import difflib

import pytest

from anyskill_cli.prompts import rules
from anyskill_cli.prompts.format import read_prompts, prompts_dir
from anyskill_cli.prompts.tokens import CONTEXT_LENGTH, count_tokens, shorten

VAGUE = ["do yoga", "dance", "celebrate", "a person is dancing happily", "wave", "jump", "kick a ball",
         "raise two arms", "dance and turn around", "coiling the arm, throw a ball", "walk in a circle",
         "someone plays basketball", "look sad", "sit on a chair", "open the door", "juggle",
         "take a few steps forward", "do a front kick", "march in place", "The man bows."]
SPECIFIC = ["raise the left hand above the head", "kick the right leg forward to waist height",
            "sit down, bent torso, legs folded at knees", "legs off the ground, wave hands",
            "a person lifts his right knee up to the chest", "turn the head to the left",
            "stand on the left leg with both arms stretched out to the sides"]


def _all_originals() -> list[str]:
    return [p.original or p.text for f in sorted(prompts_dir().glob("*.yaml")) for p in read_prompts(f)]


@pytest.mark.parametrize("text", VAGUE)
def test_vague_text_becomes_specific(text: str) -> None:
    out = rules.enhance(text)
    assert out != text
    assert rules.names_body_part(out)
    assert count_tokens(out) <= CONTEXT_LENGTH


def test_deterministic_and_in_context_for_every_shipped_instruction() -> None:
    texts = _all_originals()
    first = [rules.enhance(t) for t in texts]
    assert first == [rules.enhance(t) for t in texts]
    for text, out in zip(texts, first):
        assert rules.names_body_part(out), (text, out)
        assert count_tokens(out) <= CONTEXT_LENGTH, (text, out)


@pytest.mark.parametrize("text", SPECIFIC)
def test_specific_text_is_nearly_unchanged(text: str) -> None:
    out = rules.enhance(text)
    assert difflib.SequenceMatcher(None, text.lower(), out.lower()).ratio() > 0.9, out


def test_expansions_say_which_limb_and_where() -> None:
    assert rules.enhance("raise two arms") == "raise both arms high above the head, emphasizing the raised arms"
    assert rules.enhance("wave").startswith("wave the right hand side to side")
    assert "emphasizing the full turn" in rules.enhance("dance and turn around")
    yoga = rules.enhance("do yoga")
    assert "left leg" in yoga and "above the head" in yoga


def test_verb_forms_follow_the_input() -> None:
    assert rules.conjugate("step", "gerund") == "stepping"
    assert rules.conjugate("dance", "third") == "dances"
    assert rules.conjugate("lie", "gerund") == "lying"
    assert rules.conjugate("pick up", "third") == "picks up"
    assert rules.enhance("a person is dancing").startswith("swaying the hips")


def test_shorten_drops_trailing_clauses_then_cuts() -> None:
    long = ", ".join(["raise both arms high above the head"] * 12)
    fitted, how = shorten(long)
    assert how == "clauses" and count_tokens(fitted) <= CONTEXT_LENGTH
    assert fitted.startswith("raise both arms high above the head") and not fitted.endswith(",")
    one_clause = "raise " + "very " * 90 + "high"
    fitted, how = shorten(one_clause)
    assert how == "cut" and count_tokens(fitted) <= CONTEXT_LENGTH
    assert shorten("raise both arms") == ("raise both arms", "")
