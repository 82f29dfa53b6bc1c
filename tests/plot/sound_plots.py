"""Seeded generator of sound plots in varied styles, with the key actions a reader expects (issue 13).

Each plot is made of two or three characters' events (an opening state, an entrance, walks, sits,
lies, single-person acts, one-way and mutual interactions, exits) written in one of several styles:
present or past tense, present progressive, screenplay directions (capitalised names, "enters",
"crosses to", a scene heading), with pronouns and possessives across sentences, titles ("Mr. Lee",
"Grandma Rose"), names no list holds, scene synonyms, adverbs, quoted dialogue and parentheticals,
commas and semicolons. Every event also yields a ``crafter-plot-checks/1`` check (format:
``tests/plot/heldout/README.md``), so a run scores what the parser got wrong on sound English, not
only whether it crashed.

    .venv/bin/python tests/plot/sound_plots.py --plots 2000 --seed 0 [--misses 40] [--style past]

prints the number of plots that raised, made invalid orders, or missed checks (per check type and per
style), and the first misses. ``tests/plot/test_sound_plots.py`` runs a few hundred of them in CI.
"""
from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: Given names no name list holds (the writer passes their gender in the cast), and common ones.
RARE_NAMES = {"female": ("Ottoline", "Marisa", "Yevgenia", "Noemi", "Tuuli", "Ximena", "Oona", "Brisa", "Ilka",
                         "Saoirse", "Quilla", "Renske"),
              "male": ("Bartolo", "Teodor", "Ulrik", "Casimir", "Ezio", "Radek", "Osric", "Tiago", "Wendel",
                       "Joaquim", "Lorcan", "Mattias")}
COMMON_NAMES = {"female": ("Amy", "Nina", "Sara", "Lena", "Maya", "Rosa", "Clara", "Ines"),
                "male": ("Jack", "Tom", "Omar", "Leo", "Ben", "Hugo", "Pablo", "Ivan")}
#: Titles a writer puts before a name; the character is the name after it.
TITLES = {"female": ("Mrs.", "Ms.", "Dr.", "Grandma", "Aunt", "Miss"), "male": ("Mr.", "Dr.", "Grandpa", "Uncle")}
#: Relation nouns for a possessive first mention ("his sister Amy").
RELATIONS = {"female": ("sister", "wife", "friend", "daughter", "mother", "neighbour"),
             "male": ("brother", "husband", "friend", "son", "father", "neighbour")}
PRONOUNS = {"female": ("she", "her", "her"), "male": ("he", "him", "his")}

#: Per preset: label -> words a writer uses for it (first the label's own word).
PLACES = {
    "living_room": {"sofa": ("sofa", "couch", "settee"), "armchair": ("armchair", "easy chair"),
                    "coffee_table": ("coffee table",), "tv": ("TV", "television"), "bookshelf": ("bookshelf", "bookcase"),
                    "plant": ("plant",), "lamp": ("lamp",), "door": ("door", "front door"), "window": ("window",)},
    "bedroom": {"bed": ("bed",), "nightstand": ("nightstand", "bedside table"), "wardrobe": ("wardrobe", "closet"),
                "desk": ("desk",), "chair": ("chair",), "door": ("door", "doorway"), "window": ("window",)},
    "cafe": {"counter": ("counter",), "sofa": ("sofa", "couch"), "table": ("table",), "chair": ("chair",),
             "plant": ("plant",), "door": ("door", "entrance"), "window": ("window",)},
}
HEADINGS = {"living_room": ("INT. LIVING ROOM - DAY.", "INT. LIVING ROOM - NIGHT"),
            "bedroom": ("INT. BEDROOM - NIGHT.", "INT. BEDROOM – MORNING"),
            "cafe": ("INT. CAFE - DAY.", "INT. COFFEE SHOP - AFTERNOON")}
SEATS = {"living_room": ("sofa", "armchair"), "bedroom": ("bed", "chair"), "cafe": ("sofa", "chair")}
BEDS = {"living_room": ("sofa",), "bedroom": ("bed",), "cafe": ()}
#: Places one walks to and stands by (not seats, not the door).
STANDS = {"living_room": ("window", "bookshelf", "tv", "plant", "lamp"), "bedroom": ("window", "wardrobe", "desk"),
          "cafe": ("counter", "window", "plant")}

#: Verb forms: (present 3rd person, past, -ing).
WALKS = (("walks over to", "walked over to", "walking over to"), ("goes to", "went to", "going to"),
         ("crosses to", "crossed to", "crossing to"), ("heads to", "headed to", "heading to"),
         ("makes her way to", "made her way to", "making her way to"))
ENTERS = (("walks in", "walked in", "walking in"), ("comes in", "came in", "coming in"), ("enters", "entered", "entering"),
          ("walks in from the door", "walked in from the door", "walking in from the door"),
          ("comes in through the front door", "came in through the front door", "coming in through the front door"))
LEAVES = (("leaves", "left", "leaving"), ("walks out", "walked out", "walking out"),
          ("heads out the door", "headed out the door", "heading out the door"), ("exits", "exited", "exiting"))
SITS = (("sits down on", "sat down on", "sitting down on"), ("sits on", "sat on", "sitting on"),
        ("takes a seat on", "took a seat on", "taking a seat on"))
LIES = (("lies down on", "lay down on", "lying down on"), ("stretches out on", "stretched out on", "stretching out on"))
#: act name -> verb phrases (present, past, -ing).
ACTS = {"nod": (("nods", "nodded", "nodding"),), "shrug": (("shrugs", "shrugged", "shrugging"),),
        "clap": (("claps", "clapped", "clapping"), ("claps her hands", "clapped her hands", "clapping her hands")),
        "stretch": (("stretches", "stretched", "stretching"),),
        "cross_arms": (("crosses her arms", "crossed her arms", "crossing her arms"),
                       ("folds her arms", "folded her arms", "folding her arms")),
        "shake_head": (("shakes her head", "shook her head", "shaking her head"),),
        "look_around": (("looks around", "looked around", "looking around"),),
        "jump": (("jumps", "jumped", "jumping"),), "cheer": (("cheers", "cheered", "cheering"),),
        "phone": (("talks on the phone", "talked on the phone", "talking on the phone"),),
        "drink": (("drinks her coffee", "drank her coffee", "drinking her coffee"),),
        "read": (("reads a book", "read a book", "reading a book"),)}
#: one-way interaction -> (verb phrase with {o} for the receiver, as present/past/-ing).
ONE_WAY = {"slap": (("slaps {o}", "slapped {o}", "slapping {o}"),),
           "push": (("pushes {o}", "pushed {o}", "pushing {o}"), ("gives {o} a shove", "gave {o} a shove", "giving {o} a shove")),
           "punch": (("punches {o}", "punched {o}", "punching {o}"),),
           "kick": (("kicks {o}", "kicked {o}", "kicking {o}"),),
           "kiss": (("kisses {o}", "kissed {o}", "kissing {o}"), ("kisses {o} on the cheek", "kissed {o} on the cheek",
                                                                   "kissing {o} on the cheek")),
           "pat_shoulder": (("pats {o} on the shoulder", "patted {o} on the shoulder", "patting {o} on the shoulder"),),
           "wave": (("waves at {o}", "waved at {o}", "waving at {o}"), ("waves to {o}", "waved to {o}", "waving to {o}")),
           "tickle": (("tickles {o}", "tickled {o}", "tickling {o}"),),
           "hand_over": (("hands {o} a cup", "handed {o} a cup", "handing {o} a cup"),
                         ("gives {o} a book", "gave {o} a book", "giving {o} a book"))}
#: mutual interaction -> phrase with {o} (present, past, -ing) and the "they" form (present, past).
MUTUAL = {"hug": (("hugs {o}", "hugged {o}", "hugging {o}"), ("they hug", "they hugged")),
          "handshake": (("shakes hands with {o}", "shook hands with {o}", "shaking hands with {o}"),
                        ("they shake hands", "they shook hands")),
          "high_five": (("high-fives {o}", "high-fived {o}", "high-fiving {o}"), ("they high-five", "they high-fived"))}
ADVERBS = ("quietly", "suddenly", "finally", "happily", "calmly")
QUOTES = ("Hi there", "Finally", "We need to talk", "Is anyone home")
PARENTHETICALS = ("(smiling)", "(nervously)", "(to herself)", "(beat)")
STYLES = ("present", "past", "progressive", "screenplay")


@dataclass
class Person:
    """One character of a generated plot: the name the orders use and how the plot refers to it."""

    name: str
    gender: str
    title: str | None = None
    relation: tuple[str, str] | None = None   # (owner's name, relation noun): "his sister Amy"
    mentioned: bool = False
    at: str | None = None  # the label the plot last put them at


@dataclass
class Plot:
    """A generated plot: text, cast, scene and the checks a reader expects."""

    scene: str
    style: str
    sentences: list[str] = field(default_factory=list)
    checks: list[dict] = field(default_factory=list)
    cast: dict[str, str] = field(default_factory=dict)

    def case(self, ident: str) -> dict:
        """Return the plot as a ``crafter-plot-checks/1`` case."""
        return {"id": ident, "scene": self.scene, "cast": self.cast, "plot": " ".join(self.sentences),
                "checks": self.checks, "style": self.style}


class _Writer:
    """Writes one plot: picks people, events and wordings from one generator."""

    def __init__(self, rng: np.random.Generator, style: str | None = None, names: str | None = None) -> None:
        self.rng = rng
        self.names = names
        self.scene = self.pick(tuple(PLACES))
        self.plot = Plot(self.scene, style or self.pick(STYLES))
        self.people: list[Person] = []
        self.last_subject: Person | None = None
        self.seated: set[str] = set()

    def pick(self, options):
        """Return one of ``options`` (a sequence), drawn from the generator."""
        return options[int(self.rng.integers(len(options)))]

    def chance(self, p: float) -> bool:
        """Return True with probability ``p``."""
        return bool(self.rng.random() < p)

    def cast(self, count: int) -> None:
        """Choose ``count`` people with distinct names and first letters; rare names go in the cast."""
        genders = [self.pick(("female", "male")) for _ in range(count)]
        used: set[str] = set()
        for gender in genders:
            rare = self.chance(0.5) if self.names is None else self.names == "rare"
            pool = RARE_NAMES[gender] if rare else COMMON_NAMES[gender]
            name = self.pick([n for n in pool if n[0] not in used] or pool)
            used.add(name[0])
            person = Person(name, gender)
            if self.chance(0.15):
                person.title = self.pick(TITLES[gender])
            self.people.append(person)
            self.plot.cast[name] = gender
        if count > 1 and self.chance(0.2) and self.people[1].title is None:
            self.people[1].relation = (self.people[0].name, self.pick(RELATIONS[self.people[1].gender]))

    def place(self, label: str) -> str:
        """Return a writer's word for a label, with its article."""
        return "the " + self.pick(PLACES[self.scene][label])

    def form(self, forms: tuple[str, ...], person: Person, tense: str | None = None) -> str:
        """Return the verb phrase in the plot's tense (or ``tense``), "her" changed to the subject's possessive."""
        index = {"present": 0, "screenplay": 0, "past": 1, "progressive": 2}[tense or self.plot.style]
        phrase = forms[min(index, len(forms) - 1)]
        if index == 2 and len(forms) > 2:
            phrase = "is " + phrase
        return phrase.replace("her ", PRONOUNS[person.gender][2] + " ") if person.gender == "male" else phrase

    def subject(self, person: Person, sentence_start: bool = True) -> str:
        """Return how the plot names ``person`` as a subject: a pronoun where that is unambiguous."""
        if person.mentioned and self.last_subject is person and self._pronoun_clear(person) and self.chance(0.5):
            word = PRONOUNS[person.gender][0]
            return word.capitalize() if sentence_start else word
        return self.mention(person)

    def mention(self, person: Person) -> str:
        """Return a full mention of ``person``: title, relation or capitals at the first one."""
        first = not person.mentioned
        person.mentioned = True
        name = person.name.upper() if self.plot.style == "screenplay" and first else person.name
        if first and person.relation:
            owner = next(p for p in self.people if p.name == person.relation[0])
            return f"{owner.name}'s {person.relation[1]} {name}" if owner.mentioned else name
        if person.title and (first or self.chance(0.5)):
            return f"{person.title} {name}"
        return name

    def object(self, person: Person) -> str:
        """Return how the plot names ``person`` as an object: a pronoun where that is unambiguous."""
        if person.mentioned and self._pronoun_clear(person) and self.chance(0.5):
            return PRONOUNS[person.gender][1]
        return self.mention(person)

    def _pronoun_clear(self, person: Person) -> bool:
        """Return whether a pronoun can only mean ``person`` (nobody else mentioned has that gender)."""
        return all(p is person or p.gender != person.gender or not p.mentioned for p in self.people)

    def say(self, person: Person, verb: str, check: dict | None, opener: str = "") -> None:
        """Add one sentence: ``opener`` subject verb (decorated by the style), with its check."""
        subject = self.subject(person, sentence_start=not opener)
        if self.chance(0.15):
            verb = f"{self.pick(ADVERBS)} {verb}" if not verb.startswith(("is ", "was ")) else verb
        if self.plot.style == "screenplay" and subject not in ("He", "She") and self.chance(0.2):
            subject = f"{subject} {self.pick(PARENTHETICALS).replace('herself', 'herself' if person.gender == 'female' else 'himself')}"
        text = f"{opener}{subject} {verb}"
        if self.chance(0.1):
            quote = self.pick(QUOTES)
            if not opener and self.plot.style in ("present", "screenplay") and not verb.startswith(("is ", "was ")):
                said = subject if subject not in ("He", "She") else subject.lower()
                text = f'"{quote}," {said} says, and {verb}'
            else:
                text = f'{text}, saying "{quote}."'
        self.plot.sentences.append(text[0].upper() + text[1:] + ("" if text.endswith('"') else "."))
        self.last_subject = person
        if check:
            self.plot.checks.append(check)


def _opening(writer: _Writer, person: Person) -> None:
    """Write where ``person`` is at the start: sitting, lying or standing somewhere, or an entrance."""
    scene, style = writer.scene, writer.plot.style
    roll = writer.rng.random()
    be = "was" if style == "past" else "is"
    name = person.name
    if roll < 0.3:
        seat = writer.pick([s for s in SEATS[scene] if s not in writer.seated] or SEATS[scene])
        writer.seated.add(seat)
        on = "in" if seat == "armchair" else "on"
        person.at = seat
        check = {"who": name, "starts": seat, "pose": "sit"}
        shape = writer.rng.random()
        if shape < 0.15:
            writer.say(person, f"{be} already sitting {on} {writer.place(seat)}", check)
        elif shape < 0.3 and not writer.plot.sentences:
            writer.say(person, f"sitting {on} {writer.place(seat)}", check, opener="The scene opens with ")
        elif shape < 0.4 and style != "past":
            writer.say(person, f"sits {on} {writer.place(seat)} the whole time", check)
            writer.plot.checks.append({"who": name, "stays": seat, "whole_shot": True})
            person.at = "held"
        else:
            writer.say(person, f"{be} sitting {on} {writer.place(seat)}", check)
    elif roll < 0.4 and BEDS[scene]:
        bed = person.at = writer.pick(BEDS[scene])
        writer.say(person, f"{be} {writer.pick(('lying', 'asleep', 'napping'))} on {writer.place(bed)}",
                   {"who": name, "starts": bed, "pose": "lie"})
    elif roll < 0.65:
        spot = person.at = writer.pick(STANDS[scene])
        check = {"who": name, "starts": spot, "pose": "stand"}
        shape = writer.rng.random()
        if shape < 0.2 and style != "past":
            writer.say(person, f"stands by {writer.place(spot)} the whole time", check)
            writer.plot.checks.append({"who": name, "stays": spot, "whole_shot": True})
            person.at = "held"
        elif shape < 0.35:
            writer.say(person, f"{be} by {writer.place(spot)}", check,
                       opener=writer.pick(("At the start, ", "When the scene begins, ", "In the beginning, ")))
        else:
            writer.say(person, f"{be} standing by {writer.place(spot)}", check)
    else:
        if style == "screenplay":
            writer.say(person, "enters", {"who": name, "starts": "door"})
        else:
            writer.say(person, writer.form(writer.pick(ENTERS + EXTRA_ENTERS), person), {"who": name, "starts": "door"})
        person.at = "door"


#: entrances written other ways (present, past, -ing)
EXTRA_ENTERS = (("arrives", "arrived", "arriving"), ("steps inside", "stepped inside", "stepping inside"),
                ("bursts in", "burst in", "bursting in"), ("comes home", "came home", "coming home"))
#: walks with a pace: phrase forms and the pace word a check asks for
PACED = ((("hurries over to", "hurried over to", "hurrying over to"), "fast"),
         (("rushes to", "rushed to", "rushing to"), "fast"), (("runs to", "ran to", "running to"), "fast"),
         (("dashes over to", "dashed over to", "dashing over to"), "fast"),
         (("strolls over to", "strolled over to", "strolling over to"), "slow"),
         (("ambles to", "ambled to", "ambling to"), "slow"), (("slowly walks to", "slowly walked to", "slowly walking to"), "slow"),
         (("shuffles over to", "shuffled over to", "shuffling over to"), "slow"))
#: one-way interactions as a noun: "gives {o} a {noun}"
NOUNS = {"hug": "hug", "kiss": "kiss", "push": "push", "slap": "slap", "pat_shoulder": "pat on the back",
         "high_five": "high five", "punch": "punch"}
#: past participles for passives (one-way and mutual)
PASSIVE = {"slap": "slapped", "push": "pushed", "punch": "punched", "kick": "kicked", "kiss": "kissed",
           "tickle": "tickled", "hug": "hugged"}
MUTUAL_ACTIONS = frozenset(MUTUAL) | {"hug"}


def _check_of(action: str, name: str, other: str) -> dict:
    """Return the check of ``name`` doing ``action`` to (or with) ``other``."""
    return {"who": name, "does": action, ("with" if action in MUTUAL_ACTIONS else "to"): other}


def _phrase(writer: _Writer, person: Person, other: Person | None, tense: str | None = None) -> tuple[str, dict]:
    """Return one thing ``person`` does (alone or to ``other``) as a verb phrase without subject, with its check."""
    scene = writer.scene
    roll = writer.rng.random()
    name = person.name
    style = writer.plot.style

    def form(forms):
        return writer.form(forms, person, tense)

    if person.at == "held":
        roll = 0.45  # one who stays the whole time only acts where they are
    if roll < 0.15:
        spot = person.at = writer.pick([s for s in STANDS[scene] if s != person.at])
        return f"{form(writer.pick(WALKS))} {writer.place(spot)}", {"who": name, "goes": spot}
    if roll < 0.2:
        spot = person.at = writer.pick([s for s in STANDS[scene] if s != person.at])
        forms, pace = writer.pick(PACED)
        return f"{form(forms)} {writer.place(spot)}", {"who": name, "goes": spot, "pace": pace}
    if roll < 0.32:
        seat = writer.pick([s for s in SEATS[scene] if s not in writer.seated and s != person.at]
                           or [s for s in SEATS[scene] if s != person.at])
        writer.seated.add(seat)
        person.at = seat
        return f"{form(writer.pick(SITS))} {writer.place(seat)}", {"who": name, "does": "sit", "on": seat}
    if roll < 0.36 and BEDS[scene] and person.at not in BEDS[scene]:
        bed = person.at = writer.pick(BEDS[scene])
        return f"{form(writer.pick(LIES))} {writer.place(bed)}", {"who": name, "does": "lie", "on": bed}
    if roll < 0.55 or other is None:
        act = writer.pick(tuple(ACTS))
        return form(writer.pick(ACTS[act])), {"who": name, "does": act}
    if roll < 0.75:
        action = writer.pick(tuple(ONE_WAY))
        return form(writer.pick(ONE_WAY[action])).format(o=writer.object(other)), _check_of(action, name, other.name)
    if roll < 0.85:
        action = writer.pick(tuple(NOUNS))
        give = form(("gives {o} a", "gave {o} a", "giving {o} a"))
        return f"{give.format(o=writer.object(other))} {NOUNS[action]}", _check_of(action, name, other.name)
    action = writer.pick(tuple(MUTUAL))
    return form(MUTUAL[action][0]).format(o=writer.object(other)), _check_of(action, name, other.name)


def _simple(writer: _Writer, person: Person, other: Person | None) -> None:
    """One sentence, one thing done; sometimes two joined ("and", ", then", "; then she")."""
    phrase, check = _phrase(writer, person, other)
    if writer.chance(0.35):
        second, check2 = _phrase(writer, person, other)
        second = second.removeprefix("is ")
        joint = writer.pick((" and ", ", then ", " and then ", ", and "))
        writer.say(person, f"{phrase}{joint}{second}", check)
        writer.plot.checks.append(check2)
        return
    writer.say(person, phrase, check)


def _timed(writer: _Writer, first: Person, second: Person) -> None:
    """One sentence where ``second`` does something after ``first``: "When A sits on the sofa, B waves at her"."""
    tense = "past" if writer.plot.style == "past" else "present"
    before, inner = _phrase(writer, first, second, tense)
    writer.last_subject = first
    after, check = _phrase(writer, second, first, tense)
    while check.get("with") and inner.get("with"):  # "After A hugs B, B hugs A" is no way to tell a story
        after, check = _phrase(writer, second, first, tense)
    check = {**check, "after": inner}
    shape = writer.rng.random()
    if shape < 0.5:
        word = writer.pick(("When", "After", "As soon as", "Once", "The moment"))
        opener = f"{word} {writer.mention(first)} {before}, "
        writer.say(second, after, check, opener=opener)
    elif shape < 0.75:
        writer.say(first, f"{before}, and then {writer.mention(second)} {after}", check)
    else:
        writer.say(first, before, None)
        writer.say(second, after, check, opener=writer.pick(("Then ", "After that, ", "A moment later, ")))


def _reply(writer: _Writer, first: Person, second: Person) -> None:
    """A gesture answered: "A waves at B, and B waves back", "A nods at B. She nods back."."""
    tense = "past" if writer.plot.style == "past" else "present"
    wave = writer.chance(0.6)
    verb = ("waves at {o}", "waved at {o}", "waving at {o}") if wave else ("nods at {o}", "nodded at {o}", "nodding at {o}")
    back = ("waves back", "waved back", "waving back") if wave else ("nods back", "nodded back", "nodding back")
    inner = _check_of("wave", first.name, second.name) if wave else {"who": first.name, "does": "nod"}
    answer = _check_of("wave", second.name, first.name) if wave else {"who": second.name, "does": "nod"}
    said = writer.form(verb, first, tense).format(o=writer.object(second))
    answer["after"] = inner
    shape = writer.rng.random()
    if shape < 0.4:
        writer.say(first, f"{said}, and {writer.mention(second)} {writer.form(back, second, tense)}", answer)
    elif shape < 0.6:
        writer.say(first, f"{said}, who {writer.form(back, second, tense)}", answer)
    else:
        writer.say(first, said, None)
        writer.say(second, writer.form(back, second, tense), answer)


def _passive(writer: _Writer, actor: Person, receiver: Person) -> None:
    """A one-way or mutual action told from the receiver: "B is slapped by A", "B gets kissed by A"."""
    action = writer.pick(tuple(PASSIVE))
    be = writer.pick(("was", "got")) if writer.plot.style == "past" else writer.pick(("is", "gets"))
    writer.say(receiver, f"{be} {PASSIVE[action]} by {writer.mention(actor)}", _check_of(action, actor.name, receiver.name))


def _leave(writer: _Writer, person: Person) -> None:
    """Write ``person`` leaving by the door."""
    writer.say(person, writer.form(writer.pick(LEAVES), person), {"who": person.name, "leaves": "door"})


def generate(seed: int, style: str | None = None, names: str | None = None) -> dict:
    """Return one sound plot as a ``crafter-plot-checks/1`` case (plus its ``style``), deterministic in ``seed``.

    Parameters
    ----------
    seed : int
        Generator seed; the same seed gives the same plot.
    style : str, optional
        One of ``STYLES``; drawn from the seed when None.
    names : {"rare", "common"}, optional
        Only names no list holds, or only common ones; each drawn from the seed when None.
    """
    writer = _Writer(np.random.default_rng([seed, 13]), style, names)
    writer.cast(int(writer.rng.integers(1, 4)))
    if writer.plot.style == "screenplay" and writer.chance(0.6):
        writer.plot.sentences.append(writer.pick(HEADINGS[writer.scene]).rstrip("."))
        writer.plot.sentences[-1] += "."
    people = writer.people
    for person in people:
        _opening(writer, person)
    for _ in range(int(writer.rng.integers(1, 4))):
        person = writer.pick(people)
        others = [p for p in people if p is not person]
        other = writer.pick(others) if others else None
        roll = writer.rng.random()
        if other is None or roll < 0.55 or other.at == "held" and roll < 0.8:
            _simple(writer, person, other)
        elif roll < 0.75:
            _timed(writer, other, person)
        elif roll < 0.88:
            _reply(writer, person, other)
        else:
            _passive(writer, person, other)
    if writer.chance(0.3):
        leaver = writer.pick([p for p in people if p.at != "held"] or [None])
        if leaver is not None:
            _leave(writer, leaver)
    _drop_pose_conflicts(writer.plot)
    return writer.plot.case(f"g{seed:05d}")


def _drop_pose_conflicts(plot: Plot) -> None:
    """Drop checks a sound reading need not meet: a later pose check on a seat another took first.

    Two characters told to sit on one armchair or chair: the second is an ill-formed plot for the
    check (the parser may pick another seat of that kind); sofas and beds hold two.
    """
    taken: set[str] = set()
    kept = []
    for check in plot.checks:
        seat = check.get("on") or (check.get("starts") if check.get("pose") in ("sit", "lie") else None)
        if seat in ("armchair", "chair") and seat in taken:
            continue
        if seat:
            taken.add(seat)
        kept.append(check)
    plot.checks = kept


def run(count: int, seed: int, style: str | None = None, names: str | None = None) -> dict:
    """Parse ``count`` generated plots and score them; return counts and the failing cases.

    Returns
    -------
    dict
        ``plots``, ``raised`` and ``invalid`` (lists of (case, message)), ``misses`` (list of (case, check, rows)),
        ``by_type`` (Counter pairs passed/total per check type) and ``by_style``.
    """
    import functools

    from pipeline.plot.fidelity import check_type, score_case
    from pipeline.plot.module import orders_for_scene, scene_labels
    from pipeline.plot.validate import check_valid
    from pipeline.scene import presets

    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    from bench.fidelity import _order_set

    build = functools.lru_cache(maxsize=None)(presets.build_preset)
    labels = {scene: scene_labels(build(scene).objects) for scene in PLACES}
    presets.build_preset, original = build, presets.build_preset
    raised, invalid, misses = [], [], []
    passed, total, style_fail = Counter(), Counter(), Counter()
    try:
        for index in range(count):
            case = generate(seed + index, style, names)
            try:
                document = orders_for_scene(case["scene"], case["plot"], case["cast"])
            except Exception as error:  # noqa: BLE001 - every raise on a sound plot is a finding
                raised.append((case, f"{type(error).__name__}: {error}"))
                style_fail[case["style"]] += 1
                continue
            problems = check_valid(_order_set(document), labels[case["scene"]])
            if problems:
                invalid.append((case, "; ".join(problems)))
            failed = False
            for result in score_case(case, document):
                kind = check_type(result["check"])
                total[kind] += 1
                passed[kind] += result["passed"]
                if not result["passed"]:
                    failed = True
                    misses.append((case, result["check"], document["characters"].get(result["check"]["who"])))
            style_fail[case["style"]] += failed or bool(problems)
    finally:
        presets.build_preset = original
    return {"plots": count, "raised": raised, "invalid": invalid, "misses": misses,
            "by_type": {kind: (passed[kind], total[kind]) for kind in sorted(total)}, "style_fail": dict(style_fail)}


def main(argv: list[str] | None = None) -> int:
    """Generate and parse plots; print what failed. Exit 1 when any plot raised or made invalid orders."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--plots", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--style", choices=STYLES)
    parser.add_argument("--names", choices=("rare", "common"), help="only names no list holds, or only common ones")
    parser.add_argument("--misses", type=int, default=20, help="print this many missed checks")
    parser.add_argument("--show", type=int, default=0, help="print this many generated plots and exit")
    args = parser.parse_args(argv)
    if args.show:
        for index in range(args.show):
            case = generate(args.seed + index, args.style, args.names)
            print(json.dumps(case))
        return 0
    result = run(args.plots, args.seed, args.style, args.names)
    for case, message in result["raised"][:args.misses]:
        print(f"RAISED {case['id']} [{case['scene']}] {case['plot']}\n   {message}")
    for case, message in result["invalid"][:args.misses]:
        print(f"INVALID {case['id']} [{case['scene']}] {case['plot']}\n   {message}")
    for case, check, rows in result["misses"][:args.misses]:
        print(f"MISS {case['id']} [{case['scene']}] {case['plot']}\n   {json.dumps(check)}\n   {json.dumps(rows)[:600]}")
    types = ", ".join(f"{kind} {p}/{t}" for kind, (p, t) in result["by_type"].items())
    print(f"{result['plots']} plots: raised {len(result['raised'])}, invalid {len(result['invalid'])}, "
          f"checks missed {len(result['misses'])}; {types}; plots failing per style {result['style_fail']}")
    return 1 if result["raised"] or result["invalid"] else 0


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    sys.exit(main())
