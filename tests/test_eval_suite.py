"""Suite files and the held-out instruction sets in eval/."""

from __future__ import annotations

from pathlib import Path

import pytest

from anyskill_cli.cli import main
from anyskill_cli.errors import AnyskillError
from anyskill_cli.eval.suite import check_inputs, load_suite, slug
from anyskill_cli.prompts.format import _normalize, load_prompt_file, shipped_files

REPO = Path(__file__).resolve().parents[1]
EVAL = REPO / "eval"
PAPER_UNSEEN = ["dance and turn around", "sit down, bent torso, legs folded at knees", "coiling the arm, throw a ball",
                "legs off the ground, wave hands", "raise two arms"]


def write(tmp_path: Path, body: str) -> Path:
    p = tmp_path / "suite.toml"
    p.write_text(body)
    return p


BASE = '''
format = "anyskill-eval-suite"
version = 1
[texts]
list = ["raise two arms", "Wave the right hand!"]
'''


def test_shipped_suites_parse():
    table1 = load_suite(EVAL / "table1.toml")
    assert [t.text for t in table1.texts] == PAPER_UNSEEN
    assert [m.name for m in table1.methods] == ["AvatarCLIP", "MotionCLIP", "w/o text enhancement", "AnySkill"]
    assert table1.methods[-1].entries[0].input == REPO / "runs" / "hlc" / "eval-001"
    assert table1.settings == {"episodes": 8}
    heldout = load_suite(EVAL / "heldout.toml")
    assert len(heldout.texts) == 100 and all(len(m.entries) == 100 for m in heldout.methods)


def test_heldout_set_is_held_out():
    """None of the held-out instructions is in a training set or in prompts/eval.yaml."""
    heldout = load_prompt_file(EVAL / "heldout.yaml").prompts
    assert len(heldout) == 100
    others = {_normalize(t) for f in shipped_files() for p in load_prompt_file(f).prompts
              for t in (p.text, p.original, p.enhanced) if t}
    assert not [p.text for p in heldout if _normalize(p.text) in others]
    assert [p.text for p in load_prompt_file(REPO / "prompts" / "eval.yaml").prompts[:5]] == PAPER_UNSEEN


def test_heldout_set_validates(capsys):
    assert main(["prompts", "validate", str(EVAL / "heldout.yaml")]) == 0
    assert "ok, 100 prompts" in capsys.readouterr().out


def test_placeholders_expand_per_text(tmp_path):
    p = write(tmp_path, BASE + '''
[[methods]]
name = "ours"
inputs = ["runs/{id}", "clips/{index}_{slug}.npz"]
[[methods]]
name = "reference"
inputs = "/data/ref.npz"
texts = ["text-002"]
''')
    suite = load_suite(p)
    ours, ref = suite.methods
    assert [str(e.input.relative_to(tmp_path)) for e in ours.entries] == [
        "runs/text-001", "runs/text-002", "clips/1_raise-two-arms.npz", "clips/2_wave-the-right-hand.npz"]
    assert [e.text.text for e in ours.entries[:2]] == ["raise two arms", "Wave the right hand!"]
    assert [(str(e.input), e.text.id) for e in ref.entries] == [("/data/ref.npz", "text-002")]
    assert suite.name == "suite" and ours.kind is None


def test_texts_from_a_file_by_id_and_root(tmp_path):
    (tmp_path / "sub").mkdir()
    p = tmp_path / "sub" / "s.toml"
    p.write_text(f'''
root = ".."
[texts]
file = "{REPO / "prompts" / "eval.yaml"}"
ids = ["eval-005", "eval-002"]
[[methods]]
name = "m"
inputs = ["runs/{{id}}"]
''')
    suite = load_suite(p)
    assert [t.text for t in suite.texts] == ["raise two arms", "sit down, bent torso, legs folded at knees"]
    assert suite.methods[0].entries[0].input == tmp_path / "runs" / "eval-005"


def test_check_inputs(tmp_path):
    p = write(tmp_path, BASE + '[[methods]]\nname = "m"\ninputs = ["runs/{id}"]\n')
    suite = load_suite(p)
    with pytest.raises(AnyskillError, match=r"method 'm', text text-001: input .*runs/text-001 not found \(and 1 more"):
        check_inputs(suite)
    for t in ("text-001", "text-002"):
        (tmp_path / "runs" / t).mkdir(parents=True)
    check_inputs(suite)


@pytest.mark.parametrize("body,message", [
    (BASE + 'colour = 1\n[[methods]]\nname = "m"\ninputs = ["x"]\n', "unknown key(s) colour"),
    ('format = "other"\n', "is not 'anyskill-eval-suite'"),
    (BASE.replace("version = 1", "version = 9"), "newer than this anyskill reads"),
    (BASE, "no [[methods]]"),
    ('[[methods]]\nname = "m"\ninputs = ["x"]\n', "[texts] is missing"),
    ('[texts]\nlist = ["a"]\nfile = "p.yaml"\n', "exactly one of file"),
    ('[texts]\nlist = []\n', "[texts] list must be a non-empty list"),
    ('[texts]\nlist = ["a", "A!"]\n[[methods]]\nname = "m"\ninputs = ["x"]\n', "listed twice"),
    ('[texts]\nfile = "missing.yaml"\n', "file not found"),
    (f'[texts]\nfile = "{REPO}/prompts/eval.yaml"\nfirst = 40\n', "first = 40: use a whole number from 1 to 25"),
    (f'[texts]\nfile = "{REPO}/prompts/eval.yaml"\nids = ["eval-999"]\n', "eval-999 not in"),
    (BASE + '[[methods]]\ninputs = ["x"]\n', "has no name"),
    (BASE + '[[methods]]\nname = "m"\n', "method 'm' inputs must be a non-empty list"),
    (BASE + '[[methods]]\nname = "m"\ninputs = ["runs/{text}"]\n', "unknown placeholder {text}"),
    (BASE + '[[methods]]\nname = "m"\ninputs = ["runs/{id"]\n', "not a valid template"),
    (BASE + '[[methods]]\nname = "m"\ninputs = ["x"]\nkind = "video"\n', "kind 'video' is not one of hlc, llc, motion"),
    (BASE + '[[methods]]\nname = "m"\ninputs = ["x"]\ntexts = ["dance"]\n', "'dance' is not one of the suite's texts"),
    (BASE + '[[methods]]\nname = "m"\ninputs = ["x"]\nepisodes = 3\n', "unknown key(s) episodes"),
    (BASE + '[[methods]]\nname = "m"\ninputs = ["x"]\n[[methods]]\nname = "m"\ninputs = ["y"]\n', "named twice"),
    (BASE + '[settings]\n[settings.env]\nx = 1\n[[methods]]\nname = "m"\ninputs = ["x"]\n', "without sub-tables"),
    ('[texts\n', "not valid TOML"),
])
def test_bad_suites(tmp_path, body, message):
    p = write(tmp_path, body)
    with pytest.raises(AnyskillError) as err:
        load_suite(p)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_suite_command(tmp_path, capsys):
    assert main(["eval", "suite", str(EVAL / "table1.toml")]) == 0
    out = capsys.readouterr().out
    assert "table1: 4 methods x 5 texts" in out and "AnySkill (hlc, 5 inputs)" in out
    assert main(["eval", "suite", str(EVAL / "table1.toml"), "--check-inputs"]) == 2
    assert "not found" in capsys.readouterr().err
    assert main(["eval", "suite", str(tmp_path / "none.toml")]) == 2


def test_slug():
    assert slug("Sit down, bent torso -- legs folded!") == "sit-down-bent-torso-legs-folded"
    assert slug("!!!") == "text"
    assert len(slug("a" * 200)) == 60
