"""The enhance stage: rewrite every instruction of a file with the rules or LLM backend.

`run(EnhanceConfig) -> EnhanceResult` knows nothing of argparse. Each output text is fitted into
CLIP's context (trailing clauses dropped, or flagged when a clause had to be cut); a prompt the LLM
fails on keeps its original text, is marked with `error`, and is listed in the result. The output
file and the cache are written atomically, so an error leaves no half-written file.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from dataclasses import field as dc_field
from pathlib import Path

from anyskill_cli.config import field
from anyskill_cli.errors import AnyskillError
from anyskill_cli.progress import Progress
from anyskill_cli.prompts.format import Prompt, load_prompt_file, prompts_dir, write_prompt_file

BACKENDS = ("rules", "llm")


@dataclass
class EnhanceConfig:
    """Settings of `anyskill prompts enhance`."""

    input: str = field("", "prompt file to enhance: YAML, or .txt with one instruction per line")
    out: str = field("", "enhanced prompt file to write (YAML)")
    backend: str = field("rules", "rules (offline, deterministic) or llm (OpenAI-compatible endpoint)")
    llm_url: str = field("", "chat-completions URL for the llm backend, e.g. http://127.0.0.1:8000/v1")
    model: str = field("", "model name sent to the endpoint (llm backend)")
    api_key_env: str = field("OPENAI_API_KEY", "environment variable with the API key (unset is fine locally)")
    template: str = field("", "template with an {instruction} placeholder; empty: prompts/enhance_template.txt")
    cache: str = field("", "JSON cache of LLM replies; empty: ~/.cache/anyskill/llm_cache.json")
    timeout: float = field(30.0, "seconds to wait for one LLM reply")
    retries: int = field(4, "retries on HTTP 429/5xx and timeouts, with exponential backoff")
    backoff: float = field(1.0, "first retry delay in seconds, doubled at each retry")
    max_tokens: int = field(77, "CLIP token limit of each output text, start and end tokens included")
    keep_existing: bool = field(False, "keep entries that already have an enhanced text instead of redoing them")

    def validate(self) -> None:
        if self.backend not in BACKENDS:
            raise AnyskillError(f"--backend {self.backend}: unknown backend (choose from {', '.join(BACKENDS)})")
        if self.backend == "llm" and not self.llm_url:
            raise AnyskillError("--backend llm needs --llm-url, e.g. --llm-url http://127.0.0.1:8000/v1")
        if self.backend == "llm" and not self.model:
            raise AnyskillError("--backend llm needs --model, the model name the endpoint serves")
        if not 3 <= self.max_tokens <= 77:
            raise AnyskillError(f"--max-tokens {self.max_tokens}: must be between 3 and CLIP's 77")
        if self.timeout <= 0 or self.retries < 0 or self.backoff < 0:
            raise AnyskillError("--timeout must be > 0, --retries and --backoff >= 0")


@dataclass
class Failure:
    """A prompt that kept its original text, and why."""

    index: int
    id: str | None
    text: str
    reason: str

    def __str__(self) -> str:
        tag = f"entry {self.index}" + (f" (id {self.id})" if self.id else "")
        return f"{tag}: {self.reason}: {self.text!r}"


@dataclass
class EnhanceResult:
    """What `run` did; `summary()` is the text the CLI prints."""

    out: str
    total: int = 0
    changed: int = 0
    failed: list[Failure] = dc_field(default_factory=list)
    shortened: list[Failure] = dc_field(default_factory=list)  # trailing clauses dropped to fit
    cut: list[Failure] = dc_field(default_factory=list)  # cut mid-clause to fit: worth a look
    cache_hits: int = 0
    requests: int = 0
    cache: str | None = None

    def summary(self) -> str:
        lines = [f"wrote {self.out}: {self.total} prompts, {self.changed} rewritten, "
                 f"{self.total - self.changed - len(self.failed)} kept as they were, {len(self.failed)} failed"]
        if self.cache:
            lines.append(f"llm: {self.requests} requests, {self.cache_hits} cache hits (cache {self.cache})")
        for title, items in (("shortened to fit CLIP's context", self.shortened),
                             ("cut mid-clause to fit CLIP's context, please review", self.cut),
                             ("failed, original text kept and marked with 'error'", self.failed)):
            if items:
                lines.append(f"{title}:")
                lines += [f"  {item}" for item in items]
        return "\n".join(lines)


def default_cache_path() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "anyskill" / "llm_cache.json"


def read_input(path: str) -> tuple[list[Prompt], str | None, str | None]:
    """Prompts of a YAML prompt file, or of a text file with one instruction per line."""
    p = Path(path)
    if p.suffix.lower() == ".txt":
        from anyskill_cli.errors import InputFileError

        if not p.is_file():
            raise InputFileError(str(p), "file not found")
        lines = [line.strip() for line in p.read_text(encoding="utf-8").splitlines()]
        prompts = [Prompt(text=line) for line in lines if line and not line.startswith("#")]
        if not prompts:
            raise InputFileError(str(p), "no instructions (one per line expected)")
        return prompts, p.stem, None
    parsed = load_prompt_file(p)
    return parsed.prompts, parsed.name, parsed.description


def run(cfg: EnhanceConfig) -> EnhanceResult:
    """Enhance every prompt of `cfg.input` into `cfg.out`."""
    from anyskill_cli.prompts import llm, rules
    from anyskill_cli.prompts.tokens import shorten

    cfg.validate()
    if not cfg.input or not cfg.out:
        raise AnyskillError("enhance needs an input file and --out")
    if Path(cfg.out).resolve() == Path(cfg.input).resolve():
        raise AnyskillError(f"--out {cfg.out}: is the input file; write the enhanced prompts to a new file")
    prompts, name, description = read_input(cfg.input)
    result = EnhanceResult(out=cfg.out, total=len(prompts))
    client = cache = None
    template = ""
    if cfg.backend == "llm":
        template = llm.load_template(cfg.template or prompts_dir() / "enhance_template.txt")
        cache = llm.Cache(cfg.cache or default_cache_path())
        result.cache = str(cache.path)
        client = llm.LLMClient(cfg.llm_url, cfg.model, api_key=os.environ.get(cfg.api_key_env) or None,
                               timeout=cfg.timeout, retries=cfg.retries, backoff=cfg.backoff)
    model = cfg.model if cfg.backend == "llm" else rules.RULES_VERSION
    out: list[Prompt] = []
    try:
        with Progress(len(prompts), "enhance", unit="prompt") as bar:
            for i, p in enumerate(prompts):
                source = p.original or p.text
                entry = Prompt(text=source, weight=p.weight, id=p.id, original=source, category=p.category,
                               source=p.source, method=cfg.backend, model=model)
                if cfg.keep_existing and p.enhanced:
                    entry.text, entry.enhanced, entry.method, entry.model = p.enhanced, p.enhanced, p.method, p.model
                elif cfg.backend == "rules":
                    entry.enhanced = rules.enhance(source)
                else:
                    assert client is not None and cache is not None
                    key = llm.cache_key(source, template, cfg.model)
                    hit = cache.get(key)
                    try:
                        entry.enhanced = hit if hit is not None else client.complete(llm.render(template, source))
                    except llm.LLMUnreachable as exc:
                        raise AnyskillError(f"{exc}; {len(out)} prompts done so far are cached in {cache.path}, "
                                            "rerun to continue (nothing was written)") from None
                    except llm.LLMError as exc:
                        entry.error = str(exc)
                        result.failed.append(Failure(i, p.id, source, str(exc)))
                    else:
                        if hit is not None:
                            result.cache_hits += 1
                        else:
                            cache.put(key, entry.enhanced, source, cfg.model)
                if entry.enhanced is not None:
                    entry.text = entry.enhanced
                fitted, how = shorten(entry.text, cfg.max_tokens)
                if how:
                    (result.shortened if how == "clauses" else result.cut).append(Failure(i, p.id, entry.text, how))
                    entry.text = fitted
                    if entry.enhanced is not None:
                        entry.enhanced = fitted
                if entry.enhanced is not None and entry.enhanced != source:
                    result.changed += 1
                out.append(entry)
                bar.update(1, note=p.id or str(i))
    finally:
        if cache is not None:
            cache.save()
        if client is not None:
            result.requests = client.requests_sent
    write_prompt_file(cfg.out, out, name=name, description=description)
    return result
