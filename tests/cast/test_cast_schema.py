"""The cast attributes a user authors on /Shot/Cast/<Char> are CrafterCharacterAPI's: the stage
validators accept them with their declared types and flag them with any other."""
from pxr import Sdf, Usd

from pipeline.check import usd_validation

LAYER = """#usda 1.0
(
    defaultPrim = "Shot"
    metersPerUnit = 1
    upAxis = "Z"
)
def Scope "Shot" {
    def SkelRoot "Jack" (prepend apiSchemas = ["CrafterCharacterAPI"]) {
        token crafter:hairStyle = "bob"
        color3f crafter:color:hair = (0.1, 0.08, 0.05)
        color3f crafter:color:shirt = (0.8, 0.1, 0.1)
        string[] crafter:jointMap = ["Hips=pelvis", "LeftUpLeg=thigh_l"]
    }
    def SkelRoot "Amy" (prepend apiSchemas = ["CrafterCharacterAPI"]) {
        %s
    }
}
"""


def _errors(amy: str) -> list[str]:
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.ImportFromString(LAYER % amy)
    return usd_validation(Usd.Stage.Open(layer))[0]


def test_declared_types_validate():
    assert _errors('token crafter:hairStyle = "ponytail"') == []
    stage = Usd.Stage.CreateInMemory()
    prim = stage.DefinePrim("/Jack", "SkelRoot")
    prim.ApplyAPI("CrafterCharacterAPI")
    for name, type_name in (("crafter:asset", "asset"), ("crafter:jointMap", "string[]"),
                            ("crafter:hairStyle", "token"), ("crafter:color:iris", "color3f")):
        assert str(prim.GetAttribute(name).GetTypeName()) == type_name, name
    assert not prim.GetAttribute("crafter:hairStyle").HasValue(), "no fallback: the seed picks the style"


def test_other_types_are_flagged():
    for wrong, name in (('string crafter:hairStyle = "bob"', "crafter:hairStyle"),
                        ("float3 crafter:color:hair = (0.1, 0.1, 0.1)", "crafter:color:hair"),
                        ('string crafter:jointMap = "Hips=pelvis"', "crafter:jointMap")):
        errors = _errors(wrong)
        assert any("AttributeTypeMismatch" in e and name in e for e in errors), (wrong, errors)
