"""The LLM plot backend: an OpenAI-compatible chat-completions server the user runs.

Configuration comes only from the environment: ``CRAFTER_LLM_URL`` (base URL,
e.g. ``http://127.0.0.1:8080/v1``), ``CRAFTER_LLM_MODEL`` and optionally
``CRAFTER_LLM_API_KEY``. Two calls, as the paper does (Figs. 14/16): extract
orders from the plot (or write a plot from the scene's objects), then revise
them against the order rules; the bracket reply is parsed and validated.
"""

from __future__ import annotations

import json
import os
import urllib.error
import urllib.request

from pipeline.errors import OrderError
from pipeline.plot.brackets import format_orders, parse_orders
from pipeline.plot.labels import SceneLabels
from pipeline.plot.orders import OrderSet
from pipeline.plot.validate import validate_and_repair
from pipeline.text.actions import ACT_WORDS, INTERACTION_WORDS

RULES = """Order rules:
- Write one line per character: Name: [order | order | ...], orders separated by a vertical bar |.
- No quotation marks.
- An order is exactly one of: None (walk to a random place); the name of an object from the scene (walk to it);
  sit or lie (on the object walked to just before); stand (get up after sit or lie); or an interaction between
  the two characters written as HHI: followed by a description.
- These orders say more, written exactly so:
  START stand at OBJECT, START sit on OBJECT or START lie on OBJECT, first only: where the character is as the
  scene opens (a character who walks in from the door starts with START stand at door);
  STAY (idle where they are), STAY hold (idle until the scene ends: "the whole time");
  LEAVE through door (walk out of the room);
  ACT NAME or ACT NAME at OBJECT, a one-person action, NAME one of: {acts}; ACT NAME with PARTNER when it is
  done to or for the other character (ACT nod with Amy, ACT kneel with Amy before a proposal);
  for an action not in that list write ACT ?: followed by the plot's words (never another action in its place);
  HHI NAME ROLE with PARTNER: description, an interaction, NAME one of: {interactions} (? if none fits),
  ROLE actor (the one who does it), receiver (the one it is done to) or mutual (both alike).
- An order that must wait for another character's order ends with (after Name N), N counting that character's
  orders from 0; one that happens at the same time as another ends with (with Name N).
- A walk (an object's name) or LEAVE done at another speed than an ordinary walk ends with (pace F), F that speed
  relative to an ordinary walk: 0.5 tiptoes or creeps, 0.75 strolls, 1.5 hurries, 2 runs.
- Nothing else is allowed: no 'walk to', 'look at', 'turn on', 'pick up', 'smile', 'drink'.
- Both characters have the same HHI orders, in the same order, with exactly the same text.
- HHI descriptions use no names (say 'one person', 'the other', 'the two people'), mention no objects, and
  involve no sitting or lying: only two bodies moving together, e.g.
  'the two people hug each other.' or 'one person pushes the other away.'""".format(
    acts=", ".join(ACT_WORDS), interactions=", ".join(INTERACTION_WORDS))

EXAMPLE = """Example. Objects: chair, table, sofa, stool, door, window.
Plot: Jack and Amy are two friends who meet in a cafe. Jack is sitting on the chair, and Amy walks in and then sits
on the sofa. They talk to each other. After a while, they stand up and shake hands.
Amy: [START stand at door | sofa | sit | HHI handshake mutual with Jack: the two people greet each other by shaking hands.]
Jack: [START sit on chair | HHI handshake mutual with Amy: the two people greet each other by shaking hands.]
Plot: Tom slaps Jack, who nods and stands by the window the whole time. Then Tom juggles and leaves.
Tom: [HHI slap actor with Jack: one person slaps the other. | ACT ?: juggles | LEAVE through door]
Jack: [HHI slap receiver with Tom: one person slaps the other. | ACT nod | window | STAY hold]
"""

EXTRACT = """You turn a plot into motion orders for the characters {names}.
The objects in the scene are: {objects}.
{rules}

{example}
Plot: {plot}
Answer with the order lines only."""

GENERATE = """You are a director writing a short scene for two actors, {cast}, in a room with these objects:
{objects}. They can walk, sit or lie on objects, and interact with each other (handshakes, hugs, fights, ...).
Write a short, interesting plot that uses the objects, then each actor's motion orders.
{rules}

{example}
Answer with a line 'Plot: ...' and then the order lines."""

REVISE = """Check these motion order lists against the rules and correct them by removing, adding or changing
elements. If they are already correct, repeat them unchanged.
{rules}

{orders}
Answer with the corrected order lines only, no explanations."""


def _config() -> tuple[str, str, str | None]:
    url = os.environ.get("CRAFTER_LLM_URL")
    model = os.environ.get("CRAFTER_LLM_MODEL")
    if not url or not model:
        raise OrderError(
            "the LLM backend needs CRAFTER_LLM_URL (e.g. http://127.0.0.1:8080/v1) and CRAFTER_LLM_MODEL set",
            where="llm",
        )
    if not url.rstrip("/").endswith("/chat/completions"):
        url = url.rstrip("/") + "/chat/completions"
    return url, model, os.environ.get("CRAFTER_LLM_API_KEY")


def chat(prompt: str, timeout_s: float = 60.0) -> str:
    """Return the assistant's reply to one user message.

    Parameters
    ----------
    prompt : str
        The user message.
    timeout_s : float
        Seconds to wait for the server.

    Returns
    -------
    str
        ``choices[0].message.content``.

    Raises
    ------
    OrderError
        Missing configuration, unreachable server, time-out, HTTP error or a reply
        that is not a chat completion.
    """
    url, model, key = _config()
    body = json.dumps(
        {"model": model, "messages": [{"role": "user", "content": prompt}], "temperature": 0}
    ).encode()
    headers = {"Content-Type": "application/json"}
    if key:
        headers["Authorization"] = f"Bearer {key}"
    request = urllib.request.Request(url, data=body, headers=headers, method="POST")
    try:
        with urllib.request.urlopen(request, timeout=timeout_s) as response:
            raw = response.read()
    except TimeoutError:
        raise OrderError(f"the LLM server did not answer within {timeout_s:g} s", where=url) from None
    except urllib.error.HTTPError as error:
        raise OrderError(f"the LLM server answered HTTP {error.code}: check the model name and key", where=url) from None
    except (urllib.error.URLError, OSError) as error:
        reason = getattr(error, "reason", error)
        if isinstance(reason, TimeoutError):
            raise OrderError(f"the LLM server did not answer within {timeout_s:g} s", where=url) from None
        raise OrderError(f"cannot reach the LLM server ({reason}): is it running?", where=url) from None
    try:
        content = json.loads(raw)["choices"][0]["message"]["content"]
    except (ValueError, KeyError, IndexError, TypeError):
        raise OrderError("the LLM server's reply is not a chat completion (no choices[0].message.content)", where=url) from None
    if not isinstance(content, str):
        raise OrderError("the LLM reply has no text content", where=url)
    return content


def _orders(reply: str, names: list[str], labels: SceneLabels) -> OrderSet:
    try:
        return parse_orders(reply, labels, names)
    except OrderError as error:
        raise OrderError(
            f"the LLM reply is not a list of orders ({error}): {reply.strip()[:80]!r}", where="llm"
        ) from None


def _revise(orders: OrderSet, names: list[str], labels: SceneLabels, timeout_s: float) -> OrderSet:
    revised = _orders(chat(REVISE.format(rules=RULES, orders=format_orders(orders)), timeout_s), names, labels)
    revised.repairs[:0] = orders.repairs
    return revised


def llm_orders(plot: str, cast: dict[str, str], labels: SceneLabels, timeout_s: float = 60.0,
               pad: str = "none") -> OrderSet:
    """Return validated orders for a plot from the LLM (extraction, then revision).

    Parameters
    ----------
    plot : str
        The plot prose.
    cast : dict of str to str
        Name -> gender; at least one name.
    labels : SceneLabels
        The scene's labels, named in the prompt and used for validation.
    timeout_s : float
        Seconds per request.
    pad : str
        The shot's ``crafter:pad`` (``validate_and_repair``).

    Returns
    -------
    OrderSet
        Orders after ``validate_and_repair``.
    """
    if not cast:
        raise OrderError("the LLM backend needs the cast's names (e.g. --cast 'Amy:female,Jack:male')", where="llm")
    names = list(cast)
    prompt = EXTRACT.format(
        names=", ".join(f"{n} ({g})" for n, g in cast.items()), objects=", ".join(labels.labels), rules=RULES, example=EXAMPLE, plot=plot
    )
    orders = _revise(_orders(chat(prompt, timeout_s), names, labels), names, labels, timeout_s)
    orders.plot = plot
    orders.genders = dict(cast)
    return validate_and_repair(orders, labels, pad=pad)


def llm_generate(cast: dict[str, str], labels: SceneLabels, timeout_s: float = 60.0,
                 pad: str = "none") -> OrderSet:
    """Return a plot written by the LLM for the scene (Fig. 14) with its validated orders.

    Parameters
    ----------
    cast : dict of str to str
        Name -> gender of the two actors.
    labels : SceneLabels
        The scene's labels.
    timeout_s : float
        Seconds per request.
    pad : str
        The shot's ``crafter:pad`` (``validate_and_repair``).

    Returns
    -------
    OrderSet
        ``plot`` holds the generated plot.
    """
    names = list(cast)
    reply = chat(
        GENERATE.format(
            cast=" and ".join(f"{n} ({g})" for n, g in cast.items()), objects=", ".join(labels.labels), rules=RULES,
            example=EXAMPLE,
        ),
        timeout_s,
    )
    plot = next((line.split(":", 1)[1].strip().strip('"') for line in reply.splitlines() if line.lower().startswith("plot:")), "")
    if not plot:
        raise OrderError(f"the LLM reply has no 'Plot:' line: {reply.strip()[:80]!r}", where="llm")
    orders = _revise(_orders(reply, names, labels), names, labels, timeout_s)
    orders.plot = plot
    orders.genders = dict(cast)
    return validate_and_repair(orders, labels, pad=pad)
