"""Offline, deterministic instruction enhancer in the style of the paper's LLM rewrites (sec. 4.3).

Each clause of an instruction is made visual: a vague activity ("do yoga", "celebrate") becomes a
concrete pose or movement; an action verb gets the body part it moves and where and how far it goes
when the clause names none ("wave" -> "wave the right hand side to side above the head"); vague
amounts become concrete ("two arms" -> "both arms", "a few steps" -> "three steps"). The sentence then
ends by restating the essential action. Text that already names a body part and a direction is left
as it is: it is what the rewriting aims for, and changing it would only add noise.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from anyskill_cli.prompts import lexicon
from anyskill_cli.prompts.lexicon import Action

RULES_VERSION = "rules-v1"

_IRREGULAR = {"lie": ("lies", "lying"), "lay": ("lays", "laying"), "go": ("goes", "going"),
              "do": ("does", "doing"), "be": ("is", "being"), "set": ("sets", "setting"),
              "put": ("puts", "putting")}
_PREPOSITION = re.compile(r"(?:to|for|in|on|at|like|after|with|into|from|toward|towards|until|while|as)\b")
_NOUN_BEFORE = re.compile(r"\b(?:a|an|the)\s+(?:[a-z-]+\s+)?$")
_DOUBLING = {"step", "hop", "run", "sit", "clap", "nod", "jog", "skip", "spin", "flap", "grip", "tap", "drop",
             "swim", "jab", "hit", "drag", "shut", "grab", "wrap", "pat", "rub", "wag", "trip", "get", "dip"}


def conjugate(base: str, form: str) -> str:
    """`base` verb ("step", "pick up") in `form`: "base", "third" ("steps") or "gerund" ("stepping")."""
    word, _, tail = base.partition(" ")
    if form == "base":
        out = word
    elif word in _IRREGULAR:
        out = _IRREGULAR[word][0 if form == "third" else 1]
    elif form == "third":
        if word.endswith(("s", "sh", "ch", "x", "z", "o")):
            out = word + "es"
        elif word.endswith("y") and word[-2:-1] not in "aeiou":
            out = word[:-1] + "ies"
        else:
            out = word + "s"
    elif word in _DOUBLING:
        out = word + word[-1] + "ing"
    elif word.endswith("ie"):
        out = word[:-2] + "ying"
    elif word.endswith("e") and not word.endswith(("ee", "ye", "oe")):
        out = word[:-1] + "ing"
    else:
        out = word + "ing"
    return f"{out} {tail}" if tail else out


def _form_of(verb: str) -> str:
    first = verb.split()[0]
    if first.endswith("ing"):
        return "gerund"
    if first.endswith("s") and first not in ("press", "cross", "toss", "dress"):
        return "third"
    return "base"


def _conjugate_first(text: str, form: str) -> str:
    first, _, rest = text.partition(" ")
    return f"{conjugate(first, form)} {rest}".strip()


def _words(words: tuple[str, ...] | list[str]) -> str:
    return "|".join(re.escape(w) for w in sorted(words, key=len, reverse=True))


@dataclass(frozen=True)
class _Patterns:
    part: re.Pattern[str]
    direction: re.Pattern[str]
    action: re.Pattern[str]
    split: re.Pattern[str]
    object: re.Pattern[str]
    index: dict[str, tuple[Action, str]]
    vague: tuple[tuple[re.Pattern[str], lexicon.Vague], ...]


@lru_cache(maxsize=1)
def _patterns() -> _Patterns:
    parts = [w for group in lexicon.BODY_PARTS.values() for w in group]
    part_re = re.compile(rf"\b(?:{_words(parts)})\b|{lexicon.BACK_AS_PART}")
    side = rf"\b(?:{_words(lexicon.SIDES)})\b(?!\s+(?:{_words(parts)})\b)"
    direction_re = re.compile(rf"\b(?:{_words(lexicon.DIRECTIONS)})\b|{side}")
    index: dict[str, tuple[Action, str]] = {}
    for action in lexicon.ACTIONS:
        for verb in action.verbs:
            for form in ("base", "third", "gerund"):
                index.setdefault(conjugate(verb, form), (action, form))
    verbs = _words(list(index))
    action_re = re.compile(rf"\b(?:{verbs})\b")
    split_re = re.compile(rf"(\s*[,;]\s*(?:and then\s+|and\s+|then\s+)?|\s+and then\s+|\s+then\s+|\s+while\s+"
                          rf"|\s+and\s+(?=(?:{verbs}|do|does|doing|play|plays|playing)\b))")
    vague = tuple((re.compile(rf"^(?:{v.pattern})\b"), v) for v in lexicon.VAGUE)
    object_re = re.compile(rf"\s+(?:(?:the|both|a|an|one|each)\s+)?(?:(?:left|right)\s+)?(?:{_words(parts)})\b"
                           rf"(?:\s+and\s+(?:the\s+)?(?:{_words(parts)})\b)?")
    return _Patterns(part_re, direction_re, action_re, split_re, object_re, index, vague)


def names_body_part(text: str) -> bool:
    """True when `text` names a body part (arm, left knee, the back, ...)."""
    return bool(_patterns().part.search(text.lower()))


def names_direction(text: str) -> bool:
    """True when `text` says where something moves (up, forward, to the left, above the head, ...)."""
    return bool(_patterns().direction.search(text.lower()))


def is_specific(text: str) -> bool:
    """Already in the target style: names a body part and a direction and no vague activity."""
    low = text.lower()
    return names_body_part(low) and names_direction(low)


def _region(text: str) -> str:
    m = _patterns().part.search(text)
    if m is None:
        return "default"
    word = m.group(0).split()[-1]
    return next((r for r, words in lexicon.BODY_PARTS.items() if word in words), "torso")


def _first_part(*texts: str) -> str:
    for text in texts:
        m = _patterns().part.search(_no_heights(text))
        if m:
            return m.group(0).split()[-1]
    return "body"


def _no_heights(text: str) -> str:
    """Drop height references ("to waist height"): they measure a movement, they do not make it."""
    return re.sub(r"\b(?:waist|shoulder|hip|chest|knee|head|eye) (?:height|level)\b", "", text)


def _clean(text: str) -> str:
    """Lower-case, drop the subject, filler words and pronouns, and make vague amounts concrete."""
    out = re.sub(r"\s+", " ", text.strip().lower()).rstrip(".!;,")
    for pattern in lexicon.SUBJECTS:
        out = re.sub(pattern, "", out)
    out = re.sub(r"\b(?:his|her|their|its)\b", "the", out)
    for word in lexicon.FILLER:
        out = re.sub(rf"\b{re.escape(word)}\s+", "", out)
    for pattern, repl in lexicon.MAGNITUDE.items():
        out = re.sub(pattern, repl, out)
    return re.sub(r"\s+", " ", out).strip()


def _enhance_clause(clause: str) -> tuple[str, str | None, bool]:
    """(rewritten clause, focus phrase or None, whether its verb is a gerund)."""
    pats = _patterns()
    named_part = bool(pats.part.search(_no_heights(clause)))
    for pattern, vague in pats.vague if not named_part else ():
        m = pattern.search(clause)
        if m:
            verb = m.group("v") or (m.groupdict().get("w") or "do")
            form = _form_of(verb)
            new = clause[: m.start()] + _conjugate_first(vague.text, form) + clause[m.end():]
            return new.strip(), vague.focus, form == "gerund"
    matches = list(pats.action.finditer(clause))
    if not matches:
        return clause, None, False
    # "do a front kick": a verb after an article is a noun; prefer a real verb, else the last noun
    verbs = [m for m in matches if not _NOUN_BEFORE.search(clause[: m.start()])]
    m = verbs[0] if verbs else matches[-1]
    noun = not verbs
    action, form = pats.index[m.group(0)]
    head, rest = clause[: m.end()], clause[m.end():]
    rest = re.sub(r"^(\s+)(hands|arms|legs|feet|fists|palms|knees|shoulders)\b", r"\1both \2", rest)
    obj = pats.object.match(rest)
    if obj:  # the verb's object is a body part: details go right after it
        head, rest = head + obj.group(0), rest[obj.end():]
    elif not named_part and action.obj and not noun and (not rest.strip() or pats.direction.match(rest.strip())
                                            or _PREPOSITION.match(rest.strip())):
        head += " " + action.part
        obj = True
    extent = action.extent.get(_region(head + rest), action.extent["default"])
    if extent and not pats.direction.search(clause):
        if (action.trans or noun) and not obj and rest.strip():
            rest = f"{rest} {extent}"
        else:
            head = f"{head} {extent}"
    text = head + rest
    if not named_part and not obj:  # the extent may mention a body part only as a landmark
        text += ("" if action.link.startswith(",") else " ") + f"{action.link} {action.part}"
    focus = action.focus.format(part=_first_part(clause, action.part))
    return text.strip(), focus, form == "gerund"


def enhance(text: str, emphasis: bool = True) -> str:
    """Rewrite one instruction into a specific, visual, body-part-explicit sentence (deterministic)."""
    light = re.sub(r"\s+", " ", text.strip()).rstrip(".!")
    if not light or is_specific(light):
        return light
    cleaned = _clean(light)
    pieces = _patterns().split.split(cleaned)
    out: list[str] = []
    focuses: list[tuple[str, bool]] = []
    for i, piece in enumerate(pieces):
        if i % 2 == 1:  # a separator kept by the capturing split
            out.append(piece)
            continue
        new, focus, gerund = _enhance_clause(piece)
        out.append(new)
        if focus:
            focuses.append((focus, gerund))
    result = re.sub(r"\s+", " ", "".join(out)).strip(" ,;")
    if not names_body_part(result):
        result += ", moving both arms and legs clearly"
    if emphasis and focuses:
        main = next((f for f, gerund in reversed(focuses) if not gerund), focuses[-1][0])
        if main not in result:
            result += f", emphasizing {main}"
    return result
