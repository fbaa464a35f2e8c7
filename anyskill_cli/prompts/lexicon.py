"""Word tables for the rule-based enhancer: body parts, directions, actions and vague activities.

Kept as data so a new verb or activity is one line here, not a change to the rewriting logic.
"""

from __future__ import annotations

from dataclasses import dataclass

# Body-part words grouped by region; the region picks an action's default extent ("raise the leg"
# goes to hip height, "raise the arms" above the head).
BODY_PARTS: dict[str, tuple[str, ...]] = {
    "arm": ("arm", "arms", "forearm", "forearms", "elbow", "elbows", "wrist", "wrists", "hand", "hands",
            "palm", "palms", "finger", "fingers", "fist", "fists", "thumb", "thumbs", "shoulder", "shoulders"),
    "leg": ("leg", "legs", "thigh", "thighs", "knee", "knees", "shin", "shins", "calf", "calves", "ankle",
            "ankles", "foot", "feet", "heel", "heels", "toe", "toes", "tiptoes", "cross-legged"),
    "torso": ("torso", "chest", "waist", "hip", "hips", "pelvis", "spine", "belly", "stomach", "trunk"),
    "head": ("head", "neck", "chin", "face", "forehead", "eyes", "ears"),
}
# "back" is a body part only with a determiner ("the back", "lower back"); alone it is a direction.
BACK_AS_PART = r"\b(?:the|his|her|its|their|lower|upper)\s+back\b"

DIRECTIONS: tuple[str, ...] = (
    "up", "upward", "upwards", "down", "downward", "downwards", "forward", "forwards", "backward",
    "backwards", "back", "sideways", "side", "sides", "aside", "overhead", "above", "below", "over", "under",
    "around", "behind", "front", "across", "outward", "inward", "out", "apart", "together", "high", "low",
    "straight", "bent", "folded", "circle", "circles", "clockwise", "counterclockwise", "toward", "towards",
    "at", "ground", "floor", "off", "diagonally", "upright", "level", "parallel", "horizontal", "vertical",
    "onto", "into", "degrees", "meter", "meters", "steps", "beside", "between", "through", "along", "wide",
    "far", "tall", "place", "still", "sky", "air", "ceiling", "underhand", "overhand", "sidearm",
)
# "left"/"right" name a direction unless a body part follows ("the right hand" is a side, not a way).
SIDES: tuple[str, ...] = ("left", "right")

# Wording that says nothing visual, and vague amounts made concrete.
FILLER: tuple[str, ...] = ("very", "really", "just", "kind of", "sort of", "somewhat", "basically", "simply",
                           "gently", "casually", "nicely")
MAGNITUDE: dict[str, str] = {
    r"\ba (?:little|bit|tad)\b": "slightly",
    r"\b(?:a few|some|several|a couple of) steps\b": "three steps",
    r"\b(?:a few|some|several|a couple of) times\b": "three times",
    r"\b(?:repeatedly|again and again|over and over)\b": "three times",
    r"\btwo (arms|hands|legs|feet|knees|fists|palms|shoulders|elbows)\b": r"both \1",
    r"\bone (arm|hand|leg|foot|knee)\b": r"the right \1",
    r"\bhigh up\b": "high",
    r"\bfar away\b": "far",
}
SUBJECTS = (r"^(?:a|an|the|this|one)\s+(?:person|man|woman|human|humanoid|character|figure|guy|girl|boy|"
            r"player|dancer|athlete|agent|robot|individual|people)\s+(?:is\s+|are\s+)?",
            r"^(?:someone|somebody|he|she|they|it)\s+(?:is\s+|are\s+)?")


@dataclass(frozen=True)
class Action:
    """How to make one verb specific.

    part: body part to name when the clause names none; obj: it can be the verb's direct object
    ("raise" -> "raise both arms"), otherwise it is appended after `link` ("jump" -> "... with both
    feet"); trans: the verb takes an object, so the extent goes at the end of the clause rather than
    right after the verb; extent: where and how far, per body region ("default" when none is named);
    focus: the essential action restated in the ending, "{part}" being the first body part named.
    """

    verbs: tuple[str, ...]
    part: str
    extent: dict[str, str]
    focus: str
    link: str = "with"
    obj: bool = False
    trans: bool = False


def _ext(default: str, **by_region: str) -> dict[str, str]:
    return {"default": default, **by_region}


ACTIONS: tuple[Action, ...] = (
    Action(("raise", "lift", "hold up"), "both arms", _ext("high above the head", leg="up to hip height",
           head="to look up at the sky", torso="up tall"), "the raised {part}", obj=True, trans=True),
    Action(("lower", "drop"), "both arms", _ext("down to the sides"), "the lowered {part}", obj=True, trans=True),
    Action(("wave",), "the right hand", _ext("side to side above the head"), "the waving {part}",
           obj=True, trans=True),
    Action(("clap",), "both hands", _ext("together in front of the chest"), "the clapping hands", obj=True,
           trans=True),
    Action(("point",), "the right arm", _ext("straight forward at shoulder height"), "the pointing {part}",
           obj=True, trans=True),
    Action(("reach",), "the right arm", _ext("straight out in front as far as possible"),
           "the outstretched {part}", obj=True, trans=True),
    Action(("stretch", "extend", "spread"), "both arms", _ext("wide out to the sides", leg="straight out in front"),
           "the stretched {part}", obj=True, trans=True),
    Action(("swing",), "both arms", _ext("forward and back at the sides", leg="forward and back from the hip"),
           "the swinging {part}", obj=True, trans=True),
    Action(("shake",), "both hands", _ext("quickly in front of the chest", head="left and right",
           torso="side to side"),
           "the shaking {part}", obj=True, trans=True),
    Action(("nod",), "the head", _ext("up and down"), "the nodding head", obj=True, trans=True),
    Action(("flap",), "both arms", _ext("up and down at the sides"), "the flapping arms", obj=True, trans=True),
    Action(("rotate", "circle"), "both arms", _ext("in big circles at the shoulders", torso="left and right"),
           "the circling {part}", obj=True, trans=True),
    Action(("cross", "fold"), "both arms", _ext("in front of the chest"), "the crossed {part}", obj=True,
           trans=True),
    Action(("coil", "wind up", "cock"), "the right arm", _ext("back behind the shoulder"), "the coiled {part}",
           obj=True, trans=True),
    Action(("tilt",), "the head", _ext("to the left side"), "the tilted {part}", obj=True, trans=True),
    Action(("sway",), "the hips", _ext("side to side"), "the swaying {part}", obj=True, trans=True),
    Action(("twist",), "the torso", _ext("to the left and right from the waist"), "the twisting {part}",
           obj=True, trans=True),
    Action(("bend",), "the torso", _ext("forward at the waist", leg="deeply at the knees", arm="at the elbow"),
           "the bent {part}", obj=True, trans=True),
    Action(("tap",), "the right foot", _ext("on the ground", arm="lightly with the fingers"), "the tapping {part}", obj=True, trans=True),
    Action(("stomp", "stamp"), "the right foot", _ext("down hard on the ground"), "the stomping foot",
           obj=True, trans=True),
    Action(("kick",), "the right leg", _ext("forward up to waist height"), "the kick", obj=True, trans=True),
    Action(("punch", "jab", "strike", "hit"), "the right fist", _ext("straight forward at shoulder height"),
           "the punch", obj=True, trans=True),
    Action(("block",), "both forearms", _ext("up in front of the face"), "the block", obj=True, trans=True),
    Action(("throw", "toss", "pitch", "hurl"), "the right arm", _ext("forward overhand"), "the throwing arm",
           trans=True),
    Action(("catch",), "both hands", _ext("in front of the chest"), "the catching hands", trans=True),
    Action(("push", "shove"), "both hands", _ext("forward at chest height"), "the push", trans=True),
    Action(("pull", "drag"), "both hands", _ext("back toward the chest"), "the pull", trans=True),
    Action(("open",), "the right hand", _ext("by pulling the handle toward the body"), "the hand on the handle",
           trans=True),
    Action(("close", "shut"), "the right hand", _ext("by pushing it forward"), "the pushing hand", trans=True),
    Action(("pick up", "pick"), "both hands", _ext("up from the ground, bending the knees"), "the lifting hands",
           trans=True),
    Action(("put down", "place", "set down"), "both hands", _ext("down on the ground"), "the lowering hands",
           trans=True),
    Action(("carry", "hold", "grab", "grip"), "both hands", _ext("in front of the chest"), "the gripping hands",
           trans=True),
    Action(("dribble",), "the right hand", _ext("down to the ground"), "the dribbling hand",
           trans=True),
    Action(("shoot",), "both arms", _ext("up toward a high hoop"), "the shooting arms", link="pushing",
           trans=True),
    Action(("bow",), "the head", _ext("forward from the waist"), "the deep bow", link=", lowering"),
    Action(("lean",), "the torso", _ext("forward from the hips"), "the leaning torso", link="tilting"),
    Action(("turn", "spin", "pivot", "twirl"), "both feet", _ext("around to the left in a full circle"),
           "the full turn", link="pivoting on"),
    Action(("jump", "hop up"), "both feet", _ext("straight up off the ground"), "the jump off the ground"),
    Action(("leap",), "both feet", _ext("forward about one meter"), "the leap", link="pushing off with"),
    Action(("hop",), "the left foot", _ext("forward"), "the hop", link="on"),
    Action(("skip",), "the knees lifted high", _ext("forward"), "the skipping steps"),
    Action(("walk", "stroll", "go"), "long steps and both arms swinging", _ext("forward"), "the walking stride"),
    Action(("tiptoe",), "the heels lifted off the ground", _ext("forward"), "the raised heels"),
    Action(("limp",), "the stiff right leg", _ext("forward"), "the dragging leg", link="dragging"),
    Action(("stop", "halt"), "both feet planted side by side", _ext(""), "the sudden stop"),
    Action(("bounce",), "both knees bending softly", _ext("up and down"), "the bouncing knees"),
    Action(("dance",), "both arms", _ext("side to side"), "the dance steps", link="swinging", trans=True),
    Action(("march",), "the knees high", _ext("forward in place"), "the high marching knees", link="lifting"),
    Action(("run", "sprint", "dash"), "the knees high and both arms pumping", _ext("forward fast"),
           "the running stride"),
    Action(("jog",), "both arms bent at the sides", _ext("forward at an easy pace"), "the jogging stride"),
    Action(("crawl",), "both hands and knees", _ext("forward"), "the crawl on hands and knees", link="on"),
    Action(("climb",), "both hands and feet", _ext("upward"), "the climbing reach", link="pulling with",
           trans=True),
    Action(("step",), "the right foot", _ext("forward"), "the step", link="with"),
    Action(("shuffle", "slide"), "both feet", _ext("sideways to the left"), "the sideways steps", link="with"),
    Action(("lunge",), "the right leg, the back knee near the ground", _ext("forward"), "the deep lunge"),
    Action(("sit",), "the knees bent at a right angle", _ext("down"), "the seated pose"),
    Action(("stand",), "both arms at the sides", _ext("up straight"), "the upright stance"),
    Action(("kneel",), "the right knee", _ext("down"), "the kneeling pose", link="on"),
    Action(("squat", "crouch"), "the knees deeply bent", _ext("down low"), "the deep squat"),
    Action(("lie", "lay"), "the back on the ground", _ext("down flat"), "the body lying flat"),
    Action(("roll",), "both arms tucked in", _ext("sideways on the ground"), "the roll"),
    Action(("fall",), "both arms flung out", _ext("backward onto the ground"), "the fall"),
    Action(("duck", "dodge"), "the head and shoulders lowered", _ext("down to the left"), "the quick dodge"),
    Action(("balance",), "the left leg", _ext("upright"), "the balance on one leg", link="on"),
    Action(("look",), "the head", _ext("up"), "the turned head", link="turning"),
)


@dataclass(frozen=True)
class Vague:
    """A vague activity and the concrete, visual clause it becomes (base form, first word a verb)."""

    pattern: str  # regex over a lower-cased clause; groups "v"/"w" hold the verb whose form is kept
    text: str
    focus: str


_DO = r"(?P<v>do|does|doing|did|practice|practices|practicing|perform|performs|performing)\s+(?:some\s+|a\s+|an\s+)?"
_PLAY = r"(?P<v>play|plays|playing)\s+(?:some\s+)?"
_BE = r"(?P<v>be|is|being|look|looks|looking|feel|feels|feeling|act|acts|acting|seem|seems)\s+(?:very\s+)?"

# Every pattern is matched at the start of a clause (after the subject is dropped), and only in a
# clause that names no body part: "wave goodbye with the left hand" already says which hand.
VAGUE: tuple[Vague, ...] = (
    Vague(_DO + r"tree pose", "stand on the left leg with the right foot pressed to the inner left thigh "
          "and both palms joined above the head", "the balanced tree pose"),
    Vague(_DO + r"warrior pose", "step the feet wide apart, bend the front knee and stretch both arms out "
          "level to the sides", "the stretched arms"),
    Vague(r"(?P<v>hold|holds|holding|do|does|doing)\s+a\s+plank", "hold the body straight and level, resting on "
          "both forearms and the toes", "the straight body"),
    Vague(r"(?P<v>strike|strikes|striking)\s+a\s+superhero pose", "stand tall with the feet apart, both fists "
          "on the hips and the chest pushed out", "the fists on the hips"),
    Vague(_DO + r"yoga(?: poses?)?", "stand on the left leg with the right foot pressed to the inner left thigh "
          "and both palms joined above the head", "the balanced tree pose"),
    Vague(_DO + r"tai chi", "shift the weight onto the right leg while both arms sweep slowly in front of the chest",
          "the slow sweeping arms"),
    Vague(_DO + r"ballet", "rise onto the toes with both arms curved in a circle above the head",
          "the arms curved overhead"),
    Vague(_DO + r"cartwheels?", "put both hands on the ground to the left, swinging both legs over the head",
          "the legs passing overhead"),
    Vague(_DO + r"push-?ups?", "lie face down, pushing the body up with both arms and the legs straight",
          "the straightening arms"),
    Vague(_DO + r"sit-?ups?", "lie on the back with knees bent, curling the torso up toward the knees",
          "the curling torso"),
    Vague(_DO + r"squats?", "squat down until the thighs are level with the ground, both arms held out in front",
          "the deep squat"),
    Vague(_DO + r"lunges?", "step the right foot forward, bending both knees until the back knee nearly "
          "touches the ground", "the deep lunge"),
    Vague(_DO + r"jumping jacks?", "jump the feet apart and back together while swinging both arms up "
          "overhead", "the arms meeting overhead"),
    Vague(_DO + r"(?:the )?robot(?: dance)?", "move both arms in stiff right angles at the elbows, turning the "
          "head in sharp steps", "the stiff robotic arms"),
    Vague(_DO + r"(?:a )?handstand", "place both hands on the ground, kicking both legs straight up overhead",
          "the legs straight up"),
    Vague(_DO + r"(?:karate|kung fu|martial arts)", "punch the right fist straight forward from a wide stance, "
          "the left fist pulled back to the hip", "the punch"),
    Vague(r"(?P<v>exercise|exercises|exercising|work out|works out|working out)",
          "do jumping jacks, swinging both arms overhead as the feet jump apart and together", "the jumping jacks"),
    Vague(r"(?P<v>warm up|warms up|warming up)", "rotate both arms in big circles forward at the shoulders",
          "the circling arms"),
    Vague(r"(?P<v>dance|dances|dancing)(?: around| happily| alone| to (?:the )?music)?$",
          "sway the hips side to side, stepping left and right with both arms swinging above the head",
          "the dance steps"),
    Vague(r"(?P<v>celebrate|celebrates|celebrating)(?: a (?:goal|victory|win))?",
          "jump straight up with both fists raised high above the head", "the raised fists"),
    Vague(r"(?P<v>cheer|cheers|cheering)", "raise both arms high in a V shape above the head", "the V of the arms"),
    Vague(r"(?P<v>meditate|meditates|meditating)", "sit cross-legged on the floor with the back straight and "
          "both hands resting on the knees", "the still seated pose"),
    Vague(r"(?P<v>pray|prays|praying)", "press both palms together in front of the chest with the head bowed",
          "the joined palms"),
    Vague(r"(?P<v>salute|salutes|saluting)", "raise the right hand to the forehead with the elbow out to the side",
          "the hand at the forehead"),
    Vague(r"(?P<v>shrug|shrugs|shrugging)", "lift both shoulders up toward the ears with both palms turned up",
          "the raised shoulders"),
    Vague(r"(?P<v>think|thinks|thinking)", "rest the chin on the right hand with the right elbow bent",
          "the hand under the chin"),
    Vague(r"(?P<v>relax|relaxes|relaxing)", "stand upright with both arms hanging loosely at the sides",
          "the loose hanging arms"),
    Vague(r"(?P<v>greet|greets|greeting)(?: (?:someone|a friend))?|(?P<w>say|says|saying|wave|waves|waving) (?:hello|hi|goodbye|bye)",
          "raise the right hand beside the head, waving it side to side", "the waving hand"),
    Vague(r"(?P<v>hug|hugs|hugging)(?: (?:someone|a friend))?$", "wrap both arms forward around an imaginary person "
          "at chest height", "the wrapping arms"),
    Vague(r"(?P<v>swim|swims|swimming)", "lean the torso forward and sweep both arms in big alternating strokes "
          "overhead", "the swimming strokes"),
    Vague(r"(?P<v>fly|flies|flying)(?: like a bird)?|pretend(?:s|ing)? to fly",
          "spread both arms wide to the sides, flapping them up and down", "the flapping arms"),
    Vague(r"(?P<v>box|boxes|boxing)$", "punch forward with the left fist then the right fist, both fists guarding "
          "the chin", "the punches"),
    Vague(r"(?P<v>fight|fights|fighting)", "raise both fists in front of the face, punching forward with the right "
          "fist", "the punch"),
    Vague(r"(?P<v>moonwalk|moonwalks|moonwalking)", "slide the feet backward one at a time, heels lifting, "
          "torso upright", "the backward sliding feet"),
    Vague(_PLAY + r"basketball", "jump up from both feet, pushing both arms overhead to shoot a ball",
          "the shot"),
    Vague(_PLAY + r"(?:soccer|football)", "swing the right leg forward to kick a ball on the ground",
          "the kick"),
    Vague(_PLAY + r"tennis", "swing the right arm across the body from back to front at waist height",
          "the forehand swing"),
    Vague(_PLAY + r"golf", "swing both arms from over the right shoulder down and through to the left, "
          "hands together", "the golf swing"),
    Vague(_PLAY + r"baseball", "swing both arms level from the right shoulder across the chest as if batting",
          "the batting swing"),
    Vague(_PLAY + r"(?:the )?guitar", "hold the left hand up at the neck of a guitar, strumming the right hand "
          "down across the waist", "the strumming hand"),
    Vague(_PLAY + r"(?:the )?violin", "hold the left arm up by the chin, drawing the right hand back and forth "
          "across the chest", "the bowing hand"),
    Vague(_PLAY + r"(?:the )?drums", "beat both hands up and down in front of the waist", "the drumming hands"),
    Vague(_BE + r"(?:happy|excited|joyful|glad)", "jump up and down with both arms raised above the head",
          "the raised arms"),
    Vague(_BE + r"(?:sad|depressed|upset)", "hang the head low with shoulders slumped forward and arms limp at "
          "the sides", "the hanging head"),
    Vague(_BE + r"(?:angry|mad|furious)", "stamp the right foot, shaking both fists in front of the chest",
          "the shaking fists"),
    Vague(_BE + r"(?:tired|exhausted)", "bend forward with both hands on the knees and the head hanging down",
          "the hands on the knees"),
    Vague(_BE + r"(?:scared|afraid|frightened)", "lean back, raising both hands in front of the face",
          "the hands shielding the face"),
    Vague(_BE + r"(?:proud|confident)", "stand tall with the chest out and both fists on the hips",
          "the fists on the hips"),
)
