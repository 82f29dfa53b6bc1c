"""Words the offline parser knows: verbs of motion, posture and action, names, places.

Action verbs map to the canonical names the motion library plays (CONTRACT, issue 13), listed
with their words in ``pipeline.text.actions`` (``ACT_WORDS`` for one person, ``INTERACTION_WORDS``
for two), below both the plot and the motion packages (DESIGN §8); a test keeps them equal to the
libraries'.
"""

from __future__ import annotations

import re

from pipeline.plot.names import FEMALE_NAMES, MALE_NAMES, NEUTRAL_NAMES, WORD_NAMES
from pipeline.scene.vocabulary import CLASS_WORDS
from pipeline.text.actions import INTERACTION_WORDS, nearest

MOTION = frozenset(
    "walk go head move stroll wander come approach cross run hurry rush step return march dash stride "
    "saunter amble wander drift make get jog sprint race storm wander shuffle trudge plod limp stagger "
    "mosey meander scurry hasten bolt stomp hobble dawdle sidle burst barge stumble pop trot scamper flee hustle "
    "lumber traipse stalk zoom speed zip charge hurtle scramble inch totter waddle "
    "shamble dart potter scoot edge trundle barrel leg pelt hare scuttle bustle careen whizz whiz bound lope "
    "toddle mince reel lurch teeter wobble prowl skulk tromp sashay swagger strut pad ramble rove slog "
    "schlep flounce skedaddle scarper visit".split()
)
#: walking speed a verb of motion says, relative to an ordinary walk (1.0; Order.pace); other verbs: 1.0
PACE_VERBS = {
    "tiptoe": 0.5, "creep": 0.5, "sneak": 0.5, "slink": 0.5, "slip": 0.6, "sidle": 0.6,
    "shuffle": 0.6, "trudge": 0.6, "plod": 0.6, "limp": 0.6, "stagger": 0.6, "hobble": 0.6,
    "stroll": 0.75, "amble": 0.75, "wander": 0.75, "saunter": 0.75, "mosey": 0.75, "meander": 0.75,
    "drift": 0.75, "dawdle": 0.75, "lumber": 0.75, "traipse": 0.75,
    "march": 1.2, "stride": 1.2, "stomp": 1.2, "stalk": 1.2,
    "hurry": 1.5, "rush": 1.5, "dash": 1.5, "storm": 1.5, "hasten": 1.5, "scurry": 1.5, "burst": 1.5, "barge": 1.5,
    "trot": 1.5, "scamper": 1.5, "hustle": 1.5, "zoom": 2.0, "flee": 2.0, "speed": 1.5, "zip": 1.5,
    "charge": 1.5, "scramble": 1.5, "hurtle": 2.0, "inch": 0.5, "totter": 0.6, "waddle": 0.7, "stumble": 0.7,
    "jog": 1.8, "run": 2.0, "race": 2.0, "bolt": 2.0, "sprint": 2.5,
    "shamble": 0.6, "potter": 0.75, "edge": 0.5, "trundle": 0.7, "toddle": 0.7, "mince": 0.7, "reel": 0.6,
    "lurch": 0.6, "teeter": 0.6, "wobble": 0.6, "prowl": 0.6, "skulk": 0.6, "sashay": 0.8,
    "swagger": 0.85, "pad": 0.8, "ramble": 0.75, "rove": 0.75, "slog": 0.6, "schlep": 0.6,
    "tromp": 1.2, "flounce": 1.2, "lope": 1.2, "bustle": 1.3, "dart": 1.5, "scoot": 1.5, "scuttle": 1.5,
    "barrel": 1.8, "hare": 1.8, "careen": 1.8, "bound": 1.8, "skedaddle": 1.8, "scarper": 1.8,
    "leg": 2.0, "pelt": 2.0, "whizz": 2.0, "whiz": 2.0,
}
#: adverbs (and "in a hurry") that scale the pace of the clause's walk; "very" etc. strengthen them
PACE_ADVERBS = {
    "slowly": 0.7, "carefully": 0.7, "cautiously": 0.7, "gingerly": 0.7, "unhurriedly": 0.75,
    "leisurely": 0.75, "lazily": 0.75, "calmly": 0.85,
    "quickly": 1.5, "fast": 1.5, "swiftly": 1.5, "rapidly": 1.5, "hurriedly": 1.5, "hastily": 1.5,
    "briskly": 1.3, "urgently": 1.5, "speedily": 1.5, "hurry": 1.5, "rush": 1.5, "haste": 1.5,
    "sluggishly": 0.7, "wearily": 0.75, "tiredly": 0.75, "energetically": 1.3, "sleepily": 0.75,
    "groggily": 0.75, "drowsily": 0.75,
    "stealthily": 0.6, "furtively": 0.6, "unsteadily": 0.7, "shakily": 0.7, "hesitantly": 0.75,
    "tentatively": 0.75, "aimlessly": 0.75, "idly": 0.75, "reluctantly": 0.8, "quietly": 0.8,
    "softly": 0.8, "purposefully": 1.2, "determinedly": 1.2, "eagerly": 1.2, "impatiently": 1.2,
    "angrily": 1.2, "excitedly": 1.2, "furiously": 1.3, "frantically": 1.5, "breathlessly": 1.5,
}
PACE_INTENSIFIERS = frozenset("very really extremely so too incredibly terribly".split())
#: phrases (lower-case tokens) that scale the pace of the clause's walk, as PACE_ADVERBS ("at a snail's pace")
PACE_PHRASES = {
    "at a snail 's pace": 0.5, "at a crawl": 0.5, "taking her time": 0.75, "taking his time": 0.75,
    "taking their time": 0.75, "at a brisk pace": 1.3, "at a jog": 1.8, "in a flash": 1.8, "at a run": 2.0,
    "at full speed": 2.0, "at full tilt": 2.0, "at top speed": 2.0, "like a shot": 2.0,
}


def phrase_pace(pace: float, own: list, verb) -> float:
    """Return a clause's walking pace after its ``PACE_PHRASES`` (``pace`` itself when it has none).

    A phrase scales the pace the verb and adverbs gave, kept within 0.4-2.5 (an ordinary walk is 1.0:
    "runs at full speed" is a sprint, not twice a run).

    Parameters
    ----------
    pace : float
        The pace so far (``PACE_VERBS`` times ``PACE_ADVERBS``).
    own : list of spacy Token
        The clause's own tokens ("walks over to the plant at a snail 's pace").
    verb : spacy Token
        Its verb: a participle adjunct of it counts too ("walks over to the lamp, taking her time").
    """
    tokens = {t.i: t for t in own} | {t.i: t for c in verb.children if c.dep_ in ("advcl", "xcomp") and c.tag_ == "VBG"
                                       for t in c.subtree}
    text = " " + " ".join(tokens[i].lower_ for i in sorted(tokens)) + " "
    factors = [value for phrase, value in PACE_PHRASES.items() if f" {phrase} " in text]
    for factor in factors:
        pace *= factor
    return min(max(pace, 0.4), 2.5) if factors else pace
STEALTH = frozenset("tiptoe sneak creep slip slink skulk prowl".split())  # "tiptoes out", "sneaks in": a quiet exit or entrance
AIMLESS = frozenset("wander stroll roam mill".split())  # alone, still a walk (to a random point)
ENTER = frozenset("enter arrive".split())
#: "comes into the kitchen", "bursts into the bedroom" as a first move in a scene of several rooms: an
#: entrance into that room ("walks into the kitchen" is a walk there)
ROOM_ENTRANCES = frozenset("come burst barge".split())
LEAVE = frozenset("leave exit depart flee escape disappear vanish".split())
SIT = frozenset("sit seat perch settle sink flop plop plonk slump".split())
LIE = frozenset("lie lay recline nap sleep doze snooze sprawl".split())
STAND = frozenset("stand rise".split())
WAKE = frozenset("wake awaken".split())
PERCEIVE = frozenset("see notice admire face listen hear spot".split())  # no motion of their own
STATIVE = frozenset("relax rest work study lounge chill".split())  # on a seat: sitting there
MEET = frozenset("meet".split())
LIGHT_VERBS = frozenset("give share exchange have take".split())  # "gives her a hug", "takes a seat"
# verbs that are no body action of their own (speech, thought, perception, aspect): never "unknown"
NOT_ACTIONS = frozenset(
    "be have do see notice call tell ask meet join follow approach ignore hear find help leave love like miss face "
    "invite thank answer text introduce let make want need know remember recognise recognize wake surprise startle "
    "tease interrupt say reply whisper shout yell mutter murmur think decide realise realize wonder hope seem appear "
    "become begin start try continue keep stay remain feel agree refuse plan mean pretend forget hate notice spot "
    "admire listen explain mention announce promise suggest complain scream hesitate pause freeze return finish "
    "stop end close open turn name apologize apologise greet "
    "mumble stammer stutter grumble insist warn plead swear curse boast brag protest confess admit deny reveal "
    "inform remind assure reassure praise compliment scold nag lecture command demand ponder consider imagine "
    "recall worry hum".split()
)
#: verbs of losing one's balance ("stumbles back", "staggers"): going nowhere, an action the library lacks
#: (an unknown action, never nothing); going somewhere ("staggers to the sofa") they are walks (MOTION)
LOSING_BALANCE = frozenset("stumble stagger reel lurch totter teeter wobble".split())
#: verbs of intending, asking or trying: what their clause wants done is not done ("pretends to sleep",
#: "asks him to sit down", "tries to hug her"), a line saying so, never an order
INTENT_VERBS = frozenset("pretend want wish hope refuse forget need plan threaten mean ask tell beg urge try "
                         "decide promise invite expect".split())
#: what a face and shoulders do ("smiles", "laughs", "sighs"): the library has no clip, so each is an
#: unknown action the orders report, never dropped silently
EXPRESSIONS = frozenset("laugh smile grin chuckle giggle sigh cry weep sob frown blush wink yawn gasp smirk "
                        "pout scowl beam".split())
#: words of a greeting said to someone ("says hello to him"): a wave to them
GREETINGS = frozenset("hello hi hey hiya howdy goodbye bye".split())
#: speech to someone that is a conversation ("tells her a story", "whispers to him")
SPEECH = frozenset("tell whisper explain confide".split())
#: what one drinks ("finishes his coffee", "has a beer at the counter")
DRINKS = frozenset("drink coffee tea beer wine water juice cup glass mug soda whisky whiskey lemonade cocoa "
                   "espresso latte cappuccino champagne cocktail pint milk".split())
PLACES = frozenset(
    "room living_room bedroom kitchen hall hallway corridor house home apartment flat cafe café lounge office "
    "middle center centre corner floor space area scene stage way outside inside place spot shop restaurant "
    "around back forth side edge bathroom garden balcony street garage study".split()
)
# nouns after a preposition that are no object one walks to or sits on ("sits in silence")
NOT_OBJECTS = frozenset(
    "dark darkness silence shadow shade sun sunlight light moment while minute second time front thought peace "
    "quiet tear shock surprise night day evening morning afternoon turn hand arm start beginning outset "
    "lap knee knees shoulder shoulders chest arms feet".split()
)
SEAT_PREPS = ("on", "onto", "in", "into", "at", "", "of")
WALK_PREPS = ("to", "toward", "towards", "into", "onto", "up", "over")  # a missing object here is an error
CLIMB = frozenset("hop jump spring leap climb".split())  # "hops onto the sofa": sits there
FOLLOW = frozenset("follow join approach".split())  # "follows her": walks to where she is
SEAT_AT = ("chair", "stool", "armchair", "sofa", "bench")
SINGLE_SEATS = frozenset("chair stool armchair".split())  # one person each: "sits next to him" finds another
#: "gets dressed", "gets changed": something done to oneself the library has no clip for (an unknown action)
GET_DONE = frozenset("dressed undressed changed ready washed".split())
#: "bursts into tears": an outburst, no way into a place (an unknown action)
OUTBURSTS = frozenset("tear laughter giggle song sob applause".split())  # lemmas
#: verbs of getting off a seat or out of a bed ("slips out of bed", "rolls off the sofa"): up from it
CLAMBER = frozenset("slip climb crawl roll clamber slide tumble".split())
CARRY = frozenset("take carry bring drag haul lug".split())  # "takes it to the sofa": walks there with it  # what one sits on "at the desk/table/counter"
FEMALE = frozenset(
    "she her hers herself woman girl lady girlfriend wife sister mother mom mum daughter aunt niece grandmother "
    "gran granny grandma queen bride actress waitress mommy mummy mama nana nan auntie".split()
)
MALE = frozenset(
    "he him his himself man boy guy gentleman boyfriend husband brother father dad son uncle nephew grandfather "
    "grandpa grandad king groom actor waiter daddy papa granddad gramps".split()
)
#: furniture and fixtures a plot puts people by: one the scene lacks is an error ("stands by the window" in a
#: room with none), as a walk to it is
FIXTURE_WORDS = frozenset(CLASS_WORDS) | frozenset(w for words in CLASS_WORDS.values() for w in words) | frozenset(
    "window desk lamp fireplace piano sink stove oven mirror dresser cupboard shelf nightstand wardrobe bookshelf "
    "bookcase counter bar table sofa couch armchair chair stool bench bed tv door fridge plant".split())
#: family words a plot uses as a name when capitalised and bare ("Grandpa is asleep", "Mom hugs him")
KINSHIP_NAMES = frozenset("grandpa grandma granny gran grandad granddad gramps nana nan mom mum mommy mummy mama "
                          "dad daddy papa auntie".split())
#: words before a name that say who the person is ("Mr. Lee", "Grandma Rose", "Uncle Bob")
TITLES = frozenset("mr mrs ms miss dr doctor prof professor sir madam grandma grandpa granny grandad nana aunt "
                   "auntie uncle mom mum dad papa mama father mother sister brother officer captain".split())
#: nouns for one person: a clause whose subject (or whose interaction's object) is one of these and
#: names no character of the plot ("Her husband hugs her") is an error, never someone else's action
PERSON_NOUNS = (FEMALE | MALE | frozenset(
    "person friend stranger neighbour neighbor roommate flatmate housemate partner spouse customer barista "
    "guest visitor colleague boss child kid teenager student teacher doctor nurse officer fiance fiancee "
    "cousin sibling parent grandparent relative date lover".split())) - frozenset(
    "she her hers herself he him his himself".split())
GROUP_WORDS = frozenset("they them their themselves both couple pair two friends everyone together".split())
KNOWN_NAMES = (FEMALE_NAMES | MALE_NAMES | NEUTRAL_NAMES) - WORD_NAMES  # always a name when capitalised
_LOCATIVE = frozenset("to toward towards near by at beside next in into on onto for from behind past".split())
_IRREGULAR = {
    "sat": "sit", "sitting": "sit", "lying": "lie", "lain": "lie", "stood": "stand", "went": "go", "gone": "go",
    "came": "come", "ran": "run", "running": "run", "got": "get", "getting": "get", "rose": "rise", "slept": "sleep",
    "left": "leave", "met": "meet", "fought": "fight", "shook": "shake", "sank": "sink", "took": "take",
    # "leafs through a book" (not "leaves": that is leaving)
    "leafs": "leaf", "leafed": "leaf", "leafing": "leaf",
}


def _inflections(stem: str) -> dict[str, str]:
    if len(stem) > 2 and stem.endswith("y") and stem[-2] not in "aeiou":  # "hurry": "hurries", "hurried"
        third, past = stem[:-1] + "ies", stem[:-1] + "ied"
    else:
        third = stem + ("es" if stem.endswith(("s", "sh", "ch", "x")) else "s")
        past = stem + ("d" if stem.endswith("e") else "ed")
    gerund = (stem[:-1] if stem.endswith("e") and stem != "be" else stem) + "ing"
    forms = {stem: stem, third: stem, past: stem, gerund: stem}
    if re.fullmatch(r"[^aeiou]*[aeiou][bdgklmnprt]", stem):  # one syllable, one vowel, one consonant:
        forms |= {stem + stem[-1] + "ed": stem, stem + stem[-1] + "ing": stem}  # "clapping", "hugged", "nodded"
    return forms


# -- actions (issue 13) --------------------------------------------------------------
#: one-way interactions that hurt: a third person's blow after one goes to the one who struck
BLOWS = frozenset("slap punch push kick".split())
#: interactions done alike by both whoever the sentence's subject is
SYMMETRIC = frozenset("handshake high_five talk dance hold_hands photo".split())
#: interaction -> (text when one acts on the other, text when both do it alike); no names (Fig. 16)
INTERACTION_TEXTS = {
    "hug": ("one person hugs the other.", "the two people hug each other."),
    "handshake": ("the two people greet each other by shaking hands.",) * 2,
    "talk": ("the two people talk to each other.",) * 2,
    "high_five": ("the two people give each other a high five.",) * 2,
    "wave": ("one person waves at the other.", "the two people wave at each other."),
    "punch": ("one person punches the other, and the other tries to defend.", "the two people fight with each other."),
    "slap": ("one person slaps the other.", "the two people slap each other."),
    "push": ("one person pushes the other away.", "the two people push each other."),
    "dance": ("the two people dance together.",) * 2,
    "bow": ("one person bows to the other.", "the two people bow to each other."),
    "hold_hands": ("the two people hold hands.",) * 2,
    "pat_shoulder": ("one person pats the other on the shoulder.", "the two people pat each other on the shoulder."),
    "photo": ("the two people take a photo together.",) * 2,
    "twirl": ("one person twirls the other.", "the two people twirl each other."),
    "kiss": ("one person kisses the other.", "the two people kiss each other."),
    "kick": ("one person kicks the other.", "the two people kick each other."),
    "tickle": ("one person tickles the other.", "the two people tickle each other."),
    "side_hug": ("one person comforts the other with a hug from the side.",
                 "the two people hug each other from the side."),
    "hand_over": ("one person hands the other something.", "the two people hand each other something."),
    "help_up": ("one person helps the other up.", "the two people help each other up."),
}
#: a clause word that picks an interaction's variant, and the words the order's text then ends with (the
#: library picks the variant from them: ``interaction_library.with_variant``; a test keeps them its variants)
INTERACTION_VARIANTS = {"kiss": (("cheek", "on the cheek"),)}
#: verb lemma -> interaction (the verb alone names it)
INTERACTION_VERBS = {
    "hug": "hug", "embrace": "hug", "cuddle": "hug", "kiss": "kiss", "smooch": "kiss", "peck": "kiss",
    "highfive": "high_five", "dance": "dance", "waltz": "dance", "argue": "talk", "quarrel": "talk",
    "bicker": "talk", "talk": "talk", "chat": "talk", "converse": "talk", "fight": "punch", "punch": "punch",
    "hit": "punch", "strike": "punch", "box": "punch", "push": "push", "shove": "push", "slap": "slap",
    "smack": "slap", "kick": "kick", "tap": "pat_shoulder", "pat": "pat_shoulder", "comfort": "side_hug",
    "console": "side_hug", "tickle": "tickle", "twirl": "twirl", "spin": "twirl", "greet": "handshake",
    "wave": "wave", "bow": "bow", "hand": "hand_over", "pass": "hand_over", "nudge": "push", "elbow": "push",
    "jostle": "push", "thump": "punch", "whack": "punch", "jab": "punch", "sock": "punch", "wallop": "punch",
    "clobber": "punch", "slug": "punch", "snog": "kiss", "poke": "push", "prod": "push",
    "boot": "kick", "deck": "punch", "bash": "punch", "pummel": "punch", "thwack": "punch", "swat": "slap",
    "snuggle": "hug", "nuzzle": "hug", "canoodle": "kiss", "enfold": "hug", "backhand": "slap",
    "gossip": "talk", "natter": "talk", "banter": "talk", "chatter": "talk", "confer": "talk", "discuss": "talk",
    "debate": "talk", "flirt": "talk", "squabble": "talk", "haggle": "talk", "wrestle": "punch", "brawl": "punch",
    "scuffle": "punch", "tussle": "punch", "grapple": "punch",
}
#: noun lemma -> interaction, after a light verb ("gives her a hug") or "with" ("greets him with a kiss")
INTERACTION_NOUNS = {
    "hug": "hug", "embrace": "hug", "cuddle": "hug", "kiss": "kiss", "peck": "kiss", "highfive": "high_five",
    "handshake": "handshake", "dance": "dance", "punch": "punch", "push": "push", "shove": "push", "slap": "slap",
    "kick": "kick", "pat": "pat_shoulder", "tap": "pat_shoulder", "tickle": "tickle", "twirl": "twirl",
    "wave": "wave", "bow": "bow", "photo": "photo", "picture": "photo", "selfie": "photo", "photograph": "photo",
    "chat": "talk", "talk": "talk", "conversation": "talk", "argument": "talk", "discussion": "talk",
    "nudge": "push", "jab": "punch", "thump": "punch", "smack": "slap",
    "snuggle": "hug", "smooch": "kiss", "snog": "kiss", "poke": "push", "whack": "punch",
    "wallop": "punch", "hook": "punch", "uppercut": "punch", "haymaker": "punch", "blow": "punch",
    "word": "talk", "row": "talk", "tiff": "talk", "spat": "talk", "quarrel": "talk", "chinwag": "talk",
    "natter": "talk", "heart-to-heart": "talk", "gossip": "talk",
}
#: verb lemma -> single-person action (particles and objects refine some: see the parser)
ACT_VERBS = {
    "look": "look", "glance": "look", "gaze": "look", "stare": "look", "peer": "look", "watch": "look",
    "peek": "look", "point": "point", "gesture": "point", "nod": "nod", "shrug": "shrug", "clap": "clap",
    "applaud": "clap", "cheer": "cheer", "celebrate": "cheer", "kneel": "kneel", "crouch": "crouch",
    "squat": "crouch", "jump": "jump", "hop": "jump", "leap": "jump", "stretch": "stretch", "phone": "phone",
    "drink": "drink", "sip": "drink", "read": "read", "write": "write", "scribble": "write", "type": "type",
    "tiptoe": "tiptoe", "sneak": "tiptoe", "creep": "tiptoe", "pace": "pace", "collapse": "collapse",
    "grab": "pick_up", "lift": "pick_up", "drop": "put_down", "wave": "wave", "bow": "bow",
    "jot": "write", "scrawl": "write", "pen": "write", "glare": "look", "glower": "look", "squint": "look",
    "ogle": "look", "gawk": "look", "gawp": "look", "eye": "look", "scan": "look_around", "survey": "look_around",
    "dial": "phone", "scroll": "phone", "hunker": "crouch", "whoop": "cheer", "rejoice": "cheer",
    "slurp": "drink", "swig": "drink", "quaff": "drink", "guzzle": "drink",
    "chug": "drink", "crumple": "collapse", "peruse": "read", "skim": "read", "inspect": "look",
    "examine": "look", "observe": "look", "scrutinise": "look", "scrutinize": "look", "peep": "look",
    "leer": "look", "gape": "look", "motion": "point", "indicate": "point", "snatch": "pick_up",
    "seize": "pick_up", "retrieve": "pick_up", "sign": "write", "glug": "drink", "duck": "crouch",
}
#: noun lemma -> single-person action, after a light verb ("takes a sip", "gives a nod", "makes a call")
ACT_NOUNS = {
    "sip": "drink", "drink": "drink", "gulp": "drink", "swig": "drink", "nod": "nod", "shrug": "shrug",
    "bow": "bow", "look": "look", "glance": "look", "peek": "look", "stretch": "stretch", "call": "phone",
    "jump": "jump", "leap": "jump", "wave": "wave",
    "slurp": "drink", "squat": "crouch", "cheer": "cheer", "whoop": "cheer",
    "applause": "clap", "hop": "jump",
}
#: phrasal and noun forms of acts and interactions (issue 13, session 11); the parser's act_of and
#: interaction_of read them. A table holds a word family a stranger types, never one sentence.
#: verbs that do a look by the look they take, no sneaking, throwing or shooting of their own ("sneaks a glance
#: at the door", "casts a glance at the menu", "throws him a dirty look", "steals a peek")
GLANCE_VERBS = frozenset("sneak steal cast shoot throw dart flash send".split())
LOOKS = frozenset("glance look peek peep glimpse".split())
#: verbs one drinks with when what they take is a drink (DRINKS): "finishes his tea", "knocks back his espresso"
DRINK_VERBS = frozenset("finish drain down have enjoy nurse swallow gulp sip drink knock glug neck sup".split())
#: going through pages of something read (READING): "flicks through a magazine", "thumbs through the paper"
PAGE_VERBS = frozenset("flip leaf thumb browse flick riffle page".split())
#: hitting keys is typing: "taps away at his laptop", "hammers away at the keyboard", "bashes out an email"
KEY_VERBS = frozenset("tap bash hammer peck pound clatter bang".split())
KEYBOARDS = frozenset("keyboard laptop computer keys key typewriter".split())
TYPED = frozenset("email e-mail message report letter essay memo reply".split())  # what one types "out"
#: verbs that put a thing down when they have one ("sets it down", "places the book on the nightstand"); with
#: none, or switched "on" with no place ("drops to the floor", "puts the kettle on", "puts on her coat"), they
#: are no put_down
PUT_VERBS = frozenset("put set place drop".split())
#: going down onto the knees: "drops to his knees", "falls to her knees", "sinks to his knees"
KNEEL_VERBS = frozenset("drop fall sink go get slump collapse".split())
#: both arms thrown up: a cheer in joy ("throws her hands up in delight"), else giving up, a shrug ("throws up
#: his hands"); ARMS are lemmas
ARMS_UP_VERBS = frozenset("throw fling".split())
ARMS = frozenset("arm hand".split())
JOY = frozenset("delight joy triumph glee celebration victory excitement jubilation elation happiness".split())
#: a cheer said by what the arm does: verb -> the noun it takes ("punches the air", "pumps her fist in the air")
CHEER_IDIOMS = {"punch": frozenset({"air"}), "pump": frozenset({"fist", "air"}), "raise": frozenset({"fist"})}
#: pointing with a thumb or finger: "jerks his thumb at the wardrobe", "jabs a finger at the door"
POINT_VERBS = frozenset("jerk jab stab stick wag".split())
FINGERS = frozenset("thumb finger".split())
#: what a phone does besides ringing: "checks her messages", "answers the call"
PHONE_NOUNS = frozenset("phone mobile cellphone message text voicemail call".split())
#: a friendly blow on the back or shoulder is a pat ("claps him on the back", "slaps Tom on the shoulder")
BACK_PATS = frozenset("clap slap thump tap pat smack whack".split())
PAT_PLACES = frozenset("back shoulder".split())
#: verbs of handing something to someone ("lends him her pen", "pours him a glass of water", "fetches Tamsin a
#: slice of cake", "gets her a glass", "serves Sam a coffee"): a hand-over to them when a thing is named
GIVE_VERBS = frozenset("give hand pass offer bring toss return slide serve lend pour fetch get chuck lob".split())
#: verbs that make an interaction by the interaction noun they take ("greets her with a hug", "plants a kiss on
#: his cheek", "lands a right hook on his chin", "snaps a selfie with Lucan"); not "blow": a kiss blown from the
#: doorway touches nobody (an unknown action)
NOUN_INTERACTION_VERBS = frozenset("greet comfort console pose throw land plant deliver get receive snap "
                                   "welcome".split())
#: verbs of greeting: done "with" a gesture or an expression they are that gesture ("greets him with a nod": a nod
#: at him, "welcomes her with a smile": no clip, an unknown action), never the handshake "greets him" alone plays
GREET_VERBS = frozenset("greet welcome salute acknowledge hail".split())
#: a light verb and these is a phone call ("gives his sister a ring", "gives me a buzz"); given to someone in the
#: scene a ring is a thing handed over (the interaction reads it first)
PHONE_RINGS = frozenset("ring buzz bell call".split())
#: nouns of a quantity that an act comes "of": "a round of applause", "a burst of applause"
ACT_MEASURES = frozenset("round burst ripple spot bit".split())
#: a light verb and these is a sleep where one is ("has a nap", "grabs forty winks", "takes a snooze")
NAPS = frozenset("nap snooze kip doze siesta catnap lie-down".split())
#: words of a phone that rings ("the phone rings and she answers it"): what one answers after them is the phone
RINGING = frozenset("ring rings rang ringing buzz buzzes buzzed buzzing vibrate vibrates vibrated vibrating "
                    "beep beeps beeped beeping ping pings pinged pinging chime chimes chimed chiming trill trills".split())
PHONE_DEVICES = frozenset("phone telephone mobile cellphone cell smartphone landline".split())
#: what one sees out of a window ("watches the rain", "looks out at the garden"): a look out of it, where the scene
#: has one
OUTSIDE_SIGHTS = frozenset("rain snow garden street road traffic sky sunset sunrise view city skyline sea lake park "
                           "yard stars moon storm weather lightning snowfall drizzle passer-by passersby".split())
#: verbs that carry a thing: carried out of the door or the room, one leaves with it ("heaves his suitcase out of
#: the door", "wheels her bike out of the room")
CARRY_OUT = frozenset("carry drag haul lug heave wheel tote".split())
#: verbs of leaving with no object ("withdraws", "retreats from the room"); with a place to go to, a walk there
WITHDRAW = frozenset("withdraw retreat".split())
#: what one bursts out doing is an outburst, no exit ("bursts out laughing", "bursts out crying")
OUTBURST_DOINGS = frozenset("laugh cry sob giggle weep howl scream".split())
#: angry walks: "stomps off", "stalks out of the room", "flounces out" are read as "storms"
STORM_VERBS = frozenset("storm stomp stalk flounce".split())
#: the feet one gets to: "gets to his feet", "leaps to her feet" is standing up
FEET = frozenset("foot feet".split())
FEET_VERBS = frozenset("get jump leap spring hop scramble struggle stagger clamber haul heave push rise shoot "
                       "bounce".split())
#: actions whose clip itself crosses the floor to the target (no walk there first)
TRAVEL_ACTS = frozenset({"tiptoe", "storm_off"})
#: "make"/"do" + these is no action of its own ("makes her way to the door", "makes a face", "does nothing")
MAKE_IDIOMS = frozenset("way sure face noise sound mistake decision point joke comment effort move exit entrance "
                        "appearance call friend love peace room space time contact thing nothing something anything "
                        "everything same best job favour favor eye eyes mouth".split())
#: what one offers without handing anything over ("offers her his hand")
BODY_PARTS = frozenset("hand hands arm arms shoulder cheek".split())
#: things one reads ("flips through a magazine")
READING = frozenset("book magazine newspaper paper novel letter comic script notebook diary menu".split())
#: actions a seated character does in its seat (the rest stand up first)
#: single-person acts that answer what another just did ("Ada takes a bow. Felix applauds.")
APPLAUSE = frozenset({"clap", "cheer"})
#: verbs of being served, done at the counter when the scene has one ("orders a coffee", "pays for it")
SERVICE = frozenset("order buy pay serve".split())
#: single-person actions done seated when done "at" a table or desk ("reads at the desk", "types at a table")
DESK_WORK = frozenset("read write type".split())
#: single-person actions motion plays seated when the actor sits (``pipeline.motion.act.ACTIONS`` specs with
#: ``seated``; a test keeps them equal): no stand before them
SEATED_ACTIONS = frozenset(
    "look look_around look_window point nod shake_head shrug clap cheer cross_arms phone drink read write type "
    "wave stretch".split()
)
#: interactions whose receiver may start sitting, lying, kneeling or crouching and is got up by them
#: (the library's ``from_down`` specs; a test keeps them equal): no stand before, standing after
RISING_RECEIVER = frozenset({"help_up"})
#: interactions played with either partner sitting, lying, kneeling or crouching (the library's
#: ``seated_ok`` specs; a test keeps them equal): no stand before, the seat carries on after
SEATED_INTERACTIONS = frozenset({"talk"})
#: interactions a sitting receiver takes in its seat (the library's ``seated_receiver`` specs; a test
#: keeps them equal): no stand before, the seat carries on after; a lying receiver still gets up
SEATED_RECEIVER = frozenset({"kiss", "hand_over", "pat_shoulder", "wave", "bow"})
#: interactions a sitting actor does from its seat (the library's ``seated_actor`` specs; a test keeps them
#: equal): "Mia is sitting on the sofa. She hands Ben a cup" (or waves at him): no stand before
SEATED_ACTOR = frozenset({"hand_over", "wave"})
#: interactions two sitting side by side play in their seats (the library's ``seated_beside`` specs; a test
#: keeps them equal): "Amy sits next to Jack on the sofa and kisses him": no stand for either
SEATED_BESIDE = frozenset({"kiss", "hug", "hold_hands", "side_hug"})
#: interactions one person can also do alone ("Tom dances in front of the TV"): no partner is implied
SOLO_CAPABLE = frozenset({"dance"})
#: interactions that are single-person acts too: done towards someone who has left, they are the act
SOLO_GESTURES = frozenset(INTERACTION_VERBS.values()) & frozenset(ACT_VERBS.values())
#: words saying the subject does it without a partner
ALONE_WORDS = ("alone", "by himself", "by herself", "on his own", "on her own", "by themselves", "solo")
#: words saying a clause is how the scene opens ("sits on the sofa as the scene opens")
OPENING_WORDS = ("as the scene opens", "as the scene begins", "as the scene starts", "the scene opens with",
                 "the scene begins with", "the scene opens on", "the scene begins on", "at the start", "at the beginning", "as the shot opens", "we open on",
                 "as the curtain rises", "in the beginning", "at first", "initially", "to begin with", "to start with",
                 "when the scene opens", "when the scene begins", "when the scene starts")
#: phrases before a clause saying it happens after the one before ("a moment later", "in response")
#: phrases before a clause saying it happens at the same time as the one before ("at the same time")
TOGETHER_PHRASES = ("at the same time", "in the meantime", "meanwhile", "all the while", "at that moment")
THEN_PHRASES = ("a moment later", "moments later", "a second later", "seconds later", "minutes later", "soon after",
                "shortly after", "shortly afterwards", "after a moment", "after a while", "after a pause",
                "after that", "after this", "in response", "in reply", "in return", "at once", "right away", "a beat later",
                "with that", "only then", "just then")
#: phrases anywhere in a clause saying it answers the one before ("he kisses her in return")
ANSWER_PHRASES = ("in return", "in response", "in reply", "in answer")
#: words saying a stay lasts until the shot ends
HOLD_WORDS = ("the whole time", "the entire time", "all the time", "throughout", "all along", "the whole scene",
              "the entire scene", "the whole shot", "all scene", "all day", "all morning", "all afternoon",
              "all evening", "all night")


#: a described interaction (bracket or LLM orders) names a library action from this similarity up.
#: Descriptions in the paper's style ("one person ... the other.") share most of their words, so
#: other actions score high too: on 18 such descriptions the right action scored 0.86-1.00, wrong
#: nearest ones 0.48-0.76 ("juggles balls for" -> hand_over 0.52, "taps on the shoulder" -> hand_over 0.76).
DESCRIBED_INTERACTION_THRESHOLD = 0.8


def closest_interactions(text: str, k: int = 3) -> list[tuple[str, float]]:
    """Return the ``k`` two-person actions whose descriptions are nearest to ``text``, best first.

    Each action scores its best description (its short words and both phrasings of
    ``INTERACTION_TEXTS``), as ``pipeline.text.actions.nearest``.
    """
    rows = [*INTERACTION_WORDS.items()]
    rows += sorted((name, text) for name, texts in INTERACTION_TEXTS.items() for text in set(texts))
    return nearest(text, rows, k)


# every form of every action verb: the small tagger reads some as nouns ("Peter enters,", "they hug")
_VERB_FORMS = {
    form: stem
    for stem in MOTION | ENTER | LEAVE | SIT | LIE | STAND | WAKE | MEET | set(INTERACTION_VERBS) | set(ACT_VERBS)
    | EXPRESSIONS | KEY_VERBS | PAGE_VERBS - {"page", "leaf"} | {"wait", "stay", "remain", "linger", "storm"}
    for form, stem in _inflections(stem).items()
} | _IRREGULAR
# verbs whose subject is a person: a capitalised word doing one of these is a name
HUMAN_VERBS = (
    MOTION | ENTER | LEAVE | SIT | LIE | STAND | WAKE | PERCEIVE | STATIVE | MEET | set(INTERACTION_VERBS)
    | set(ACT_VERBS) | NOT_ACTIONS | EXPRESSIONS | LIGHT_VERBS | CLIMB | FOLLOW
    | frozenset("pick grab hold order apologize apologise wait".split())
)
