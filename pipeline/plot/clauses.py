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

from pipeline.plot.lexicon import _VERB_FORMS, INTERACTION_VERBS, MOTION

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


#: one item of a comma series: ", hugs", ", and sits", ", then quickly waves" (group 1: "and"/"then" leading it, 2: an
#: adverb, 3: the verb)
_SERIES_ITEM = re.compile(r",\s+((?:and\s+)?(?:then\s+)?)((?:[a-z]+ly\s+)?)([a-z]+)\b")
#: a walk over or up to no one named: "Nora walks over", "Tom hurries up"
_BARE_APPROACH = re.compile(r"\b([a-z]+)\s+(?:over|up|across)\s*$")
#: a relative clause set off by commas
_RELATIVE = re.compile(r",\s*(?:who|whom|whose|which)\b")
#: a subject pronoun
_SUBJECT_PRONOUNS = frozenset("he she they".split())
#: a clause's subject: a name or a subject pronoun, or two of them joined by "and"
_SUBJECT = re.compile(r"\s*((?:[A-Z][a-z'-]+|[Hh]e|[Ss]he|[Tt]hey)(?:\s+and\s+(?:[A-Z][a-z'-]+|he|she))?)\s")


def split_series(text: str, names: set[str], verbs: frozenset[str],
                 added: list[int]) -> tuple[str, list[int], list[int]]:
    """Return the text with each verb of a comma series after a subject's clause made a sentence of that subject.

    "Mia enters, hugs Tom, and sits down": the small tagger reads "enters" and "hugs" as nouns (Mia a
    compound, "hugs Tom" an apposition), so Tom did the hug and Mia walked in twice; "Mia enters. Mia hugs
    Tom. Mia sits down." it parses as three clauses of Mia's, in the order written ("then" before the verb
    does not help: "Tom enters, then greets Amy" is still two nouns). A series item is a comma, an optional
    "and", an optional "-ly" adverb, then a third-person or past form of a known action verb
    ("hugs", "sat"; not "hugging", not a noun such as "plates"); the piece before the first item (from the
    last comma) starts with a subject (one of ``names``, "he", "she", "they", or two joined by "and") and
    has a finite verb, no subordinating word ("When Amy enters, ...", "Tom, who enters, ..." stay), and is
    not the end of a list of names ("Tom, Amy and Mia entered, ..."). The series goes on while each next comma
    starts an item ("Mia buys cups, plates, and drinks" has none); an item after ", then" goes on the series but
    stays as written (the tagger reads it), and so does one after a walk "over" or "up" to no one named, which
    an interaction after it joins with "and then" ("walks over and then hugs Tom": to him). A sentence with a
    relative clause after a comma ("hugs Ayse, who is sitting ..., and walks out") stays as written, for the
    parser's rules on those.

    Parameters
    ----------
    text : str
        The plot after ``split_joints``, names capitalised.
    names : set of str
        Words that are names in this plot.
    verbs : frozenset of str
        English verb lemmas, for the first clause's verb ("curtsies", "blushes").
    added : list of int
        Where the sentences ``split_joints`` began start (character offsets in ``text``).

    Returns
    -------
    (str, list of int, list of int)
        The new text, ``added`` moved to where those sentences start in it, and where the series' own
        sentences start (the parser numbers sentences as written; these are timed as the writer's own
        sentences would be, not as a joint's).
    """
    lower_names = {n.lower() for n in names}
    edits: list[tuple[int, int, str]] = []  # (start, end, replacement) in ``text``
    for sentence in re.finditer(r"[^.!?;]+", text):
        body, offset, subject, chain_verb = sentence.group(0), sentence.start(), None, 0
        if _RELATIVE.search(body):
            continue  # "hugs Ayse, who is sitting in the armchair, and walks out": read as written (parser rules)
        for item in _SERIES_ITEM.finditer(body):
            lead, adverb, word = item.groups()
            finite = word in _VERB_FORMS and _VERB_FORMS[word] != word and not word.endswith("ing")
            before = body[:item.start()]
            if not finite or word in lower_names:
                subject = None
                continue
            if subject is None or "," in before[chain_verb:]:
                # the series starts after a main clause, or goes on from the item before (no other comma between)
                pieces = before.split(",")
                subject = _clause_subject(pieces[-1], names, verbs)
                if subject is None or len(pieces) >= 2 and all(
                        w in names or w.lower() == "and" for w in _WORDS.findall(pieces[-2])):
                    subject = None
                    continue
            piece = before[chain_verb:].rsplit(",", 1)[-1]
            chain_verb = item.start(3)
            if "then" in lead.split():
                continue  # "paces by the window, then sits down": the tagger reads ", then" (and the parser its "then")
            approach = _BARE_APPROACH.search(piece)
            if approach and _VERB_FORMS.get(approach.group(1)) in MOTION:
                # "Nora walks over, hugs Tom, and leaves": the walk is to the one hugged ("walks over and then hugs
                # Tom" says so); "Jake walks over, sits on the sofa": to the sofa (a sentence "Jake walks over."
                # alone goes nowhere)
                if _VERB_FORMS[word] in INTERACTION_VERBS:
                    edits.append((offset + item.start(), offset + item.start(3), f" and then {adverb}"))
                continue
            sentence_subject = subject[:1].upper() + subject[1:]  # "She hugs him", "Mia hugs Tom"
            edits.append((offset + item.start(), offset + item.start(3), f". {sentence_subject} {adverb}"))
    pieces, starts, last, shift = [], [], 0, 0
    moved = list(added)
    for start, end, replacement in edits:
        pieces.append(text[last:start] + replacement)
        grown = len(replacement) - (end - start)
        moved = [a + grown if a > start + shift else a for a in moved]
        if replacement.startswith(". "):
            starts.append(start + shift + len(". "))
        shift += grown
        last = end
    pieces.append(text[last:])
    return "".join(pieces), moved, starts


def _clause_subject(clause: str, names: set[str], verbs: frozenset[str]) -> str | None:
    """Return the subject a piece of a sentence (between commas) starts with when it is a main clause with a finite
    verb ("Mia enters": "Mia", "she stands": "she", "Mia and Tom hugged": "Mia and Tom"), else None
    ("When Tom arrives", "who enters", "plates", "gives Tom a hug")."""
    if any(w.lower() in _SUBORDINATORS for w in _WORDS.findall(clause)):
        return None
    subject = _SUBJECT.match(clause)
    if subject is None or not all(w in names or w.lower() in _SUBJECT_PRONOUNS | {"and"}
                                  for w in subject.group(1).split()):
        return None
    if not any(w.lower() in ("is", "was") or w not in names and not w.lower().endswith("ing")
               and _finite(w.lower(), verbs) for w in _WORDS.findall(clause[subject.end():])):
        return None
    return subject.group(1)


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
