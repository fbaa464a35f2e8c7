"""Instruction files and their enhancement (paper sec. 4.3).

`training_texts(path)` gives the (text, weight) pairs a high-level policy trains on and
`sample_texts(path, k)` draws texts by weight; `anyskill_cli.prompts.enhance.run` rewrites a file
with the offline rules backend or an OpenAI-compatible LLM. Importing this package is cheap: the
CLIP tokenizer (and with it torch) loads only when tokens are counted.
"""

from anyskill_cli.prompts.format import (
    Problem,
    Prompt,
    PromptFile,
    check_file,
    load_prompt_file,
    prompts_dir,
    read_prompts,
    sample_texts,
    shipped_files,
    training_texts,
    write_prompt_file,
)

__all__ = [
    "Problem",
    "Prompt",
    "PromptFile",
    "check_file",
    "load_prompt_file",
    "prompts_dir",
    "read_prompts",
    "sample_texts",
    "shipped_files",
    "training_texts",
    "write_prompt_file",
]
