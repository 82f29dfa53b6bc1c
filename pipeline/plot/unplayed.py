"""Nothing a character does is dropped silently: a clause that changed no order gets a repair line.

The parser reads each clause by rules; a verb no rule turns into an order ("Jack shoves Amy. She stumbles
back") used to leave no trace. :func:`report` runs after every clause: when the clause's subject is a
character and nothing of any character changed (no order, no seat, no repair), it says so:

- a verb with no motion of its own (speech, thought, perception: ``NOT_PLAYED``; what one intends, asks or
  tries: ``INTENT_VERBS``; a participle saying how another action is done, "Hearing the doorbell, ...",
  "Looking tired, ..."; a state, "looks tired") gets a ``not-played`` line;
- any other verb becomes an unknown action (an ``act`` order keeping the writer's words, with the
  closest library actions named, as ``_Reader.act`` does for verbs the library lacks);
- nothing is said of words that are no action of their own: auxiliaries and modals ("has", "will"), "be",
  "asleep", a verb whose action is its complement ("keeps dozing": the dozing clause is read), a way to
  somewhere the next order walks ("walks over and sits down": the sit goes there; ``MOTION`` and posture
  verbs, except losing one's balance), a name given ("a waiter named Luis"), a narrator's verb ("The scene
  opens on Greta") and speech inside quotation marks.
"""

from __future__ import annotations

from pipeline.plot.labels import normalise
from pipeline.plot.lexicon import (ACT_NOUNS, CARRY, CLIMB, ENTER, FOLLOW, INTENT_VERBS, INTERACTION_NOUNS, LEAVE,
                                   LIE, LIGHT_VERBS, LOSING_BALANCE, MOTION, NOT_ACTIONS, PERCEIVE, PLACES, SIT,
                                   SPEECH, STAND, STATIVE, phrase_pace)
from pipeline.plot.orders import Repair

#: verbs a clause may say without any motion of its own: reported as not played, never as unknown actions
NOT_PLAYED = NOT_ACTIONS | PERCEIVE | SPEECH | INTENT_VERBS
#: verbs of going somewhere or of a posture, whose order (if any) another clause makes
WAYS = (MOTION | ENTER | LEAVE | SIT | LIE | STAND | STATIVE | CLIMB | FOLLOW | CARRY
        | frozenset("get go come head".split())) - LOSING_BALANCE
#: who tells the scene rather than acts in it ("The scene opens on Greta", "We find Tom on the couch")
NARRATORS = frozenset("scene shot story film camera curtain we".split())
QUOTES = frozenset({'"', "'", "\u201c", "\u201d", "\u2018", "\u2019"})


def snapshot(reader) -> tuple:
    """Return what a clause can change: every character's orders, seat and pending entrance, and the repairs.

    Orders are frozen dataclasses replaced, never mutated, so the tuple compares by value.
    """
    people = tuple((tuple(c.orders), c.seat, c.entry) for c in reader.characters.values())
    return people, len(reader.repairs), len(reader.consumed)


def report(reader, verb, before: tuple) -> None:
    """Report the clause of ``verb`` when its subject is a character and it changed nothing since ``before``.

    Parameters
    ----------
    reader : pipeline.plot.parser._Reader
        The reader that has just read the clause (``reader.current`` is ``verb.i`` when the clause had a
        character for its subject).
    verb : spacy Token
        The clause's verb.
    before : tuple
        :func:`snapshot` taken before the clause was read.
    """
    if reader.current != verb.i or not reader.subject or snapshot(reader) != before:
        return
    lemma = reader.lemma(verb)
    intended = verb.dep_ in ("xcomp", "ccomp") and reader.lemma(verb.head) in INTENT_VERBS
    if not intended and silent(reader, verb, lemma):
        return
    subjects = [name for name in reader.subject if not reader.gone(name)]
    # "turns off the TV", "turns it on": a hand on a switch, an action the library lacks (not "turns around")
    switched = lemma == "turn" and any(c.lower_ in ("on", "off") for c in verb.children if c.dep_ in ("prt", "prep"))
    if intended or lemma in NOT_PLAYED and not switched or manner(reader, verb):
        words = clause_words(reader, verb.head if intended else verb, whole=intended)
        for name in subjects:
            reader.repairs.append(Repair(name, None, "not-played",
                                         f"{name}: '{words}' is not played (no motion of its own)"))
        return
    # done by a place the clause names ("stumbles back against the bookshelf"): there; else where they are
    where = next((label for _, noun in reader.places(verb) if (label := reader.ground(noun))
                  and normalise(label) not in ("floor", "ground")), None)
    for name in subjects:
        reader.act(name, None, clause_words(reader, verb), None, where, None, False)


def silent(reader, verb, lemma: str) -> bool:
    """Return whether a clause that made nothing is no action of its own (nothing to report)."""
    if verb.dep_ in ("aux", "auxpass", "amod", "compound") or verb.tag_ == "MD" or lemma in ("be", "have", "do") \
            or verb.lower_ == "asleep" or lemma in STAND | SIT | LIE:
        return True  # no verb of its own ("dripping wet"), or a posture said again ("stands over him")
    if lemma in WAYS and led(reader, verb) and not any(
            c.dep_ == "dobj" and c.pos_ == "NOUN" and c.lemma_.lower() not in PLACES and not reader.ground(c)
            for c in verb.children):
        return True  # not "takes off her boots", "shuffles a deck of cards": something done to a thing
    if any(c.dep_ in ("xcomp", "ccomp") and reader.is_action(c) for c in verb.children):
        return True  # "keeps dozing in the armchair", "lets Jack kiss her": the complement is read itself
    if verb.tag_ == "VBG" and phrase_pace(1.0, list(verb.subtree), verb) != 1.0:
        return True  # "walks over to the lamp, taking her time": the walk's pace
    if verb.dep_ == "acl" and lemma in ("name", "call"):
        return True  # "a waiter named Luis"
    if any(c.dep_ in ("nsubj", "nsubjpass", "dobj") and c.lower_ in NARRATORS for c in verb.children):
        return True  # "The scene opens on Greta", "Jack begins the scene seated in the armchair"
    if lemma in LIGHT_VERBS and any(said(reader, c) for c in verb.children if c.dep_ == "dobj"):
        return True  # "puts an arm around Julia and gives her a side hug": the one side hug is made
    before = [t for t in verb.sent if t.i < verb.i and t.text in QUOTES]
    return len(before) % 2 == 1  # inside quotation marks: the words spoken


def said(reader, noun) -> bool:
    """Return whether a light verb's object is a place, or an action its subject's last order already is.

    "gives her a side hug" after "puts an arm around Julia": one side hug, made by the first; "takes a
    photo of the plant" alone is no photo together: reported.
    """
    lemma = noun.lemma_.lower()
    if lemma in PLACES or reader.ground(noun):
        return True
    action = INTERACTION_NOUNS.get(lemma) or ACT_NOUNS.get(lemma)
    last = [reader.characters[name].orders[-1] for name in reader.subject if reader.characters[name].orders]
    # "hug" said again of a side hug
    return action is not None and any(o.sentence == reader.sentence and action in (o.action or "") for o in last)


def led(reader, verb) -> bool:
    """Return whether a way to somewhere that made nothing is walked by another order.

    It leads into another action ("walks over and sits down next to Amy": the sit goes there), follows
    one ("walks in, crosses to the counter"), restates one ("when she gets there") or goes to a place
    the character already goes to ("comes in and heads for the counter"). A way that does none of these
    ("walks up and down the room", "shuffles a deck of cards") is reported.
    """
    joined = ("conj", "xcomp", "advcl", "dep", "ccomp", "parataxis")
    if any(c.dep_ in joined and reader.is_action(c) for c in verb.children):
        return True
    if verb.dep_ in joined and reader.is_action(verb.head) or any(c.dep_ == "mark" for c in verb.children):
        return True
    # the small parse may hang the place on another word ("comes into the cafe and heads for the counter")
    targets = {o.target for name in reader.subject for o in reader.characters[name].orders} - {None}
    return any(reader.ground(noun) in targets for noun in verb.sent if noun.i > verb.i and noun.pos_ == "NOUN")


def manner(reader, verb) -> bool:
    """Return whether a verb says how another action is done or how someone is, not an action itself.

    "Hearing the doorbell, Ignatia scurries to the door", "Beatriz barges in, shouting", "she looks
    tired", "falls asleep".
    """
    if verb.tag_ in ("VBG", "VBN") and verb.dep_ not in ("ROOT", "conj") and reader.is_action(verb.head) and not any(
            c.dep_ in ("aux", "nsubj") for c in verb.children):
        return True  # not "While Wiremu was still taking off his coat, ...": a clause of its own
    return any(c.dep_ in ("acomp", "oprd") and c.pos_ == "ADJ" for c in verb.children)


def clause_words(reader, verb, whole: bool = False) -> str:
    """Return the writer's words of the clause of ``verb`` alone, from the verb on ("stumbles back").

    The words run on from the verb while they are the clause's own and unbroken: the small parse may hang
    the next clause on this verb ("stumbles back, then slaps him": "slaps" a ``dep`` of "stumbles").
    ``whole``: the verb's subtree as written ("pretends to sleep"), complements included.
    """
    if whole:
        return " ".join(t.text for t in verb.doc[verb.i:verb.right_edge.i + 1] if not t.is_punct)
    own = {t.i for t in reader.own_tokens(verb)} - {
        t.i for c in verb.children if c.pos_ in ("VERB", "AUX") and reader.is_action(c) for t in c.subtree}
    end = verb.i
    while end + 1 in own:
        end += 1
    return " ".join(t.text for t in verb.doc[verb.i:end + 1] if t.lower_ not in ("then", "meanwhile", "later", "finally"))
