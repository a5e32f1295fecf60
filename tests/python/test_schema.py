"""The JSON Schema in docs/ describes the files brachiate reads and writes."""

import json

import jsonschema
import pytest

import brachiate


@pytest.fixture
def validator(source_dir):
    schema = json.loads((source_dir / "docs" / "scene.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_bundled_scenes_validate_against_the_schema(source_dir, validator):
    scenes = sorted((source_dir / "examples" / "scenes").glob("*.json"))
    assert scenes, "no bundled scenes found"
    for f in scenes:
        errors = list(validator.iter_errors(json.loads(f.read_text())))
        assert not errors, f"{f.name}: {errors[0].message}"
        brachiate.Scene.load(f)


def test_saved_scenes_validate_against_the_schema(tmp_path, validator):
    s = brachiate.sample_scene(empty_probability=0.2, seed=8)
    s.path = list(brachiate.plan(s).handholds)
    s.save(tmp_path / "s.json")
    assert not list(validator.iter_errors(json.loads((tmp_path / "s.json").read_text())))


@pytest.mark.parametrize(
    "mutate",
    [
        lambda d: d.pop("start"),
        lambda d: d.update(version=6),
        lambda d: d.update(geometry=[{"path": "tree.obj"}]),  # a version 1 file has no geometry
        lambda d: d.update(plan={"fps": 30}),  # a version 1 file has no plan section
        lambda d: d["handholds"][0].update(colour="red"),
        lambda d: d["handholds"][1].update(position=[1, 2]),
        lambda d: d["gibbon"].update(arm_length=0),
        lambda d: d["handholds"][2].update(id=-4),
        lambda d: d["handholds"][2].update(position=[0, 0, 1e16]),
        lambda d: d["gibbon"].update(arm_length=1e-300),
        lambda d: d.update(world={"bounds": {"min": [0, 0, 0], "max": [2e6, 1, 1]}}),
    ],
)
def test_schema_and_loader_both_refuse_a_bad_scene(source_dir, validator, mutate):
    doc = json.loads((source_dir / "examples" / "scenes" / "default.json").read_text())
    mutate(doc)
    assert list(validator.iter_errors(doc))
    with pytest.raises(brachiate.SceneError):
        brachiate.Scene.from_json(json.dumps(doc))


def test_a_version_2_document_with_plan_and_cameras_validates(source_dir, validator):
    doc = json.loads((source_dir / "examples" / "scenes" / "default.json").read_text())
    doc["version"] = 2
    doc["plan"] = {"solver": "blend", "fps": 24, "default_weight": 0.0, "weights": [0.0, 0.5, 1.0],
                   "physics_preset": "vigorous", "physics": {"bias": 0.8, "max_retries": 4, "controls": True},
                   "keyframe": {"lateral_corrective": 1.0}}
    doc["editor"] = {"cameras": [{"name": "side", "position": [8, -12, 5], "focal_point": [8, 2, 4]}]}
    assert not list(validator.iter_errors(doc))
    brachiate.Scene.from_json(json.dumps(doc))
    doc["plan"]["weights"][1] = 7
    assert list(validator.iter_errors(doc))


def test_gaits_validate_from_version_5_only(source_dir, validator, tmp_path):
    doc = json.loads((source_dir / "examples" / "scenes" / "default.json").read_text())
    doc["version"] = 5
    doc["plan"] = {"gait": "auto", "gaits": ["auto", "ricochetal", "continuous"]}
    assert not list(validator.iter_errors(doc))
    (tmp_path / "s.json").write_text(json.dumps(doc))
    assert list(brachiate.load_document(tmp_path / "s.json").plan.gaits) == ["auto", "ricochetal", "continuous"]
    for version, gaits in ((4, ["ricochetal"]), (5, ["hop"])):
        doc["version"], doc["plan"] = version, {"gaits": gaits}
        assert list(validator.iter_errors(doc))
        (tmp_path / "s.json").write_text(json.dumps(doc))
        with pytest.raises(brachiate.SceneError, match=r"plan\.gaits"):
            brachiate.load_document(tmp_path / "s.json")
