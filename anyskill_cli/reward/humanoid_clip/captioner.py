"""The rule-based captioner: a pose's geometry -> one label per caption family -> sentences.

Four families, each with a closed set of labels (or None when no rule fires cleanly; the rules
leave dead zones between labels so a caption is never a coin flip):

    whole  stand, crouch, sit, lie_up, lie_down, air
    legs   kneel, squat, lunge, knee_up, kick, apart, together
    arms   overhead, one_up, forward, sides, hips, head, down
    torso  upright, lean_forward, lean_back, lean_side, twisted, bow

Every label has several wordings in two styles, descriptive ("with both arms raised overhead")
and imperative ("raise both arms overhead"). The last wording of each style is held out: it never
appears in training captions, so evaluation can test wording the model has not seen.
`CAPTIONER_VERSION` changes whenever a rule, threshold or wording changes. `LABEL_RULES` says which
versions label frames alike: training composes its captions from a frame's stored labels with the
wordings here, so it takes data of any version with the same rules; reading the stored captions
themselves needs data of this very version.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anyskill_cli.reward.humanoid_clip.geometry import measure

CAPTIONER_VERSION = "humanoid-captioner/3"  # 3: the idioms "over the head", "get down low", "on the heels"
# and a few more (2: 353 wordings instead of 213); the rules of 1
LABEL_RULES = {"humanoid-captioner/1": 1, "humanoid-captioner/2": 1, "humanoid-captioner/3": 1}
FAMILIES = ("whole", "legs", "arms", "torso")
FOOT_DOWN = 0.04  # a foot whose lowest point is within 4 cm of the floor carries weight

# label -> (descriptive wordings, imperative wordings); the last of each is held out.
# Wordings vary the verb, the body part named and the extent ("high", "deep", "wide"), the way
# people write instructions, so a paraphrase lands near the label rather than near a word it
# shares with another label ("hands ... head": overhead or on the head?).
PHRASES: dict[str, dict[str, tuple[tuple[str, ...], tuple[str, ...]]]] = {
    "whole": {
        "stand": (("standing", "standing upright", "on its feet", "standing tall", "standing still",
                   "standing up straight", "standing in place", "upright on both feet"),
                  ("stand", "stand up", "stand on your feet", "stand still", "stand tall", "stay standing",
                   "stand in place", "stay on your feet")),
        "crouch": (("crouching", "crouched low", "in a low crouch", "hunched down low", "crouched down",
                    "bent low with knees deeply bent", "hunkered down", "down low", "low to the ground"),
                   ("crouch", "crouch down", "get low", "crouch low", "bend down low", "hunker down",
                    "lower your body close to the ground", "get down low", "drop down low", "drop into a crouch")),
        "sit": (("sitting on the floor", "seated on the ground", "sitting down", "seated on the floor",
                 "sitting with its bottom on the ground", "sitting on the ground"),
                ("sit down", "sit on the floor", "take a seat on the ground", "sit down on the floor",
                 "lower yourself onto the floor and sit", "sit on the ground")),
        "lie_up": (("lying on its back", "lying face up", "flat on its back", "lying down facing up",
                    "stretched out on its back", "lying supine"),
                   ("lie on your back", "lie down face up", "lie flat on your back", "lie down facing the ceiling",
                    "stretch out on your back", "lie down on your back")),
        "lie_down": (("lying face down", "lying on its stomach", "flat on its belly", "lying on its front",
                      "lying on the floor on its front", "lying prone"),
                     ("lie face down", "lie on your stomach", "lie flat on your belly", "lie down on your belly",
                      "lie with your face to the floor", "lie down on your front")),
        "air": (("in the air", "jumping", "off the ground", "airborne", "jumping up high", "in mid-air",
                 "with both feet off the floor", "leaping into the air"),
                ("jump", "jump in the air", "leap up", "jump high", "hop up", "spring into the air",
                 "jump with both feet", "jump up off the ground")),
    },
    "legs": {
        "kneel": (("kneeling", "on its knees", "down on one knee", "kneeling down", "with knees on the ground",
                   "resting on its knees", "kneeling on the floor"),
                  ("kneel", "kneel down", "go down on your knees", "kneel on the floor", "get on your knees",
                   "put your knees on the ground", "get down on one knee")),
        "squat": (("squatting", "in a deep squat", "squatting down low", "in a squat", "squatting deeply",
                   "with knees bent deeply and hips low", "sitting back into a squat", "in a low squat",
                   "down on its heels with the knees bent", "sitting low on its heels", "squatting on its heels"),
                  ("squat", "squat down", "squat down low", "do a deep squat", "squat low", "bend your knees deeply",
                   "lower your hips into a squat", "sink into a deep squat", "drop your hips low",
                   "squat on your heels", "get down into a squat", "sit back on your heels", "do a squat")),
        "lunge": (("lunging", "in a lunge", "with one leg stepped far forward", "lunging forward",
                   "with one foot far in front and the knee bent", "in a deep lunge"),
                  ("lunge", "lunge forward", "step into a lunge", "take a big step forward and bend the knee",
                   "step one foot far forward", "do a lunge")),
        "knee_up": (("with one knee raised", "lifting one knee high", "standing on one leg with a knee up",
                     "with a knee lifted", "balancing on one leg", "raising one knee to the hip",
                     "with a knee pulled up"),
                    ("raise one knee", "lift your knee high", "bring one knee up", "stand on one leg",
                     "lift one leg with the knee bent", "raise a knee to hip height",
                     "pull a knee up to your chest")),
        "kick": (("kicking", "with one leg kicked out", "with a leg extended in a kick", "kicking a leg forward",
                  "with one leg swung out straight", "kicking one leg out"),
                 ("kick", "kick one leg out", "do a kick", "kick forward", "swing one leg out straight",
                  "kick your leg out straight")),
        "apart": (("with legs apart", "with feet wide apart", "in a wide stance", "with feet spread apart",
                   "standing with a wide stance", "with legs spread wide"),
                  ("spread your legs", "stand with your feet wide apart", "take a wide stance", "spread your feet",
                   "widen your stance", "step your feet wide apart")),
        "together": (("with feet together", "with legs together", "with both feet side by side",
                      "with its feet touching", "with legs close together", "with feet close together"),
                     ("put your feet together", "bring your legs together", "keep your feet together",
                      "close your legs", "bring your feet side by side", "stand with your feet together")),
    },
    "arms": {
        "overhead": (("with both arms raised overhead", "with arms up above its head", "with both hands up high",
                      "reaching up with both arms", "with both arms up in the air", "holding both arms up high",
                      "with both hands raised toward the sky", "with arms lifted high above the head",
                      "with both hands held high above its head", "raising both arms up",
                      "with both arms up over its head", "with hands raised high over the head",
                      "with both hands raised over its head",
                      "with both arms stretched above the head"),
                     ("raise both arms overhead", "put your hands up", "reach up with both arms",
                      "lift both arms up high", "put both arms up in the air", "hold both hands high above you",
                      "reach for the sky", "raise your hands toward the ceiling", "stretch both arms straight up",
                      "lift your arms high above your head", "put your arms up over your head",
                      "reach up over your head with both hands", "hold both hands up over your head",
                      "stretch your arms up over your head", "raise both arms above the head")),
        "one_up": (("with one hand raised", "with one arm up in the air", "raising a single arm",
                    "holding one hand up high", "with a single hand lifted high", "reaching up with one arm",
                    "with one arm up over its head",
                    "with one arm lifted above the head"),
                   ("raise one hand", "put one arm up", "lift a single arm", "hold one hand up high",
                    "reach up with one arm", "lift one hand into the air", "put one arm up over your head",
                   "raise one arm above your head")),
        "forward": (("with arms stretched forward", "with both arms held out in front", "reaching forward with both hands",
                     "with both arms pointing forward", "holding both arms straight out in front",
                     "with hands reaching ahead", "with arms extended straight ahead"),
                    ("stretch your arms forward", "hold both arms out in front", "reach forward",
                     "push both hands out in front of you", "extend your arms in front", "reach straight ahead",
                     "point both arms straight ahead")),
        "sides": (("with arms out to the sides", "with arms spread wide", "in a T pose",
                   "with arms held out horizontally", "with both arms extended to the sides",
                   "with arms spread out level with the shoulders", "with arms held out wide",
                   "with both arms stretched out sideways"),
                  ("spread your arms", "hold your arms out to the sides", "make a T pose", "open your arms wide",
                   "extend both arms sideways", "raise your arms to shoulder height at the sides",
                   "stretch both arms out sideways")),
        "hips": (("with hands on its hips", "with both hands on the hips", "with arms akimbo",
                  "with hands placed on the waist", "with fists on the hips", "hands resting on the hips"),
                 ("put your hands on your hips", "place both hands on your hips", "rest your hands on your hips",
                  "put your hands on your waist", "set your hands on your hips", "hands on hips")),
        "head": (("with hands on its head", "with both hands near the head", "holding its head",
                  "with hands touching the head", "with both hands on top of the head", "with hands behind the head"),
                 ("put your hands on your head", "hold your head", "touch your head with both hands",
                  "cover your head with your hands", "rest both hands on top of your head",
                  "place your hands behind your head")),
        "down": (("with arms at its sides", "with arms hanging down", "with arms relaxed by its sides",
                  "with hands down by the sides", "with arms lowered", "with arms down"),
                 ("keep your arms down", "let your arms hang", "relax your arms at your sides", "drop your arms",
                  "put your arms down by your sides", "lower your arms")),
    },
    "torso": {
        "upright": (("with a straight back", "holding its torso upright", "with an upright torso",
                     "with its chest up", "with the back held straight", "keeping its back straight"),
                    ("keep your back straight", "stand up straight", "hold your torso upright", "keep your chest up",
                     "keep your upper body vertical", "straighten your back")),
        "lean_forward": (("leaning forward", "tilting its upper body forward", "leaning ahead",
                          "leaning slightly forward", "with the chest tilted forward",
                          "with the torso tipped forward"),
                         ("lean forward", "tilt your body forward", "lean ahead", "lean your chest forward",
                          "tilt your upper body forward a little", "tip your torso forward")),
        "lean_back": (("leaning back", "leaning backwards", "tilting its upper body back", "leaning its torso back",
                       "with the chest tilted backwards", "arching backwards"),
                      ("lean back", "lean backwards", "tilt your upper body back", "lean your torso back",
                       "bend backwards", "arch your back")),
        "lean_side": (("leaning to the side", "bending sideways", "tilting to one side", "leaning sideways",
                       "with the torso bent to one side", "with a side bend"),
                      ("lean to the side", "bend sideways", "tilt to one side", "lean sideways",
                       "bend your upper body to one side", "do a side bend")),
        "twisted": (("twisting its torso", "with its upper body turned", "twisting at the waist",
                     "with the shoulders turned", "turning its upper body", "rotating its torso"),
                    ("twist your torso", "turn your upper body", "twist at the waist", "turn your shoulders",
                     "twist your upper body to one side", "rotate your torso")),
        "bow": (("bowing", "bent over at the waist", "bending forward deeply", "folded forward at the hips",
                 "bent over with its chest down", "bowing low", "taking a deep bow"),
                ("bow", "bend over", "bend forward at the waist", "fold forward at the hips", "bow down low",
                 "bend your chest toward the floor", "take a bow")),
    },
}
LABELS: dict[str, tuple[str, ...]] = {fam: tuple(PHRASES[fam]) for fam in FAMILIES}
SUBJECTS = ("a person", "a humanoid", "someone", "a figure", "the character", "a man", "a woman")
# Motion-library categories that describe a whole clip (docs/method.md section 3); the
# low-pelvis "crawl" category is left out: it also fires on squats.
CATEGORY_PHRASES = {"walk": ("walking", "walk"), "jump": ("jumping", "jump"), "dance": ("dancing", "dance"),
                    "attack": ("fighting", "fight")}


@dataclass(frozen=True)
class Labels:
    """One label (or None) per family for one frame."""

    whole: str | None
    legs: str | None
    arms: str | None
    torso: str | None

    def as_dict(self) -> dict[str, str | None]:
        return {f: getattr(self, f) for f in FAMILIES}


def _arm_state(m: dict[str, np.ndarray], side: str, i: int) -> str | None:
    over = m[f"{side}_hand_over_head"][i]
    fwd, out, rise = m[f"{side}_hand_fwd"][i], m[f"{side}_hand_out"][i], m[f"{side}_hand_rise"][i]
    if over > 0.12:
        return "up"
    if m[f"{side}_hand_head"][i] < 0.2 and over > -0.12:
        return "head"
    if fwd > 0.38 and abs(rise) < 0.2 and abs(out) < 0.25:
        return "forward"
    if out > 0.38 and abs(rise) < 0.2 and abs(fwd) < 0.25:
        return "side"
    h = m[f"{side}_hand_t"][i]
    if (-0.28 < h[2] < 0.0 and abs(h[0]) < 0.15 and m[f"{side}_elbow_bend"][i] > 55
            and m[f"{side}_elbow_out"][i] > 0.05 and abs(h[1]) < 0.26):
        return "hip"
    if rise < -0.40 and abs(fwd) < 0.25 and out < 0.22:
        return "down"
    return None


def _arms(m: dict[str, np.ndarray], i: int) -> str | None:
    r, l = _arm_state(m, "right", i), _arm_state(m, "left", i)
    if r == l == "up":
        return "overhead"
    if "up" in (r, l):
        other = l if r == "up" else r
        return "one_up" if other in ("down", "hip", "side", "forward", None) and other != "head" else None
    pairs = {"forward": "forward", "side": "sides", "hip": "hips", "head": "head", "down": "down"}
    return pairs.get(r) if r == l else None


def _torso(m: dict[str, np.ndarray], i: int) -> str | None:
    tilt, f, s, tw = m["tilt"][i], m["lean_fwd"][i], m["lean_side"][i], abs(m["twist"][i])
    if tilt < 12 and tw < 15:
        return "upright"
    if tilt < 12 and tw > 30:
        return "twisted"
    if tilt > 20 and f > 1.5 * abs(s):
        return "bow" if tilt > 55 else ("lean_forward" if tilt < 48 else None)
    if tilt > 18 and -f > 1.5 * abs(s):
        return "lean_back"
    if tilt > 18 and abs(s) > 1.5 * abs(f):
        return "lean_side"
    return None


def _legs(m: dict[str, np.ndarray], i: int) -> str | None:
    down = {s: m[f"{s}_foot_low"][i] < FOOT_DOWN for s in ("right", "left")}
    lifted = {s: m[f"{s}_foot_low"][i] > 0.15 for s in ("right", "left")}
    bend = {s: m[f"{s}_knee_bend"][i] for s in ("right", "left")}
    pz = m["pelvis_z"][i]
    if min(m["right_knee_z"][i], m["left_knee_z"][i]) < 0.14 and pz > 0.3:
        return "kneel"
    if all(down.values()):
        if min(bend.values()) > 75 and pz < 0.62:
            return "squat"
        front = "left" if m["left_in_front"][i] > 0 else "right"
        if m["feet_gap_fwd"][i] > 0.55 and bend[front] > 40:
            return "lunge"
        if m["feet_gap_side"][i] > 0.5 and m["feet_gap_fwd"][i] < 0.35:
            return "apart"
        if m["feet_gap"][i] < 0.13:
            return "together"
        return None
    for s, o in (("right", "left"), ("left", "right")):
        if lifted[s] and down[o]:
            if m[f"{s}_knee_z"][i] > pz - 0.15 and bend[s] > 50:
                return "knee_up"
            if bend[s] < 35 and m[f"{s}_foot_reach"][i] > 0.45:
                return "kick"
    return None


def _whole(m: dict[str, np.ndarray], i: int) -> str | None:
    pz, tilt = m["pelvis_z"][i], m["tilt"][i]
    feet = min(m["right_foot_low"][i], m["left_foot_low"][i]) < FOOT_DOWN
    if m["ground"][i] > 0.08:
        return "air"
    if tilt > 60 and pz < 0.4:
        c = m["chest_up"][i]
        return "lie_up" if c > 0.6 else ("lie_down" if c < -0.6 else None)
    if m["pelvis_low"][i] < 0.08 and tilt < 50:
        return "sit"
    if pz > 0.72 and feet and m["head_z"][i] > pz + 0.3:
        return "stand"
    if 0.25 < pz < 0.62 and feet and min(m["right_knee_z"][i], m["left_knee_z"][i]) > 0.14 and tilt < 70:
        return "crouch"
    return None


def label_poses(body_pos: np.ndarray, body_rot: np.ndarray) -> list[Labels]:
    """Labels of each frame (body positions (N, 15, 3), rotations (N, 15, 3, 3), floor at z = 0)."""
    m = measure(body_pos, body_rot)
    out = []
    for i in range(len(m["tilt"])):
        whole = _whole(m, i)
        flat = whole in ("lie_up", "lie_down", "sit", "air")
        out.append(Labels(
            whole=whole,
            legs=None if whole in ("lie_up", "lie_down", "sit") else _legs(m, i),
            arms=_arms(m, i),
            torso=None if flat or whole is None and m["tilt"][i] > 60 else _torso(m, i),
        ))
    return out


def wordings(family: str, label: str, style: str, heldout: bool = False) -> tuple[str, ...]:
    """The training wordings of a label (all but the last), or its held-out one."""
    words = PHRASES[family][label][0 if style == "describe" else 1]
    return words[-1:] if heldout else words[:-1]


def family_text(family: str, label: str, heldout: bool = True, style: str = "describe") -> str:
    """One sentence naming only this label (used as the retrieval query in evaluation)."""
    w = wordings(family, label, style, heldout)[0]
    return f"a person {w}" if style == "describe" else w


def same_labels(version: str | None) -> bool:
    """Whether data captioned by `version` carries the labels this captioner's rules would give."""
    return version in LABEL_RULES and LABEL_RULES[version] == LABEL_RULES[CAPTIONER_VERSION]


def compose(labels: Labels, rng: np.random.Generator, category: str | None = None,
            heldout: bool = False) -> tuple[str, dict[str, str]] | None:
    """One caption for a frame and what it names ({family or "category": label}); wordings, order
    and which families are named are drawn from `rng`. None when no family has a label."""
    present = [(f, getattr(labels, f)) for f in FAMILIES if getattr(labels, f)]
    if not present and not category:
        return None
    style = "describe" if rng.random() < 0.6 else "command"
    # Name every family at least sometimes alone, so single-attribute texts (the usual instruction)
    # match; drop each of the others with probability 0.3.
    keep = [p for p in present if rng.random() > 0.3]
    if not keep and present:
        keep = [present[int(rng.integers(len(present)))]]
    named = dict(keep)
    parts = [rng.choice(wordings(f, lab, style, heldout)) for f, lab in keep]
    if category and (not parts or rng.random() < 0.5):
        parts.insert(0, CATEGORY_PHRASES[category][0 if style == "describe" else 1])
        named["category"] = category
    if not parts:
        return None
    head, rest = parts[0], list(parts[1:])
    rng.shuffle(rest)
    parts = [head] + rest
    if style == "describe":
        subject = str(rng.choice(SUBJECTS))
        body = ", ".join(parts) if len(parts) < 3 else ", ".join(parts[:-1]) + " and " + parts[-1]
        return f"{subject} {body}", named
    return (" and ".join(parts) if len(parts) == 2 else ", ".join(parts)), named


def coded_captions(labels: Labels, seed, k: int = 4, category: str | None = None) -> list[tuple[str, dict[str, str]]]:
    """`k` distinct training captions of one frame with what each names, reproducible from `seed`."""
    rng = np.random.default_rng(seed)
    out: list[tuple[str, dict[str, str]]] = []
    for _ in range(4 * k):
        c = compose(labels, rng, category)
        if c is None:
            break
        if c[0] not in (t for t, _ in out):
            out.append(c)
        if len(out) == k:
            break
    return out


def captions(labels: Labels, seed, k: int = 4, category: str | None = None) -> list[str]:
    """`k` distinct training captions of one frame, reproducible from `seed`."""
    return [t for t, _ in coded_captions(labels, seed, k, category)]
