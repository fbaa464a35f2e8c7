"""LLM enhancement through any OpenAI-compatible chat-completions endpoint, standard library only.

Requests use temperature 0, a per-request timeout, and retries with exponential backoff on HTTP 429,
5xx and timeouts. Replies are cached in a JSON file keyed by sha256(text, template, model), so a
rerun over the same file sends nothing.
"""

from __future__ import annotations

import hashlib
import http.client
import json
import re
import socket
import time
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from anyskill_cli.errors import AnyskillError

PLACEHOLDER = "{instruction}"


class LLMError(Exception):
    """One prompt could not be enhanced (the message says why); other prompts go on."""


class LLMUnreachable(LLMError):
    """The endpoint cannot be reached at all (connection refused, unknown host)."""


@dataclass
class LLMClient:
    """A chat-completions client. `sleep` is replaceable so tests need not wait."""

    url: str
    model: str
    api_key: str | None = None
    timeout: float = 30.0
    retries: int = 4
    backoff: float = 1.0
    max_tokens: int = 120
    sleep: Callable[[float], None] = field(default=time.sleep, repr=False)
    requests_sent: int = 0

    @property
    def endpoint(self) -> str:
        """POST target: the URL itself when it already ends in /chat/completions."""
        url = self.url.rstrip("/")
        return url if url.endswith("/chat/completions") else url + "/chat/completions"

    def _post(self, body: bytes) -> Any:
        headers = {"Content-Type": "application/json", "Accept": "application/json"}
        if self.api_key:
            headers["Authorization"] = f"Bearer {self.api_key}"
        request = urllib.request.Request(self.endpoint, data=body, headers=headers, method="POST")
        self.requests_sent += 1
        with urllib.request.urlopen(request, timeout=self.timeout) as response:
            raw = response.read()
        try:
            return json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError):
            raise LLMError(f"malformed reply: not JSON ({raw[:80]!r})") from None

    def complete(self, prompt: str) -> str:
        """Send one user message and return the reply text, retrying transient failures."""
        body = json.dumps({"model": self.model, "temperature": 0, "max_tokens": self.max_tokens,
                           "messages": [{"role": "user", "content": prompt}]}).encode("utf-8")
        last = "no attempt"
        for attempt in range(self.retries + 1):
            wait = self.backoff * (2 ** attempt)
            try:
                return _reply_text(self._post(body))
            except urllib.error.HTTPError as exc:
                detail = exc.read()[:200].decode("utf-8", "replace").strip()
                last = f"HTTP {exc.code} from {self.endpoint}" + (f": {detail}" if detail else "")
                if exc.code != 429 and exc.code < 500:
                    raise LLMError(last) from None
                retry_after = exc.headers.get("Retry-After") if exc.headers else None
                if retry_after and retry_after.strip().isdigit():
                    wait = max(wait, min(float(retry_after), 60.0))
            except (TimeoutError, socket.timeout):
                last = f"no reply within {self.timeout:g} s from {self.endpoint}"
            except urllib.error.URLError as exc:
                if isinstance(exc.reason, (TimeoutError, socket.timeout)):
                    last = f"no reply within {self.timeout:g} s from {self.endpoint}"
                else:
                    raise LLMUnreachable(f"cannot reach {self.endpoint} ({exc.reason})") from None
            except (ConnectionError, http.client.HTTPException) as exc:
                last = f"connection to {self.endpoint} failed ({exc})"
            if attempt < self.retries:
                self.sleep(wait)
        raise LLMError(f"{last} (gave up after {self.retries + 1} attempts)")


def _reply_text(data: Any) -> str:
    """The assistant's text from a chat-completions reply, cleaned to a single instruction."""
    try:
        content = data["choices"][0]["message"]["content"]
    except (KeyError, IndexError, TypeError):
        raise LLMError(f"malformed reply: no choices[0].message.content in {json.dumps(data)[:120]}") from None
    if not isinstance(content, str):
        raise LLMError(f"malformed reply: content is {type(content).__name__}, not text")
    text = clean_reply(content)
    if not text:
        raise LLMError("malformed reply: empty text")
    return text


def clean_reply(content: str) -> str:
    """First meaningful line of a reply, without labels, list markers or surrounding quotes."""
    quotes = "\"'`“”"
    for line in content.strip().splitlines():
        line = line.strip().strip(quotes)
        line = re.sub(r"^(?:[-*\d.)]+\s+)?(?:(?:rewritten|enhanced)?\s*instruction\s*:)?\s*", "", line,
                      flags=re.IGNORECASE)
        line = line.strip().strip(quotes).strip()
        if line:
            return re.sub(r"\s+", " ", line).rstrip(".")
    return ""


def render(template: str, text: str) -> str:
    """The template with the instruction filled in."""
    return template.replace(PLACEHOLDER, text)


def load_template(path: str | Path) -> str:
    """Read an enhancement template; it must contain the {instruction} placeholder."""
    p = Path(path)
    if not p.is_file():
        raise AnyskillError(f"--template {p}: file not found; the default is prompts/enhance_template.txt")
    text = p.read_text(encoding="utf-8")
    if PLACEHOLDER not in text:
        raise AnyskillError(f"{p}: the template has no {PLACEHOLDER} placeholder for the instruction")
    return text


def cache_key(text: str, template: str, model: str) -> str:
    """sha256 of (text, template, model): a change to any of them asks the model again."""
    return hashlib.sha256(json.dumps([text, template, model]).encode("utf-8")).hexdigest()


class Cache:
    """A JSON file mapping cache keys to enhanced texts; written atomically by `save`."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.data: dict[str, dict[str, str]] = {}
        self.dirty = False
        if self.path.is_file():
            try:
                loaded = json.loads(self.path.read_text(encoding="utf-8"))
            except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
                raise AnyskillError(f"{self.path}: the LLM cache is not valid JSON ({exc}); delete it or pass "
                                    "another --cache") from None
            if isinstance(loaded, dict):
                self.data = {k: v for k, v in loaded.items() if isinstance(v, dict) and "text" in v}

    def get(self, key: str) -> str | None:
        entry = self.data.get(key)
        return entry["text"] if entry else None

    def put(self, key: str, text: str, original: str, model: str) -> None:
        self.data[key] = {"text": text, "original": original, "model": model}
        self.dirty = True

    def save(self) -> None:
        if not self.dirty:
            return
        from anyskill_cli.prompts.format import write_atomic

        write_atomic(self.path, json.dumps(self.data, indent=1, sort_keys=True, ensure_ascii=False) + "\n")
        self.dirty = False
