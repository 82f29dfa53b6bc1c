"""Text -> interaction by meaning; unknown texts below the threshold name the supported ones."""
import pytest

from pipeline.errors import MotionError
from pipeline.motion.interaction_library import BY_NAME, SIMILARITY_THRESHOLD, match_interaction, style_from_text


@pytest.mark.parametrize("text, name", [
    ("the two people hug each other.", "hug"), ("they embrace warmly", "hug"),
    ("they greet each other with a firm handshake", "handshake"), ("they chat for a while", "talk"),
    ("they slap hands high in the air", "high_five"), ("one waves hello to the other", "wave"),
    ("one throws a punch and the other blocks it", "punch"), ("one slaps the other in the face", "slap"),
    ("one shoves the other away", "push"), ("they dance and one twirls the other", "dance"),
    ("they bow politely", "bow"), ("they walk hand in hand", "hold_hands"),
    ("one comforts the other with a pat on the shoulder", "pat_shoulder"), ("they take a selfie together", "photo"),
    ("he spins her under his arm", "twirl"),
])
def test_paraphrases_match(text, name):
    match = match_interaction(text)
    assert match.spec.name == name
    assert SIMILARITY_THRESHOLD <= match.similarity <= 1.0 + 1e-5


def test_unknown_text_is_an_error_listing_interactions():
    with pytest.raises(MotionError) as error:
        match_interaction("the stock market closes lower", where="Jack order 3 (interact)")
    message = str(error.value)
    assert "Jack order 3" in message and all(name in message for name in BY_NAME)


def test_style_from_text():
    assert style_from_text("they hug quickly")[0] > 1
    assert style_from_text("they shake hands gently")[1] < 1
    assert style_from_text("they hug") == (1.0, 1.0)
