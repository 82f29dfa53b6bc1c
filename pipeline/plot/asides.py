"""Asides a writer puts between a subject and its verb, taken out before the parse.

Screenplay parentheticals ("AMY (furious) slaps JACK", "JACK (beat) crosses to the lamp") and comma
asides ("Amy, smiling, enters") sit between a name and its verb; the small tagger then reads the verb as
a noun and the whole clause is lost. A manner word there says nothing the orders can play ("furious",
"smiling", "beat", "O.S."), so such an aside is dropped. One that says something the orders keep stays:
a pace ("hurrying": the walk's ``pace``), a timing word ("meanwhile"), a place or any preposition ("still
in bed", "to himself"), a name, a relative clause. A parenthesis the rule keeps becomes a comma aside;
one that is a sentence of its own ("(Beat.)") loses only its brackets, so the writer's sentence
numbering (``Order.sentence``) holds.
"""

from __future__ import annotations

import re

from pipeline.plot.lexicon import _VERB_FORMS, PACE_ADVERBS, PACE_VERBS

#: words that make an aside worth keeping: timing, opening-state and relative words, prepositions, and the
#: determiners of an apposition ("Tom, her husband, walks in": who Tom is)
_KEEP = frozenset("meanwhile then later first finally still already again too also instead now soon afterwards "
                  "who whom whose which that when while after before once until as and or but not "
                  "in on at by near next to from into onto with without behind beside across under over "
                  "up down out off around through toward towards against along past "
                  "a an the her his their its my our your".split())
#: a subject (a capitalised word or a pronoun), an aside in brackets or commas, then a lower-case word
_ASIDE = re.compile(r"\b([A-Z][A-Za-z'-]*)(\s*\(([^()]{1,40})\)\s*|,\s*([a-z][a-z' -]{0,30}?)\s*,\s*)(?=[a-z])")
#: a parenthesis that is a sentence of its own: "(Beat.)", "(A long pause.)"
_STANDALONE = re.compile(r"(^|[.!?]\s+)\(([^()]+[.!?])\)")


def _droppable(aside: str) -> bool:
    """Return whether an aside's words say nothing the orders keep (1-3 lower-case manner words)."""
    words = re.findall(r"[A-Za-z'.]+", aside)
    if not 1 <= len(words) <= 3 or any(w[:1].isupper() and w.upper() != w for w in words):
        return False
    lower = [w.lower().strip(".") for w in words]
    return not any(w in _KEEP or w in PACE_ADVERBS or _stem(w) in PACE_VERBS for w in lower)


def _stem(word: str) -> str:
    """Return the verb a participle or third-person form is of, where ``_VERB_FORMS`` knows it ("hurrying")."""
    return _VERB_FORMS.get(word, word)


def drop_asides(text: str) -> str:
    """Return the plot with manner asides between a subject and its verb taken out.

    Parameters
    ----------
    text : str
        The plot, names capitalised.

    Returns
    -------
    str
        "AMY (furious) slaps JACK" -> "AMY slaps JACK", "Amy, smiling, enters" -> "Amy enters",
        "Jack (hurrying) crosses" -> "Jack, hurrying, crosses", "(Beat.)" -> "Beat."; other text as written.
    """
    text = _STANDALONE.sub(lambda m: m.group(1) + m.group(2), text)

    def aside(match: re.Match) -> str:
        subject, inner = match.group(1), match.group(3) if match.group(3) is not None else match.group(4)
        if _droppable(inner):
            return subject + " "
        return f"{subject}, {inner.strip()}, " if match.group(3) is not None else match.group(0)

    return _ASIDE.sub(aside, text)
