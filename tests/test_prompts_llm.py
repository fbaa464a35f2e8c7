"""The LLM backend against a small chat-completions server on 127.0.0.1."""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import pytest

from anyskill_cli.errors import AnyskillError
from anyskill_cli.prompts import llm
from anyskill_cli.prompts.enhance import EnhanceConfig, run
from anyskill_cli.prompts.format import Prompt, read_prompts, write_prompt_file


class FakeServer:
    """Replies from a script: a list of actions consumed one per request, then `default`."""

    def __init__(self) -> None:
        self.script: list[Any] = []
        self.default: Any = "ok"
        self.requests: list[dict[str, Any]] = []
        self.headers: list[dict[str, str]] = []
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args: Any) -> None:
                pass

            def do_POST(self) -> None:
                try:
                    self._reply()
                except (BrokenPipeError, ConnectionResetError):
                    pass  # the client gave up waiting (the timeout tests): nobody is left to answer

            def _reply(self) -> None:
                body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
                outer.requests.append(body)
                outer.headers.append(dict(self.headers))
                action = outer.script.pop(0) if outer.script else outer.default
                if isinstance(action, int):
                    self.send_response(action)
                    self.end_headers()
                    self.wfile.write(b"server says no")
                    return
                if action == "sleep":
                    time.sleep(0.5)
                    action = "ok"
                if action == "garbage":
                    payload = b"<html>not json</html>"
                elif action == "no-choices":
                    payload = json.dumps({"error": "oops"}).encode()
                else:
                    instruction = body["messages"][0]["content"].rsplit("Instruction: ", 1)[-1].split("\n")[0]
                    reply = f'"Rewritten instruction: {instruction} with both arms raised high."'
                    payload = json.dumps({"choices": [{"message": {"role": "assistant", "content": reply}}]}).encode()
                self.send_response(200)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(payload)))
                self.end_headers()
                self.wfile.write(payload)

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        # close() waits for handlers still answering, so none outlives its test.
        self.httpd.daemon_threads = False
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.httpd.serve_forever, kwargs={"poll_interval": 0.05},
                                       daemon=True)
        self.thread.start()

    def close(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture
def server() -> Iterator[FakeServer]:
    s = FakeServer()
    yield s
    s.close()


TEMPLATE = "Rewrite it.\nInstruction: {instruction}\n"


def _client(server: FakeServer, **kw: Any) -> llm.LLMClient:
    return llm.LLMClient(server.url, "test-model", timeout=kw.pop("timeout", 2.0), retries=kw.pop("retries", 2),
                         backoff=0.0, **kw)


def test_success_sends_temperature_zero_and_cleans_reply(server: FakeServer) -> None:
    client = _client(server, api_key="secret")
    assert client.complete(llm.render(TEMPLATE, "wave")) == "wave with both arms raised high"
    body = server.requests[0]
    assert body["temperature"] == 0 and body["model"] == "test-model"
    assert server.headers[0]["Authorization"] == "Bearer secret"


def test_full_url_is_used_as_given(server: FakeServer) -> None:
    client = llm.LLMClient(server.url + "/chat/completions", "m", backoff=0.0)
    assert client.endpoint == server.url + "/chat/completions"
    assert client.complete("Instruction: jump") == "jump with both arms raised high"


def test_http_500_then_success_is_retried(server: FakeServer) -> None:
    server.script = [500, 429]
    slept: list[float] = []
    client = llm.LLMClient(server.url, "m", retries=3, backoff=0.5, sleep=slept.append)
    assert client.complete("Instruction: jump") == "jump with both arms raised high"
    assert len(server.requests) == 3 and slept == [0.5, 1.0]


def test_permanent_http_error_is_not_retried(server: FakeServer) -> None:
    server.script = [401]
    with pytest.raises(llm.LLMError, match="HTTP 401.*server says no"):
        _client(server).complete("Instruction: jump")
    assert len(server.requests) == 1


def test_persistent_5xx_gives_up(server: FakeServer) -> None:
    server.default = 503
    with pytest.raises(llm.LLMError, match="gave up after 3 attempts"):
        _client(server).complete("Instruction: jump")
    assert len(server.requests) == 3


def test_timeout_is_retried_then_reported(server: FakeServer) -> None:
    server.default = "sleep"
    with pytest.raises(llm.LLMError, match="no reply within 0.1 s"):
        _client(server, timeout=0.1, retries=1).complete("Instruction: jump")
    assert len(server.requests) == 2


@pytest.mark.parametrize("reply", ["garbage", "no-choices"])
def test_malformed_reply(server: FakeServer, reply: str) -> None:
    server.script = [reply]
    with pytest.raises(llm.LLMError, match="malformed reply"):
        _client(server, retries=0).complete("Instruction: jump")


def test_clean_reply() -> None:
    assert llm.clean_reply('\n"Enhanced instruction: raise both arms."\nBecause...') == "raise both arms"
    assert llm.clean_reply("1. kick the right leg forward") == "kick the right leg forward"
    assert llm.clean_reply("  \n ") == ""


def _config(server: FakeServer, tmp_path: Path, **kw: Any) -> EnhanceConfig:
    template = tmp_path / "template.txt"
    template.write_text(TEMPLATE)
    return EnhanceConfig(input=str(tmp_path / "in.yaml"), out=str(tmp_path / "out.yaml"), backend="llm",
                         llm_url=server.url, model="test-model", template=str(template),
                         cache=str(tmp_path / "cache.json"), timeout=2.0, retries=1, backoff=0.0, **kw)


def test_enhance_run_caches_and_keeps_failures(server: FakeServer, tmp_path: Path) -> None:
    write_prompt_file(tmp_path / "in.yaml", [Prompt("wave", id="a"), Prompt("jump", id="b", weight=2.0),
                                             Prompt("kick", id="c")])
    server.script = ["ok", 400, "ok"]
    result = run(_config(server, tmp_path))
    out = read_prompts(tmp_path / "out.yaml")
    assert [p.text for p in out] == ["wave with both arms raised high", "jump", "kick with both arms raised high"]
    assert out[1].error and "HTTP 400" in out[1].error and out[1].enhanced is None and out[1].weight == 2.0
    assert [f.id for f in result.failed] == ["b"] and result.requests == 3
    assert out[0].original == "wave" and out[0].method == "llm" and out[0].model == "test-model"

    before = len(server.requests)
    again = run(_config(server, tmp_path))
    assert len(server.requests) == before + 1  # only the failed prompt is asked again
    assert again.cache_hits == 2 and not again.failed
    cache = json.loads((tmp_path / "cache.json").read_text())
    assert len(cache) == 3


def test_unreachable_server_writes_nothing(tmp_path: Path) -> None:
    write_prompt_file(tmp_path / "in.yaml", [Prompt("wave")])
    template = tmp_path / "t.txt"
    template.write_text(TEMPLATE)
    cfg = EnhanceConfig(input=str(tmp_path / "in.yaml"), out=str(tmp_path / "out.yaml"), backend="llm",
                        llm_url="http://127.0.0.1:9/v1", model="m", template=str(template),
                        cache=str(tmp_path / "c.json"), retries=0)
    with pytest.raises(AnyskillError, match="cannot reach"):
        run(cfg)
    assert not (tmp_path / "out.yaml").exists()


def test_cache_key_depends_on_text_template_and_model() -> None:
    keys = {llm.cache_key("wave", "t", "m"), llm.cache_key("wave", "t2", "m"), llm.cache_key("wave", "t", "m2"),
            llm.cache_key("jump", "t", "m")}
    assert len(keys) == 4 and all(len(k) == 64 for k in keys)
