"""Bad input gives one clear OrderError line; brackets, generation and the LLM backend work."""

import json
import threading
from http.server import BaseHTTPRequestHandler, HTTPServer

import numpy as np
import pytest

from pipeline.errors import OrderError
from pipeline.plot.brackets import parse_orders
from pipeline.plot.generate import generate_plot
from pipeline.plot.llm import llm_generate, llm_orders
from pipeline.plot.orders import Order
from pipeline.plot.parser import parse_plot
from pipeline.plot.validate import check_valid, validate_and_repair


@pytest.mark.parametrize(
    "plot, words",
    [
        ("", "empty"),
        ("   ", "empty"),
        ("The sofa stands by the window.", "names nobody"),
        ("Jack sits on the sofa. " * 5000, "limit is"),
        ("Jacques s'assoit sur le canapé et regarde la télévision avec Marie.", "English"),
        ("\x00\x01binary\xff", "binary"),
        ("Jack, Amy and Tom hug each other.", "three or more"),
    ],
)
def test_bad_plots(nlp, scenes, plot, words):
    with pytest.raises(OrderError) as error:
        parse_plot(plot, {}, scenes["living_room"])
    assert words in str(error.value) and "\n" not in str(error.value)


def test_target_existing_nowhere(nlp, scenes):
    with pytest.raises(OrderError, match="use one of: sofa, armchair"):
        validate_and_repair(parse_orders("Jack: [None | grand piano]"), scenes["living_room"])


def test_bracket_reply_that_is_not_a_list():
    with pytest.raises(OrderError, match="no order list"):
        parse_orders("Sure! Here is a lovely plot.")


def test_generated_plots_parse_to_valid_orders(nlp, scenes):
    for name, labels in scenes.items():
        plots = [generate_plot(labels, np.random.default_rng(seed)) for seed in range(8)]
        assert generate_plot(labels, np.random.default_rng(3)) == plots[3]
        assert len(set(plots)) >= 6
        for plot in plots:
            orders = validate_and_repair(parse_plot(plot, {"Amy": "female", "Jack": "male"}, labels), labels)
            assert check_valid(orders, labels) == []
            assert any(o.kind == "interact" for o in orders.characters["Amy"]), plot


class _Server:
    """A tiny OpenAI-compatible chat-completions server on 127.0.0.1 with canned replies."""

    def __init__(self, replies):
        self.replies, self.prompts = list(replies), []
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self):
                body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
                outer.prompts.append((self.path, self.headers.get("Authorization"), body))
                reply = outer.replies.pop(0)
                data = reply if isinstance(reply, bytes) else json.dumps(
                    {"choices": [{"message": {"role": "assistant", "content": reply}}]}
                ).encode()
                self.send_response(200)
                self.send_header("Content-Type", "application/json")
                self.end_headers()
                self.wfile.write(data)

            def log_message(self, *args):
                pass

        self.server = HTTPServer(("127.0.0.1", 0), Handler)
        threading.Thread(target=self.server.serve_forever, daemon=True).start()
        self.url = f"http://127.0.0.1:{self.server.server_port}/v1"

    def close(self):
        self.server.shutdown()
        self.server.server_close()


@pytest.fixture
def llm(monkeypatch):
    servers = []

    def start(replies):
        server = _Server(replies)
        servers.append(server)
        monkeypatch.setenv("CRAFTER_LLM_URL", server.url)
        monkeypatch.setenv("CRAFTER_LLM_MODEL", "test-model")
        monkeypatch.setenv("CRAFTER_LLM_API_KEY", "secret")
        return server

    yield start
    for server in servers:
        server.close()


HHI = "HHI: the two people hug each other."


def test_llm_extract_then_revise(llm, scenes):
    server = llm([f"Amy: [None | couch | sit | HHI: Amy hugs Jack]\nJack: [door | smile | {HHI}]",
                  f"Amy: [None | sofa | sit | {HHI}]\nJack: [None | door | {HHI}]"])
    orders = llm_orders("Amy sits on the sofa. Jack comes in and they hug.", {"Amy": "female", "Jack": "male"}, scenes["living_room"])
    assert check_valid(orders, scenes["living_room"]) == []
    assert [o.kind for o in orders.characters["Amy"]] == ["walk", "walk", "sit", "stand", "interact"]
    path, auth, body = server.prompts[0]
    assert path == "/v1/chat/completions" and auth == "Bearer secret" and body["model"] == "test-model"
    assert "sofa, armchair" in body["messages"][0]["content"]
    assert "Amy: [None | couch | sit" in server.prompts[1][2]["messages"][0]["content"]
    assert any("smile" in r.message for r in orders.repairs)


def test_llm_generate(llm, scenes):
    llm([f'Plot: "Amy lies on the bed. Jack enters and they hug."\nAmy: [bed | lie | {HHI}]\nJack: [door | {HHI}]',
         f"Amy: [None | bed | lie | {HHI}]\nJack: [None | door | {HHI}]"])
    orders = llm_generate({"Amy": "female", "Jack": "male"}, scenes["bedroom"])
    assert orders.plot.startswith("Amy lies on the bed")
    assert check_valid(orders, scenes["bedroom"]) == []


@pytest.mark.parametrize("reply, words", [("I cannot help with that.", "not a list"), (b"<html>oops</html>", "not a chat completion")])
def test_llm_garbage(llm, scenes, reply, words):
    llm([reply])
    with pytest.raises(OrderError, match=words):
        llm_orders("Amy sits on the sofa.", {"Amy": "female"}, scenes["living_room"])


def test_llm_timeout(monkeypatch, scenes):
    import socket

    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(1)  # accepts the connection, never answers
    monkeypatch.setenv("CRAFTER_LLM_URL", f"http://127.0.0.1:{listener.getsockname()[1]}/v1")
    monkeypatch.setenv("CRAFTER_LLM_MODEL", "m")
    try:
        with pytest.raises(OrderError, match="did not answer within 0.5 s"):
            llm_orders("Amy sits on the sofa.", {"Amy": "female"}, scenes["living_room"], timeout_s=0.5)
    finally:
        listener.close()


def test_llm_unconfigured(monkeypatch, scenes):
    monkeypatch.delenv("CRAFTER_LLM_URL", raising=False)
    with pytest.raises(OrderError, match="CRAFTER_LLM_URL"):
        llm_orders("Amy sits.", {"Amy": "female"}, scenes["living_room"])


def test_llm_reply_says_every_kind(llm, scenes):
    """The prompt teaches the extended syntax; a reply using it keeps roles, actions, poses, holds and timing."""
    slap = "one person slaps the other."
    reply = (f"Jack: [START sit on sofa | HHI slap actor: {slap} | ACT ?: juggles | LEAVE through door]\n"
             f"Amy: [START stand at door | HHI slap receiver: {slap} | ACT nod (after Jack 3) | window | STAY hold]")
    server = llm([reply, reply])
    orders = llm_orders("Jack slaps Amy.", {"Jack": "male", "Amy": "female"}, scenes["living_room"])
    prompt = server.prompts[0][2]["messages"][0]["content"]
    assert "START stand at OBJECT" in prompt and "look_window" in prompt and "help_up" in prompt
    jack, amy = orders.characters["Jack"], orders.characters["Amy"]
    assert jack[0] == Order("start", "sofa", pose="sit") and amy[0] == Order("start", "door", pose="stand")
    slaps = [o for o in jack + amy if o.kind == "interact"]
    assert [(o.role, o.action) for o in slaps] == [("actor", "slap"), ("receiver", "slap")]
    assert any(o.kind == "act" and o.action is None and o.text == "juggles" for o in jack)
    assert jack[-1].kind == "leave" and amy[-1] == Order("stay", hold=True)
    nod = next(o for o in amy if o.action == "nod")
    assert jack[nod.after[0][1]].kind == "leave"
    assert check_valid(orders, scenes["living_room"]) == []


def test_a_rule_that_breaks_names_the_sentence(monkeypatch, scenes, cli):
    """Whatever goes wrong inside a rule, the writer gets one line naming the sentence (exit 2 in the CLI)."""
    from pipeline.plot import parser

    def broken(self, *args, **kwargs):
        raise IndexError("list index out of range")

    monkeypatch.setattr(parser._Reader, "acted", broken)
    with pytest.raises(OrderError) as error:
        parse_plot("Amy sits on the sofa. Jack nods.", {}, scenes["living_room"])
    message = str(error.value)
    assert "'Jack nods.'" in message and "IndexError" in message and "\n" not in message
    code, _, err = cli("orders", "--scene", "living_room", "--plot", "Amy sits on the sofa. Jack nods.")
    assert code == 2 and "Jack nods." in err
