"""Split a plot sentence where a second subject starts a clause of its own, before the parse.

The small tagger misreads "Jack slaps Tom and Amy kicks Mia" (``kicks`` a noun in apposition)
and "Jack and Amy hug, then Tom and Mia shake hands" (Tom and Mia lost): a name right after
"and" or ", then" followed by a verb form reads as one long noun phrase. Written as two
sentences ("Jack slaps Tom. Amy kicks Mia.") the same tagger parses each clause. This module
finds those joints in the text; the parser keeps the writer's sentence numbering
(``Order.sentence``) by skipping the sentence starts it added.
"""

from __future__ import annotations

import re

from pipeline.plot.lexicon import _VERB_FORMS, INTERACTION_VERBS

#: words that make what follows a subordinate clause: a joint after one of them stays (the "when" would be lost)
_SUBORDINATORS = frozenset("when whenever while after before as once until till if because since though although "
                           "unless whereas meanwhile who whom whose which that".split())
#: the joints: "and" (a comma before it or not), ", then", ", and then"; group 1 is the word that follows
_JOINT = re.compile(r"(?:,\s*and\s+then|,\s*then|,?\s+and)\s+([A-Z][a-z'-]+)(?=\s+([a-z]+))")
_WORDS = re.compile(r"[A-Za-z'-]+")
#: verbs with two objects: "hands Jack and Tom drinks", "passes Amy and Mia plates" name two receivers, not a clause
_GIVING = frozenset("hand give pass offer bring toss serve throw show send pour buy make get fetch slide tell ask teach "
                    "read sing write".split())
_SENTENCE_END = re.compile(r"[.!?;:]\s")


def _verb(word: str) -> bool:
    """Return whether a word is a form of a known action verb that can head a clause ("kicks", "hug", not "hugging")."""
    return word in _VERB_FORMS and not word.endswith("ing")


def _stem(word: str) -> str:
    """Return a verb form's stem as far as the giving verbs need it ("hands" -> "hand", "passed" -> "pass")."""
    irregular = {"gave": "give", "brought": "bring", "threw": "throw", "sent": "send", "bought": "buy", "made": "make",
                 "got": "get", "poured": "pour", "showed": "show"}
    if word in irregular:
        return irregular[word]
    for end in ("es", "s", "ed", "d"):
        if word.endswith(end) and word[:-len(end)] in _GIVING:
            return word[:-len(end)]
    return word


def _finite(word: str, verbs: frozenset[str]) -> bool:
    """Return whether a word is a known action verb's form, or a third-person or past form of an English verb
    (``verbs``, lemmas) the action lists lack ("curtsies", "blushes", "laughed")."""
    if word in _VERB_FORMS:
        return True
    stems = ([word[:-3] + "y"] if word.endswith("ies") else []) + (
        [word[:-1], word[:-2]] if word.endswith("s") else []) + ([word[:-1], word[:-2]] if word.endswith("ed") else [])
    return any(stem in verbs for stem in stems)


def split_joints(text: str, names: set[str], verbs: frozenset[str] = frozenset()) -> tuple[str, list[int]]:
    """Return the text with each joint between two clauses made a sentence end, and where the new sentences start.

    A joint is split when the word after it is a name (``names``, as written) followed by a verb
    form, and the clause before it (from the sentence start, or the last comma) has a name and a
    verb of its own with no subordinating word before the joint: "Jack hugs Amy and Tom
    hugs Mia", "Jack and Amy hug, then Tom and Mia shake hands". "Jack and Amy hug" (no verb
    before the joint) and "When Jack sits and Amy stands, ..." (a subordinate clause) stay.

    Parameters
    ----------
    text : str
        The plot, names capitalised.
    names : set of str
        Words that are names in this plot (known first names and the cast).
    verbs : frozenset of str
        English verb lemmas: a name followed by a third-person or past form of one starts a clause too.

    Returns
    -------
    (str, list of int)
        The new text, and the character offsets (in it) of the sentences the splits began.
    """
    pieces, starts, last = [], [], 0
    for joint in _JOINT.finditer(text):
        name, following = joint.group(1), joint.group(2)
        then = "then" in joint.group(0).lower()
        # "..., then Tom and Mia shake hands": after "then" a pair of names may lead the clause
        if name not in names or not (_finite(following, verbs) or then and following == "and"):
            continue
        sentence_start = max((m.end() for m in _SENTENCE_END.finditer(text, 0, joint.start())), default=0)
        sentence_start = max(sentence_start, last)
        words = [w.lower() for w in _WORDS.findall(text[sentence_start:joint.start()])]
        if any(w in _SUBORDINATORS for w in words):
            continue
        clause = text[sentence_start:joint.start()].rsplit(",", 1)[-1]
        clause_words = _WORDS.findall(clause)
        if len(clause_words) >= 2 and clause_words[-1] in names and (
                clause_words[-2].lower() == "with" or _stem(clause_words[-2].lower()) in _GIVING):
            continue  # "hands Jack and Tom drinks", "walks in with Jack and Tom follows": a list of names
        # "She leaves, and Maren sits down": a subject pronoun leads a clause as a name does
        # "Odin does a cartwheel and Eira applauds", "Lena serves Omar a coffee and Kate waves": the clause before
        # may have any finite verb, one the action lists lack included
        if not any(w in names or w.lower() in ("he", "she") for w in clause_words) \
                or not any(_verb(w.lower()) or w.lower() not in _VERB_FORMS and _finite(w.lower(), verbs)
                           for w in clause_words if w not in names):
            continue
        pieces.append(text[last:joint.start()] + ". " + ("Then " if then else ""))
        starts.append(sum(len(p) for p in pieces) - (len("Then ") if then else 0))
        last = joint.start(1)
    pieces.append(text[last:])
    return "".join(pieces), starts


#: "and" then a verb form then a capitalised word: "Tom runs over and hugs Lena"
_AND_VERB_NAME = re.compile(r"\band\s+([a-z]+)(?=\s+([A-Z][a-z'-]+))")


def mark_sequence(text: str, names: set[str]) -> str:
    """Return the text with "then" after an "and" that joins an interaction with a named object to a clause.

    The small tagger reads "Tom runs over and hugs Lena" as "runs over and [hugs Lena]", a noun phrase
    conjoined to Tom (Lena hugs him, or nobody does); "Tom runs over and then hugs Lena" it parses as a
    second verb of Tom's. Only where the verb is a third-person or past form of an interaction verb
    ("hugs", "kissed") and the word after it is one of ``names``.

    Parameters
    ----------
    text : str
        The plot, names capitalised.
    names : set of str
        Words that are names in this plot.

    Returns
    -------
    str
        The text, "and then" where such an "and" stood.
    """
    def then(match: re.Match) -> str:
        verb, name = match.group(1), match.group(2)
        stem = _VERB_FORMS.get(verb)
        finite = verb != stem and not verb.endswith("ing")
        return f"and then {verb}" if name in names and stem in INTERACTION_VERBS and finite else match.group(0)

    return _AND_VERB_NAME.sub(then, text)


#: "The moment Amy sits down, ...", "the instant he leaves": a noun phrase saying "as soon as"
_THE_MOMENT = re.compile(r"(^|[.!?;,]\s+|\band\s+)[Tt]he (?:very )?(?:moment|instant|second|minute) (?:that )?"
                         r"(?=(?:[A-Z][a-z'-]+|he|she|they)\s)")


#: "No sooner had Bogdan lain down on the bed than Irina ran in": inverted, with "than" for the comma
_NO_SOONER = re.compile(r"(^|[.!?;]\s+)[Nn]o sooner (had|has|have|did|does|was|is|were) ([A-Z][a-z'-]+|he|she|they) (.+?) than ")


def as_soon_as(text: str) -> str:
    """Return the text with "the moment (that) X ..." written "as soon as X ..." (the tagger knows that one).

    "The moment Teodor sits down on the couch, Joaquim cheers" read "the moment" as an object and lost the
    sit, or took "Joaquim cheers" for a place; only before a name or a subject pronoun, so "waits for the
    moment" and "the moment passes" stay. "No sooner had Bogdan lain down than Irina ran in" is "As soon as
    Bogdan had lain down, Irina ran in" (its "than" clause made no wait).
    """
    def sub(match: re.Match) -> str:
        lead = match.group(1)
        return f"{lead}{'As' if not lead or lead.rstrip().endswith(('.', '!', '?')) else 'as'} soon as "

    text = _NO_SOONER.sub(lambda m: f"{m.group(1)}As soon as {m.group(3)} {m.group(2)} {m.group(4)}, ", text)
    return _THE_MOMENT.sub(sub, text)


_GAP_PREPS = "on|in|into|onto|to|towards|toward|at|by|near|beside|behind|next to"
#: "Ngozi sits on the armchair and Bartholomew on the sofa": a name, its verb (and particle), a place; then
#: "and" another name and a place with no verb of its own
_GAPPED = re.compile(rf"\b([A-Z][a-z'-]+) ((?:is |was )?[a-z]+(?: down| over| up| back)?) (?:{_GAP_PREPS})\b"
                     rf"[^.;!?]*?(?:,\s*|\s+)and\s+([A-Z][a-z'-]+)(?=\s+(?:{_GAP_PREPS})\b)")


def fill_gaps(text: str, names: set[str]) -> str:
    """Return the text with a verb left out after "and NAME" written again ("... and Bartholomew [sits] on the sofa").

    "Ngozi sits on the armchair and Bartholomew on the sofa", "Ngozi is on the sofa and Bartholomew in the
    armchair": the parse loses the second person (no verb); with it written out, the clause splits like
    any "and NAME verbs". Only where both words are ``names`` and the first clause's verb is a form of a
    verb (``_VERB_FORMS``) or "is"/"was".
    """
    def fill(match: re.Match) -> str:
        first, verb, second = match.group(1), match.group(2), match.group(3)
        head = verb.split()[0]
        before = _WORDS.findall(match.group(0)[:match.start(3) - match.start(0)])
        if first not in names or second not in names or not (head in ("is", "was") or head in _VERB_FORMS) \
                or "with" in before or before[-2:-1] and before[-2] in names:
            return match.group(0)  # "walks in with Tom and Jack to ...", "... Tom and Jack on ...": a list of names
        return f"{match.group(0)} {verb}"

    return _GAPPED.sub(fill, text)


#: "Piers high-fives Mona, then Gita.": a name, ", then", a name that ends the clause (no verb of its own)
_THEN_OBJECT = re.compile(r"\b([A-Z][a-z'-]+),\s*then\s+([A-Z][a-z'-]+)(?=\s*(?:[.!?;,]|$))")


def then_objects(text: str, names: set[str]) -> str:
    """Return the text with "VERB X, then Y." written "VERB X and then Y." (Y the verb's second object).

    The parse reads the comma's "then Y" as an apposition of X and loses Y ("hugs Mona, then Gita": Gita
    idled; "high-fives Mona, then Gita": both did). Only where both words are ``names``.
    """
    def join(match: re.Match) -> str:
        first, second = match.group(1), match.group(2)
        return f"{first} and then {second}" if first in names and second in names else match.group(0)

    return _THEN_OBJECT.sub(join, text)
