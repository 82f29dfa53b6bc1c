"""Given names and the gender they usually are, for plots that name characters without a cast.

A hand-written list of common given names across many languages (English, Irish, Scandinavian,
German, Romance, Slavic, Greek, Arabic, Persian, Turkish, South and East Asian, African), lower
case. A name that is usually either gender ("Sam", "Alex") is in ``NEUTRAL_NAMES`` and in neither
of the others: its gender comes from the plot's pronouns or the cast, or a warning says how to
give it. The parser asks these lists only after the cast and the plot's own words (relation
nouns, pronouns) have not settled it.
"""

from __future__ import annotations

FEMALE_NAMES = frozenset("""
abigail ada adele adriana agnes aisha aiko alba alessandra alexandra alice alicia alina alison alma
amal amanda amara amber amelia amina amy ana anastasia andrea angela angelica anika anita ann anna anne
annika anya aoife arabella aria ariana astrid aurora ava aylin ayesha barbara beatrice bella bianca birgit
brenda bridget brigitte britta camila camille carla carmen carolina caroline cassandra catalina catherine
cecilia celine charlotte chiara chloe christina christine cindy claire clara claudia colette cora cristina
daisy dalia dana daniela daphne daria deborah deepa diana dina dolores donna dora doris dorothy edith elena
eleanor elif elin elisa elisabeth eliza elizabeth ella ellen eloise elsa emilia emily emma erika esther
eva evelyn fatima fatma felicity fiona flora frances francesca freya frida gabriela gabrielle gemma
georgia gina giulia gloria grace greta gretchen gudrun hana hanna hannah harriet hazel heather heidi
helen helena helga hilda hina hiroko holly ida ilse imogen ines ingrid irene iris isabel isabella isla
ivana jacqueline jana jane janet janice jasmine jen jennifer jenny jess beth meg liz sue pam abby becky jessica jill joan joanna johanna josephine
joy judith julia julie juliet kamala karen karin karina kate katharina katherine kathleen katie katja
keiko kerstin kirsten klara krisztina laila lara laura lauren layla leah leila lena leonie
liesl lila lily linda lisa liv liz lois lola lorena lotte louise lucia lucy luisa lydia mabel madeleine
maeve magda magdalena maisie malika mara margaret margot maria mariam marie marina marisol marta martha
mary matilda maya megan mei melanie melissa meredith mia michelle mila mina miriam moira molly monica
nadia nadine naomi natalia natasha nell nia nicole nina noor nora nuala olga olivia paloma pamela paola
patricia paula pauline penelope petra philippa phoebe pia polly priya rachel rana rebecca renata rhiannon
rita roberta rosa rosalind rose rosie ruth sabine sabrina sadie sakura salma samantha sandra sara sarah
saskia selena selma shanti sharon sheila shirin simone siobhan sofia sonia sophia sophie stella stephanie
susan susanne suzanne svetlana sylvia tamara tanya tara teresa tessa thea tina tove ursula valentina
valerie vanessa vera veronica victoria vivian wanda wendy yara yasmin yuki yvonne zainab zara zeynep zoe
zofia zuzana ngozi chioma amaka adaeze folake funmi yetunde akosua abena efua ama wanjiru nyambura
""".split())

MALE_NAMES = frozenset("""
aaron abdul adam adrian ahmed aidan akash alan albert aldo alejandro alessandro alexander alfie alfred ali
amir anders andre andreas andrew angus anil anton antonio arjun armando arnold arthur arturo axel ben
benedict benjamin bernard bjorn boris brian bruno caleb callum carl carlos cedric cesar charles christian
christoph christopher ciaran colin conor cormac craig cyril damian dan daniel darius dave david declan
dennis derek diego dieter dimitri dmitri dominic donal donald douglas duncan dylan eamon edgar edmund
eduardo edward elias elliot emil emilio emmanuel enrique eric erik ernest ethan eugene evan fabian farid
felix fergus fernando finn florian francesco francis franco frank franz fred frederick gabriel gareth gary
gavin geoffrey george gerald gerhard giacomo gianni gil giorgio giovanni gordon graham gregory gunnar gustav
hakim hamid hamza hans harold harry harvey hassan hector heinrich helmut henri henry herbert hiroshi hugh
hugo ian ibrahim igor ivan jack jacob jake jakob james jamal jason javier jeremy jerome jim joachim joe
johan johannes john jonah jonas jonathan jorge jose josef joseph joshua juan julian julius jurgen karl
keith kenji kenneth kevin kieran klaus knut kofi kwame kwabena lars laurence leo leon leonard leonardo
liam lionel lorenzo louis luca lucas ludwig luis luke magnus malcolm manuel marco marcus mario mark martin
mateo matteo matthew matthias max maxim maximilian mehmet michael miguel mikael mike milan miles mohammed
muhammad mustafa nathan neil nicholas nico nikolai nils noah norman oliver omar oscar oskar owen pablo
padraig paolo patrick paul pavel pedro peter philip pierre pieter rafael rahul rajesh ralph ramon raul ravi
raymond reza ricardo richard robert roberto rodrigo roger roland roman ronald rory ross rupert russell ryan
salvatore samuel santiago sean sebastian sergei sergio seth shane simon soren stanley stefan stephen steve
sven takashi tariq ted theo theodore thomas tim timothy tobias todd tom tomas tony travis trevor umar vasily
victor vikram vincent vladimir walter werner wilhelm william xavier yannick yusuf yuri zachary zane
chidi chinedu emeka obinna tunde segun femi kojo kwesi jomo kamau otieno
""".split())

NEUTRAL_NAMES = frozenset(
    "sam alex jordan taylor robin chris charlie jamie casey riley morgan kim pat sasha jesse avery quinn "
    "jan jun kiran akira andy billie bobbie dani drew eden elliott frankie jo kai lee leslie noel parker reese rowan "
    "sky skyler toni yu".split()
)

#: Given names that are also everyday words, and their usual gender ("Will", "Hope", "May", "Bill").
FEMALE_WORD_NAMES = frozenset("hope june may april summer autumn faith dawn mercy ivy pearl violet ruby olive poppy "
                              "ginger honey crystal destiny harmony liberty willow jade charity patience".split())
MALE_WORD_NAMES = frozenset("will bill bob buck jay ray rob chase hunter cliff dean grant heath lance rocky rusty "
                            "wade woody rex sonny duke earl pierce art gene".split())
FEMALE_NAMES = FEMALE_NAMES | FEMALE_WORD_NAMES
MALE_NAMES = MALE_NAMES | MALE_WORD_NAMES

#: names that are also everyday lower-case words ("rose", "frank", "holly"): not taken for a name on
#: their own, only where the plot uses them as one (pipeline.plot.parser._is_name, word_names_used)
WORD_NAMES = frozenset("amber daisy frank hazel heather holly iris joy lily rose sky drew rowan miles ruth "
                       "stella parker".split()) | FEMALE_WORD_NAMES | MALE_WORD_NAMES
