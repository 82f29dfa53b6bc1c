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


#: a screenplay's character cue: a name in capitals alone on its line, maybe with an extension ("AMY (V.O.)")
_CUE = re.compile(r"[A-Z][A-Z'-]+(?: [A-Z][A-Z'-]+){0,2}(?: ?\((?:V\.?O\.?|O\.?S\.?|O\.?C\.?|CONT'?D\.?)\))?")
#: capitals alone on a line that are no cue: transitions and headings
_NOT_CUES = frozenset("fade cut dissolve end continued int ext intercut later montage".split())
#: a parenthetical alone on its line, and one that says where the speaker is ("(from the doorway)")
_PARENTHETICAL = re.compile(r"\(([^()]*)\)")
_WHERE = re.compile(r"(?:from|at|by|in|on|near|beside|behind|inside|outside)\s+\S.*", re.I)


def drop_dialogue(text: str) -> str:
    """Return a screenplay plot with its dialogue taken out (speech is no action).

    Parameters
    ----------
    text : str
        The plot as written.

    Returns
    -------
    str
        Each cue (a name in capitals alone on its line: "MAGDA", "AMY (V.O.)"), its parentheticals and the
        lines spoken after it, up to a blank line (in a plot without blank lines: the one line after), taken
        out: "MAGDA\\n(softly)\\nCome to bed." plays no walk to the bed. A parenthetical that says where the
        speaker is stays as a sentence ("KWAME\\n(from the doorway)" -> "KWAME is at the doorway."); each
        spoken line becomes "Beat." so the writer's sentence numbering holds. Other text as written.
    """
    lines = text.split("\n")
    blank_lines = any(not line.strip() for line in lines)
    out, speaker, spoken = [], None, 0
    for line in lines:
        stripped = line.strip()
        if speaker is not None and stripped and (blank_lines or not spoken):
            inner = _PARENTHETICAL.fullmatch(stripped)
            if inner is not None:
                where = inner.group(1).strip()
                at = re.sub(r"^from\b", "at", where, flags=re.I)  # "(from the doorway)": there
                out.append(f"{speaker} is {at}." if _WHERE.fullmatch(where) else "")
            else:
                out.append(" ".join(["Beat."] * max(1, len(re.findall(r"[.!?]+(?:\s|$)", stripped + " ")))))
                spoken += 1
            continue
        speaker, spoken = None, 0
        cue = _CUE.fullmatch(stripped)
        if cue is not None and stripped.split()[0].lower().strip(".") not in _NOT_CUES:
            speaker = stripped.split(" (")[0].split("(")[0]
            out.append("")
            continue
        out.append(line)
    return "\n".join(out)


def _droppable(aside: str) -> bool:
    """Return whether an aside's words say nothing the orders keep (1-3 lower-case manner words; not a
    verb's -s form, which is the next action of a series: "Nora walks over to Tom, hugs him, and leaves")."""
    words = re.findall(r"[A-Za-z'.]+", aside)
    if not 1 <= len(words) <= 3 or any(w[:1].isupper() and w.upper() != w for w in words):
        return False
    lower = [w.lower().strip(".") for w in words]
    if lower[0].endswith("s") and _stem(lower[0]) != lower[0]:
        return False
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
