"""`anyskill eval study make`: a blinded, offline human rating study from videos (paper sec. 4.2).

    run(StudyConfig(inputs=["out/eval_a", "out/eval_b"], out="study")) -> StudyResult

Output (eval/README.md describes it for experimenters):
    STUDY/key.json           ids -> method, instruction, source video; rater orders. Keep it apart.
    STUDY/share/index.html   the rating page (opens from the folder in any browser, no server)
    STUDY/share/videos/ID.*  the videos under blinded ids, metadata stripped by a remux
    STUDY/README.md          what to send, what to keep, how to aggregate
Inputs are evaluation folders (or their `eval_info.json`) listing videos with method and text, or
video files with `--method` and `--text`. The folder is built beside STUDY and renamed into place,
so a failed run leaves nothing behind.
"""

from __future__ import annotations

import hashlib
import json
import random
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError, InputFileError
from anyskill_cli.paths import data_dir

KEY_FORMAT = "anyskill-study-key"
KEY_VERSION = 1
EVAL_INFO = "eval_info.json"
VIDEO_SUFFIXES = (".mp4", ".webm")
# (column, table header, label on the page, question); the paper's four criteria, rated 0-10
CRITERIA = (
    ("success", "Success", "Task success", "How well does the motion do what the instruction asks?"),
    ("naturalness", "Natural", "Naturalness", "Does it look like a person moving naturally?"),
    ("smoothness", "Smooth", "Smoothness", "Is the motion free of jitter, shaking and sudden jumps?"),
    ("physics", "Physics", "Physical plausibility",
     "Could a real body do this: feet not sliding or sinking into the floor, no floating, balance kept?"),
)
CRITERIA_KEYS = tuple(c[0] for c in CRITERIA)
SCALE = (0, 10)
MIN_REPEAT_GAP = 3  # positions between a clip and its repeat, so the repeat is not recognised as one


@dataclass
class StudyConfig:
    inputs: list[str] = field([], "evaluation folders with an eval_info.json, eval_info.json files, or .mp4/.webm videos")
    out: str = field("study", "study folder to create")
    raters: int = field(24, "number of rater codes, each with its own random clip order (the paper had 24 raters)")
    attention_checks: int = field(1, "clips shown twice under different ids; a rater whose two ratings differ is flagged")
    seed: int = field(0, "seed of the ids, the repeated clips and the orders")
    method: str | None = field(None, "method name of the video files given directly (default: each one's folder name)")
    text: str | None = field(None, "instruction of the video files given directly")
    title: str = field("Rate the motions", "heading of the rating page")
    overwrite: bool = field(False, "replace an existing study folder")

    def validate(self) -> None:
        if not self.inputs:
            raise AnyskillError("eval study make: give at least one evaluation folder or video file")
        if self.raters < 1:
            raise AnyskillError(f"--raters {self.raters}: need at least one rater")
        if self.attention_checks < 0:
            raise AnyskillError(f"--attention-checks {self.attention_checks}: must be 0 or more")


@dataclass
class StudyVideo:
    path: Path
    method: str
    text: str


@dataclass
class StudyResult:
    out: Path
    key: Path
    page: Path
    clips: int
    repeats: int
    raters: int
    methods: dict[str, int]

    def summary(self) -> str:
        per = ", ".join(f"{m} {n}" for m, n in self.methods.items())
        return (f"study: {self.clips} clips ({per}) + {self.repeats} attention repeat(s), {self.raters} rater orders\n"
                f"  send to raters: {self.page.parent}/ (open index.html)\n"
                f"  keep apart:     {self.key}\n"
                f"  then:           anyskill eval study aggregate ratings-*.csv --key {self.key}")


# ---------------------------------------------------------------- inputs

def read_eval_info(path: Path) -> list[StudyVideo]:
    """The videos of an `eval_info.json` (layout in eval/README.md); paths are relative to its folder."""
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputFileError(path, f"not readable JSON ({exc}); re-run `anyskill eval --export-videos`") from None
    videos = data.get("videos") if isinstance(data, dict) else None
    if not isinstance(videos, list) or not videos:
        raise InputFileError(path, 'no "videos" list; it needs {"videos": [{"path": ..., "method": ..., "text": ...}]}')
    out = []
    for i, entry in enumerate(videos):
        where = f'"videos"[{i}]'
        if not isinstance(entry, dict):
            raise InputFileError(path, f"{where} is not an object with path, method and text")
        for key in ("path", "method", "text"):
            if not isinstance(entry.get(key), str) or not entry[key].strip():
                raise InputFileError(path, f'{where} has no "{key}" string')
        video = (path.parent / entry["path"]).resolve()
        if not video.is_file():
            raise InputFileError(path, f'{where}: video {entry["path"]} not found (relative paths are from {path.parent})')
        out.append(StudyVideo(_video_suffix_ok(video), entry["method"].strip(), entry["text"].strip()))
    return out


def _video_suffix_ok(path: Path) -> Path:
    if path.suffix.lower() not in VIDEO_SUFFIXES:
        raise AnyskillError(f"{path}: not a browser video; export .mp4 (H.264) or .webm (VP9)")
    return path


def collect_videos(cfg: StudyConfig) -> list[StudyVideo]:
    """Every input resolved to (video, method, text), in the order given; repeats are errors."""
    found: list[StudyVideo] = []
    for item in cfg.inputs:
        p = Path(item)
        if p.is_dir():
            if not (p / EVAL_INFO).is_file():
                raise AnyskillError(f"{p}: no {EVAL_INFO}; give an `anyskill eval --export-videos` folder, "
                                    "or the video files themselves with --method and --text")
            found += read_eval_info(p / EVAL_INFO)
        elif p.is_file() and p.suffix.lower() == ".json":
            found += read_eval_info(p)
        elif p.is_file():
            _video_suffix_ok(p)
            if not cfg.text:
                raise AnyskillError(f"{p}: a video given directly needs its instruction: add --text, "
                                    f"or list it in an {EVAL_INFO} (see eval/README.md)")
            method = cfg.method or p.resolve().parent.name
            found.append(StudyVideo(p.resolve(), method, cfg.text.strip()))
        else:
            raise AnyskillError(f"{p}: no such file or directory")
    seen: set[Path] = set()
    for v in found:
        if v.path in seen:
            raise AnyskillError(f"{v.path}: given twice; each video may be rated once (attention repeats are added by --attention-checks)")
        seen.add(v.path)
    return found


# ---------------------------------------------------------------- blinding

def _ffmpeg() -> str:
    import imageio_ffmpeg

    return imageio_ffmpeg.get_ffmpeg_exe()


def video_codec(path: Path) -> str:
    """Codec name of the first video stream (from ffmpeg's stream listing)."""
    res = subprocess.run([_ffmpeg(), "-hide_banner", "-i", str(path)], capture_output=True, text=True)
    m = re.search(r"Stream #\S+.*?: Video: (\w+)", res.stderr)
    if not m:
        raise AnyskillError(f"{path}: no video stream ffmpeg can read; re-export it as .mp4 (H.264)")
    return m.group(1)


def blind_copy(src: Path, dst: Path) -> None:
    """Copy the video stream only, without container metadata, chapters, audio or encoder tags.

    A plain copy would keep titles, encoder strings and x264's settings banner (an H.264 SEI
    message), any of which can tell one method's pipeline from another's; the remux drops them
    without re-encoding, so the pictures are bit-identical.
    """
    cmd = [_ffmpeg(), "-v", "error", "-y", "-i", str(src), "-map", "0:v:0", "-c", "copy",
           "-map_metadata", "-1", "-map_chapters", "-1", "-fflags", "+bitexact", "-flags", "+bitexact"]
    if video_codec(src) == "h264":
        cmd += ["-bsf:v", "filter_units=remove_types=6"]  # SEI units: the encoder's banner
    if dst.suffix == ".mp4":
        cmd += ["-movflags", "+faststart"]
    res = subprocess.run(cmd + [str(dst)], capture_output=True, text=True)
    if res.returncode != 0:
        last = (res.stderr.strip().splitlines() or ["unknown error"])[-1]
        raise AnyskillError(f"{src}: could not remux the video ({last}); re-export it as .mp4 (H.264)")


# ---------------------------------------------------------------- ids and orders

def _study_id(cfg: StudyConfig, videos: list[StudyVideo]) -> str:
    """Depends on the seed and the inputs, so ratings of two studies cannot be mixed up silently."""
    text = json.dumps([cfg.seed, cfg.raters, cfg.attention_checks, [(str(v.path), v.method, v.text) for v in videos]])
    return hashlib.sha256(text.encode()).hexdigest()[:10]


def blinded_ids(n: int, rng: random.Random) -> list[str]:
    """n distinct random ids (6 hex digits), drawn so their order says nothing about the inputs."""
    ids: list[str] = []
    while len(ids) < n:
        c = f"{rng.getrandbits(24):06x}"
        if c not in ids:
            ids.append(c)
    return ids


def rater_order(ids: list[str], repeats: dict[str, str], rng: random.Random, tries: int = 200) -> list[str]:
    """A random order of `ids` (repeat ids included) keeping each repeat MIN_REPEAT_GAP from its original."""
    order = list(ids)
    for _ in range(tries):
        rng.shuffle(order)
        pos = {c: i for i, c in enumerate(order)}
        if all(abs(pos[r] - pos[o]) >= MIN_REPEAT_GAP for r, o in repeats.items()):
            break
    return order  # with very few clips no order keeps the gap; the last shuffle is used


def rater_codes(n: int) -> list[str]:
    width = max(2, len(str(n)))
    return [f"R{i:0{width}d}" for i in range(1, n + 1)]


# ---------------------------------------------------------------- page

def page_data(title: str, study: str, clips: dict[str, dict], orders: dict[str, list[str]]) -> dict:
    """What the page needs, and nothing that names a method or a source file."""
    return {
        "study": study,
        "title": title,
        "scale": list(SCALE),
        "criteria": [{"key": k, "label": label, "question": q} for k, _, label, q in CRITERIA],
        "clips": {cid: {"video": c["video"], "text": c["text"]} for cid, c in sorted(clips.items())},
        "raters": orders,
    }


def render_page(data: dict) -> str:
    template = data_dir("eval") / "study_template.html"
    if not template.is_file():
        raise AnyskillError(f"{template}: the rating-page template is missing; reinstall anyskill")
    # "</" inside a <script> would end it early; "<\/" is the same string to JavaScript
    payload = json.dumps(data, ensure_ascii=False).replace("</", "<\\/")
    html = template.read_text()
    if "__STUDY_DATA__" not in html:
        raise AnyskillError(f"{template}: no __STUDY_DATA__ placeholder; reinstall anyskill")
    return html.replace("__STUDY_DATA__", payload)


def _readme(study: str, n_raters: int) -> str:
    codes = rater_codes(n_raters)
    return (f"# Rating study {study}\n\n"
            f"- `share/` is what raters get (zip it). Give each rater one code ({codes[0]} to {codes[-1]}): each code "
            "has its own clip order. They open `share/index.html`, pick their code, rate every clip and send back "
            "the CSV the page downloads.\n"
            "- `key.json` maps the blinded ids to methods: never send it.\n"
            "- Aggregate: `anyskill eval study aggregate ratings-*.csv --key key.json --out results`.\n")


# ---------------------------------------------------------------- run

def _prepare_out(out: Path, overwrite: bool) -> None:
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        if not overwrite:
            raise AnyskillError(f"{out}: already exists; choose another --out or pass --overwrite to replace it")
        if not (out / "key.json").is_file():
            raise AnyskillError(f"{out}: exists and is not a study folder (no key.json); --overwrite only replaces studies")


def run(cfg: StudyConfig) -> StudyResult:
    """Build the study folder (see the module docstring)."""
    cfg.validate()
    out = Path(cfg.out)
    _prepare_out(out, cfg.overwrite)
    videos = collect_videos(cfg)
    study = _study_id(cfg, videos)
    rng = random.Random(study)
    n_repeat = min(cfg.attention_checks, len(videos))
    ids = blinded_ids(len(videos) + n_repeat, rng)
    shuffled = list(videos)
    rng.shuffle(shuffled)  # ids are assigned in a random order of the inputs
    clips: dict[str, dict] = {}
    for cid, v in zip(ids, shuffled):
        clips[cid] = {"method": v.method, "text": v.text, "source": str(v.path), "video": f"videos/{cid}{v.path.suffix.lower()}",
                      "repeat_of": None}
    originals = rng.sample(ids[: len(videos)], n_repeat)
    repeats = dict(zip(ids[len(videos):], originals))
    for rid, oid in repeats.items():
        clips[rid] = dict(clips[oid], video=f"videos/{rid}{Path(clips[oid]['video']).suffix}", repeat_of=oid)
    codes = rater_codes(cfg.raters)
    orders = {code: rater_order(list(clips), repeats, random.Random(f"{study}:{code}")) for code in codes}

    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.partial-"))
    try:
        (tmp / "share" / "videos").mkdir(parents=True)
        for cid, c in clips.items():
            blind_copy(Path(c["source"]), tmp / "share" / c["video"])
        (tmp / "share" / "index.html").write_text(render_page(page_data(cfg.title, study, clips, orders)))
        methods = list(dict.fromkeys(v.method for v in videos))
        key = {"format": KEY_FORMAT, "version": KEY_VERSION, "study": study, "criteria": list(CRITERIA_KEYS),
               "scale": list(SCALE), "methods": methods, "seed": cfg.seed, "clips": clips, "raters": orders}
        (tmp / "key.json").write_text(json.dumps(key, indent=1, ensure_ascii=False) + "\n")
        (tmp / "README.md").write_text(_readme(study, cfg.raters))
        if out.exists():
            old = out.with_name(f".{out.name}.old-{study}")
            out.rename(old)
            tmp.rename(out)
            shutil.rmtree(old)
        else:
            tmp.rename(out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
    counts = {m: sum(1 for v in videos if v.method == m) for m in methods}
    return StudyResult(out, out / "key.json", out / "share" / "index.html", len(videos), n_repeat, cfg.raters, counts)
