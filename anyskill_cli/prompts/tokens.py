"""CLIP token counting: every training text must fit CLIP's 77-token context.

Counts use OpenCLIP's own BPE tokenizer (its vocabulary ships inside the `open_clip_torch` wheel, so
nothing is downloaded) and include the start and end tokens, exactly as CLIP sees the text.
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import Any

from anyskill_cli.errors import AnyskillError

CONTEXT_LENGTH = 77  # CLIP text context, start and end tokens included

# Clause boundaries, strongest first: a sentence end, a semicolon, a comma, a joining "and"/"then".
_CLAUSE_SPLITS = (r"(?<=[.!?])\s+", r"\s*;\s*", r"\s*,\s*", r"\s+(?:and then|then|and|while)\s+")


@lru_cache(maxsize=1)
def _tokenizer() -> Any:
    try:
        from open_clip.tokenizer import SimpleTokenizer
    except ImportError as exc:  # open_clip pulls in torch; either may be missing
        raise AnyskillError(
            f"counting CLIP tokens needs open_clip_torch ({exc}); install it with: pip install open_clip_torch"
        ) from None
    return SimpleTokenizer()


def count_tokens(text: str) -> int:
    """Number of CLIP tokens in `text`, start and end tokens included."""
    return len(_tokenizer().encode(text)) + 2


def fits(text: str, limit: int = CONTEXT_LENGTH) -> bool:
    """True when `text` fits a `limit`-token context."""
    return count_tokens(text) <= limit


def _split_last_clause(text: str) -> str | None:
    """`text` without its last clause, or None when it is a single clause."""
    text = text.strip()
    for pattern in _CLAUSE_SPLITS:
        matches = list(re.finditer(pattern, text))
        if matches:
            head = text[: matches[-1].start()].rstrip(" ,;")
            if head:
                return head
    return None


def shorten(text: str, limit: int = CONTEXT_LENGTH) -> tuple[str, str]:
    """Fit `text` into `limit` tokens.

    Returns (text, how): how is "" when it already fitted, "clauses" when trailing clauses were
    dropped, and "cut" when a single clause had to be cut word by word (worth a human look).
    """
    if fits(text, limit):
        return text, ""
    current = text.strip()
    while not fits(current, limit):
        head = _split_last_clause(current)
        if head is None:
            break
        current = head
    if fits(current, limit):
        return current, "clauses"
    words = current.split()
    while words and not fits(" ".join(words), limit):
        words.pop()
    return " ".join(words).rstrip(" ,;"), "cut"
